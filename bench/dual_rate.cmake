# bench_dual_rate: haptic tick beside physics and frames, Bullet steps, the main job
add_executable(bench_dual_rate ${CMAKE_CURRENT_LIST_DIR}/dual_rate_bench.cpp)
target_link_libraries(bench_dual_rate PRIVATE hapto_cli hapto::view benchmark::benchmark)
hapto_warnings(bench_dual_rate)
