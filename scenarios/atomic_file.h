#pragma once
// Writes files so an interrupted run never leaves a half-written file under its final name:
// the content goes to "<path>.tmp" first, then is renamed over <path>.

#include <string>

namespace hapsim {

/// Writes `content` to `path` atomically; throws std::runtime_error on an I/O failure.
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace hapsim
