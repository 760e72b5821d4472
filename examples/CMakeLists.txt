# examples: small programs on the engine. This folder builds two ways:
#  - inside hapto's build (add_subdirectory from the top level), where the test suite builds
#    them and runs them as the Example.* tests;
#  - on its own, against an installed hapto found with find_package(hapto):
#      cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
#      cmake --build build-examples && ctest --test-dir build-examples
#    (the install_examples test does exactly this against a scratch install).
# Either way the examples link only hapto:: targets, the names the package exports, and
# find their default scenes in HAPTO_SCENE_DIR: the sources' scenes/ here, the installed
# <prefix>/share/hapto/scenes (set by haptoConfig.cmake) on their own.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(hapto_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(hapto 0.1 REQUIRED)
  # the warnings hapto builds with (-DCMAKE_COMPILE_WARNING_AS_ERROR=ON makes them errors)
  function(hapto_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                             -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                                             -Woverloaded-virtual)
  endfunction()
  set(HAPTO_EXAMPLE_FRAMES 5 CACHE STRING "Frames the Example.Capture test writes")
  enable_testing()
  set(scene_dir ${HAPTO_SCENE_DIR})
else()
  set(scene_dir ${PROJECT_SOURCE_DIR}/scenes)
  set(HAPTO_EXAMPLE_FRAMES 20)
endif()

# hapto_example(name libs...): example_<name> from <name>.cpp, linking the hapto:: targets
function(hapto_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE ${ARGN})
  target_compile_definitions(example_${name} PRIVATE HAPTO_SCENE_DIR="${scene_dir}")
  hapto_warnings(example_${name})
endfunction()

hapto_example(assembly hapto::engine hapto::device)
add_test(NAME Example.Assembly COMMAND example_assembly)  # the default scene

hapto_example(bimanual hapto::engine hapto::device)
add_test(NAME Example.Bimanual COMMAND example_bimanual)  # scenes/bimanual.yaml

hapto_example(custom_device hapto::engine hapto::device)
add_test(NAME Example.CustomDevice COMMAND example_custom_device)

hapto_example(palpation hapto::engine hapto::device)
add_test(NAME Example.Palpation COMMAND example_palpation ${scene_dir}/palpation.yaml)

hapto_example(capture hapto::view hapto::engine hapto::device)
add_test(NAME Example.Capture COMMAND example_capture ${scene_dir}/default.yaml
                                      ${CMAKE_CURRENT_BINARY_DIR}/capture_frames
                                      ${HAPTO_EXAMPLE_FRAMES})
