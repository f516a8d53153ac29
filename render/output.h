#pragma once
// Picture outputs of a run: numbered frames written off the caller's thread, and a video made
// from them by the ffmpeg program.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "render/image.h"

namespace hapsim::render {

/// Writes frames/NNNNNN.png (000000, 000001, …) every `every_s` of sim time. PNG encoding (the
/// costly part: ~30 ms per 1024² frame) runs on one background thread so the simulation goes on;
/// at most `kMaxQueued` frames wait, after which add() blocks.
class FrameWriter {
 public:
  static constexpr size_t kMaxQueued = 2;
  /// `dir` is created; `every_s` > 0 (s).
  FrameWriter(const std::string& dir, double every_s);
  ~FrameWriter();  ///< finishes writing
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// True when a frame is due at sim time `t` (the first at t = 0, then every every_s).
  bool due(double t) const;
  /// Queues the frame for sim time `t` and advances the next due time past `t`.
  void add(double t, Image image);
  /// Waits until every queued frame is on disk; rethrows the first write error.
  void finish();
  int count() const { return count_; }
  const std::string& dir() const { return dir_; }

 private:
  void work();
  std::string dir_;
  double every_s_;
  double next_t_ = 0;
  int count_ = 0;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::pair<std::string, Image>> queue_;
  bool busy_ = false, stop_ = false;
  std::string error_;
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
