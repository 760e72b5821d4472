# the serial-link suites: the protocol in memory, the host driver against the emulator
# process over a real pseudo-terminal
hapto_test(serial_tests
  ${CMAKE_CURRENT_LIST_DIR}/protocol_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/serial_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/engine_link_test.cpp)
add_dependencies(serial_tests hapto-emulator)
target_compile_definitions(serial_tests PRIVATE HAPTO_EMULATOR="$<TARGET_FILE:hapto-emulator>")
