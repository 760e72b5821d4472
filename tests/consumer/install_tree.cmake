# install_tree.cmake: the install_tree test, the fixture of install_consumer and
# install_examples: empty the scratch folder WORK_DIR, install the build BINARY_DIR into
# WORK_DIR/prefix and check that the package config and the data files are there.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BINARY_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
foreach(f ${LIBDIR}/cmake/hapto/haptoConfig.cmake ${DATADIR}/hapto/scenes/default.yaml
          ${DATADIR}/hapto/assets/meshes/open_box.obj ${DATADIR}/hapto/models/delta7.yaml)
  if(NOT EXISTS "${WORK_DIR}/prefix/${f}")
    message(FATAL_ERROR "install: ${WORK_DIR}/prefix/${f} is missing")
  endif()
endforeach()
