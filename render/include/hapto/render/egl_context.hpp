// egl_context.hpp: a window-less OpenGL context through EGL (Mesa llvmpipe, or a GPU).
//
// the display comes from the first platform that works, in this order:
//   1. EGL_MESA_platform_surfaceless (Mesa: llvmpipe without /dev/dri, else the GPU driver)
//   2. EGL_EXT_platform_device (NVIDIA's EGL, Mesa's devices), every device in turn
// on the display, a surfaceless context (EGL_KHR_surfaceless_context; without a config
// where EGL_KHR_no_config_context allows) with desktop OpenGL core, 4.5 by default, else
// the highest core version down to 3.3.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace hapto::render {

namespace detail {
struct GlApi;
}

// no OpenGL context could be had; what() lists each platform tried and why it failed
// (with EGL error codes, e.g. "EGL_BAD_MATCH (0x3009)").
class RenderUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ContextDef {
  bool allow_surfaceless = true;  // try EGL_MESA_platform_surfaceless
  bool allow_device = true;       // try EGL_EXT_platform_device
  int device_index = -1;          // -1: every EGL device in turn; else only this one
  // a software rasteriser from the surfaceless platform (llvmpipe) is kept only when no
  // hardware EGL device gives a context (a GPU machine with NVIDIA's EGL, say)
  bool prefer_hardware = true;
  int gl_major = 4, gl_minor = 5;          // the core version asked for first
  int min_gl_major = 3, min_gl_minor = 3;  // the lowest accepted (>= 3.3: GLSL 330)
  bool debug = false;                      // ask for a debug context
};

// the environment variable HAPTO_EGL_PLATFORM restricts the choice made by a ContextDef:
// "surfaceless", "device" or "device:N" (only EGL device N). unknown values throw
// std::invalid_argument.

struct ContextInfo {
  std::string platform{};     // "surfaceless" or "device N"
  std::string egl_vendor{};   // EGL_VENDOR of the display
  std::string gl_renderer{};  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_version{};   // GL_VERSION
  int gl_major = 0, gl_minor = 0;
  bool software = false;  // llvmpipe, softpipe or another software rasteriser
};

// owns an EGL context, current on the constructing thread. OpenGL objects made with it
// (Renderer, FrameCapture) must be used and destroyed on the thread where it is current,
// and before it. the EGL display stays initialised (EGL shares it process-wide).
// the EGL context current on this thread, made by someone else (a window toolkit: GLFW with
// GLFW_EGL_CONTEXT_API), for the renderer to draw with; it is neither made nor destroyed here
struct AdoptCurrentContext {};

class EglContext {
 public:
  explicit EglContext(const ContextDef& def = {});  // throws RenderUnavailable
  // wraps the current EGL context with its draw and read surfaces (make_current binds them);
  // RenderUnavailable when none is current or it is older than desktop GL 3.3 core
  explicit EglContext(AdoptCurrentContext);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // a context is current on at most one thread: release it on one before making it
  // current on another (EGL_BAD_ACCESS otherwise)
  void make_current() const;  // binds the context to the calling thread
  void release() const;       // unbinds it from the calling thread, if bound there
  bool is_current() const;    // current on the calling thread
  const ContextInfo& info() const;
  const detail::GlApi& gl() const;  // the loaded functions (library-internal)

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace hapto::render
