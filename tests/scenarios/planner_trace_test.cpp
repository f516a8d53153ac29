// The planner trace (scenarios/planner_trace.h): a run records every planner tick's inputs without
// changing the run, and a fresh planner ticked through them plans exactly what the run planned;
// the recorded views are the sensed maps, the fence goes with the operating area.

#include "scenarios/planner_trace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenarios/runner.h"
#include "scenarios/scenario.h"
#include "scenarios/sensing.h"

namespace hapsim::scenarios {
namespace {

// a flat plate with a wall of boxes between start and goal: the planner has to go around it, so
// its ticks grow, rewire and switch subgoals (the run takes a few seconds)
const char* kWall = R"(
return {
  name = "trace_wall",
  seed = 5,
  terrain = { generate = { kind = "flat", size = 16 },
              obstacles = { { kind = "box", x = 0, y = 0.5, size_x = 0.4, size_y = 3.0, height = 0.6 } } },
  start = { x = -3, y = 0, yaw = 0 },
  goal = { x = 3, y = 0 },
  planner = { footprint_half_width = 0.5 },
  limits = { sim_time_s = 40 },
}
)";

// planner.csv has a header and one row per planner tick
std::size_t csvRows(const std::string& csv) {
  return static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
}

TEST(PlannerTrace, ARecordedRunReplaysWithIdenticalPlansAndTheRunIsUnchanged) {
  Scenario plain = loadScenarioString(kWall, "trace_wall.lua", ".");
  const RunRecord without = runScenario(plain);

  Scenario sc = loadScenarioString(kWall, "trace_wall.lua", ".");
  PlannerTrace trace;
  RunObserver observer;
  observer.planner_trace = &trace;
  const RunRecord with = runScenario(sc, observer);
  EXPECT_EQ(with.outcome, Outcome::reached);
  // recording copies only: the same trajectory, tick for tick
  EXPECT_EQ(with.result["trajectory_hash"], without.result["trajectory_hash"]);
  EXPECT_EQ(with.result["final_state_hash"], without.result["final_state_hash"]);

  // one record per tick the run made, with the planner's name and the map it was given
  ASSERT_GT(trace.ticks.size(), 20u);
  EXPECT_EQ(trace.ticks.size(), csvRows(with.planner_csv));
  EXPECT_EQ(trace.planner, "hap");
  EXPECT_EQ(trace.ground_truth, nullptr);
  EXPECT_EQ(trace.ticks.front().map.resolution(), sc.spec.map.resolution);
  EXPECT_GT(trace.ticks.back().t, trace.ticks.front().t);
  EXPECT_GT(trace.bytes(), trace.ticks.size() * sizeof(float));

  const ReplayCheck a = replayAndCheck(trace);
  EXPECT_EQ(a.ticks, trace.ticks.size());
  EXPECT_EQ(a.mismatched, 0u);
  EXPECT_EQ(a.first_mismatch, -1);
  // and again: the planner is deterministic given its inputs
  const ReplayCheck b = replayAndCheck(trace);
  EXPECT_EQ(b.mismatched, 0u);
  EXPECT_EQ(a.plan_hashes, b.plan_hashes);

  // the views are the sensed maps: the terrain's fence goes to the planner as its operating
  // area, and no cell outside it holds the wall
  const Fence fence = terrainFence(sc.terrain);
  EXPECT_EQ(trace.operating_area.box.lo, fence.area.min());
  EXPECT_EQ(trace.operating_area.box.hi, fence.area.max());
  EXPECT_EQ(trace.operating_area.wall_z, fence.wall_z);
  std::size_t outside = 0, walls = 0;
  for (const PlannerTickRecord& r : trace.ticks)
    for (int iy = 0; iy < r.map.rows(); ++iy)
      for (int ix = 0; ix < r.map.cols(); ++ix) {
        if (fence.area.contains(r.map.cellCenter(ix, iy))) continue;
        ++outside;
        walls += r.map.height(ix, iy) >= fence.wall_z;
      }
  EXPECT_GT(outside, 0u);
  EXPECT_EQ(walls, 0u);
}

TEST(PlannerTrace, AReplayFromOtherInputsIsCaughtAtTheTickThatChanged) {
  Scenario sc = loadScenarioString(kWall, "trace_wall.lua", ".");
  PlannerTrace trace;
  RunObserver observer;
  observer.planner_trace = &trace;
  runScenario(sc, observer);
  ASSERT_GT(trace.ticks.size(), 20u);

  // another Rng state at tick 10: that tick samples other points, so its plan (its tree's
  // statistics at least) and the Rng it leaves differ
  const std::size_t k = 10;
  trace.ticks[k].rng_before.reseed(12345);
  const ReplayCheck c = replayAndCheck(trace);
  EXPECT_EQ(c.first_mismatch, static_cast<long>(k));
  EXPECT_GT(c.mismatched, 0u);
}

TEST(PlannerTrace, PlanHashSeesThePathAndTheStatus) {
  planner::Plan p;
  p.path = {{0, 0, 0}, {1, 0, 0}};
  const std::uint64_t h = planHash(p);
  EXPECT_EQ(planHash(p), h);
  planner::Plan moved = p;
  moved.path[1].y() = 1e-9;
  EXPECT_NE(planHash(moved), h);
  planner::Plan status = p;
  status.status = planner::PlanStatus::navigating;
  EXPECT_NE(planHash(status), h);
}

}  // namespace
}  // namespace hapsim::scenarios
