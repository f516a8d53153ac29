#pragma once
// A headless OpenGL 3.3 core context through EGL: no window, no DISPLAY, no GPU needed
// (Mesa llvmpipe on a CPU; the vendor's EGL where a GPU is there).

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hapsim::render {

/// Thrown when no headless GL context can be made; the message is one line saying why and what
/// to install (or to pass --no-render).
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

/// Sets the Mesa options hapsim's pictures rely on, each only where the environment does not
/// already: a writable shader cache (MESA_SHADER_CACHE_DIR: `cache_dir`, else
/// /tmp/hapsim-mesa-cache) and llvmpipe rasterizing on the drawing thread (LP_NUM_THREADS=0).
/// EglContext calls it; a program that starts threads calls it first, as setenv is not safe
/// beside threads that read the environment.
void setMesaDefaults(const std::string& cache_dir = "");

/// The headless stack hapsim renders with, for `hapsim --version`: {"egl", "1.5 (Mesa Project)"},
/// {"gl", "<renderer>, <GL version>, via <path>"}; without one, {"egl", "unavailable: <why>"}.
/// Makes (and drops) a context.
std::vector<std::pair<std::string, std::string>> glStackVersions();

/// Owns an EGL display + GL 3.3 core context, current on the creating thread.
/// Path: EGL_PLATFORM_SURFACELESS_MESA; fallback: EGL device enumeration, preferring Mesa's
/// software device. Calls setMesaDefaults(cache_dir) first.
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
