# hapsim::scenarios — the Lua 5.4 sandbox and schemas that turn scripts into plain structs.
# The only module that sees a lua_State.
add_library(hapsim_scenarios STATIC
  atomic_file.cpp
  fatal_exit.cpp
  output_folder.cpp
  json_io.cpp
  lua_hooks.cpp
  lua_sim_api.cpp
  lua_state.cpp
  planner_schema.cpp
  planner_trace.cpp
  scenario_schema.cpp
  drive_session.cpp
  runner.cpp
  scenario_terrain.cpp
  sensing.cpp
  sweep.cpp
  table_reader.cpp
  tick_worker.cpp
  truth_grid.cpp
  vehicle_schema.cpp
  # α/β validation (docs/validate.md): the script, the true terrains, the stratified edge sample,
  # the trials, their files, the rates and the summary
  validation/spec.cpp
  validation/terrain.cpp
  validation/edge_plan.cpp
  validation/trial.cpp
  validation/codec.cpp
  validation/stats.cpp
  validation/summary.cpp
)
add_library(hapsim::scenarios ALIAS hapsim_scenarios)
hapsim_target_defaults(hapsim_scenarios)
target_include_directories(hapsim_scenarios SYSTEM PUBLIC ${LUA_INCLUDE_DIR})
target_link_libraries(hapsim_scenarios PUBLIC hapsim::core hapsim::engine hapsim::planner ${LUA_LIBRARIES} nlohmann_json::nlohmann_json Threads::Threads)
