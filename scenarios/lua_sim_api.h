#pragma once
// The `sim` table scenario callbacks receive (docs/lua-api.md):
//   sim.time()            -> sim time (s)
//   sim.pose()            -> {x, y, z, roll, pitch, yaw} (m, rad)
//   sim.speed()           -> forward speed (m/s)
//   sim.goal()            -> {x, y} of the current goal
//   sim.map_stats()       -> {known_cells, explored_fraction}
//   sim.planner_stats()   -> {tree_nodes, graph_vertices, graph_edges, hazards, bytes}
//   sim.set_goal(x, y)    replaces the current goal
//   sim.push(fx, fy, fz [, dz])  an impulse on the chassis (N s, world frame), applied dz m
//                         above its centre of mass (default 0)
//   sim.log(key, value)   records a number, string or boolean into result.json's "log"
//   sim.stop(outcome)     ends the run with a run outcome's name (core/outcome.h: "reached",
//                         "stuck", "timeout", ...)

struct lua_State;

#include "scenarios/scenario_hooks.h"

namespace hapsim::scenarios {

/// Pushes a new `sim` table bound to `control`, which must live until releaseSimTables().
void pushSimTable(lua_State* L, SimControl* control);
/// Unbinds every `sim` table of `L`: a script that kept one gets an error, not a dangling pointer.
void releaseSimTables(lua_State* L);

}  // namespace hapsim::scenarios
