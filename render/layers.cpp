#include "render/layers.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace hapsim::render {

const std::vector<std::string>& allLayers() {
  static const std::vector<std::string> kLayers = {
      "terrain", "obstacles", "explored",   "window",  "hazards", "graph", "tree",   "candidates",
      "path",    "subgoal",   "trajectory", "vehicle", "start",   "goal",  "legend", "header"};
  return kLayers;
}

LayerSet::LayerSet() : names_(allLayers().begin(), allLayers().end()) {}

LayerSet LayerSet::only(std::set<std::string> names) {
  LayerSet s;
  s.names_ = std::move(names);
  return s;
}

LayerSet LayerSet::parse(const std::string& spec) {
  LayerSet s = only({});
  std::stringstream in(spec);
  std::string item;
  const auto& known = allLayers();
  auto joined = [&] {
    std::string all;
    for (const auto& n : known) all += (all.empty() ? "" : ",") + n;
    return all;
  };
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    const bool minus = item[0] == '-';
    const std::string name = minus ? item.substr(1) : item;
    if (name == "all") {
      if (minus)
        s.names_.clear();
      else
        s.names_.insert(known.begin(), known.end());
      continue;
    }
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw std::invalid_argument("layers: unknown layer '" + name +
                                  "' (expected all or one of: " + joined() + ")");
    if (minus)
      s.names_.erase(name);
    else
      s.names_.insert(name);
  }
  return s;
}

}  // namespace hapsim::render
