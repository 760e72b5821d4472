# bench_dual_rate: haptic tick beside physics and frames, Bullet steps, the main job (the
# hapto program itself)
add_executable(bench_dual_rate ${CMAKE_CURRENT_LIST_DIR}/dual_rate_bench.cpp)
target_link_libraries(bench_dual_rate PRIVATE hapto::view benchmark::benchmark)
target_compile_definitions(bench_dual_rate PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   HAPTO_PROGRAM="$<TARGET_FILE:hapto>")
add_dependencies(bench_dual_rate hapto)
hapto_warnings(bench_dual_rate)
