// hapsim validate: the statistics, the script schema, and tiny validations through the real
// binary (a too-high α must show false accepts; the same seed must give the same files, whatever
// the process split, and a resumed run the same answer).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/grid_map.h"
#include "core/input_error.h"
#include "planner/feasibility.h"
#include "scenarios/validation/codec.h"
#include "scenarios/validation/spec.h"
#include "scenarios/validation/stats.h"
#include "scenarios/validation/trial.h"
#include "tests/apps/cli_runner.h"
#include "tests/scenarios/tiny_inputs.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;
using hapsim::test::slurp;
using nlohmann::json;
namespace sc = hapsim::scenarios;

namespace {

fs::path writeScript(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(testing::TempDir()) / "validate_case";
  fs::create_directories(d);
  std::ofstream(d / name) << text;
  return d / name;
}

const json& cell(const json& v, double alpha_deg, double beta) {
  for (const json& c : v["grid"]["cells"])
    if (std::abs(c["slope_max_deg"].get<double>() - alpha_deg) < 1e-9 &&
        c["slope_sum_max"].get<double>() == beta)
      return c;
  throw std::runtime_error("no such cell");
}

TEST(ValidateSchema, UnknownKeysAndWrongTypesNameTheLine) {
  const std::string base = "return {\n  terrains = { { generate = { kind = \"flat\" } } },\n";
  try {
    sc::loadValidateSpecString(base + "  edges = { cout = 3 },\n}\n", "v.lua", ".");
    FAIL() << "no error";
  } catch (const hapsim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("v.lua:3: unknown key 'validate.edges.cout'"),
              std::string::npos)
        << e.what();
  }
  try {
    sc::loadValidateSpecString(base + "  grid = { slope_max_deg = { 30, 20 } },\n}\n", "v.lua",
                               ".");
    FAIL() << "no error";
  } catch (const hapsim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("v.lua:3: validate.grid.slope_max_deg"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("strictly ascending"), std::string::npos) << e.what();
  }
  try {
    sc::loadValidateSpecString(base + "  edges = { speeds = 1 },\n}\n", "v.lua", ".");
    FAIL() << "no error";
  } catch (const hapsim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("v.lua:3: validate.edges.speeds = 1: expected a table"),
              std::string::npos)
        << e.what();
  }
  try {
    sc::loadValidateSpecString("return { terrains = { { file = \"nope.ply\" } } }\n", "v.lua", ".");
    FAIL() << "no error";
  } catch (const hapsim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
  // the defaults: edges one planner step long
  const sc::ValidateSpec s =
      sc::loadValidateSpecString(base + "  planner = { step = 0.6 },\n}\n", "v.lua", ".");
  EXPECT_DOUBLE_EQ(s.length, 0.6);
  EXPECT_EQ(s.vehicles.size(), 1u);
  EXPECT_NEAR(s.slipMax(s.vehicles[0]), 0.5 - 0.699 / 2, 1e-12);
}

TEST(ValidateSchema, RequiredModulesAreHashedAndTheirKeysNamed) {
  const fs::path dir = fs::path(testing::TempDir()) / "validate_modules";
  fs::remove_all(dir);
  fs::create_directories(dir / "lib");
  const auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
  const std::string lib = (dir / "lib" / "shared.lua").string();
  write(dir / "v.lua", "return require('shared')\n");
  write(lib,
        "return {\n  terrains = { { generate = { kind = \"flat\" } } },\n  edges = { count = 3 "
        "},\n}\n");
  const sc::ValidateSpec a = sc::loadValidateSpec((dir / "v.lua").string());
  ASSERT_EQ(a.modules.size(), 1u);
  EXPECT_EQ(a.count, 3);
  // the script's own text is unchanged, yet a resume must not take the old plan
  write(lib,
        "return {\n  terrains = { { generate = { kind = \"flat\" } } },\n  edges = { count = 4 "
        "},\n}\n");
  const sc::ValidateSpec b = sc::loadValidateSpec((dir / "v.lua").string());
  EXPECT_EQ(a.source, b.source);
  EXPECT_NE(a.hash(), b.hash());
  // a bad key that came from the module is reported at the module's line
  write(lib,
        "return {\n  terrains = { { generate = { kind = \"flat\" } } },\n  edges = { cout = 3 "
        "},\n}\n");
  try {
    sc::loadValidateSpec((dir / "v.lua").string());
    FAIL() << "no error";
  } catch (const hapsim::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(lib + ":3: unknown key 'validate.edges.cout'", 0), 0u)
        << e.what();
  }
}

sc::EdgeTrial trial(int edge, const std::string& accept, std::vector<hapsim::Outcome> drives) {
  sc::EdgeTrial t;
  t.edge = edge;
  t.sensed_result = "ok";
  t.accept_sensed = t.accept_true = accept;
  for (hapsim::Outcome o : drives) {
    sc::DriveResult d;
    d.outcome = o;
    d.reason = "because";
    t.drives.push_back(d);
  }
  return t;
}

// the shipped validation scripts load, and share the edges and grid of lib/validation.lua
TEST(ValidateSchema, ShippedScriptsLoad) {
  const std::string dir = hapsim::test::sourceDir() + "/scenarios/";
  const sc::ValidateSpec def = sc::loadValidateSpec(dir + "validate_default.lua");
  const sc::ValidateSpec hazards = sc::loadValidateSpec(dir + "validate_hazards.lua");
  EXPECT_EQ(hazards.name, "validate_hazards");
  std::vector<std::string> names;
  for (const sc::ValidateTerrain& t : hazards.terrains) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"pits_rolling", "terrace_ramp", "ridge45_pass",
                                             "boulders_dense", "marsyard2022", "vertibench5"}));
  EXPECT_EQ(hazards.count, def.count);
  EXPECT_TRUE(hazards.sense_blind_fill_start_only);  // the closed loop's rule
  EXPECT_FALSE(def.sense_blind_fill_start_only);
  EXPECT_EQ(sc::loadValidateSpec(dir + "validate_suspended.lua").count, def.count);
}

// a drive stops at the edge's end with the front half of its body beyond it: an edge ending at a
// boulder's foot passes the edge check, and is accepted only as the planner would end a path there
TEST(ValidateTrial, AnEdgeIsAcceptedAsAPathThatEndsThere) {
  hapsim::GridMap map(60, 40, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& c) { return c.x() >= 3.3 && c.x() < 3.8 ? 0.5 : 0.0; });
  hapsim::planner::HapParams p;
  const Eigen::Vector2d a(2.5, 2.0), b(3.0, 2.0);
  EXPECT_TRUE(hapsim::planner::checkEdge(map, a, b, p).ok());
  EXPECT_FALSE(sc::acceptAsPathEnd(map, a, b, p));  // the rock lies 0.3 m past the end
  EXPECT_TRUE(sc::acceptAsPathEnd(map, {1.5, 2.0}, {2.0, 2.0}, p));
  EXPECT_FALSE(sc::acceptAsPathEnd(map, {3.0, 2.0}, {3.5, 2.0}, p));  // the edge itself fails
  p.node_clearance_ahead = 0.0;  // the path-end rule off: the edge alone
  EXPECT_TRUE(sc::acceptAsPathEnd(map, a, b, p));
}

TEST(ValidateCodec, ATrialRoundTripsAndAnotherVersionsNameIsRefused) {
  using hapsim::Outcome;
  const sc::EdgeTrial t = trial(3, "10", {Outcome::traversed, Outcome::fell_off});
  const json j = sc::toJson(t);
  EXPECT_EQ(j["drives"][1]["outcome"], "fell_off");
  const sc::EdgeTrial back = sc::edgeTrialFromJson(j);
  EXPECT_EQ(back.outcome(), Outcome::fell_off);
  EXPECT_EQ(sc::toJson(back), j);
  for (const char* name : {"slid", "reached"}) {
    json old = j;
    old["drives"][1]["outcome"] = name;
    try {
      sc::edgeTrialFromJson(old);
      FAIL() << "no error for " << name;
    } catch (const hapsim::InputError& e) {
      EXPECT_EQ(std::string(e.what()), "edge 3, vehicle 0, drive 2: outcome '" + std::string(name) +
                                           "' is not one of traversed, tipped, fell_off, stuck, "
                                           "physics_error");
    }
  }
}

TEST(ValidateStats, ACellCountsItsAcceptedFailuresAndRejectedTraversableEdges) {
  using hapsim::Outcome;
  // two grid cells: the first accepts edges 0 and 1, the second edges 0 and 2
  const sc::EdgeTrial a = trial(0, "11", {Outcome::traversed});
  const sc::EdgeTrial b = trial(1, "10", {Outcome::traversed, Outcome::tipped});
  const sc::EdgeTrial c = trial(2, "01", {Outcome::traversed});
  const sc::EdgeTrial d = trial(3, "00", {Outcome::stuck, Outcome::fell_off});
  EXPECT_EQ(d.outcome(), Outcome::fell_off);  // the worse of the two
  const std::vector<const sc::EdgeTrial*> trials = {&a, &b, &c, &d};
  const sc::CellCounts first = sc::countCell(trials, 0, true);
  EXPECT_EQ(first.accepted, 2);
  EXPECT_EQ(first.failures, 1);
  EXPECT_EQ(first.rejected_traversable, 1);  // edge 2
  EXPECT_EQ(first.failures_by_outcome,
            (std::map<std::string, long>{
                {"tipped", 1}, {"fell_off", 0}, {"stuck", 0}, {"physics_error", 0}}));
  const sc::CellCounts second = sc::countCell(trials, 1, false);
  EXPECT_EQ(second.accepted, 2);
  EXPECT_EQ(second.failures, 0);
  EXPECT_EQ(second.rejected_traversable, 0);
  EXPECT_EQ(sc::ratio(1, 0), nullptr);
  EXPECT_EQ(sc::rateJson(0, 10, 0.95)["rate"], 0.0);
}

TEST(ValidateCli, BadScriptIsOneLineAndExitTwo) {
  const fs::path f = writeScript("bad.lua", "return {\n  terrains = {},\n}\n");
  const fs::path out = fs::path(testing::TempDir()) / "validate_bad_out";
  fs::remove_all(out);
  const auto r = runHapsim("validate '" + f.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.lua:2: validate.terrains"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ValidateCli, TooHighSlopeMaxAcceptsEdgesTheVehicleCannotDrive) {
  const fs::path f = writeScript("tiny.lua", hapsim::test::tinyValidateScript());
  const fs::path out = fs::path(testing::TempDir()) / "validate_tiny_a";
  fs::remove_all(out);
  const auto r = runHapsim("validate '" + f.string() + "' --out '" + out.string() + "' --jobs 2");
  ASSERT_LE(r.exit_code, 1) << r.err << r.out;
  const json j = json::parse(slurp(out / "validation.json"));
  const json& v = j["vehicles"][0];
  EXPECT_EQ(j["edges"], 10);
  // both strata are filled: flat edges and plate edges
  EXPECT_GT(j["terrains"][0]["edges"].get<int>(), 0);
  EXPECT_GT(j["terrains"][1]["edges"].get<int>(), 0);
  // α = 15°: the plate's 50° edges are rejected; what is accepted is driven without a failure
  const json& low = cell(v, 15, 100)["sensed"];
  EXPECT_GT(low["accepted"].get<int>(), 0);
  EXPECT_EQ(low["failures"].get<int>(), 0);
  // α = 60° accepts the plate too, and those edges fail physically: false accepts, on the sensed
  // map and on the true terrain alike
  const json& high = cell(v, 60, 100);
  EXPECT_GT(high["sensed"]["failures"].get<int>(), 0);
  EXPECT_GT(high["sensed"]["false_accept"]["rate"].get<double>(), 0.0);
  EXPECT_GT(high["true"]["failures"].get<int>(), 0);
  EXPECT_GT(high["sensed"]["false_accept"]["ci"][0].get<double>(), 0.0);
  // so the recommendation stays at 15°, and says how many edges back it
  const json& rec = j["recommended"];
  ASSERT_TRUE(rec["found"].get<bool>()) << rec.dump();
  EXPECT_NEAR(rec["slope_max_deg"].get<double>(), 15, 1e-9);
  EXPECT_EQ(rec["failures"], 0);
  EXPECT_EQ(rec["accepted_edges"], low["accepted"]);
  EXPECT_TRUE(rec["below_limits"].get<bool>());
  EXPECT_GT(j["rigs"]["tip_deg"].get<double>(), 40.0);
  EXPECT_TRUE(fs::exists(out / "edges.csv"));
  EXPECT_TRUE(fs::exists(out / "validation.html"));
}

TEST(ValidateCli, SameSeedSameFilesWhateverTheSplitAndAfterAResume) {
  // the rigs are the same program whatever the split; off here to keep the test short
  const std::string script = hapsim::test::tinyValidateScript(false);
  const fs::path f = writeScript("tiny_norigs.lua", script);
  const fs::path a = fs::path(testing::TempDir()) / "validate_tiny_b1";
  const fs::path b = fs::path(testing::TempDir()) / "validate_tiny_b2";
  fs::remove_all(a);
  fs::remove_all(b);
  const auto ra = runHapsim("validate '" + f.string() + "' --out '" + a.string() + "' --jobs 1");
  const auto rb = runHapsim("validate '" + f.string() + "' --out '" + b.string() + "' --jobs 2");
  ASSERT_LE(ra.exit_code, 1) << ra.err;
  ASSERT_LE(rb.exit_code, 1) << rb.err;
  const std::string ja = slurp(a / "validation.json");
  EXPECT_FALSE(ja.empty());
  EXPECT_EQ(ja, slurp(b / "validation.json"));
  EXPECT_EQ(slurp(a / "edges.csv"), slurp(b / "edges.csv"));

  // resume: a lost chunk is redone, the rest kept, and the answer is the same
  fs::remove(a / "parts" / "chunk-00000.json");
  const auto rc = runHapsim("validate '" + f.string() + "' --out '" + a.string() + "' --jobs 2");
  ASSERT_LE(rc.exit_code, 1) << rc.err;
  EXPECT_NE(rc.err.find("1 to run"), std::string::npos) << rc.err;
  EXPECT_EQ(ja, slurp(a / "validation.json"));

  // a chunk with an outcome name from another version is an error naming it, exit 2
  const fs::path chunk = a / "parts" / "chunk-00000.json";
  std::string text = slurp(chunk);
  const std::string traversed = "\"outcome\":\"traversed\"";
  const size_t at = text.find(traversed);
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, traversed.size(), "\"outcome\":\"stalled\"");
  std::ofstream(chunk) << text;
  const auto rm = runHapsim("validate '" + f.string() + "' --out '" + a.string() + "' --merge");
  EXPECT_EQ(rm.exit_code, 2) << rm.err;
  EXPECT_NE(rm.err.find("chunk-00000.json: edge 0, vehicle 0, drive 1: outcome 'stalled' is not "
                        "one of traversed, tipped, fell_off, stuck, physics_error"),
            std::string::npos)
      << rm.err;

  // another seed in the same folder is refused, not mixed in
  std::string other = script;
  other.replace(other.find("seed = 7"), 8, "seed = 8");
  const fs::path g = writeScript("tiny_seed8.lua", other);
  const auto rd = runHapsim("validate '" + g.string() + "' --out '" + a.string() + "'");
  EXPECT_EQ(rd.exit_code, 2) << rd.err;
  EXPECT_NE(rd.err.find("another script or seed"), std::string::npos) << rd.err;
}

}  // namespace
