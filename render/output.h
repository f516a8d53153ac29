#pragma once
// Picture outputs of a run: numbered frames drawn and written off the caller's thread, and a
// video made from them by the ffmpeg program.

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace hapsim::render {

/// What changes from one frame of a run to the next; the rest of the picture is the
/// FrameRenderer's base scene.
struct FrameState {
  double t = 0;                             ///< sim time shown in the header (s)
  std::vector<TrajectoryPoint> trajectory;  ///< the path driven so far
  std::optional<Footprint> vehicle;
  DrawList overlays;               ///< the planner's state at `t` (tree, graph, hazards, path, …)
  MaskRaster explored;             ///< the explored mask at `t`
  std::optional<Outcome> outcome;  ///< none while the run goes on
};

/// Puts a frame's state into `scene` (trajectory, vehicle, overlays, explored mask, header time
/// and outcome), leaving the rest (terrain, goals, layers) as it is.
void applyFrame(Scene& scene, FrameState&& state);

/// Draws and writes frames/NNNNNN.png (000000, 000001, …), one per add(), entirely on one
/// background thread with its own Renderer (EGL context) at a lower priority: the caller only
/// hands over the state, and the run goes on while frames render and compress. At most `kMaxQueued`
/// states wait, after which add() blocks.
class FrameRenderer {
 public:
  static constexpr size_t kMaxQueued = 8;
  /// Empties and creates `dir`; `base` is drawn under every frame's state (terrain, obstacles,
  /// start, goal, header.scenario); `options` says the size and layers.
  FrameRenderer(const std::string& dir, Scene base, const RenderOptions& options);
  ~FrameRenderer();  ///< finishes writing; errors are dropped (call finish() to see them)
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// Queues the next frame. Never throws: after a failure (no EGL, a full disk) frames are
  /// dropped and finish() reports it.
  void add(FrameState state);
  /// Waits until every queued frame is on disk; rethrows the first error (RenderError when there
  /// is no headless EGL, std::runtime_error when a file cannot be written).
  void finish();
  /// Frames queued so far.
  int count() const { return count_; }
  /// Of the PNG bands of the frames written so far, the share compressed (the rest were the same
  /// as in the frame before, see PngWriter). Call after finish().
  double bandsCompressedShare() const {
    return bands_ > 0 ? static_cast<double>(bands_compressed_) / bands_ : 0.0;
  }
  const std::string& dir() const { return dir_; }

 private:
  void work();
  std::string dir_;
  Scene base_;
  RenderOptions options_;
  int count_ = 0;
  long bands_ = 0, bands_compressed_ = 0;  // written under mu_
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::pair<std::string, FrameState>> queue_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

/// The full path of `program` found on $PATH, or "" when it is not there.
std::string findProgram(const std::string& program);

/// What encodeVideo did.
struct VideoResult {
  bool ok = false;
  std::string message;  ///< one line: what was written, or why not
};

/// Encodes `frames_dir`/%06d.png into `out_path` (H.264 MP4, yuv420p) at `fps` frames per second
/// with the ffmpeg program. Never throws: when ffmpeg is missing or fails, `message` says so.
VideoResult encodeVideo(const std::string& frames_dir, const std::string& out_path, double fps);

}  // namespace hapsim::render
