# Google Benchmark suites; figures go to BENCHMARKS.md with the command that made them
add_executable(bench_device device_bench.cpp)
target_link_libraries(bench_device PRIVATE hapto::device benchmark::benchmark)
hapto_warnings(bench_device)

# benchmarks of other modules, one CMake include each
set(bench_modules render engine mesh_import passivity dual_rate soft)
if(HAPTO_WITH_SERIAL)
  list(APPEND bench_modules sim)
endif()
foreach(module ${bench_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
  endif()
endforeach()
