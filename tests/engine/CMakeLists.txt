hapto_test(engine_tests hapto::engine
  proxy_test.cpp
  mesh_bvh_test.cpp
  haptic_loop_test.cpp
  haptic_effects_test.cpp
  virtual_fixtures_test.cpp
  scene_test.cpp
  broadphase_test.cpp
  device_safety_test.cpp
  ideal_device_loop_test.cpp
  guard_test.cpp
  haptic_world_test.cpp
  run_health_test.cpp
  workspace_map_test.cpp)

# the dual-rate engine: Bullet beside the haptic loop, recording and replay
hapto_test(dual_rate_tests hapto::engine dual_rate_test.cpp peg_guidance_test.cpp two_hands_test.cpp
           two_hands_replay_test.cpp)

# its own binary: it replaces the global operator new to count allocations
hapto_test(tick_alloc_tests hapto::engine tick_alloc_test.cpp)

# FCL (with libccd) as an independent oracle
find_package(fcl REQUIRED)
hapto_test(fcl_oracle_tests hapto::engine fcl_oracle_test.cpp)
target_link_libraries(fcl_oracle_tests PRIVATE fcl)

# mesh import: readers, cleaning figures, the robustness run over assimp's test models
hapto_test(mesh_import_tests hapto::engine mesh_import_test.cpp mesh_import_robustness_test.cpp
           mesh_import_refs_test.cpp)

# soft bodies: the tet meshes, the co-rotational FEM against elasticity theory, the step
hapto_test(soft_tests hapto::engine
  soft/tet_mesh_test.cpp
  soft/tet_lattice_test.cpp
  soft/fem_test.cpp
  soft/beam_test.cpp
  soft/hertz_test.cpp
  soft/soft_body_test.cpp
  soft/pcg_test.cpp
  soft/soft_contact_test.cpp)

# volume meshes other tools wrote (TetGen, and meshio's gmsh, VTK and TetGen writers)
hapto_test(volume_mesh_tests hapto::engine soft/volume_mesh_file_test.cpp)

# soft: in scene files, compiled into soft bodies
hapto_test(scene_soft_tests hapto::engine scene_soft_test.cpp)

# soft bodies on the physics thread: the hand's dent, the step multiple, a blow-up frozen
hapto_test(soft_runtime_tests hapto::engine soft_runtime_test.cpp)

# feeling soft bodies at 1 kHz: the deformed surface, static agreement, continuity
hapto_test(soft_haptics_tests hapto::engine soft_haptics_test.cpp)

# the coupled hand, delta and tissue from 1 kPa to 1 MPa against the delta's exact boundary
hapto_test(soft_stability_tests hapto::engine soft_stability_test.cpp)
