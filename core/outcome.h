#pragma once
// How a closed-loop run or a validation drive ended. One name per outcome everywhere: result.json,
// events.jsonl, sim.stop(), sweep and benchmark summaries, the validation's files and the reports
// all write and read these names, and nothing else.

#include <string>
#include <string_view>

namespace hapsim {

enum class Outcome {
  reached,        ///< run: within goal_tolerance of the last goal
  traversed,      ///< validation drive: at the edge's end and still upright hold_s later
  tipped,         ///< the monitor's tip-over rule (engine/monitor.h)
  stuck,          ///< run: the monitor's stuck rule; drive: that, or not arrived in time
  fell_off,       ///< off the terrain (run, drive); drive: also off the edge's line by slip_max
  timeout,        ///< run: limits.sim_time_s reached
  unreachable,    ///< run: the planner gave up on the goal
  physics_error,  ///< NaN state or runaway velocity
};

/// Every outcome, in declaration order.
inline constexpr Outcome kOutcomes[] = {
    Outcome::reached,  Outcome::traversed, Outcome::tipped,      Outcome::stuck,
    Outcome::fell_off, Outcome::timeout,   Outcome::unreachable, Outcome::physics_error};

/// The outcome's name ("reached", "fell_off", ...).
const char* toString(Outcome o);

/// The outcome called `name`; false (and `out` unchanged) for any other string.
bool parse(std::string_view name, Outcome& out);

/// The outcome called `name`; throws InputError("<where>: outcome '<name>' is not one of
/// reached, traversed, ...") for any other string, e.g. a file from another version.
Outcome parseOutcome(std::string_view name, const std::string& where);

/// parseOutcome for a run's outcome (result.json): traversed is an error too, and the message
/// lists the run outcomes only.
Outcome parseRunOutcome(std::string_view name, const std::string& where);

/// The outcomes a run can end in (all but traversed): what sim.stop() accepts.
bool isRunOutcome(Outcome o);

/// "reached, traversed, tipped, ...": every name in declaration order, or only the run outcomes'
/// (for messages).
std::string outcomeNames(bool run_only = false);

}  // namespace hapsim
