#pragma once
// render::Renderer: draws a Scene top-down (orthographic, +y up on the picture) into an offscreen
// framebuffer of a headless GL 3.3 core context and reads it back as an Image.
//
// Picture layout (render/layout.h): a header band on top, a legend panel on the right, the map in
// the rest with equal scale on both axes. Sizes given in px (line widths, point sizes, text) are
// pixels of a 1024-high picture and scale with the picture's height.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "render/image.h"
#include "render/layers.h"
#include "render/layout.h"
#include "render/scene.h"

namespace hapsim::render {

/// How to draw one picture.
struct RenderOptions {
  int width = 1024, height = 1024;  ///< px
  LayerSet layers;                  ///< what to draw (default: everything)
  int msaa_samples = 4;             ///< multisampling for smooth edges; 0 = none
  /// Keep the still layers (terrain, obstacles, margins, legend, header band; the explored mask,
  /// mended where it grew) between calls and draw only the rest over them: for a run's frames,
  /// which differ little. Pictures equal ones drawn whole. Applies only without multisampling
  /// (the layers are kept unsampled): with msaa_samples > 0 the picture is drawn whole.
  bool frame_cache = false;
};

/// A headless renderer. Construction creates the EGL context (throws RenderError when there is
/// none); one Renderer per thread. Keeps textures between pictures (the terrain's while the
/// terrain stays the same) and, for RenderOptions::frame_cache, the layers of a run's frames.
class Renderer {
 public:
  /// `cache_dir`: Mesa's shader cache when MESA_SHADER_CACHE_DIR is unset (empty: /tmp/…).
  explicit Renderer(const std::string& cache_dir = "");
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` and returns the picture. Throws std::invalid_argument on a bad size.
  Image render(const Scene& scene, const RenderOptions& options = {});
  /// The same into `out`, whose pixel buffer is reused: a run's frames skip a fresh megabyte
  /// allocation (page faults, zeroing) each.
  void render(const Scene& scene, const RenderOptions& options, Image& out);
  /// The GL renderer, version and EGL path, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core
  /// Profile) Mesa 22.3.6, via surfaceless".
  const std::string& description() const;
  /// True when text is drawn (a font was found; see Font::findDefault()).
  bool hasFont() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hapsim::render
