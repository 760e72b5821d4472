# the serial-link suites: the protocol in memory, the host driver against the emulator
# process over a real pseudo-terminal
hapto_test(serial_tests
  ${CMAKE_CURRENT_LIST_DIR}/protocol_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/serial_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/engine_link_test.cpp)
# the engine-link tests run hapto-emulator and `hapto run` over the serial link
add_dependencies(serial_tests hapto-emulator hapto)
target_compile_definitions(serial_tests PRIVATE HAPTO_EMULATOR="$<TARGET_FILE:hapto-emulator>")
