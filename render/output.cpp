#include "render/output.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace hapsim::render {
namespace {
constexpr double kTimeEpsilon = 1e-9;  // s: a frame exactly on its due time counts as due
}

FrameWriter::FrameWriter(const std::string& dir, double every_s) : dir_(dir), every_s_(every_s) {
  if (!(every_s > 0))
    throw std::invalid_argument("frames: every_s must be > 0, got " + std::to_string(every_s));
  std::filesystem::create_directories(dir);
  worker_ = std::thread([this] { work(); });
}

FrameWriter::~FrameWriter() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

bool FrameWriter::due(double t) const { return t + kTimeEpsilon >= next_t_; }

void FrameWriter::add(double t, Image image) {
  char name[32];
  std::snprintf(name, sizeof name, "/%06d.png", count_++);
  while (next_t_ <= t + kTimeEpsilon) next_t_ += every_s_;
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return queue_.size() < kMaxQueued || !error_.empty(); });
  if (!error_.empty()) throw std::runtime_error(error_);
  queue_.emplace_back(dir_ + name, std::move(image));
  cv_.notify_all();
}

void FrameWriter::finish() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return (queue_.empty() && !busy_) || !error_.empty(); });
  if (!error_.empty()) throw std::runtime_error(error_);
}

void FrameWriter::work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stop requested and nothing left
    auto item = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    std::string err;
    try {
      writePng(item.first, item.second);
    } catch (const std::exception& e) {
      err = e.what();
    }
    lock.lock();
    busy_ = false;
    if (!err.empty() && error_.empty()) error_ = err;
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
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    return {false, "video: cannot start " + ffmpeg};
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp);
    return {false, "video: ffmpeg failed (exit " +
                       std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                       ") encoding " + frames_dir + "; frames are kept"};
  }
  std::filesystem::rename(tmp, out_path);
  return {true, "video: wrote " + out_path};
}

}  // namespace hapsim::render
