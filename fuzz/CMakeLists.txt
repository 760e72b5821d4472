# libFuzzer targets (HAPTO_BUILD_FUZZ=ON, clang only). scripts/fuzz.sh configures build-fuzz/
# with -fsanitize=fuzzer-no-link,address,undefined in CMAKE_CXX_FLAGS, so the code under test
# is coverage-instrumented and sanitized, and builds only these targets; they link
# libFuzzer's main. docs/safety.md has how to run and reproduce.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HAPTO_BUILD_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz.sh")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "HAPTO_BUILD_FUZZ: CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link, so the "
                  "libraries are not coverage-instrumented (scripts/fuzz.sh sets it)")
endif()

# the code under test, compiled here from its sources rather than by building the whole
# hapto_device and hapto_engine libraries, so that the fuzz build stays short; a source the
# targets come to need goes here too (the link fails until it does)
find_package(assimp REQUIRED)
add_library(hapto_fuzz_code STATIC
  ${PROJECT_SOURCE_DIR}/core/src/errors.cpp
  ${PROJECT_SOURCE_DIR}/core/src/input_files.cpp
  ${PROJECT_SOURCE_DIR}/core/src/yaml_reader.cpp
  ${PROJECT_SOURCE_DIR}/device/src/device_spec.cpp
  ${PROJECT_SOURCE_DIR}/device/src/serial/protocol.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/scene_io.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/scene_soft_io.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/asset_files.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/mesh_import.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/mesh_import_clean.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/mesh_import_gltf.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/mesh_import_ply.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/mesh_import_stl.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/scene/texture_check.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/geometry/triangle_mesh.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/soft/tet_mesh.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/soft/volume_mesh_file.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/soft/volume_mesh_gmsh.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/soft/volume_mesh_tetgen.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/soft/volume_mesh_text.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/soft/volume_mesh_vtk.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/geometry/height_map.cpp
  ${PROJECT_SOURCE_DIR}/core/src/png_file.cpp
  ${PROJECT_SOURCE_DIR}/core/src/image.cpp)
target_include_directories(hapto_fuzz_code PUBLIC ${PROJECT_SOURCE_DIR}/core/include
                                                  ${PROJECT_SOURCE_DIR}/device/include
                                                  ${PROJECT_SOURCE_DIR}/engine/include
                                                  ${PROJECT_SOURCE_DIR}/render/include)
target_link_libraries(hapto_fuzz_code PUBLIC Eigen3::Eigen PRIVATE yaml-cpp assimp::assimp PNG::PNG)
hapto_warnings(hapto_fuzz_code)

function(hapto_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE hapto_fuzz_code)
  hapto_warnings(${name})
endfunction()

# parse_scene_text on the input
hapto_fuzzer(fuzz_scene fuzz_scene.cpp)
# import_mesh (readers + cleaning) on a temporary file; the first byte picks the extension
# (glTF among them: the node graph check)
hapto_fuzzer(fuzz_mesh_import fuzz_mesh_import.cpp)
# the texture path: the PNG header check, then decoding what it accepts
hapto_fuzzer(fuzz_texture fuzz_texture.cpp)
# the serial frame Decoder, in chunks, with its invariants checked
hapto_fuzzer(fuzz_serial fuzz_serial.cpp)
# read_volume_mesh (gmsh, VTK legacy, TetGen) on temporary files; the first byte picks
hapto_fuzzer(fuzz_volume_mesh fuzz_volume_mesh.cpp)
