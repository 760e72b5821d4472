hapto_test(engine_tests
  proxy_test.cpp
  mesh_bvh_test.cpp
  haptic_loop_test.cpp
  touch_test.cpp
  scene_test.cpp
  broadphase_test.cpp
  device_safety_test.cpp)
target_link_libraries(engine_tests PRIVATE hapto::engine)

# the dual-rate engine: Bullet beside the haptic loop, recording and replay
hapto_test(dual_rate_tests dual_rate_test.cpp)
target_link_libraries(dual_rate_tests PRIVATE hapto::engine)

# its own binary: it replaces the global operator new to count allocations
hapto_test(tick_alloc_tests tick_alloc_test.cpp)
target_link_libraries(tick_alloc_tests PRIVATE hapto::engine)

# FCL (with libccd) as an independent oracle
find_package(fcl REQUIRED)
hapto_test(fcl_oracle_tests fcl_oracle_test.cpp)
target_link_libraries(fcl_oracle_tests PRIVATE hapto::engine fcl)

# mesh import robustness (its own file)
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_import.cmake OPTIONAL)

# the virtual-wall passivity bench
hapto_test(passivity_tests passivity_test.cpp)
target_link_libraries(passivity_tests PRIVATE hapto::engine)
