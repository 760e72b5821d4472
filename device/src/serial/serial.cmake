# the serial link: protocol and host driver in hapto::device, the firmware emulator program
target_sources(hapto_device PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/protocol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/serial_device.cpp)

# hapto-emulator: the prototype's firmware around the simulated device, on a pty
add_executable(hapto-emulator
  ${CMAKE_CURRENT_LIST_DIR}/emulator/firmware.cpp
  ${CMAKE_CURRENT_LIST_DIR}/emulator/main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/emulator/options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/emulator/pty.cpp)
target_link_libraries(hapto-emulator PRIVATE hapto_device)
hapto_warnings(hapto-emulator)
install(TARGETS hapto-emulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
