# hapto::view: a scene and the engine's state turned into frames: the render model of a
# scene, display imports (UVs, textures) and decimated display copies, the frame sink
find_package(meshoptimizer REQUIRED)
find_package(assimp REQUIRED)
hapto_library(view
  src/display_import.cpp
  src/scene_frames.cpp
  src/scene_render.cpp)
target_link_libraries(hapto_view PUBLIC hapto::engine hapto::render
                                 PRIVATE meshoptimizer::meshoptimizer assimp::assimp)
