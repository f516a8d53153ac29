#include "render/output.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/process.h"

namespace hapsim::render {
namespace {
// nice value of the frame thread (0 normal .. 19 lowest): low enough that a busy run keeps its
// cores, not so low that frames starve behind other programs
constexpr int kFrameThreadNice = 10;
}  // namespace

void applyFrame(Scene& scene, FrameState&& state) {
  scene.trajectory = std::move(state.trajectory);
  scene.vehicle = state.vehicle;
  scene.overlays = std::move(state.overlays);
  scene.explored = std::move(state.explored);
  scene.header.time_s = state.t;
  scene.header.outcome = std::move(state.outcome);
}

FrameRenderer::FrameRenderer(const std::string& dir, Scene base, const RenderOptions& options)
    : dir_(dir), base_(std::move(base)), options_(options) {
  // the terrain stays, so its elevation range is found once here, not in every frame's layout
  if (!base_.z_range) base_.z_range = terrainElevationRange(base_.terrain);
  // frames of an earlier run would end up in its video
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  worker_ = std::thread([this] { work(); });
}

FrameRenderer::~FrameRenderer() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void FrameRenderer::add(FrameState state) {
  char name[32];
  std::snprintf(name, sizeof name, "/%06d.png", count_++);
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return queue_.size() < kMaxQueued || error_; });
  if (error_) return;
  queue_.emplace_back(dir_ + name, std::move(state));
  cv_.notify_all();
}

void FrameRenderer::finish() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

void FrameRenderer::work() {
  // frames give way to the run they picture: the run's threads (physics, sensing and planning)
  // come first, frames take the CPU time they leave. Mesa's rasterizer threads, started with the
  // context below, inherit this thread's nice value.
  setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), kFrameThreadNice);
  // the context is made at once, on this thread, so its ~0.3 s overlap the start of the run
  std::unique_ptr<Renderer> renderer;
  std::unique_lock<std::mutex> lock(mu_, std::defer_lock);
  try {
    renderer = std::make_unique<Renderer>();
  } catch (...) {
    lock.lock();
    error_ = std::current_exception();
    queue_.clear();
    cv_.notify_all();
    return;
  }
  lock.lock();
  Scene& s = base_;
  PngWriter png;
  Image picture;
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stop requested and nothing left
    auto [path, state] = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    std::exception_ptr err;
    try {
      applyFrame(s, std::move(state));
      renderer->render(s, options_, picture);
      png.write(path, picture);
    } catch (...) {
      err = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    bands_ += png.bands(), bands_compressed_ += png.bandsCompressed();
    if (err && !error_) error_ = err, queue_.clear();
    cv_.notify_all();
  }
}

std::string findProgram(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream in(path);
  std::string dir;
  while (std::getline(in, dir, ':')) {
    if (dir.empty()) continue;
    const std::string full = dir + "/" + program;
    if (::access(full.c_str(), X_OK) == 0) return full;
  }
  return "";
}

VideoResult encodeVideo(const std::string& frames_dir, const std::string& out_path, double fps) {
  const std::string ffmpeg = findProgram("ffmpeg");
  if (ffmpeg.empty())
    return {false,
            "video: the ffmpeg program is not on PATH (apt-get install ffmpeg); frames are in " +
                frames_dir};
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  const std::string tmp = out_path + ".tmp.mp4";
  // even sizes for yuv420p; quiet unless it fails
  std::vector<std::string> args = {ffmpeg,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-framerate",
                                   rate,
                                   "-i",
                                   frames_dir + "/%06d.png",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   tmp};
  const pid_t pid = spawnProcess(args);
  if (pid < 0) return {false, "video: cannot start " + ffmpeg};
  const ExitStatus status = waitProcess(pid);
  if (!status.success()) {
    std::filesystem::remove(tmp);
    return {false, "video: ffmpeg failed (exit " + std::to_string(status.code) + ") encoding " +
                       frames_dir + "; frames are kept"};
  }
  std::filesystem::rename(tmp, out_path);
  return {true, "video: wrote " + out_path};
}

}  // namespace hapsim::render
