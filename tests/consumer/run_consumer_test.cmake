# run_consumer_test.cmake: configure, build and run a project outside hapto, SOURCE_DIR,
# against the hapto installed in PREFIX (by the install_tree test), with find_package(hapto),
# in the scratch folder WORK_DIR (emptied first). Warnings are errors. RUN names the program
# to run from the build; without RUN the project's own tests run, with CTEST.
if(NOT NAME)
  set(NAME consumer)
endif()
if(NOT EXISTS "${PREFIX}")
  message(FATAL_ERROR "no install in ${PREFIX} (the install_tree test makes it)")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build"
                        -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_COMPILE_WARNING_AS_ERROR=ON
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the ${NAME} failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" --parallel 2
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the ${NAME} failed: ${rc}")
endif()
if(RUN)
  execute_process(COMMAND "${WORK_DIR}/build/${RUN}" RESULT_VARIABLE rc)
else()
  execute_process(COMMAND ${CTEST} --test-dir "${WORK_DIR}/build" --output-on-failure
                  RESULT_VARIABLE rc)
endif()
if(rc)
  message(FATAL_ERROR "the ${NAME} failed: ${rc}")
endif()
