# hapto::core: what every module uses: located input errors and the YAML reader, files
# written whole, the monotonic clock, parallel_for, the triple buffer
find_package(Threads REQUIRED)
hapto_library(core
  src/errors.cpp
  src/input_files.cpp
  src/output_files.cpp
  src/parallel_for.cpp
  src/yaml_reader.cpp)
target_link_libraries(hapto_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE yaml-cpp)

# hapto::png: 8-bit RGB images in memory and PNG files written atomically and read back
# (plots, captured frames, textures, haptic height maps); libpng
add_library(hapto_png STATIC src/png_file.cpp src/image.cpp)
add_library(hapto::png ALIAS hapto_png)
set_target_properties(hapto_png PROPERTIES EXPORT_NAME png OUTPUT_NAME hapto_png)
target_include_directories(hapto_png PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hapto_png PRIVATE PNG::PNG)
hapto_warnings(hapto_png)
install(TARGETS hapto_png EXPORT haptoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
