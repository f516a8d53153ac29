#pragma once
// planner::HapPlanner: Hap (and its Full Tree mode and ablations) behind the Planner interface.

#include <string>

#include "planner/hap.h"
#include "planner/planner.h"

namespace hapsim::planner {

class HapPlanner final : public Planner {
 public:
  /// `name` is the registry name; `history_graph` false = decisions without the history graph.
  HapPlanner(std::string name, const HapParams& params, bool history_graph = true);

  std::string name() const override { return name_; }
  Plan tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
            const Budget& budget, Rng& rng) override {
    return hap_.tick(map, pose, goal, budget, rng);
  }
  /// Tree, graph, hazards, candidates, window, subgoal and path (drawPlanner).
  void draw(const Plan& plan, DrawList& out, const MapView* map) const override {
    drawPlanner(hap_, plan, out, map);
  }
  /// Hap fences its own view (Hap::setOperatingArea).
  void setOperatingArea(const OperatingArea& area) override { hap_.setOperatingArea(area); }
  std::string checkInvariants() const override { return hap_.checkInvariants(); }

  const Hap& hap() const { return hap_; }

 private:
  std::string name_;
  Hap hap_;
};

}  // namespace hapsim::planner
