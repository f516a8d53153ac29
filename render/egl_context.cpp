#include "render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

namespace hapsim::render {
namespace {

constexpr const char* kDefaultCacheDir = "/tmp/hapsim-mesa-cache";
constexpr const char* kInstallHint =
    " (install Mesa's EGL: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri, or pass "
    "--no-render)";

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    default:
      return "EGL error 0x" + [&] {
        char b[16];
        std::snprintf(b, sizeof b, "%x", static_cast<unsigned>(e));
        return std::string(b);
      }();
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// Returns an initialized display, or EGL_NO_DISPLAY with `why` filled.
EGLDisplay openDisplay(std::string& path, std::string& why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
      path = "surfaceless";
      return d;
    }
    why = "surfaceless display: " + eglErrorName(eglGetError());
  } else {
    why = "no EGL_MESA_platform_surfaceless";
  }
  if (!hasExtension(client, "EGL_EXT_device_enumeration") ||
      !hasExtension(client, "EGL_EXT_platform_device")) {
    why += "; no EGL device enumeration";
    return EGL_NO_DISPLAY;
  }
  auto queryDevices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  EGLint count = 0;
  if (!queryDevices || !queryDevices(0, nullptr, &count) || count == 0) {
    why += "; no EGL devices";
    return EGL_NO_DISPLAY;
  }
  std::vector<EGLDeviceEXT> devices(count);
  queryDevices(count, devices.data(), &count);
  // a GPU first when there is one, Mesa's software device as the last resort
  std::vector<EGLDeviceEXT> order;
  for (EGLDeviceEXT dev : devices)
    if (!hasExtension(queryDeviceString ? queryDeviceString(dev, EGL_EXTENSIONS) : nullptr,
                      "EGL_MESA_device_software"))
      order.push_back(dev);
  for (EGLDeviceEXT dev : devices)
    if (hasExtension(queryDeviceString ? queryDeviceString(dev, EGL_EXTENSIONS) : nullptr,
                     "EGL_MESA_device_software"))
      order.push_back(dev);
  for (EGLDeviceEXT dev : order) {
    EGLDisplay d = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, dev, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
      path = "device";
      return d;
    }
  }
  why += "; no EGL device initialized (" + eglErrorName(eglGetError()) + ")";
  return EGL_NO_DISPLAY;
}

}  // namespace

void setMesaDefaults(const std::string& cache_dir) {
  // Mesa compiles shaders into a disk cache; without a writable one frames are slower
  // (docs/render.md)
  if (!std::getenv("MESA_SHADER_CACHE_DIR") && !std::getenv("MESA_SHADER_CACHE_DISABLE")) {
    const std::string dir = cache_dir.empty() ? kDefaultCacheDir : cache_dir;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!ec) setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 0);
  }
  // llvmpipe's rasterizer threads cost more in hand-offs than they save on these pictures: a
  // 1024² demo frame took 3.5 ms of CPU on the drawing thread alone against 5.0 ms with a thread
  // per core, and less wall time too (docs/render.md, "Cost")
  setenv("LP_NUM_THREADS", "0", 0);
}

EglContext::EglContext(const std::string& cache_dir) {
  setMesaDefaults(cache_dir);
  std::string path, why;
  EGLDisplay d = openDisplay(path, why);
  if (d == EGL_NO_DISPLAY)
    throw RenderError("render: no headless EGL display: " + why + kInstallHint);
  display_ = d;
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(d);
    throw RenderError("render: EGL cannot bind desktop OpenGL: " + eglErrorName(eglGetError()) +
                      kInstallHint);
  }
  // no config, no surface: we render into our own framebuffer object
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            3,
                            EGL_CONTEXT_MINOR_VERSION,
                            3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  const char* ext = eglQueryString(d, EGL_EXTENSIONS);
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasExtension(ext, "EGL_KHR_no_config_context")) {
    const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(d, want, &config, 1, &n) || n == 0) {
      eglTerminate(d);
      throw RenderError("render: EGL has no OpenGL config (" + path + ")" + kInstallHint);
    }
  }
  EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, attribs);
  if (c == EGL_NO_CONTEXT) {
    const std::string e = eglErrorName(eglGetError());
    eglTerminate(d);
    throw RenderError("render: cannot create an OpenGL 3.3 core context (" + path + "): " + e +
                      kInstallHint);
  }
  context_ = c;
  makeCurrent();
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  description_ =
      std::string(renderer ? renderer : "?") + ", " + (version ? version : "?") + ", via " + path;
}

std::vector<std::pair<std::string, std::string>> glStackVersions() {
  try {
    EglContext context;
    const EGLDisplay d = eglGetCurrentDisplay();
    const char* version = eglQueryString(d, EGL_VERSION);
    const char* vendor = eglQueryString(d, EGL_VENDOR);
    return {{"egl", std::string(version ? version : "?") + " (" + (vendor ? vendor : "?") + ")"},
            {"gl", context.description()}};
  } catch (const RenderError& e) {
    return {{"egl", std::string("unavailable: ") + e.what()}};
  }
}

EglContext::~EglContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
}

void EglContext::makeCurrent() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw RenderError("render: eglMakeCurrent failed: " + eglErrorName(eglGetError()));
}

}  // namespace hapsim::render
