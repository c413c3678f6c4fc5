// Campaign plans (`quadsim campaign PLAN`): a matrix of scenarios x swept values x seeds,
// expanded into a fixed, numbered list of cases. The file format is documented at the top
// of campaign_plan.cc.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/config/config_node.h"

namespace quadsim {

/// One axis of the matrix: a scenario key and the values it takes, in file order.
struct PlanAxis {
  std::string key;    // a --set key path, e.g. "timeline[2].fault.effectiveness"
  std::string label;  // column name in campaign.csv and part of case ids
  std::vector<std::string> values;     // as shown in ids and campaign.csv
  std::vector<std::string> overrides;  // the YAML text given to --set for each value
  std::vector<int> value_lines;        // plan line of each value (the range's for a range)
  std::string plan_key;                // "matrix[1]"
  int key_line = 0;
  bool is_range = false;
};

/// One condition of an expected-verdict rule: the case's value on one matrix axis is below
/// and/or above a number (open bounds), or equals a value.
struct VerdictCondition {
  size_t axis = 0;  // into CampaignPlan::axes
  std::optional<double> below, above;
  std::optional<std::string> equals;  // compared as numbers when both are, else as shown
};

/// `expect_verdict[i]`: the verdict the cases it matches (every condition holds) should get.
struct VerdictRule {
  std::vector<VerdictCondition> when;
  std::string verdict;   // "pass" or "fail"
  std::string plan_key;  // "expect_verdict[0]"
  int line = 0;
};

/// A validated plan (config: immutable once parsed).
struct CampaignPlan {
  std::string file;  // the plan file as given
  std::string name;
  std::vector<std::string> scenarios;       // as written in the plan (shown in campaign.csv)
  std::vector<std::string> scenario_paths;  // resolved against the plan's folder
  std::vector<int> scenario_lines;
  std::vector<PlanAxis> axes;
  std::vector<uint64_t> seeds;  // empty: each scenario's own seed
  int seeds_line = 0;
  std::vector<std::string> metrics;  // summary.json metrics shown as columns
  std::vector<int> metric_lines;
  std::vector<VerdictRule> verdict_rules;  // the first that matches a case gives its verdict
};

/// One run of the campaign.
struct CampaignCase {
  size_t index = 0;
  std::string id;  // "0034_channel-1_effectiveness-0.4_seed-1"
  size_t scenario = 0;              // into CampaignPlan::scenarios
  std::vector<size_t> value_index;  // one per axis
  std::optional<uint64_t> seed;     // set when the plan lists seeds
  std::vector<std::string> overrides;  // `key=value` for loadScenario / quadsim run --set
  std::string expected = "pass";       // the verdict the plan expects: "pass" or "fail"
};

/// Most cases one plan may expand to (a guard against a mistyped range).
constexpr size_t kMaxCampaignCases = 100000;

/// Reads and validates a plan file; throws InputError naming file, line and key.
CampaignPlan loadCampaignPlan(const std::string& path);
CampaignPlan parseCampaignPlan(const ConfigNode& root);

/// The cases in their fixed order: scenario slowest, then the matrix axes in file order,
/// then the seed fastest. Case k has index k.
std::vector<CampaignCase> enumerateCases(const CampaignPlan& plan);

/// Loads every case's scenario with its overrides, before anything runs. Returns the seed
/// each case flies with. Throws InputError at the plan line that caused the problem, naming
/// the case and quoting the scenario's own message.
std::vector<uint64_t> validateCases(const CampaignPlan& plan, const std::vector<CampaignCase>& cases);

/// A range value as shown and passed on: up to 6 significant digits ("0.3", "1", "0").
std::string formatPlanNumber(double v);

/// A fingerprint of the case list (name, ids, scenarios, overrides, expected verdicts, metric
/// columns) that tells whether two campaign outputs come from the same plan: 16 hex digits
/// (FNV-1a 64).
std::string planFingerprint(const CampaignPlan& plan, const std::vector<CampaignCase>& cases);

}  // namespace quadsim
