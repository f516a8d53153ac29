#pragma once
// Output folders hapsim writes (a run folder, a sweep folder). hapsim writes only where it may:
// a folder it creates, or one it marked before with a ".hapsim" file; a non-empty folder without
// the mark is the user's and is refused unless forced. The check comes before any simulation,
// so a bad --out fails at once with exit code 2.
//
// A run folder's result.json is its commit point, written last: a run that fails before it
// (disk full, a script past its CPU time) removes the files it wrote, so a resumed sweep never
// counts it as done.

#include <memory>
#include <string>

namespace hapsim {

class OnFatalExit;

/// The files a run folder holds; the ones an earlier run in the same folder wrote are replaced.
inline constexpr const char* kRunFiles[] = {
    "result.json", "trajectory.csv", "planner.csv", "events.jsonl", "scenario.lua", "final.png",
    "video.mp4",   "report.html",    "frames",      "plots",        "lib"};

/// Claims `dir` for writing: creates it (and its parents) and marks it, or accepts a folder hapsim
/// marked, or with `force` any folder. Throws InputError naming `flag` and `dir` when it is a
/// file, a non-empty folder hapsim did not mark, or cannot be written. Returns true when it
/// created the folder.
bool claimFolder(const std::string& dir, bool force, const std::string& flag = "--out");

/// A run folder being written: claimed at construction (clearing an earlier run's files), and
/// unless commit() was called, its files are removed when it goes (and on a fatal exit).
class RunFolderWriter {
 public:
  RunFolderWriter(std::string dir, bool force);
  ~RunFolderWriter();
  RunFolderWriter(const RunFolderWriter&) = delete;
  RunFolderWriter& operator=(const RunFolderWriter&) = delete;

  const std::string& dir() const { return dir_; }
  /// The run is complete (its result.json is written): the files stay.
  void commit();

 private:
  void removeWritten() const;

  std::string dir_;
  bool created_ = false, committed_ = false;
  std::unique_ptr<OnFatalExit> on_fatal_;
};

}  // namespace hapsim
