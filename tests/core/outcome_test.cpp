#include "core/outcome.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/input_error.h"

namespace {

using hapsim::Outcome;

TEST(Outcome, EveryNameParsesBackToItsOutcome) {
  std::set<std::string> names;
  for (Outcome o : hapsim::kOutcomes) {
    const std::string name = hapsim::toString(o);
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    Outcome back = Outcome::physics_error;
    ASSERT_TRUE(hapsim::parse(name, back)) << name;
    EXPECT_EQ(back, o) << name;
    EXPECT_EQ(hapsim::parseOutcome(name, "x"), o);
  }
  EXPECT_EQ(names, (std::set<std::string>{"reached", "traversed", "tipped", "stuck", "fell_off",
                                          "timeout", "unreachable", "physics_error"}));
}

TEST(Outcome, AnUnknownNameIsAClearError) {
  Outcome o = Outcome::tipped;
  // the names validation used before it took the run's
  for (const char* old : {"stalled", "slid", "error", "", "Reached"}) {
    EXPECT_FALSE(hapsim::parse(old, o)) << old;
    EXPECT_EQ(o, Outcome::tipped);
  }
  try {
    hapsim::parseOutcome("slid", "parts/chunk-00000.json: edge 3");
    FAIL() << "no error";
  } catch (const hapsim::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "parts/chunk-00000.json: edge 3: outcome 'slid' is not one of reached, traversed, "
              "tipped, stuck, fell_off, timeout, unreachable, physics_error");
  }
}

TEST(Outcome, RunsEndInAllButTraversed) {
  EXPECT_FALSE(hapsim::isRunOutcome(Outcome::traversed));
  EXPECT_TRUE(hapsim::isRunOutcome(Outcome::reached));
  EXPECT_TRUE(hapsim::isRunOutcome(Outcome::physics_error));
  EXPECT_EQ(hapsim::parseRunOutcome("stuck", "x"), Outcome::stuck);
  EXPECT_THROW(hapsim::parseRunOutcome("traversed", "x"), hapsim::InputError);
  EXPECT_EQ(hapsim::outcomeNames(true),
            "reached, tipped, stuck, fell_off, timeout, unreachable, physics_error");
}

}  // namespace
