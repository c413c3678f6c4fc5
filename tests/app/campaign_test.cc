// Campaigns (scenarios/campaign_plan.h, scenarios/campaign.h): plan parsing and its error
// messages, case enumeration and ids, range expansion, and `quadsim campaign` end to end
// with the real binary (QUADSIM_BINARY): determinism across --jobs, shards + merge equal to
// the unsharded run, exit codes, per-case folders.
#include <gtest/gtest.h>

#include "tests/test_support.h"
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/campaign.h"
#include "app/campaign_plan.h"
#include "app/scenario/scenario.h"
#include "engine/core/errors.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::readFile;
using test::TempDir;
using test::writeFile;
using test::quadsim;
using test::Result;
using test::shellQuote;
using test::contains;

// An open-loop iris hop of 2 s: the motors go to 0.8 at timeline[0].at_s. The later the
// start, the lower the hop, so `max_altitude_m above 1.0` passes for early starts only.
constexpr const char* kBaseScenario = R"(name: campaign_hop
vehicle: iris
duration_s: 2
seed: 3
controller: {type: open_loop}
timeline:
  - {at_s: 0.2, motors: [0.8, 0.8, 0.8, 0.8]}
expect:
  - {metric: max_altitude_m, above: 1.0}
)";

// 5 starts x 2 throttles x 2 seeds = 20 cases.
constexpr const char* kPlan = R"(name: hop_sweep
scenarios: [base.yaml]
matrix:
  - {key: "timeline[0].at_s", range: {from: 0.2, to: 1.8, step: 0.4}, label: start}
  - {key: "timeline[0].motors", values: [[0.8, 0.8, 0.8, 0.8], [0.9, 0.9, 0.9, 0.9]], label: throttle}
seeds: [1, 2]
metrics: [crashed, max_altitude_m, final_altitude_m]
)";

// A temp folder with base.yaml and plan.yaml (the plan text given).
struct PlanDir {
  TempDir dir;
  std::string plan;
  explicit PlanDir(const std::string& plan_text) : plan(dir.str("plan.yaml")) {
    writeFile(dir.str("base.yaml"), kBaseScenario);
    writeFile(plan, plan_text);
  }
};

// The InputError message of parsing `plan_text` as plan.yaml next to base.yaml.
std::string planError(const PlanDir& d) {
  return test::inputError([&] {
    const CampaignPlan plan = loadCampaignPlan(d.plan);
    validateCases(plan, enumerateCases(plan));
  });
}

// The metric names as the unknown-metric message lists them.
std::string knownList() {
  std::string out;
  for (const std::string& m : knownMetrics()) out.append(out.empty() ? "" : ", ").append(m);
  return out;
}

// --- plan parsing -----------------------------------------------------------------------

TEST(CampaignPlanTest, ParsesTheDesignExample) {
  PlanDir d(kPlan);
  const CampaignPlan plan = loadCampaignPlan(d.plan);
  EXPECT_EQ(plan.name, "hop_sweep");
  ASSERT_EQ(plan.scenarios.size(), 1u);
  EXPECT_EQ(plan.scenarios[0], "base.yaml");
  EXPECT_EQ(plan.scenario_paths[0], d.dir.str("base.yaml"));
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_EQ(plan.axes[0].label, "start");
  EXPECT_EQ(plan.axes[0].values, (std::vector<std::string>{"0.2", "0.6", "1", "1.4", "1.8"}));
  EXPECT_EQ(plan.axes[1].values,
            (std::vector<std::string>{"[0.8, 0.8, 0.8, 0.8]", "[0.9, 0.9, 0.9, 0.9]"}));
  EXPECT_EQ(plan.seeds, (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(plan.metrics,
            (std::vector<std::string>{"crashed", "max_altitude_m", "final_altitude_m"}));
}

TEST(CampaignPlanTest, RangeIsInclusiveAndPrintedWithSixDigits) {
  // GIVEN 1.0 -> 0.0 by -0.1, where from + i*step is not exactly a tenth
  PlanDir d(R"(scenarios: [base.yaml]
matrix:
  - {key: "timeline[0].motors[0]", range: {from: 1.0, to: 0.0, step: -0.1}}
)");
  const CampaignPlan plan = loadCampaignPlan(d.plan);
  // THEN 11 values, shown and passed on as a person writes them
  ASSERT_EQ(plan.axes.size(), 1u);
  EXPECT_EQ(plan.axes[0].values, (std::vector<std::string>{"1", "0.9", "0.8", "0.7", "0.6", "0.5",
                                                           "0.4", "0.3", "0.2", "0.1", "0"}));
  EXPECT_EQ(plan.axes[0].label, "motors");  // the key's last name
  EXPECT_EQ(plan.name, "plan");             // the file's stem
  EXPECT_EQ(formatPlanNumber(0.1 + 0.2), "0.3");
  EXPECT_EQ(formatPlanNumber(-0.0), "0");
  EXPECT_EQ(formatPlanNumber(1234567), "1.23457e+06");
}

TEST(CampaignPlanTest, CasesAreNumberedScenarioThenAxesThenSeed) {
  PlanDir d(kPlan);
  const CampaignPlan plan = loadCampaignPlan(d.plan);
  const std::vector<CampaignCase> cases = enumerateCases(plan);
  ASSERT_EQ(cases.size(), 20u);
  for (size_t k = 0; k < cases.size(); ++k) EXPECT_EQ(cases[k].index, k);
  EXPECT_EQ(cases[0].id, "0000_start-0.2_throttle-0.8_0.8_0.8_0.8_seed-1");
  EXPECT_EQ(cases[1].id, "0001_start-0.2_throttle-0.8_0.8_0.8_0.8_seed-2");
  EXPECT_EQ(cases[2].id, "0002_start-0.2_throttle-0.9_0.9_0.9_0.9_seed-1");
  EXPECT_EQ(cases[7].id, "0007_start-0.6_throttle-0.9_0.9_0.9_0.9_seed-2");
  EXPECT_EQ(cases[19].id, "0019_start-1.8_throttle-0.9_0.9_0.9_0.9_seed-2");
  EXPECT_EQ(cases[7].overrides,
            (std::vector<std::string>{"timeline[0].at_s=0.6", "timeline[0].motors=[0.9, 0.9, 0.9, 0.9]",
                                      "seed=2"}));
  EXPECT_EQ(validateCases(plan, cases)[7], 2u);

  // Shards: index % N == K-1.
  const std::vector<CampaignCase> second = shardCases(cases, 2, 3);
  ASSERT_EQ(second.size(), 7u);
  EXPECT_EQ(second[0].index, 1u);
  EXPECT_EQ(second[1].index, 4u);
  EXPECT_EQ(second[6].index, 19u);
}

TEST(CampaignPlanTest, SeveralScenariosNameTheirStemAndSeedsDefaultToTheScenarios) {
  PlanDir d(R"(name: two
scenarios: [base.yaml, other.yaml]
matrix:
  - {key: duration_s, values: [1, 2], label: dur}
)");
  std::string other = kBaseScenario;
  other.replace(other.find("seed: 3"), 7, "seed: 9");
  writeFile(d.dir.str("other.yaml"), other);
  const CampaignPlan plan = loadCampaignPlan(d.plan);
  const std::vector<CampaignCase> cases = enumerateCases(plan);
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].id, "0000_base_dur-1");
  EXPECT_EQ(cases[3].id, "0003_other_dur-2");
  EXPECT_EQ(cases[3].scenario, 1u);
  EXPECT_EQ(validateCases(plan, cases), (std::vector<uint64_t>{3, 3, 9, 9}));
  // The fingerprint follows the case list.
  const std::string fp = planFingerprint(plan, cases);
  EXPECT_EQ(fp.size(), 16u);
  CampaignPlan changed = plan;
  changed.axes[0].overrides[1] = "3";
  EXPECT_NE(planFingerprint(changed, enumerateCases(changed)), fp);
}

TEST(CampaignPlanTest, ExpectVerdictRulesGiveEachCaseItsExpectedVerdict) {
  // GIVEN late starts expected to fail, and one late start at 0.9 throttle expected to pass
  // (the first rule that matches wins)
  PlanDir d(std::string(kPlan) + R"(expect_verdict:
  - {when: {start: {equals: 1.4}, throttle: {equals: [0.9, 0.9, 0.9, 0.9]}}, verdict: pass}
  - {when: {start: {above: 1.2}}, verdict: fail}
)");
  const CampaignPlan plan = loadCampaignPlan(d.plan);
  ASSERT_EQ(plan.verdict_rules.size(), 2u);
  EXPECT_EQ(plan.verdict_rules[1].plan_key, "expect_verdict[1]");
  EXPECT_EQ(plan.verdict_rules[1].line, 10);
  const std::vector<CampaignCase> cases = enumerateCases(plan);
  std::string expected;
  for (const CampaignCase& c : cases) expected += c.expected == "pass" ? 'p' : 'f';
  // start 0.2, 0.6, 1 pass; 1.4 fails at 0.8 throttle only; 1.8 fails.
  EXPECT_EQ(expected, "pppppppppppp" "ffpp" "ffff");
  // Without rules every case is expected to pass, and the expectations are in the fingerprint.
  PlanDir plain(kPlan);
  const CampaignPlan plain_plan = loadCampaignPlan(plain.plan);
  const std::vector<CampaignCase> plain_cases = enumerateCases(plain_plan);
  for (const CampaignCase& c : plain_cases) EXPECT_EQ(c.expected, "pass") << c.id;
  EXPECT_NE(planFingerprint(plan, cases), planFingerprint(plain_plan, plain_cases));
}

TEST(CampaignPlanTest, BadVerdictRulesNameFileLineAndKey) {
  const std::string head = std::string(kPlan) + "expect_verdict:\n";  // rules start at line 9
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  - {when: {strat: {below: 1}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.strat: not a matrix label (labels: start, throttle)"},
      {"  - {when: {start: {below: 1}}, verdict: crash}\n",
       ":9: expect_verdict[0].verdict: expected pass or fail, got \"crash\""},
      {"  - {when: {start: {below: 1}}}\n", ":9: expect_verdict[0].verdict: missing (required)"},
      {"  - {when: {start: {below: 1}}, verdict: fail, why: x}\n",
       ":9: expect_verdict[0].why: unknown key (allowed: when, verdict)"},
      {"  - {when: {}, verdict: fail}\n",
       ":9: expect_verdict[0].when: expected matrix labels with a condition each, e.g. "
       "{effectiveness: {below: 0.5}}"},
      {"  - {when: {start: {under: 1}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start.under: unknown key (allowed: below, above, equals)"},
      {"  - {when: {start: {}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start: needs below, above or equals"},
      {"  - {when: {start: {below: low}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start.below: expected a number, got \"low\""},
      {"  - {when: {start: {below: 1, equals: 0.2}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start.equals: cannot be combined with below or above"},
      {"  - {when: {throttle: {below: 1}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.throttle: throttle takes \"[0.8, 0.8, 0.8, 0.8]\", not a number: "
       "below and above compare numbers"},
      // A boundary no value of the axis meets is a mistyped one.
      {"  - {when: {start: {below: 0.2}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start: no value of start is below 0.2 (its 5 values go 0.2 ... 1.8)"},
      {"  - {when: {start: {above: 1, below: 1.2}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start: no value of start is above 1 and below 1.2 (its 5 values "
       "go 0.2 ... 1.8)"},
      {"  - {when: {start: {equals: 0.3}}, verdict: fail}\n",
       ":9: expect_verdict[0].when.start: no value of start is equal to 0.3 (its 5 values go 0.2 ... 1.8)"},
      {"  []\n", ":9: expect_verdict: needs at least one rule (or leave expect_verdict out)"},
  };
  for (const auto& [rule, message] : cases) {
    PlanDir d(head + rule);
    EXPECT_EQ(planError(d), d.plan + message) << rule;
  }
  PlanDir no_matrix("scenarios: [base.yaml]\nexpect_verdict:\n  - {when: {start: {below: 1}}, verdict: fail}\n");
  EXPECT_EQ(planError(no_matrix),
            no_matrix.plan + ":3: expect_verdict[0].when.start: not a matrix label (the plan has no matrix)");
  PlanDir fixed("scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, values: [1], label: expected}\n");
  EXPECT_EQ(planError(fixed),
            fixed.plan + ":3: matrix[0].label: label \"expected\" is a fixed column of campaign.csv");
}

TEST(CampaignPlanTest, BadPlansNameFileLineAndKey) {
  struct Case {
    std::string text;
    std::string message;  // after "<dir>/plan.yaml"
  };
  const std::vector<Case> cases = {
      {"name: x\n", ":1: scenarios: missing (required)"},
      {"scenarios: [base.yaml]\nmatrx: []\n",
       ":2: matrx: unknown key (allowed: name, description, scenarios, matrix, seeds, metrics, "
       "expect_verdict)"},
      {"scenarios: []\n", ":1: scenarios: needs at least one scenario file"},
      {"scenarios: [nope.yaml]\n", ":1: scenarios[0]: no such file: DIR/nope.yaml"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s}\n",
       ":3: matrix[0]: needs exactly one of values or range"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, values: []}\n",
       ":3: matrix[0].values: needs at least one value"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, values: [1, 1]}\n",
       ":3: matrix[0].values[1]: value 1 is listed twice"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, range: {from: 0, to: 1, step: -0.5}}\n",
       ":3: matrix[0].range.step: goes away from `to` (from 0 to 1 needs a step of the other sign)"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, range: {from: 0, to: 1, step: 0}}\n",
       ":3: matrix[0].range.step: must not be 0"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, values: [1], label: seed}\n",
       ":3: matrix[0].label: label \"seed\" is a fixed column of campaign.csv"},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, values: [1], label: \"a b\"}\n",
       ":3: matrix[0].label: expected letters, digits and _, got \"a b\""},
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, values: [1]}\n"
       "  - {key: duration_s, values: [2], label: d2}\n",
       ":4: matrix[1].key: key duration_s is already swept by matrix[0]"},
      {"scenarios: [base.yaml]\nseeds: [1, -2]\n", ":2: seeds[1]: must not be negative, got -2"},
      // The name is the default output folder runs/<name>.
      {"name: sweeps/today\nscenarios: [base.yaml]\n",
       ":1: name: \"sweeps/today\" holds a '/': it must be a single file name (it names the output folder)"},
      // A seed list longer than the cases a plan may have is refused before it is read (the
      // check for seeds listed twice compared each with every other: quadratic).
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: duration_s, range: {from: 1, to: 50000, step: 1}}\n"
       "seeds: [1, 2, 3]\n",
       ":4: seeds: the plan gives more than 100000 cases"},
      {"scenarios: [base.yaml]\nmetrics: [crashed, speed]\n",
       ":2: metrics[1]: unknown metric \"speed\" (known: " + knownList() + ")"},
      {"scenarios: [base.yaml]\nmetrics:\n  - crashed\n  - mean_cmd4\n",
       ":4: metrics[1]: case 0000: iris has no rotor for mean_cmd4 (channels 0..3)"},
      // Case validation: a key path the scenario does not have, named at the key's line.
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: \"timeline[5].at_s\", values: [1], label: t}\n",
       ":3: matrix[0].key: case 0000_t-1: --set: timeline[5].at_s: no element [5]"},
      // A value the scenario rejects, named at the value's line, with the case and the
      // scenario's own message.
      {"scenarios: [base.yaml]\nmatrix:\n  - key: \"timeline[0].at_s\"\n    label: t\n"
       "    values:\n      - 0.5\n      - -1\n",
       ":7: matrix[0].values[1]: case 0001_t--1: DIR/base.yaml: timeline[0].at_s: must not be "
       "negative, got -1"},
      // A key the scenario does not know.
      {"scenarios: [base.yaml]\nmatrix:\n  - {key: \"controller.kind\", values: [x]}\n",
       ":3: matrix[0].values[0]: case 0000_kind-x: DIR/base.yaml: controller.kind: unknown key "
       "(allowed: type, estimator, link)"},
  };
  for (const Case& c : cases) {
    PlanDir d(c.text);
    std::string expected = d.plan + c.message;
    const std::string dir = d.dir.str("");
    for (size_t at; (at = expected.find("DIR/")) != std::string::npos;) expected.replace(at, 4, dir);
    EXPECT_EQ(planError(d), expected) << c.text;
  }
}

// --- the shipped sweep -------------------------------------------------------------------

const char* kShippedSweep = "scenarios/campaigns/motor_loss_sweep.yaml";

TEST(ShippedSweepTest, ItsBaseScenarioIsAShippedScenarioThatPassesOnItsOwn) {
  // The base lives in scenarios/ (so it is installed with the plan and `ctest -L scenario`
  // flies it), not in tests/.
  const CampaignPlan plan = loadCampaignPlan(test::sourcePath(kShippedSweep));
  ASSERT_EQ(plan.scenario_paths.size(), 1u);
  const fs::path base = fs::weakly_canonical(plan.scenario_paths[0]);
  EXPECT_EQ(base, fs::weakly_canonical(test::sourcePath("scenarios/hover_motor_loss.yaml")));
  const Result r = quadsim({"check", base.string()});
  EXPECT_EQ(r.out, "ok  " + base.string() + " (scenario)\n");
}

// The shipped sweep in `dir` with its boundary rule rewritten to `boundary` (and its base
// scenario named by its path in the source tree).
std::string movedSweep(const TempDir& dir, const std::string& boundary) {
  std::string text = readFile(test::sourcePath(kShippedSweep));
  const std::string rule = "{effectiveness: {below: 0.5}}", base = "../hover_motor_loss.yaml";
  EXPECT_TRUE(contains(text, rule) && contains(text, base)) << text;
  text.replace(text.find(rule), rule.size(), boundary);
  text.replace(text.find(base), base.size(), test::sourcePath("scenarios/hover_motor_loss.yaml"));
  const std::string plan = dir.str("sweep.yaml");
  writeFile(plan, text);
  return plan;
}

// The shipped sweep flies 44 cases of 20 s: a second or two in the release build, a quarter
// of an hour in the sanitizer build, where flying the same code 44 times finds nothing the
// other campaign tests do not. The release build runs these (and ctest campaign/motor_loss_sweep).
#if defined(__SANITIZE_ADDRESS__)
#define QUADSIM_SKIP_FULL_SWEEP() GTEST_SKIP() << "the full sweep runs in the release build"
#else
#define QUADSIM_SKIP_FULL_SWEEP() (void)0
#endif

TEST(ShippedSweepTest, PassesAsShippedAndQuietlyExpectsEveryCrashBelowHalfEffectiveness) {
  QUADSIM_SKIP_FULL_SWEEP();
  TempDir dir;
  const Result r = quadsim({"campaign", kShippedSweep, "-q", "-j", "2", "--out", dir.str("out")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(contains(readFile(dir.str("out/campaign.md")), "44 cases: 24 pass, 20 fail, 0 error; all as expected\n"));
}

TEST(ShippedSweepTest, FailsNamingTheCasesWhenTheBoundaryMoves) {
  QUADSIM_SKIP_FULL_SWEEP();
  // GIVEN the boundary put a step too high: the 0.5 cases, which hold, are expected to fail
  TempDir dir;
  const Result high = quadsim({"campaign", movedSweep(dir, "{effectiveness: {below: 0.6}}"), "-q", "-j", "2",
                               "--out", dir.str("high")});
  EXPECT_EQ(high.exit_code, 1);
  EXPECT_EQ(high.out, "");
  EXPECT_EQ(high.err,
            "0005_channel-0_effectiveness-0.5: expected fail, got pass\n"
            "0016_channel-1_effectiveness-0.5: expected fail, got pass\n"
            "0027_channel-2_effectiveness-0.5: expected fail, got pass\n"
            "0038_channel-3_effectiveness-0.5: expected fail, got pass\n");
  // GIVEN it a step too low: the 0.4 cases, which crash or drift, are expected to pass
  const Result low = quadsim({"campaign", movedSweep(dir, "{effectiveness: {below: 0.4}}"), "-q", "-j", "2",
                              "--out", dir.str("low")});
  EXPECT_EQ(low.exit_code, 1);
  const std::vector<std::string> lines = test::splitLines(low.err);
  ASSERT_EQ(lines.size(), 4u) << low.err;
  const char* ids[] = {"0006_channel-0", "0017_channel-1", "0028_channel-2", "0039_channel-3"};
  for (size_t i = 0; i < 4; ++i)
    EXPECT_EQ(lines[i].rfind(std::string(ids[i]) + "_effectiveness-0.4: expected pass, got fail: ", 0), 0u) << lines[i];
}

// --- running ----------------------------------------------------------------------------

TEST(CampaignRunTest, SpawnFailureIsAnErrorVerdict) {
  // GIVEN a binary that does not exist: every case errors, and the outputs say so
  PlanDir d("name: nobin\nscenarios: [base.yaml]\nseeds: [1, 2]\nmetrics: [crashed]\n");
  CampaignOptions o;
  o.out_dir = d.dir.str("out");
  o.jobs = 2;
  o.binary = d.dir.str("no_such_binary");
  const CampaignReport r = runCampaign(loadCampaignPlan(d.plan), o);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.error, 2u);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_TRUE(contains(r.problems[0], "0000_seed-1: expected pass, got error: cannot start ")) << r.problems[0];
  EXPECT_EQ(readFile(d.dir.str("out/campaign.csv")),
            "case,id,scenario,seed,exit_code,expected,verdict,crashed\n"
            "0,0000_seed-1,base.yaml,1,3,pass,error,\n"
            "1,0001_seed-2,base.yaml,2,3,pass,error,\n");
  EXPECT_TRUE(contains(readFile(d.dir.str("out/campaign.md")),
                       "2 cases: 0 pass, 0 fail, 2 error; 2 not as expected\n"));
}

TEST(CampaignRunTest, MergeRefusesOutputsWithoutTheExpectedColumn) {
  // GIVEN the outputs of a quadsim from before expect_verdict (no expected column)
  TempDir dir;
  writeFile(dir.str("old/campaign.json"),
            R"({"plan": "p", "fingerprint": "0123456789abcdef", "total_cases": 1, "shard": null,)"
            R"( "columns": ["case", "id", "scenario", "seed", "exit_code", "verdict"], "cases": [0]})");
  writeFile(dir.str("old/campaign.csv"), "case,id,scenario,seed,exit_code,verdict\n0,0000,b.yaml,1,0,pass\n");
  EXPECT_EQ(test::inputError([&] { mergeCampaigns({dir.str("old")}, dir.str("m"), false); }),
            dir.str("old/campaign.json") + ": columns: no expected column (written by an older quadsim? run it again)");
}

TEST(CampaignCliTest, JobsDoNotChangeTheResultsAndShardsMergeToTheWhole) {
  PlanDir d(kPlan);
  const std::string one = d.dir.str("one"), two = d.dir.str("two");
  const Result r1 = quadsim({"campaign", d.plan, "--jobs", "1", "--out", one});
  const Result r2 = quadsim({"campaign", d.plan, "--jobs", "2", "--out", two});
  // Some starts are too late for the hop: the campaign fails (exit 1), not errors.
  EXPECT_EQ(r1.exit_code, 1) << r1.err;
  EXPECT_EQ(r2.exit_code, 1) << r2.err;
  const std::string csv = readFile(one + "/campaign.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv, readFile(two + "/campaign.csv"));
  EXPECT_EQ(readFile(one + "/campaign.md"), readFile(two + "/campaign.md"));

  // The table: header, 20 rows in case order, verdicts that differ.
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "case,id,scenario,start,throttle,seed,exit_code,expected,verdict,crashed,max_altitude_m,"
            "final_altitude_m");
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 20u);
  EXPECT_EQ(rows[7].rfind("7,0007_start-0.6_throttle-0.9_0.9_0.9_0.9_seed-2,base.yaml,0.6,"
                          "\"[0.9, 0.9, 0.9, 0.9]\",2,0,pass,pass,false,",
                          0),
            0u)
      << rows[7];
  EXPECT_TRUE(contains(rows[0], ",0,pass,pass,")) << rows[0];
  EXPECT_TRUE(contains(rows[19], ",1,pass,fail,")) << rows[19];
  const std::string md = readFile(one + "/campaign.md");
  EXPECT_TRUE(contains(md, "# Campaign hop_sweep\n")) << md;
  EXPECT_TRUE(contains(md, "| case | id | scenario | start | throttle |")) << md;
  EXPECT_TRUE(contains(md, "20 cases: ")) << md;
  EXPECT_TRUE(contains(md, " fail, 0 error; 8 not as expected\n")) << md;
  // A case folder per case, with the run's outputs.
  EXPECT_TRUE(fs::exists(one + "/0007_start-0.6_throttle-0.9_0.9_0.9_0.9_seed-2/summary.json"));
  EXPECT_TRUE(fs::exists(one + "/0019_start-1.8_throttle-0.9_0.9_0.9_0.9_seed-2/log.csv"));
  // The failures (no rule expects them) are listed on stderr with their reason.
  EXPECT_TRUE(contains(r1.err, "0019_start-1.8_throttle-0.9_0.9_0.9_0.9_seed-2: expected pass, got fail: "))
      << r1.err;
  EXPECT_TRUE(contains(r1.out, "hop_sweep: 20 cases: ")) << r1.out;

  // Shards 1/2 and 2/2, merged (in either order), equal the unsharded run.
  const std::string s1 = d.dir.str("s1"), s2 = d.dir.str("s2"), merged = d.dir.str("merged");
  EXPECT_EQ(quadsim({"campaign", d.plan, "--shard", "1/2", "--out", s1, "-q"}).exit_code, 1);
  EXPECT_EQ(quadsim({"campaign", d.plan, "--shard", "2/2", "--out", s2, "-q"}).exit_code, 1);
  const std::string shard_csv = readFile(s1 + "/campaign.csv");
  EXPECT_EQ(std::count(shard_csv.begin(), shard_csv.end(), '\n'), 11);  // header + 10 rows
  EXPECT_TRUE(contains(readFile(s2 + "/campaign.md"), "Shard 2/2: 10 of the plan's 20 cases."));
  const Result m = quadsim({"campaign", "merge", s2, s1, "--out", merged});
  EXPECT_EQ(m.exit_code, 1) << m.err;
  EXPECT_EQ(readFile(merged + "/campaign.csv"), csv);
  EXPECT_EQ(readFile(merged + "/campaign.md"), readFile(one + "/campaign.md"));

  // Merge refuses duplicates, missing shards (unless --partial) and other plans.
  const Result dup = quadsim({"campaign", "merge", s1, s1, "--out", d.dir.str("dup")});
  EXPECT_EQ(dup.exit_code, 2);
  EXPECT_TRUE(contains(dup.err, "/campaign.csv:2: case: case 0 (0000_start-0.2_throttle-0.8_0.8_0.8_0.8_seed-1) is also in "))
      << dup.err;
  const Result missing = quadsim({"campaign", "merge", s1, "--out", d.dir.str("missing")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "campaign merge: 10 of 20 cases are missing (case 1, 3, 5, 7, 9, 11, 13, 15, 17, 19); merge every shard, or pass --partial"))
      << missing.err;
  const Result partial = quadsim({"campaign", "merge", s1, "--partial", "--out", d.dir.str("partial")});
  EXPECT_EQ(partial.exit_code, 1) << partial.err;
  EXPECT_TRUE(contains(readFile(d.dir.str("partial/campaign.md")), "Partial merge: 10 of the plan's 20 cases."));

  PlanDir other("name: hop_sweep\nscenarios: [base.yaml]\nmetrics: [crashed, max_altitude_m, final_altitude_m]\n");
  const std::string o = other.dir.str("o");
  EXPECT_EQ(quadsim({"campaign", other.plan, "--out", o, "-q"}).exit_code, 0);
  const Result mixed = quadsim({"campaign", "merge", s1, o, "--out", d.dir.str("mixed")});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_TRUE(contains(mixed.err, "/campaign.json: fingerprint: comes from another plan than ")) << mixed.err;
}

// The hop sweep with the late starts (1.4 and 1.8) expected to fail: where its boundary is.
std::string hopPlanExpecting(const std::string& rule) {
  return std::string(kPlan) + "expect_verdict:\n  - " + rule + "\n";
}

TEST(CampaignCliTest, ExpectedFailuresPassAndQuietPrintsNothing) {
  // GIVEN the hop sweep whose late starts are expected to fail
  PlanDir d(hopPlanExpecting("{when: {start: {above: 1.2}}, verdict: fail}"));
  const std::string out = d.dir.str("out");
  // WHEN it runs quietly THEN it passes and prints nothing: no line for an expected failure
  const Result q = quadsim({"campaign", d.plan, "-q", "-j", "2", "--out", out});
  EXPECT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.out, "");
  EXPECT_EQ(q.err, "");
  // campaign.csv and campaign.md record the expected and the actual verdict of each case.
  const std::vector<std::string> rows = test::splitLines(readFile(out + "/campaign.csv"));
  ASSERT_EQ(rows.size(), 21u);
  EXPECT_TRUE(contains(rows[1], ",0,pass,pass,")) << rows[1];
  EXPECT_TRUE(contains(rows[20], ",1,fail,fail,")) << rows[20];
  const std::string md = readFile(out + "/campaign.md");
  EXPECT_TRUE(contains(md, "| seed | exit_code | expected | verdict |")) << md;
  EXPECT_TRUE(contains(md, "20 cases: 12 pass, 8 fail, 0 error; all as expected\n")) << md;
  EXPECT_FALSE(contains(md, "**")) << md;  // nothing deviates, nothing stands out
  // Not quiet: one result line, still no per-case line.
  const Result loud = quadsim({"campaign", d.plan, "-j", "2", "--out", d.dir.str("loud")});
  EXPECT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_EQ(loud.err, "");
  EXPECT_TRUE(contains(loud.out, "hop_sweep: 20 cases: 12 pass, 8 fail, 0 error; all as expected in ")) << loud.out;

  // Shards carry the expectations: each shard and their merge pass.
  const std::string s1 = d.dir.str("s1"), s2 = d.dir.str("s2"), merged = d.dir.str("merged");
  EXPECT_EQ(quadsim({"campaign", d.plan, "--shard", "1/2", "--out", s1, "-q"}).exit_code, 0);
  EXPECT_EQ(quadsim({"campaign", d.plan, "--shard", "2/2", "--out", s2, "-q"}).exit_code, 0);
  const Result m = quadsim({"campaign", "merge", s1, s2, "--out", merged, "-q"});
  EXPECT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.err, "");
  EXPECT_EQ(readFile(merged + "/campaign.csv"), readFile(out + "/campaign.csv"));
}

TEST(CampaignCliTest, AMovedBoundaryFailsNamingEachDeviatingCase) {
  // GIVEN the boundary one step too low: the 1.4 starts are expected to pass but fail
  PlanDir low(hopPlanExpecting("{when: {start: {above: 1.6}}, verdict: fail}"));
  const Result l = quadsim({"campaign", low.plan, "-q", "-j", "2", "--out", low.dir.str("out")});
  EXPECT_EQ(l.exit_code, 1);
  EXPECT_EQ(l.out, "");
  const std::vector<std::string> l_lines = test::splitLines(l.err);
  ASSERT_EQ(l_lines.size(), 4u) << l.err;
  EXPECT_EQ(l_lines[0].rfind("0012_start-1.4_throttle-0.8_0.8_0.8_0.8_seed-1: expected pass, got fail: ", 0), 0u)
      << l_lines[0];
  EXPECT_TRUE(contains(l_lines[0], "max_altitude_m = ")) << l_lines[0];  // the run's own reason
  EXPECT_EQ(l_lines[3].rfind("0015_start-1.4_throttle-0.9_0.9_0.9_0.9_seed-2: expected pass, got fail: ", 0), 0u)
      << l_lines[3];
  const std::string md = readFile(low.dir.str("out/campaign.md"));
  EXPECT_TRUE(contains(md, "| 1 | pass | **fail** |")) << md;
  EXPECT_TRUE(contains(md, "; 4 not as expected\n")) << md;

  // GIVEN the boundary one step too high: the 1 starts are expected to fail but pass
  PlanDir high(hopPlanExpecting("{when: {start: {above: 0.8}}, verdict: fail}"));
  const Result h = quadsim({"campaign", high.plan, "-q", "-j", "2", "--out", high.dir.str("out")});
  EXPECT_EQ(h.exit_code, 1);
  EXPECT_EQ(h.err,
            "0008_start-1_throttle-0.8_0.8_0.8_0.8_seed-1: expected fail, got pass\n"
            "0009_start-1_throttle-0.8_0.8_0.8_0.8_seed-2: expected fail, got pass\n"
            "0010_start-1_throttle-0.9_0.9_0.9_0.9_seed-1: expected fail, got pass\n"
            "0011_start-1_throttle-0.9_0.9_0.9_0.9_seed-2: expected fail, got pass\n");
  // merge names them too.
  const Result m = quadsim({"campaign", "merge", high.dir.str("out"), "--out", high.dir.str("m"), "-q"});
  EXPECT_EQ(m.exit_code, 1);
  EXPECT_EQ(m.err, h.err);
}

TEST(CampaignCliTest, ExitCodesAndBadInput) {
  // Every case passes: exit 0.
  PlanDir pass("name: early\nscenarios: [base.yaml]\nmatrix:\n"
               "  - {key: \"timeline[0].at_s\", values: [0.1, 0.3], label: start}\n");
  const Result ok = quadsim({"campaign", pass.plan, "--out", pass.dir.str("out"), "-j", "2"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(contains(readFile(pass.dir.str("out/campaign.md")),
                       "2 cases: 2 pass, 0 fail, 0 error; all as expected\n"));
  EXPECT_TRUE(fs::exists(pass.dir.str("out/0000_start-0.1/events.csv")));
  EXPECT_TRUE(fs::exists(pass.dir.str("out/0001_start-0.3/run.log")));

  // A bad value: exit 2 before anything runs, naming plan file, line, key and case.
  PlanDir bad("scenarios: [base.yaml]\nmatrix:\n  - {key: \"timeline[0].motors[1]\", values: [0.5, 1.5], label: m1}\n");
  const Result b = quadsim({"campaign", bad.plan, "--out", bad.dir.str("out")});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_EQ(b.err, bad.plan + ":3: matrix[0].values[1]: case 0001_m1-1.5: " + bad.dir.str("base.yaml") +
                       ": timeline[0].motors[1]: must be within [0, 1], got 1.5\n");
  EXPECT_FALSE(fs::exists(bad.dir.str("out")));

  // Bad options.
  EXPECT_EQ(quadsim({"campaign", pass.plan, "--shard", "3/2"}).exit_code, 2);
  EXPECT_EQ(quadsim({"campaign", pass.plan, "--jobs", "0"}).exit_code, 2);
  EXPECT_EQ(quadsim({"campaign"}).exit_code, 2);
  EXPECT_EQ(quadsim({"campaign", "merge", pass.dir.str("none"), "--out", pass.dir.str("m")}).exit_code, 2);

  // --list prints this shard's cases without running them.
  const Result list = quadsim({"campaign", pass.plan, "--list", "--shard", "2/2"});
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_TRUE(contains(list.out, "0001_start-0.3  quadsim run ")) << list.out;
  EXPECT_FALSE(contains(list.out, "0000_start-0.1")) << list.out;

  // Help for both verbs.
  const Result help = quadsim({"campaign", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(contains(help.out, "usage: quadsim campaign PLAN")) << help.out;
  EXPECT_TRUE(contains(help.out, "--shard")) << help.out;
  EXPECT_TRUE(contains(help.out, "range: {from: 1.0, to: 0.0, step: -0.1}")) << help.out;
  const Result merge_help = quadsim({"campaign", "merge", "--help"});
  EXPECT_EQ(merge_help.exit_code, 0);
  EXPECT_TRUE(contains(merge_help.out, "usage: quadsim campaign merge DIR... --out OUT")) << merge_help.out;
}

}  // namespace
}  // namespace quadsim
