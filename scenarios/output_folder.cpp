#include "scenarios/output_folder.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "scenarios/fatal_exit.h"

namespace hapsim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMark = ".hapsim";
constexpr const char* kMarkText =
    "This folder was written by hapsim, which may replace the files it wrote here.\n";

}  // namespace

bool claimFolder(const std::string& dir, bool force, const std::string& flag) {
  const std::string what = flag + " " + dir + ": ";
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  bool created = false;
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(what + "exists and is not a folder");
    const bool marked = fs::exists(fs::path(dir) / kMark);
    if (!marked && !force && !fs::is_empty(dir, ec))
      throw InputError(what +
                       "the folder is not empty and hapsim did not write it (no .hapsim mark); "
                       "choose another folder, or pass --force to write into it");
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw InputError(what + "cannot create the folder: " + ec.message());
    created = true;
  }
  // the mark is also the check that the folder can be written, before any work is done
  const std::string mark = (fs::path(dir) / kMark).string();
  std::ofstream f(mark, std::ios::trunc);
  f << kMarkText;
  f.close();
  if (!f) {
    const int err = errno;
    if (created) fs::remove(dir, ec);
    throw InputError(what + "cannot write into the folder: " + std::strerror(err));
  }
  return created;
}

RunFolderWriter::RunFolderWriter(std::string dir, bool force) : dir_(std::move(dir)) {
  created_ = claimFolder(dir_, force);
  if (!created_) removeWritten();  // an earlier run's files would no longer match this run
  on_fatal_ = std::make_unique<OnFatalExit>([this] { removeWritten(); });
}

RunFolderWriter::~RunFolderWriter() {
  on_fatal_.reset();
  if (!committed_) removeWritten();
}

void RunFolderWriter::commit() { committed_ = true; }

void RunFolderWriter::removeWritten() const {
  std::error_code ec;
  if (created_) {
    fs::remove_all(dir_, ec);
    return;
  }
  // result.json first: without it the folder is no completed run, whatever else stays
  for (const char* name : kRunFiles) {
    const fs::path p = fs::path(dir_) / name;
    fs::remove_all(p, ec);
    fs::remove(p.string() + ".tmp", ec);
  }
}

}  // namespace hapsim
