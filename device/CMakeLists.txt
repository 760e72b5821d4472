# hapto::device: the device interface and its implementations: the paper's delta model
# (model/: kinematics, wrist, gravity, identification), the simulated plant (sim/) and the
# serial link to the prototype with its firmware emulator (serial/)
set(embedded_model ${CMAKE_CURRENT_BINARY_DIR}/embedded_delta7.cpp)
add_custom_command(
  OUTPUT ${embedded_model}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/models/delta7.yaml
          -DOUTPUT=${embedded_model} -DFUNCTION=hapto::device::embedded_delta7_yaml
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/delta7.yaml ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding device/models/delta7.yaml")

hapto_library(device
  src/device.cpp
  src/device_make.cpp
  src/device_spec.cpp
  src/kinematic_device.cpp
  src/model/capability.cpp
  src/model/gravity.cpp
  src/model/identification.cpp
  src/model/kinematics.cpp
  src/model/model_io.cpp
  src/model/reference_dynamics.cpp
  src/model/reference_model.cpp
  src/model/workspace.cpp
  src/model/wrist.cpp
  src/sim/ideal_device.cpp
  src/sim/pointer_device.cpp
  src/sim/sim_device.cpp
  src/sim/sim_plant.cpp
  ${embedded_model})
target_link_libraries(hapto_device PUBLIC hapto::core Eigen3::Eigen)
target_compile_definitions(hapto_device PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(FILES models/delta7.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/hapto/models)

# the serial link (protocol, host driver) and the firmware emulator program
if(HAPTO_WITH_SERIAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/serial/serial.cmake)
  target_compile_definitions(hapto_device PRIVATE HAPTO_HAS_SERIAL=1)
endif()
