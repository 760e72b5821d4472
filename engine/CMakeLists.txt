# hapto::engine: haptic world, mesh queries (Embree), god-object proxy, walls
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)  # the broadphase across objects (libccd comes with it)
find_package(PkgConfig REQUIRED)
# Bullet in double precision (its float64 build defines BT_USE_DOUBLE_PRECISION)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

add_library(hapto_engine STATIC
  src/asset_files.cpp
  src/engine.cpp
  src/haptic_bodies.cpp
  src/haptic_loop.cpp
  src/haptic_world.cpp
  src/mass_properties.cpp
  src/mesh_bvh.cpp
  src/mesh_import.cpp
  src/mesh_import_clean.cpp
  src/mesh_import_gltf.cpp
  src/mesh_import_ply.cpp
  src/mesh_import_stl.cpp
  src/mesh_import_write.cpp
  src/passivity_control.cpp
  src/passivity_device.cpp
  src/passivity_exact.cpp
  src/passivity_model.cpp
  src/passivity_motion.cpp
  src/passivity_search.cpp
  src/passivity_sim.cpp
  src/passivity_sweep.cpp
  src/physics_world.cpp
  src/proxy.cpp
  src/recording.cpp
  src/replay.cpp
  src/scene_io.cpp
  src/scene_model.cpp
  src/scene_textures.cpp
  src/shapes.cpp
  src/texture_check.cpp
  src/tick_stats.cpp
  src/touch_probe.cpp
  src/triangle_mesh.cpp
  src/world_broadphase.cpp)
add_library(hapto::engine ALIAS hapto_engine)
set_target_properties(hapto_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME hapto_engine)
target_include_directories(hapto_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(hapto_engine PUBLIC hapto::device Eigen3::Eigen Threads::Threads PRIVATE embree assimp::assimp PkgConfig::BULLET fcl)
hapto_warnings(hapto_engine)

install(TARGETS hapto_engine EXPORT haptoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/hapto DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
