# hapto: a haptic rendering engine built around a 7-DOF modified-delta interface.
cmake_minimum_required(VERSION 3.25)
project(hapto VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HAPTO_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(HAPTO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HAPTO_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(HAPTO_WITH_SERIAL "Build the serial link and the firmware emulator" ON)
option(HAPTO_WITH_PYTHON "Build the Python bindings (import hapto; python/, docs/python.md)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)

# warnings for every hapto target
function(hapto_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(HAPTO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

include(cmake/hapto_library.cmake)
# the modules, each using only those before it (docs/architecture.md)
add_subdirectory(core)
add_subdirectory(device)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(view)
add_subdirectory(lab)
add_subdirectory(cli)
if(HAPTO_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(HAPTO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # the examples are built with the tests and run as tests
  add_subdirectory(examples)
endif()
if(HAPTO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# package config: find_package(hapto) gives the modules' targets hapto::core, hapto::device,
# hapto::engine, hapto::png, hapto::render, hapto::view, hapto::lab, and HAPTO_SCENE_DIR:
# the scenes, installed with the assets they use (the standalone examples/ build uses them)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hapto/scenes
        FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hapto/assets)
install(EXPORT haptoTargets NAMESPACE hapto:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hapto)
configure_package_config_file(cmake/haptoConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/haptoConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hapto)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/haptoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/haptoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/haptoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hapto)

# libFuzzer targets (clang only; scripts/fuzz.sh builds and runs them in build-fuzz/)
option(HAPTO_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(HAPTO_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
