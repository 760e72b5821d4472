add_executable(bench_soft ${CMAKE_CURRENT_LIST_DIR}/soft_bench.cpp)
target_link_libraries(bench_soft PRIVATE hapto::engine benchmark::benchmark)
hapto_warnings(bench_soft)
