# GoogleTest suites, one folder per module; each test program links only the module it
# tests (and what that module uses), so an include against the dependency rule
# (docs/architecture.md) fails to build
find_package(GTest REQUIRED)
include(GoogleTest)

# hapto_test(NAME MODULE SOURCES... [COST C]): a test program of one module (a hapto::
# target); COST: ctest starts its tests before cheaper ones (long scans first, so that -j2
# runs the short tests beside them instead of after)
function(hapto_test name module)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "COST" "")
  if(NOT arg_COST)
    set(arg_COST 0)
  endif()
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${module} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # tests/*.hpp helpers
  target_compile_definitions(${name} PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HAPTO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  hapto_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${arg_COST})
endfunction()

hapto_test(core_tests hapto::core core/errors_test.cpp core/input_file_test.cpp
  core/parallel_for_test.cpp)

hapto_test(device_tests hapto::device
  device/kinematics_test.cpp
  device/wrist_test.cpp
  device/gravity_test.cpp
  device/identification_test.cpp
  device/capability_test.cpp
  device/device_spec_test.cpp
  device/ideal_device_test.cpp
  device/pointer_device_test.cpp
  device/kinematic_device_test.cpp
  device/model_io_test.cpp
  device/sim_plant_test.cpp)

hapto_test(lab_tests hapto::lab
  lab/evaluation_test.cpp
  lab/report_test.cpp
  lab/touch_test.cpp
  lab/plot_test.cpp)
# the virtual-wall passivity bench (its own program: its sweeps run long)
# the palpation scans (each seeded placement a scan of its own, 2-4 minutes each here)
hapto_test(palpation_tests hapto::lab lab/palpation_test.cpp COST 1000)

hapto_test(passivity_tests hapto::lab lab/passivity_test.cpp lab/passivity_ideal_test.cpp
           lab/passivity_one_dof_test.cpp)

hapto_test(cli_tests hapto_cli
  cli/capture_physics_test.cpp
  cli/capture_soft_test.cpp
  cli/cli_test.cpp
  cli/command_names_test.cpp
  cli/device_faults_test.cpp
  cli/flags_test.cpp
  cli/ideal_device_test.cpp
  cli/input_files_test.cpp
  cli/outputs_test.cpp
  cli/palpate_command_test.cpp
  cli/run_test.cpp
  cli/scene_check_test.cpp
  cli/soft_command_test.cpp)
add_dependencies(cli_tests hapto)
# (the output tests parse what hapto writes with nlohmann-json)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
if(TARGET hapto-emulator)  # InputFiles.* runs it too
  add_dependencies(cli_tests hapto-emulator)
endif()

# the install tree works for other CMake projects: install_tree installs into a scratch
# prefix (emptied first); against it, with find_package(hapto), install_consumer configures,
# builds and runs a tiny consumer, install_examples builds examples/ on its own and runs its
# five Example.* tests
set(install_test_dir ${PROJECT_BINARY_DIR}/install-test)
add_test(NAME install_tree
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${install_test_dir}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DDATADIR=${CMAKE_INSTALL_DATADIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_tree.cmake)
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${install_test_dir}/prefix
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${install_test_dir}/consumer -DRUN=consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
add_test(NAME install_examples
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${install_test_dir}/prefix
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples -DNAME=examples
                 -DWORK_DIR=${install_test_dir}/examples -DCTEST=${CMAKE_CTEST_COMMAND}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_tree PROPERTIES TIMEOUT 300 FIXTURES_SETUP hapto_install)
set_tests_properties(install_consumer install_examples PROPERTIES TIMEOUT 900
                     FIXTURES_REQUIRED hapto_install)

add_subdirectory(render)
add_subdirectory(engine)

# the serial-link suites: the protocol in memory, the host driver against the emulator
# process over a real pseudo-terminal
if(HAPTO_WITH_SERIAL)
  hapto_test(serial_tests hapto::device device/protocol_test.cpp device/serial_test.cpp)
  add_dependencies(serial_tests hapto-emulator)
  target_compile_definitions(serial_tests PRIVATE HAPTO_EMULATOR="$<TARGET_FILE:hapto-emulator>")
  # the engine over the serial link: the loop in-process and `hapto run` against the emulator
  hapto_test(engine_link_tests hapto::engine engine/engine_link_test.cpp)
  add_dependencies(engine_link_tests hapto-emulator hapto)
  target_compile_definitions(engine_link_tests PRIVATE
                             HAPTO_EMULATOR="$<TARGET_FILE:hapto-emulator>")
endif()

# the dependency rule on the real tree, and the check itself on a tree that breaks it in
# three places (each must be named) and keeps it in a fourth (which must not be)
set(check_includes ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
add_test(NAME Architecture.IncludesFollowTheDependencyRule
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${check_includes})
add_test(NAME Architecture.TheCheckNamesEveryIncludeAgainstTheRule
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/architecture/against_the_rule
                 -P ${check_includes})
set_tests_properties(Architecture.TheCheckNamesEveryIncludeAgainstTheRule PROPERTIES
  PASS_REGULAR_EXPRESSION
  "device/src/bad.cpp: device/ may not include hapto/engine/.*engine/src/geometry/bad.cpp: engine layer runtime/ is above.*render/src/bad.cpp: render/ may not include hapto/engine/"
  FAIL_REGULAR_EXPRESSION "fine.cpp")

# the live view in a real window: Xvfb, xdotool, the view's screenshot key (docs/view.md)
find_package(X11 REQUIRED)
hapto_test(view_tests hapto::view view/live_view_test.cpp view/x11_client.cpp)
add_dependencies(view_tests hapto)
target_link_libraries(view_tests PRIVATE nlohmann_json::nlohmann_json X11::X11)
