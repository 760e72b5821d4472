# the haptic core: tick time on meshes, BVH build
add_executable(bench_engine ${CMAKE_CURRENT_SOURCE_DIR}/engine_bench.cpp)
find_package(fcl REQUIRED)
target_link_libraries(bench_engine PRIVATE hapto::lab benchmark::benchmark fcl)
target_compile_definitions(bench_engine PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hapto_warnings(bench_engine)
