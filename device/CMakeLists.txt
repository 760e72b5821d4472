# hapto::device: device models, kinematics, gravity models, identification.
set(embedded_model ${CMAKE_CURRENT_BINARY_DIR}/embedded_delta7.cpp)
add_custom_command(
  OUTPUT ${embedded_model}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/models/delta7.yaml
          -DOUTPUT=${embedded_model} -DFUNCTION=hapto::device::embedded_delta7_yaml
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/delta7.yaml ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding device/models/delta7.yaml")

add_library(hapto_device STATIC
  src/capability.cpp
  src/device.cpp
  src/eval_force.cpp
  src/eval_gravity.cpp
  src/eval_rig.cpp
  src/gravity.cpp
  src/identification.cpp
  src/kinematics.cpp
  src/model_io.cpp
  src/parallel_for.cpp
  src/reference_dynamics.cpp
  src/reference_model.cpp
  src/report.cpp
  src/sim_device.cpp
  src/sim_plant.cpp
  src/workspace.cpp
  src/wrist.cpp
  src/yaml_reader.cpp
  ${embedded_model})
add_library(hapto::device ALIAS hapto_device)
set_target_properties(hapto_device PROPERTIES EXPORT_NAME device OUTPUT_NAME hapto_device)
target_include_directories(hapto_device PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hapto_device PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_definitions(hapto_device PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hapto_warnings(hapto_device)

install(TARGETS hapto_device EXPORT haptoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/hapto DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES models/delta7.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/hapto/models)

# the serial link (protocol, host driver) and the firmware emulator program
if(HAPTO_WITH_SERIAL AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/serial.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/serial.cmake)
  target_compile_definitions(hapto_device PRIVATE HAPTO_HAS_SERIAL=1)
endif()
