# examples: small programs on the engine, each built and run by the test suite
function(hapto_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE hapto::view)
  target_compile_definitions(example_${name} PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  hapto_warnings(example_${name})
endfunction()

hapto_example(assembly)
add_test(NAME Example.Assembly COMMAND example_assembly)

hapto_example(custom_device)
add_test(NAME Example.CustomDevice COMMAND example_custom_device)

hapto_example(palpation)
add_test(NAME Example.Palpation COMMAND example_palpation ${PROJECT_SOURCE_DIR}/scenes/palpation.yaml
                                        ${CMAKE_CURRENT_BINARY_DIR}/force_depth.csv)

hapto_example(capture)
add_test(NAME Example.Capture COMMAND example_capture ${PROJECT_SOURCE_DIR}/scenes/default.yaml
                                      ${CMAKE_CURRENT_BINARY_DIR}/capture_frames 20)
