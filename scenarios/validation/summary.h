#pragma once
// The validation's answer for one vehicle: the rates over the (α, β) grid, the rigs' limits and
// the recommended (α, β), as validation.json writes them (docs/cli.md "validate").

#include <nlohmann/json.hpp>
#include <vector>

#include "scenarios/validation/spec.h"
#include "scenarios/validation/trial.h"

namespace hapsim::scenarios {

/// Rig results for a vehicle (hapsim tilt) and the friction of the validation's terrains;
/// {"skipped": true} when spec.rigs is off.
nlohmann::json rigsJson(const ValidateSpec& spec, int vehicle);

/// The summary for one vehicle: per grid cell and map (sensed, true) the counts, the
/// false-accept rate (failures among accepted edges) and false-reject rate (rejected among
/// traversable edges) with Clopper-Pearson intervals, and the recommendation. `rigs` is
/// rigsJson()'s object; the recommended α must lie below its limit_deg.
nlohmann::json summarize(const ValidateSpec& spec, const std::vector<EdgeTrial>& trials,
                         int vehicle, const nlohmann::json& rigs);

}  // namespace hapsim::scenarios
