# hapto::render: off-screen OpenGL rendering through EGL (no window system), frame
# readback and PNG/MP4 output. it draws a RenderModel and knows nothing of the engine.
# glvnd: libOpenGL + libEGL; GL entry points are loaded with eglGetProcAddress.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(Threads REQUIRED)
add_library(hapto_render STATIC
  src/gl_api.cpp
  src/egl_context.cpp
  src/camera.cpp
  src/primitives.cpp
  src/render_model.cpp
  src/render_target.cpp
  src/mesh_buffers.cpp
  src/shading.cpp
  src/renderer.cpp
  src/frame_capture.cpp
  src/window_output.cpp
  src/frame_writer.cpp
  src/video.cpp)
add_library(hapto::render ALIAS hapto_render)
set_target_properties(hapto_render PROPERTIES EXPORT_NAME render OUTPUT_NAME hapto_render)
target_include_directories(hapto_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hapto_render
  PUBLIC hapto::png Eigen3::Eigen
  PRIVATE OpenGL::OpenGL OpenGL::EGL Threads::Threads)
hapto_warnings(hapto_render)
install(TARGETS hapto_render EXPORT haptoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES
  include/hapto/render/camera.hpp
  include/hapto/render/egl_context.hpp
  include/hapto/render/frame_capture.hpp
  include/hapto/render/frame_writer.hpp
  include/hapto/render/primitives.hpp
  include/hapto/render/render_model.hpp
  include/hapto/render/render_target.hpp
  include/hapto/render/renderer.hpp
  include/hapto/render/video.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hapto/render)
