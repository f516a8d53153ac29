#pragma once
// Writes files so an interrupted run never leaves a half-written file under its final name:
// the content goes to "<path>.tmp" first, then is renamed over <path>.

#include <string>
#include <system_error>

namespace hapsim {

/// A file could not be written (disk full, no permission): what() is "cannot write PATH: reason",
/// one line. The CLI exits with code 3 (as for any std::system_error).
class WriteError : public std::system_error {
 public:
  WriteError(int err, const std::string& path)
      : std::system_error(err, std::generic_category(), "cannot write " + path) {}
};

/// Writes `content` to `path` atomically; throws WriteError (and leaves no .tmp) on a failure.
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace hapsim
