#pragma once
// A headless OpenGL 3.3 core context through EGL: no window, no DISPLAY, no GPU needed
// (Mesa llvmpipe on a CPU; the vendor's EGL where a GPU is there).

#include <stdexcept>
#include <string>

namespace hapsim::render {

/// Thrown when no headless GL context can be made; the message is one line saying why and what
/// to install (or to pass --no-render).
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

/// Owns an EGL display + GL 3.3 core context, current on the creating thread.
/// Path: EGL_PLATFORM_SURFACELESS_MESA; fallback: EGL device enumeration, preferring Mesa's
/// software device. Before the first context it points Mesa's shader cache at a writable folder
/// (MESA_SHADER_CACHE_DIR, when unset: `cache_dir`, else /tmp/hapsim-mesa-cache).
class EglContext {
 public:
  explicit EglContext(const std::string& cache_dir = "");
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes the context current on the calling thread.
  void makeCurrent();
  /// "renderer string, GL version string, via <path>".
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

}  // namespace hapsim::render
