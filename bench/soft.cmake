add_executable(bench_soft ${CMAKE_CURRENT_LIST_DIR}/soft_bench.cpp)
target_link_libraries(bench_soft PRIVATE hapto::engine benchmark::benchmark)
target_compile_definitions(bench_soft PRIVATE HAPTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hapto_warnings(bench_soft)

# hapto's soft step beside Bullet's soft bodies (btSoftBody links and the deformable world)
# on the same tet mesh; Bullet in double precision, as the engine links it
find_package(PkgConfig REQUIRED)
pkg_check_modules(SOFT_BENCH_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
add_executable(bench_soft_bullet ${CMAKE_CURRENT_LIST_DIR}/soft_bullet_bench.cpp)
target_link_libraries(bench_soft_bullet PRIVATE hapto::engine benchmark::benchmark
                                                PkgConfig::SOFT_BENCH_BULLET)
hapto_warnings(bench_soft_bullet)
# GCC 12 reports Bullet's own inlined headers (btAlignedObjectArray, btReducedVector) as
# maybe uninitialized in this file; nothing of hapto's is
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/soft_bullet_bench.cpp
                            PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
