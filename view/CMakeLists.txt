# hapto::view: a scene and the engine's state turned into frames: the render model of a
# scene, display imports (UVs, textures) and decimated display copies, the frame sink, and
# the live window of `hapto view` (GLFW, an EGL context the renderer adopts; cairo for the
# HUD's text)
find_package(meshoptimizer REQUIRED)
find_package(assimp REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # (the name the installed config gives it)
hapto_library(view
  src/display_import.cpp
  src/live_view.cpp
  src/scene_frames.cpp
  src/scene_render.cpp)
target_link_libraries(hapto_view PUBLIC hapto::engine hapto::render
                                 PRIVATE meshoptimizer::meshoptimizer assimp::assimp glfw
                                         PkgConfig::CAIRO)
