#include "scenarios/fatal_exit.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <utility>
#include <vector>

namespace hapsim {

namespace {

// the process's registered cleanups (one list: the process is what fatalInputError ends)
struct Cleanups {
  std::mutex mutex;
  int next_id = 0;
  std::vector<std::pair<int, std::function<void()>>> list;
};

Cleanups& cleanups() {
  static Cleanups c;
  return c;
}

}  // namespace

void fatalInputError(const std::string& line) {
  Cleanups& c = cleanups();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    std::fflush(stdout);
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
    for (auto it = c.list.rbegin(); it != c.list.rend(); ++it) {
      try {
        it->second();
      } catch (...) {  // a cleanup that fails must not stop the exit
      }
    }
  }
  _exit(2);
}

OnFatalExit::OnFatalExit(std::function<void()> cleanup) {
  Cleanups& c = cleanups();
  std::lock_guard<std::mutex> lock(c.mutex);
  id_ = c.next_id++;
  c.list.emplace_back(id_, std::move(cleanup));
}

OnFatalExit::~OnFatalExit() {
  Cleanups& c = cleanups();
  std::lock_guard<std::mutex> lock(c.mutex);
  c.list.erase(std::remove_if(c.list.begin(), c.list.end(),
                              [this](const auto& e) { return e.first == id_; }),
               c.list.end());
}

}  // namespace hapsim
