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
