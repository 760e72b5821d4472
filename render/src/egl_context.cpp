// egl_context.cpp: choosing an EGL platform, a display and a surfaceless GL context.
#include "hapto/render/egl_context.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "gl_api.hpp"

namespace hapto::render {
namespace {

// "EGL_BAD_MATCH (0x3009)"
std::string egl_error_name(EGLint error) {
  static constexpr const char* kNames[] = {
      "EGL_SUCCESS",       "EGL_NOT_INITIALIZED",     "EGL_BAD_ACCESS",
      "EGL_BAD_ALLOC",     "EGL_BAD_ATTRIBUTE",       "EGL_BAD_CONFIG",
      "EGL_BAD_CONTEXT",   "EGL_BAD_CURRENT_SURFACE", "EGL_BAD_DISPLAY",
      "EGL_BAD_MATCH",     "EGL_BAD_NATIVE_PIXMAP",   "EGL_BAD_NATIVE_WINDOW",
      "EGL_BAD_PARAMETER", "EGL_BAD_SURFACE",         "EGL_CONTEXT_LOST"};
  const EGLint first = EGL_SUCCESS;
  const EGLint count = static_cast<EGLint>(std::size(kNames));
  const char* name = "unknown EGL error";
  if (error == EGL_BAD_DEVICE_EXT) name = "EGL_BAD_DEVICE_EXT";
  if (error >= first && error < first + count) name = kNames[error - first];
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(error));
  return std::string(name) + " (" + code + ")";
}

std::string last_egl_error() { return egl_error_name(eglGetError()); }

// whole-word search in a space-separated extension list (null: none)
bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + 1, name)) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

template <typename Fn>
Fn egl_proc(const char* name) {
  return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

// a display of the given platform, or EGL_NO_DISPLAY with *why set
EGLDisplay platform_display(EGLenum platform, void* native, std::string* why) {
  EGLDisplay display = EGL_NO_DISPLAY;
  if (auto ext = egl_proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT")) {
    display = ext(platform, native, nullptr);
  } else if (auto core = egl_proc<PFNEGLGETPLATFORMDISPLAYPROC>("eglGetPlatformDisplay")) {
    display = core(platform, native, nullptr);
  } else {
    *why = "neither eglGetPlatformDisplayEXT nor eglGetPlatformDisplay is available";
    return EGL_NO_DISPLAY;
  }
  if (display == EGL_NO_DISPLAY) *why = "eglGetPlatformDisplay failed: " + last_egl_error();
  return display;
}

bool is_software_renderer(const std::string& renderer) {
  for (const char* soft :
       {"llvmpipe", "softpipe", "swrast", "Software Rasterizer", "SwiftShader"}) {
    if (renderer.find(soft) != std::string::npos) return true;
  }
  return false;
}

struct Version {
  int major = 0, minor = 0;
  int key() const { return major * 10 + minor; }
};

// the core versions to ask for, highest first: the wanted one, then the known ones below
// it down to the minimum
std::vector<Version> versions_to_try(const ContextDef& def) {
  const Version wanted{def.gl_major, def.gl_minor}, lowest{def.min_gl_major, def.min_gl_minor};
  std::vector<Version> out{wanted};
  for (Version v : {Version{4, 6}, Version{4, 5}, Version{4, 4}, Version{4, 3}, Version{4, 2},
                    Version{4, 1}, Version{4, 0}, Version{3, 3}}) {
    if (v.key() < wanted.key() && v.key() >= lowest.key()) out.push_back(v);
  }
  return out;
}

// a context that is current on this thread, with what it reported
struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ContextInfo info;
  detail::GlApi gl;
};

void destroy(const Candidate& c) {
  eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(c.display, c.context);
}

// initialises display and makes a surfaceless core context current on it; nullopt with
// *why set on failure
std::optional<Candidate> make_context(EGLDisplay display, const std::string& platform,
                                      const ContextDef& def, std::string* why) {
  // the display and what it offers
  EGLint egl_major = 0, egl_minor = 0;
  if (eglInitialize(display, &egl_major, &egl_minor) == EGL_FALSE) {
    *why = "eglInitialize failed: " + last_egl_error();
    return std::nullopt;
  }
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  const bool egl15 = egl_major > 1 || (egl_major == 1 && egl_minor >= 5);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
    *why = "the display lacks EGL_KHR_surfaceless_context";
    return std::nullopt;
  }
  if (!egl15 && !has_extension(extensions, "EGL_KHR_create_context")) {
    *why = "EGL " + std::to_string(egl_major) + "." + std::to_string(egl_minor) +
           " without EGL_KHR_create_context cannot ask for a core profile";
    return std::nullopt;
  }
  if (eglBindAPI(EGL_OPENGL_API) == EGL_FALSE) {
    *why = "eglBindAPI(EGL_OPENGL_API) failed: " + last_egl_error();
    return std::nullopt;
  }

  // no config where the display allows it, else any desktop-GL config
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(extensions, "EGL_KHR_no_config_context") &&
      !has_extension(extensions, "EGL_MESA_configless_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                             EGL_NONE};
    EGLint found = 0;
    if (eglChooseConfig(display, wanted, &config, 1, &found) == EGL_FALSE || found < 1) {
      *why = "no EGL config for desktop OpenGL: " + last_egl_error();
      return std::nullopt;
    }
  }

  // the wanted core version first, then lower ones
  Candidate c;
  c.display = display;
  std::string failures;
  for (const Version v : versions_to_try(def)) {
    std::vector<EGLint> attribs = {
        EGL_CONTEXT_MAJOR_VERSION,       v.major,
        EGL_CONTEXT_MINOR_VERSION,       v.minor,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
    if (def.debug) {
      attribs.insert(attribs.end(), {egl15 ? EGL_CONTEXT_OPENGL_DEBUG : EGL_CONTEXT_FLAGS_KHR,
                                     egl15 ? EGL_TRUE : EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR});
    }
    attribs.push_back(EGL_NONE);
    c.context = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs.data());
    if (c.context != EGL_NO_CONTEXT) break;
    failures += (failures.empty() ? "" : ", ") + std::to_string(v.major) + "." +
                std::to_string(v.minor) + ": " + last_egl_error();
  }
  if (c.context == EGL_NO_CONTEXT) {
    *why = "eglCreateContext failed for OpenGL core " + failures;
    return std::nullopt;
  }
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, c.context) == EGL_FALSE) {
    *why = "eglMakeCurrent without a surface failed: " + last_egl_error();
    eglDestroyContext(display, c.context);
    return std::nullopt;
  }

  // the functions, and what the driver says about itself
  try {
    c.gl = detail::load_gl_api();
  } catch (const RenderUnavailable& e) {
    *why = e.what();
    destroy(c);
    return std::nullopt;
  }
  auto gl_string = [&](GLenum name) {
    const GLubyte* s = c.gl.GetString(name);
    return s == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(s));
  };
  c.info.platform = platform;
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  c.info.egl_vendor = vendor == nullptr ? "" : vendor;
  c.info.gl_renderer = gl_string(GL_RENDERER);
  c.info.gl_version = gl_string(GL_VERSION);
  c.gl.GetIntegerv(GL_MAJOR_VERSION, &c.info.gl_major);
  c.gl.GetIntegerv(GL_MINOR_VERSION, &c.info.gl_minor);
  c.info.software = is_software_renderer(c.info.gl_renderer);
  return c;
}

// HAPTO_EGL_PLATFORM=surfaceless|device|device:N narrows def
ContextDef apply_environment(ContextDef def) {
  const char* env = std::getenv("HAPTO_EGL_PLATFORM");
  if (env == nullptr || *env == '\0') return def;
  const std::string value = env;
  if (value == "surfaceless") {
    def.allow_device = false;
  } else if (value == "device") {
    def.allow_surfaceless = false;
  } else if (value.rfind("device:", 0) == 0 && value.size() > 7 &&
             value.find_first_not_of("0123456789", 7) == std::string::npos) {
    def.allow_surfaceless = false;
    def.device_index = std::atoi(value.c_str() + 7);
  } else {
    throw std::invalid_argument("HAPTO_EGL_PLATFORM='" + value +
                                "': expected surfaceless, device or device:N");
  }
  return def;
}

void check_def(const ContextDef& def) {
  const Version wanted{def.gl_major, def.gl_minor}, lowest{def.min_gl_major, def.min_gl_minor};
  if (lowest.key() < 33 || wanted.key() < lowest.key() || def.gl_minor < 0 ||
      def.min_gl_minor < 0) {
    throw std::invalid_argument("ContextDef: need gl version >= min_gl version >= 3.3, got " +
                                std::to_string(def.gl_major) + "." + std::to_string(def.gl_minor) +
                                " and min " + std::to_string(def.min_gl_major) + "." +
                                std::to_string(def.min_gl_minor));
  }
  if (def.device_index < -1) {
    throw std::invalid_argument("ContextDef: device_index must be -1 (any) or >= 0");
  }
}

}  // namespace

struct EglContext::State {
  Candidate current;
  bool owned = true;                 // false: adopted, its maker destroys it
  EGLSurface draw = EGL_NO_SURFACE;  // an adopted context's surfaces
  EGLSurface read = EGL_NO_SURFACE;
};

EglContext::EglContext(AdoptCurrentContext) {
  Candidate c;
  c.display = eglGetCurrentDisplay();
  c.context = eglGetCurrentContext();
  if (c.display == EGL_NO_DISPLAY || c.context == EGL_NO_CONTEXT) {
    throw RenderUnavailable("hapto::render: no EGL context is current on this thread to adopt");
  }
  c.gl = detail::load_gl_api();
  auto gl_string = [&](GLenum name) {
    const GLubyte* s = c.gl.GetString(name);
    return s == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(s));
  };
  c.info.platform = "adopted";
  const char* vendor = eglQueryString(c.display, EGL_VENDOR);
  c.info.egl_vendor = vendor == nullptr ? "" : vendor;
  c.info.gl_renderer = gl_string(GL_RENDERER);
  c.info.gl_version = gl_string(GL_VERSION);
  c.gl.GetIntegerv(GL_MAJOR_VERSION, &c.info.gl_major);
  c.gl.GetIntegerv(GL_MINOR_VERSION, &c.info.gl_minor);
  c.info.software = is_software_renderer(c.info.gl_renderer);
  if (c.info.gl_major * 10 + c.info.gl_minor < 33) {
    throw RenderUnavailable("hapto::render: the current context is OpenGL " + c.info.gl_version +
                            ", the renderer needs desktop GL core >= 3.3");
  }
  state_ = std::make_unique<State>();
  state_->current = c;
  state_->owned = false;
  state_->draw = eglGetCurrentSurface(EGL_DRAW);
  state_->read = eglGetCurrentSurface(EGL_READ);
}

EglContext::EglContext(const ContextDef& requested) {
  const ContextDef def = apply_environment(requested);
  check_def(def);
  std::vector<std::string> tried;     // one line per platform (or device) that failed
  std::optional<Candidate> software;  // a software context kept while looking for hardware
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto adopt = [&](const Candidate& c) {
    state_ = std::make_unique<State>();
    state_->current = c;
    make_current();
  };

  // 1. the mesa surfaceless platform
  const std::string surfaceless = "surfaceless (EGL_MESA_platform_surfaceless)";
  if (!def.allow_surfaceless) {
    tried.push_back(surfaceless + ": disabled");
  } else if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
    tried.push_back(surfaceless + ": client extension missing");
  } else {
    std::string why;
    EGLDisplay display = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, &why);
    std::optional<Candidate> c;
    if (display != EGL_NO_DISPLAY) c = make_context(display, "surfaceless", def, &why);
    if (c && (!c->info.software || !def.prefer_hardware)) {
      adopt(*c);
      return;
    }
    if (c) software = c;
    if (!c) tried.push_back(surfaceless + ": " + why);
  }

  // 2. the device platform, each device in turn (hardware only when software is at hand)
  const std::string device = "device (EGL_EXT_platform_device)";
  auto query_devices = egl_proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  auto device_string = egl_proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  EGLint count = 0;
  std::vector<EGLDeviceEXT> devices(16);
  if (!def.allow_device) {
    tried.push_back(device + ": disabled");
  } else if (!has_extension(client, "EGL_EXT_platform_device") || query_devices == nullptr) {
    tried.push_back(device +
                    ": client extensions EGL_EXT_platform_device/device_enumeration missing");
  } else if (query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count) ==
             EGL_FALSE) {
    tried.push_back(device + ": eglQueryDevicesEXT failed: " + last_egl_error());
  } else if (count == 0) {
    tried.push_back(device + ": no EGL devices");
  } else if (def.device_index >= count) {
    tried.push_back(device + ": device " + std::to_string(def.device_index) + " requested but " +
                    std::to_string(count) + " found");
  } else {
    const int first = def.device_index < 0 ? 0 : def.device_index;
    const int last = def.device_index < 0 ? count - 1 : def.device_index;
    for (int i = first; i <= last; ++i) {
      EGLDeviceEXT dev = devices[static_cast<std::size_t>(i)];
      const char* dev_ext = device_string ? device_string(dev, EGL_EXTENSIONS) : nullptr;
      if (software && has_extension(dev_ext, "EGL_MESA_device_software")) continue;
      std::string name = "device " + std::to_string(i);
      const char* file = has_extension(dev_ext, "EGL_EXT_device_drm") && device_string
                             ? device_string(dev, EGL_DRM_DEVICE_FILE_EXT)
                             : nullptr;
      if (file != nullptr) name += std::string(" (") + file + ")";
      std::string why;
      EGLDisplay display = platform_display(EGL_PLATFORM_DEVICE_EXT, dev, &why);
      std::optional<Candidate> c;
      if (display != EGL_NO_DISPLAY) c = make_context(display, name, def, &why);
      if (c && software && c->info.software) {
        destroy(*c);
        continue;
      }
      if (c) {
        if (software) destroy(*software);
        adopt(*c);
        return;
      }
      tried.push_back(device + " " + name + ": " + why);
    }
  }

  // 3. the software context after all, or nothing
  if (software) {
    adopt(*software);
    return;
  }
  std::string message = "hapto::render: no off-screen OpenGL context (desktop GL core >= " +
                        std::to_string(def.min_gl_major) + "." + std::to_string(def.min_gl_minor) +
                        "); tried ";
  for (std::size_t i = 0; i < tried.size(); ++i) message += (i ? "; " : "") + tried[i];
  throw RenderUnavailable(message);
}

EglContext::~EglContext() {
  if (!state_ || !state_->owned) return;
  const Candidate& c = state_->current;
  if (eglGetCurrentContext() == c.context) {
    eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(c.display, c.context);
}

void EglContext::make_current() const {
  const Candidate& c = state_->current;
  if (eglBindAPI(EGL_OPENGL_API) == EGL_FALSE ||
      eglMakeCurrent(c.display, state_->draw, state_->read, c.context) == EGL_FALSE) {
    throw std::runtime_error("hapto::render: eglMakeCurrent failed: " + last_egl_error());
  }
}

void EglContext::release() const {
  if (is_current()) {
    eglMakeCurrent(state_->current.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

bool EglContext::is_current() const { return eglGetCurrentContext() == state_->current.context; }

const ContextInfo& EglContext::info() const { return state_->current.info; }

const detail::GlApi& EglContext::gl() const { return state_->current.gl; }

}  // namespace hapto::render
