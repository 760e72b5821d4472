# GoogleTest suites, mirroring the modules
find_package(GTest REQUIRED)
include(GoogleTest)

function(hapto_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hapto_cli GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HAPTO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  hapto_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

hapto_test(device_tests
  device/kinematics_test.cpp
  device/wrist_test.cpp
  device/gravity_test.cpp
  device/identification_test.cpp
  device/capability_test.cpp
  device/model_io_test.cpp
  device/input_file_test.cpp
  device/report_test.cpp
  device/sim_plant_test.cpp
  device/evaluation_test.cpp)

hapto_test(cli_tests
  cli/plot_test.cpp
  cli/cli_test.cpp
  cli/device_faults_test.cpp
  cli/flags_test.cpp
  cli/input_files_test.cpp
  cli/outputs_test.cpp
  cli/run_test.cpp
  cli/scene_check_test.cpp)
add_dependencies(cli_tests hapto)
if(TARGET hapto-emulator)  # InputFiles.* runs it too
  add_dependencies(cli_tests hapto-emulator)
endif()

# the install tree works for another CMake project: install, then configure and build a
# tiny consumer against it
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# suites of other modules live in their own folders
foreach(module render engine)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# the serial-link suites (protocol, host driver against the emulator over a pty)
if(HAPTO_WITH_SERIAL)
  include(${CMAKE_CURRENT_SOURCE_DIR}/device/serial.cmake OPTIONAL)
endif()
