#pragma once
// The report page of an α/β validation folder (`hapsim validate`, docs/validate.md).

#include <string>

namespace hapsim::render {

/// Writes `dir`/validation.html and `dir`/plots/*.svg from `dir`/validation.json: per vehicle the
/// recommendation beside the rig limits, a heat map of false accepts over the (α, β) grid, the
/// false-accept rate against α with its intervals (sensed map and true terrain), ROC-style curves
/// (share of failing edges accepted against share of traversable edges accepted, one per β), the
/// grid as a table, and the closed-loop runs. Returns the page's path. Throws std::runtime_error
/// when validation.json is missing or malformed.
std::string writeValidationReport(const std::string& dir);

}  // namespace hapsim::render
