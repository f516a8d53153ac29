#pragma once
// Subgoal cost functions (Eq. 8-9), pluggable: Hap calls a CostModel; PaperCost is the paper's,
// CodeCost the authors' code's (docs/planner.md "Paper vs authors' code").

#include <memory>
#include <vector>

#include "planner/params.h"

namespace hapsim::planner {

/// What Cost^T needs about one local candidate.
struct LocalTerms {
  double length = 0.0;        ///< T_i: branch length from the root (m)
  double gradient = 0.0;      ///< Γ_i: summed edge gradability along the branch (ratio)
  double turning = 0.0;       ///< Υ_i: summed |heading change| between consecutive edges (rad)
  double dist_to_goal = 0.0;  ///< Dist(S_i, S+): planar (m)
};

/// What Cost^G needs about one global candidate.
struct GlobalTerms {
  double dist_to_goal = 0.0;  ///< Dist(S_j, S+): planar (m)
  double nabla_max = 0.0;     ///< ∇_max(S_j), [0, 1]
  double path_length = 0.0;   ///< graph path length from the robot (m); unused by both models
};

class CostModel {
 public:
  virtual ~CostModel() = default;
  /// Costs of all local candidates at once (the normalising sums span the set); out gets one
  /// cost per term. Lower is better.
  virtual void local(const std::vector<LocalTerms>& terms, std::vector<double>& out) const = 0;
  /// Cost of one global candidate. Lower is better.
  virtual double global(const GlobalTerms& terms) const = 0;
};

/// Eq. 8: (w_len T_i/ΣT + w_grad Γ_i/ΣΓ) e^(-λ Υ_i) + Dist; Eq. 9: Dist e^(∇_max).
/// A zero sum (all T or all Γ zero, e.g. a flat map) makes that ratio 0 instead of 0/0.
class PaperCost final : public CostModel {
 public:
  PaperCost(double w_length, double w_gradient, double lambda)
      : w_len_(w_length), w_grad_(w_gradient), lambda_(lambda) {}
  void local(const std::vector<LocalTerms>& terms, std::vector<double>& out) const override;
  double global(const GlobalTerms& terms) const override;

 private:
  double w_len_, w_grad_, lambda_;
};

/// The authors' code: Eta (0.5 (T_i + Dist)/ΣT + 0.5 Γ_i/ΣΓ) with Eta = 100; global 5 Dist.
/// Zero sums guarded as in PaperCost (the code divides by zero there).
class CodeCost final : public CostModel {
 public:
  void local(const std::vector<LocalTerms>& terms, std::vector<double>& out) const override;
  double global(const GlobalTerms& terms) const override;

  static constexpr double kEta = 100.0;         // the code's cost scale
  static constexpr double kHalf = 0.5;          // its hard-coded weights
  static constexpr double kGlobalFactor = 5.0;  // its Cost^G = 5 Dist
};

/// The model HapParams::cost_model names.
std::unique_ptr<CostModel> makeCostModel(const HapParams& p);

}  // namespace hapsim::planner
