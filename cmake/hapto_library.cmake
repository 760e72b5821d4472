# hapto_library(NAME SOURCES...): one module's static library hapto_NAME, exported as
# hapto::NAME, with its headers under NAME/include/hapto/NAME installed beside it
function(hapto_library name)
  add_library(hapto_${name} STATIC ${ARGN})
  add_library(hapto::${name} ALIAS hapto_${name})
  set_target_properties(hapto_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME hapto_${name})
  target_include_directories(hapto_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  hapto_warnings(hapto_${name})
  install(TARGETS hapto_${name} EXPORT haptoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/hapto DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
