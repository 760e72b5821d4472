# hapto::engine, in five layers, each using only those above it:
#   geometry/  meshes, the Embree BVH, shapes, the FCL broadphase, mass properties
#   soft/      deformable bodies: tet meshes, the co-rotational FEM, the implicit step
#   haptics/   the haptic world, proxy, contact force, passivity control, the haptic loop
#   scene/     scene files, mesh import, compiling a scene into its worlds
#   runtime/   the dual-rate engine: the haptic thread beside Bullet physics, replay
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)  # the broadphase across objects (libccd comes with it)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# Bullet in double precision (its float64 build defines BT_USE_DOUBLE_PRECISION)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

hapto_library(engine
  src/geometry/height_map.cpp
  src/geometry/mass_properties.cpp
  src/geometry/mesh_bvh.cpp
  src/geometry/shapes.cpp
  src/geometry/triangle_mesh.cpp
  src/geometry/world_broadphase.cpp
  src/soft/constrained_pcg.cpp
  src/soft/corotational_fem.cpp
  src/soft/soft_body.cpp
  src/soft/soft_contact.cpp
  src/soft/soft_material.cpp
  src/soft/soft_validation.cpp
  src/soft/tet_lattice.cpp
  src/soft/tet_mesh.cpp
  src/soft/volume_mesh_file.cpp
  src/soft/volume_mesh_gmsh.cpp
  src/soft/volume_mesh_tetgen.cpp
  src/soft/volume_mesh_text.cpp
  src/soft/volume_mesh_vtk.cpp
  src/haptics/haptic_bodies.cpp
  src/haptics/haptic_soft.cpp
  src/haptics/haptic_effects.cpp
  src/haptics/virtual_fixtures.cpp
  src/haptics/haptic_loop.cpp
  src/haptics/haptic_loop_thread.cpp
  src/haptics/haptic_model.cpp
  src/haptics/haptic_world.cpp
  src/haptics/passivity_control.cpp
  src/haptics/proxy.cpp
  src/haptics/recording.cpp
  src/haptics/tick_stats.cpp
  src/scene/asset_files.cpp
  src/scene/mesh_import.cpp
  src/scene/mesh_import_clean.cpp
  src/scene/mesh_import_gltf.cpp
  src/scene/mesh_import_ply.cpp
  src/scene/mesh_import_stl.cpp
  src/scene/mesh_import_write.cpp
  src/scene/scene_device.cpp
  src/scene/scene_io.cpp
  src/scene/scene_check.cpp
  src/scene/scene_model.cpp
  src/scene/scene_soft.cpp
  src/scene/scene_soft_io.cpp
  src/scene/scene_textures.cpp
  src/scene/texture_check.cpp
  src/runtime/engine.cpp
  src/runtime/physics_world.cpp
  src/runtime/soft_world.cpp
  src/runtime/replay.cpp
  src/runtime/run_health.cpp)
target_link_libraries(hapto_engine PUBLIC hapto::device hapto::core Eigen3::Eigen Threads::Threads
                                   PRIVATE hapto::png embree assimp::assimp PkgConfig::BULLET fcl)
