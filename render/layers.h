#pragma once
// Layer names: every part of a picture can be switched on or off by name.

#include <set>
#include <string>
#include <vector>

namespace hapsim::render {

/// Every layer the renderer knows, in drawing order (later ones on top).
/// terrain: hillshade tinted by the elevation colour map; obstacles: tree/rock footprints;
/// explored: unknown cells darkened; window, hazards (bubbles + saturated nodes), graph, tree,
/// candidates, path, subgoal: the planner's DrawList layers; trajectory: the driven path coloured
/// by elevation; vehicle: its footprint; start, goal: markers; legend: colour bars + scale bar;
/// header: scenario, time, outcome.
const std::vector<std::string>& allLayers();

/// A set of layer names; default: all of them.
class LayerSet {
 public:
  /// All layers on.
  LayerSet();
  /// Parses a comma-separated list: "all", names, and "-name" to remove one
  /// ("all,-tree,-graph"). Throws std::invalid_argument naming an unknown layer.
  static LayerSet parse(const std::string& spec);
  /// Exactly these layers (names unchecked: DrawList items with other layer names need them).
  static LayerSet only(std::set<std::string> names);

  bool has(const std::string& name) const { return names_.count(name) != 0; }
  void add(const std::string& name) { names_.insert(name); }
  void remove(const std::string& name) { names_.erase(name); }
  const std::set<std::string>& names() const { return names_; }

 private:
  std::set<std::string> names_;
};

}  // namespace hapsim::render
