#include "planner/costs.h"

#include <cmath>

namespace hapsim::planner {
namespace {
double ratio(double x, double sum) { return sum > 0.0 ? x / sum : 0.0; }
}  // namespace

void PaperCost::local(const std::vector<LocalTerms>& terms, std::vector<double>& out) const {
  double sum_t = 0.0, sum_g = 0.0;
  for (const LocalTerms& t : terms) sum_t += t.length, sum_g += t.gradient;
  out.resize(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const LocalTerms& t = terms[i];
    out[i] = (w_len_ * ratio(t.length, sum_t) + w_grad_ * ratio(t.gradient, sum_g)) *
                 std::exp(-lambda_ * t.turning) +
             t.dist_to_goal;
  }
}

double PaperCost::global(const GlobalTerms& t) const {
  return t.dist_to_goal * std::exp(t.nabla_max);
}

void CodeCost::local(const std::vector<LocalTerms>& terms, std::vector<double>& out) const {
  double sum_t = 0.0, sum_g = 0.0;
  for (const LocalTerms& t : terms) sum_t += t.length, sum_g += t.gradient;
  out.resize(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const LocalTerms& t = terms[i];
    out[i] =
        kEta * (kHalf * ratio(t.length + t.dist_to_goal, sum_t) + kHalf * ratio(t.gradient, sum_g));
  }
}

double CodeCost::global(const GlobalTerms& t) const { return kGlobalFactor * t.dist_to_goal; }

std::unique_ptr<CostModel> makeCostModel(const HapParams& p) {
  if (p.cost_model == CostModelKind::code) return std::make_unique<CodeCost>();
  return std::make_unique<PaperCost>(p.cost_w_length, p.cost_w_gradient, p.cost_lambda);
}

}  // namespace hapsim::planner
