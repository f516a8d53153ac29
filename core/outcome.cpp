#include "core/outcome.h"

#include "core/input_error.h"

namespace hapsim {

const char* toString(Outcome o) {
  switch (o) {
    case Outcome::reached:
      return "reached";
    case Outcome::traversed:
      return "traversed";
    case Outcome::tipped:
      return "tipped";
    case Outcome::stuck:
      return "stuck";
    case Outcome::fell_off:
      return "fell_off";
    case Outcome::timeout:
      return "timeout";
    case Outcome::unreachable:
      return "unreachable";
    case Outcome::physics_error:
      return "physics_error";
  }
  return "?";
}

bool parse(std::string_view name, Outcome& out) {
  for (Outcome o : kOutcomes)
    if (name == toString(o)) {
      out = o;
      return true;
    }
  return false;
}

Outcome parseOutcome(std::string_view name, const std::string& where) {
  Outcome o{};
  if (!parse(name, o))
    throw InputError(where + ": outcome '" + std::string(name) + "' is not one of " +
                     outcomeNames());
  return o;
}

Outcome parseRunOutcome(std::string_view name, const std::string& where) {
  Outcome o{};
  if (!parse(name, o) || !isRunOutcome(o))
    throw InputError(where + ": outcome '" + std::string(name) + "' is not one of " +
                     outcomeNames(true));
  return o;
}

bool isRunOutcome(Outcome o) { return o != Outcome::traversed; }

std::string outcomeNames(bool run_only) {
  std::string s;
  for (Outcome o : kOutcomes) {
    if (run_only && !isRunOutcome(o)) continue;
    if (!s.empty()) s += ", ";
    s += toString(o);
  }
  return s;
}

}  // namespace hapsim
