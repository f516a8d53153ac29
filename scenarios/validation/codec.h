#pragma once
// The validation's files: plan.json (the sample), parts/chunk-NNNNN.json (finished trials) and
// edges.csv (one row per edge x vehicle x speed). What a worker writes, the merge reads back.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenarios/validation/edge_plan.h"
#include "scenarios/validation/spec.h"
#include "scenarios/validation/trial.h"

namespace hapsim::scenarios {

/// plan.json: the edges with the script's hash, so a resume never mixes scripts or seeds.
nlohmann::json toJson(const EdgePlan& plan, const ValidateSpec& spec);
EdgePlan edgePlanFromJson(const nlohmann::json& j);

/// A trial as a chunk file holds it.
nlohmann::json toJson(const EdgeTrial& t);
/// Throws InputError naming the edge and the value for an outcome that is not a drive's.
EdgeTrial edgeTrialFromJson(const nlohmann::json& j);

/// edges.csv: one row per edge x vehicle x speed.
std::string edgesCsv(const ValidateSpec& spec, const EdgePlan& plan,
                     const std::vector<EdgeTrial>& trials);

}  // namespace hapsim::scenarios
