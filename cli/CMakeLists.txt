# the hapto command-line program and its report helpers (JSON, CSV, PNG plots)
set(embedded_scene ${CMAKE_CURRENT_BINARY_DIR}/embedded_default_scene.cpp)
add_custom_command(
  OUTPUT ${embedded_scene}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/scenes/default.yaml
          -DOUTPUT=${embedded_scene} -DFUNCTION=hapto::cli::embedded_default_scene_yaml
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/scenes/default.yaml ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding scenes/default.yaml")
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
add_library(hapto_cli STATIC
  ${embedded_scene}
  args.cpp
  capture_command.cpp
  device_commands.cpp
  eval_commands.cpp
  json.cpp
  evaluate_command.cpp
  passivity_command.cpp
  passivity/device.cpp
  passivity/one_dof.cpp
  passivity/passivity_setup.cpp
  passivity/scene.cpp
  passivity/sweep.cpp
  replay_command.cpp
  run_command.cpp
  run_trace.cpp
  scene_commands.cpp
  palpate_command.cpp
  soft_command.cpp
  touch_command.cpp
  view_command.cpp
  report_files.cpp)
target_include_directories(hapto_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hapto_cli PUBLIC hapto::view hapto::lab)
# the JSON writer (cli/json.cpp) and the flag parser (cli/args.cpp): kept out of the headers
target_link_libraries(hapto_cli PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11)
hapto_warnings(hapto_cli)

add_executable(hapto main.cpp)
target_link_libraries(hapto PRIVATE hapto_cli)
hapto_warnings(hapto)
install(TARGETS hapto RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
