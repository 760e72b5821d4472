add_executable(bench_passivity ${CMAKE_CURRENT_LIST_DIR}/passivity_bench.cpp)
target_link_libraries(bench_passivity PRIVATE hapto::lab benchmark::benchmark)
hapto_warnings(bench_passivity)
