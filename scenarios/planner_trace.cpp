#include "scenarios/planner_trace.h"

#include <cassert>

#include "core/hash.h"
#include "planner/registry.h"

namespace hapsim::scenarios {

std::size_t PlannerTrace::bytes() const {
  std::size_t n = sizeof(*this) + ticks.capacity() * sizeof(PlannerTickRecord);
  for (const PlannerTickRecord& r : ticks)
    n += static_cast<std::size_t>(r.map.cols()) * static_cast<std::size_t>(r.map.rows()) *
         sizeof(float);
  return n;
}

std::uint64_t planHash(const planner::Plan& plan) {
  // field by field: the structs have padding, whose bytes are not part of the value
  Fnv1a h;
  h.value(static_cast<std::uint8_t>(plan.status));
  h.value(static_cast<std::uint8_t>(plan.unreachable));
  h.value(plan.closest_approach);
  h.value(plan.path.size());
  for (const Eigen::Vector3d& p : plan.path) h.value(p.x()), h.value(p.y()), h.value(p.z());
  h.value(static_cast<std::uint8_t>(plan.subgoal.kind));
  h.value(plan.subgoal.xy.x());
  h.value(plan.subgoal.xy.y());
  h.value(plan.subgoal.cost);
  h.value(plan.subgoal.id);
  h.value(plan.global);
  h.value(plan.events.size());
  for (const planner::PlanEvent& e : plan.events) {
    h.value(static_cast<std::uint8_t>(e.type));
    h.value(static_cast<std::uint8_t>(e.kind));
    h.value(e.xy.x());
    h.value(e.xy.y());
    h.value(e.value);
  }
  const planner::PlanStats& s = plan.stats;
  for (std::uint64_t v : {s.tick, s.tree_nodes_created, s.tree_nodes_pruned, s.tree_resets})
    h.value(v);
  for (std::size_t v :
       {s.tree_nodes, s.graph_vertices, s.graph_edges, s.hazards, s.local_candidates,
        s.global_candidates, s.bytes, s.tree_bytes, s.graph_bytes, s.hazard_bytes, s.other_bytes})
    h.value(v);
  for (int v : {s.iterations, s.nodes_added, s.rewires, s.edge_checks}) h.value(v);
  return h.digest();
}

PlannerReplay::PlannerReplay(const PlannerTrace& trace)
    : trace_(trace), planner_(planner::makePlanner(trace.planner, trace.params)) {
  planner_->setOperatingArea(trace.operating_area);
  if (planner_->usesGroundTruth()) planner_->setGroundTruth(trace.ground_truth);
}

planner::Plan PlannerReplay::next() {
  assert(more());
  const PlannerTickRecord& r = trace_.ticks[next_++];
  rng_ = r.rng_before;
  return planner_->tick(r.map, r.pose, r.goal, r.budget, rng_);
}

ReplayCheck replayAndCheck(const PlannerTrace& trace) {
  ReplayCheck c;
  PlannerReplay replay(trace);
  while (replay.more()) {
    const std::size_t i = replay.index();
    const std::uint64_t h = planHash(replay.next());
    c.plan_hashes.push_back(h);
    if (h != trace.ticks[i].plan_hash || !replay.rngMatches()) {
      ++c.mismatched;
      if (c.first_mismatch < 0) c.first_mismatch = static_cast<long>(i);
    }
  }
  c.ticks = trace.ticks.size();
  return c;
}

}  // namespace hapsim::scenarios
