// Campaign plan files. The format (every key but `scenarios` is optional):
//
//   name: motor_loss_sweep                 # default: the plan file's stem
//   description: "free text"
//   scenarios: [hover_fault_base.yaml]     # paths relative to the plan file's folder
//   matrix:                                # every combination; the first axis varies slowest
//     - {key: "timeline[2].fault.motor", values: [0, 1, 2, 3], label: channel}
//     - {key: "timeline[2].fault.effectiveness", range: {from: 1.0, to: 0.0, step: -0.1},
//        label: effectiveness}
//   seeds: [1, 2]                          # default: each scenario's own seed
//   metrics: [crashed, max_position_error_m, final_altitude_m]   # default: none
//   expect_verdict:                        # default: every case is expected to pass
//     - {when: {effectiveness: {below: 0.5}}, verdict: fail}
//
// - `key` is a `quadsim run --set` key path into the scenario; `values` are YAML values
//   (scalars, or lists/maps written in flow style), `range` is inclusive and computed as
//   from + i*step (printed with up to 6 significant digits, so 0.3 is "0.3" and the end
//   of 1.0 -> 0.0 is "0"). `label` names the campaign.csv column and the case-id part
//   (letters, digits, _; default: the key's last name, e.g. "effectiveness").
// - Cases are numbered in the order scenario, then the matrix axes, then the seed; case k
//   is `<k, zero-padded to 4>[_<scenario stem, when there are several>]_<label>-<value>...
//   [_seed-<n>]`, e.g. 0034_channel-1_effectiveness-0.4_seed-1.
// - `metrics` are names from summary.json's "metrics" (the scenario metrics list).
// - `expect_verdict` rules say which cases should fail (their scenario's expectations do not
//   hold, e.g. a crash): `when` maps matrix labels to a condition on the case's value,
//   `below` and/or `above` a number (open bounds) or `equals` a value; every condition must
//   hold. The first rule that matches a case gives its expected verdict (pass or fail), no
//   rule: pass. A condition that no value of its axis meets is refused (a mistyped
//   boundary). A case whose verdict is the expected one counts as passing.
#include "app/campaign_plan.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "app/scenario/scenario.h"
#include "engine/core/errors.h"
#include "engine/sim/metrics.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

// Columns of campaign.csv that a matrix label must not take.
const std::vector<std::string> kFixedColumns = {"case",      "id",       "scenario", "seed",
                                                "exit_code", "expected", "verdict"};

bool validLabel(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// The last name in a key path: "timeline[2].fault.effectiveness" -> "effectiveness",
// "timeline[1].motors[0]" -> "motors".
std::string defaultLabel(const std::string& key) {
  std::string names;  // the key without its [index] parts
  bool in_index = false;
  for (char c : key) {
    if (c == '[' || c == ']') {
      in_index = c == '[';
    } else if (!in_index) {
      names += c;
    }
  }
  const size_t dot = names.rfind('.');
  std::string out;
  for (char c : names.substr(dot == std::string::npos ? 0 : dot + 1))
    out += validLabel(std::string(1, c)) ? c : '_';
  return out;
}

// A value made safe for a folder name: [A-Za-z0-9.+-] kept, runs of others become one _.
std::string idPart(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '+' || c == '-';
    if (keep) {
      out += c;
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "_" : out;
}

// YAML text of a value in flow style, as --set reads it.
std::string flowYaml(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

void readAxisValues(const ConfigNode& entry, PlanAxis* axis) {
  if (entry.has("values") == entry.has("range")) entry.fail("needs exactly one of values or range");
  if (entry.has("values")) {
    const ConfigNode values = entry.get("values");
    if (values.size() == 0) values.fail("needs at least one value");
    std::set<std::string> seen;
    for (size_t i = 0; i < values.size(); ++i) {
      const ConfigNode v = values[i];
      if (v.isNull()) v.fail("expected a value, got nothing");
      const std::string shown = v.yaml().IsScalar() ? v.yaml().Scalar() : flowYaml(v.yaml());
      if (!seen.insert(shown).second) v.fail("value " + shown + " is listed twice");
      axis->values.push_back(shown);
      axis->overrides.push_back(flowYaml(v.yaml()));
      axis->value_lines.push_back(v.line());
    }
    return;
  }
  const ConfigNode range = entry.get("range");
  range.expectMap({"from", "to", "step"});
  const double from = range.require("from").asDouble();
  const double to = range.require("to").asDouble();
  const ConfigNode step_node = range.require("step");
  const double step = step_node.asDouble();
  if (step == 0) step_node.fail("must not be 0");
  const double span = (to - from) / step;
  if (span < -1e-9)
    step_node.fail("goes away from `to` (from " + formatPlanNumber(from) + " to " +
                   formatPlanNumber(to) + " needs a step of the other sign)");
  if (span > static_cast<double>(kMaxCampaignCases))
    range.fail("gives more than " + std::to_string(kMaxCampaignCases) + " values");
  // Inclusive of `to` within rounding: 1.0 -> 0.0 by -0.1 is 11 values.
  const auto n = static_cast<size_t>(std::floor(std::max(0.0, span) + 1e-9)) + 1;
  const double scale = std::max({std::abs(from), std::abs(to), std::abs(step)});
  axis->is_range = true;
  for (size_t i = 0; i < n; ++i) {
    double v = from + static_cast<double>(i) * step;
    if (std::abs(v) < 1e-12 * scale) v = 0;  // 1.0 - 10 * 0.1 is 0, not 1e-17
    const std::string text = formatPlanNumber(v);
    axis->values.push_back(text);
    axis->overrides.push_back(text);
    axis->value_lines.push_back(range.line());
  }
}

// The plan line and key to blame for a case's scenario error, and whether it was found.
struct Culprit {
  int line = 0;
  std::string key;
};

bool keyWithin(const std::string& key, const std::string& prefix) {
  if (key == prefix) return true;
  if (key.size() <= prefix.size() || key.compare(0, prefix.size(), prefix) != 0) return false;
  const char next = key[prefix.size()];
  return next == '.' || next == '[';
}

Culprit culpritOf(const InputError& e, const CampaignPlan& plan, const CampaignCase& c) {
  for (size_t a = 0; a < plan.axes.size(); ++a) {
    const PlanAxis& axis = plan.axes[a];
    if (!keyWithin(e.key(), axis.key)) continue;
    // A path --set cannot follow is the key's fault; anything else is the value's.
    if (e.file() == "--set") return {axis.key_line, axis.plan_key + ".key"};
    const size_t v = c.value_index[a];
    if (axis.is_range) return {axis.value_lines[v], axis.plan_key + ".range"};
    return {axis.value_lines[v], axis.plan_key + ".values[" + std::to_string(v) + "]"};
  }
  if (c.seed && e.key() == "seed") return {plan.seeds_line, "seeds"};
  return {plan.scenario_lines[c.scenario], "scenarios[" + std::to_string(c.scenario) + "]"};
}

}  // namespace

std::string formatPlanNumber(double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, res.ptr);
}

namespace {

// Scenarios, resolved against the plan's folder.
void readPlanScenarios(const ConfigNode& scenarios, CampaignPlan* plan) {
  const fs::path base = fs::path(scenarios.file()).parent_path();
  if (scenarios.size() == 0) scenarios.fail("needs at least one scenario file");
  std::set<std::string> seen;
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const ConfigNode s = scenarios[i];
    const std::string written = s.asString();
    if (written.empty()) s.fail("expected a scenario file, got \"\"");
    const fs::path p(written);
    const std::string resolved = p.is_absolute() || base.empty() ? p.string() : (base / p).string();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) s.fail("no such file: " + resolved);
    if (!seen.insert(written).second) s.fail("scenario " + written + " is listed twice");
    plan->scenarios.push_back(written);
    plan->scenario_paths.push_back(resolved);
    plan->scenario_lines.push_back(s.line());
  }
}

// Metric columns.
void readPlanMetrics(const ConfigNode& metrics, CampaignPlan* plan) {
  std::set<std::string> seen;
  for (size_t i = 0; i < metrics.size(); ++i) {
    const ConfigNode m = metrics[i];
    const std::string name = m.asString();
    // Per-rotor names (mean_cmd2) are checked against each vehicle in validateCases.
    if (!isKnownMetric(name, std::numeric_limits<size_t>::max())) {
      std::string names;
      for (const auto& k : knownMetrics()) names.append(names.empty() ? "" : ", ").append(k);
      m.fail("unknown metric \"" + name + "\" (known: " + names + ")");
    }
    if (!seen.insert(name).second) m.fail("metric " + name + " is listed twice");
    plan->metrics.push_back(name);
    plan->metric_lines.push_back(m.line());
  }
}

// One matrix axis: its key, its label (not a fixed column, a metric or another axis's) and
// its values. `keys` and `labels` hold the axes' so far.
PlanAxis readPlanAxis(const ConfigNode& entry, const CampaignPlan& plan, std::map<std::string, std::string>* keys,
                      std::map<std::string, std::string>* labels) {
  entry.expectMap({"key", "values", "range", "label"});
  PlanAxis axis;
  axis.plan_key = entry.keyPath();
  const ConfigNode key = entry.require("key");
  axis.key = key.asString();
  axis.key_line = key.line();
  if (axis.key.empty() || axis.key.find_first_of("= ") != std::string::npos)
    key.fail("expected a key path like timeline[2].fault.motor, got \"" + axis.key + "\"");
  if (const auto it = keys->find(axis.key); it != keys->end())
    key.fail("key " + axis.key + " is already swept by " + it->second);
  if (entry.has("label")) {
    const ConfigNode label = entry.get("label");
    axis.label = label.asString();
    if (!validLabel(axis.label)) label.fail("expected letters, digits and _, got \"" + axis.label + "\"");
  } else {
    axis.label = defaultLabel(axis.key);
    if (!validLabel(axis.label)) entry.fail("needs a label (letters, digits and _)");
  }
  const ConfigNode label_at = entry.has("label") ? entry.get("label") : entry;
  auto taken = [&](const std::vector<std::string>& names) {
    return std::find(names.begin(), names.end(), axis.label) != names.end();
  };
  if (taken(kFixedColumns)) label_at.fail("label \"" + axis.label + "\" is a fixed column of campaign.csv");
  if (taken(plan.metrics)) label_at.fail("label \"" + axis.label + "\" is also a metric column");
  if (const auto it = labels->find(axis.label); it != labels->end())
    label_at.fail("label \"" + axis.label + "\" is already used by " + it->second);
  readAxisValues(entry, &axis);
  keys->emplace(axis.key, axis.plan_key);
  labels->emplace(axis.label, axis.plan_key);
  return axis;
}

void readPlanSeeds(const ConfigNode& seeds, CampaignPlan* plan) {
  plan->seeds_line = seeds.line();
  if (seeds.size() == 0) seeds.fail("needs at least one seed (or leave seeds out)");
  std::set<uint64_t> seen;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const ConfigNode s = seeds[i];
    const long long v = s.asInt();
    if (v < 0) s.fail("must not be negative, got " + std::to_string(v));
    const auto seed = static_cast<uint64_t>(v);
    if (!seen.insert(seed).second) s.fail("seed " + std::to_string(v) + " is listed twice");
    plan->seeds.push_back(seed);
  }
}

// A matrix value as a number, when it is one ("0.4", "1", "-2e3"; not "[0.8, 0.8]").
bool planValueNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool conditionHolds(const VerdictCondition& c, const std::string& value) {
  double v = 0;
  const bool numeric = planValueNumber(value, &v);
  if (c.below && !(numeric && v < *c.below)) return false;
  if (c.above && !(numeric && v > *c.above)) return false;
  if (c.equals) {
    double e = 0;
    if (numeric && planValueNumber(*c.equals, &e)) return v == e;
    return value == *c.equals;
  }
  return true;
}

// "below 0.5", "above 0.2 and below 0.5", "equal to 3", as a message says it.
std::string describeCondition(const VerdictCondition& c) {
  if (c.equals) return "equal to " + *c.equals;
  std::string out;
  if (c.above) out.append("above ").append(formatPlanNumber(*c.above));
  if (c.above && c.below) out.append(" and ");
  if (c.below) out.append("below ").append(formatPlanNumber(*c.below));
  return out;
}

// `expect_verdict[i].when.<label>`: a condition on one matrix axis, which some value of that
// axis must meet.
VerdictCondition readVerdictCondition(const ConfigNode& node, const std::string& label,
                                      const CampaignPlan& plan) {
  const auto axis = std::find_if(plan.axes.begin(), plan.axes.end(),
                                 [&](const PlanAxis& a) { return a.label == label; });
  if (axis == plan.axes.end()) {
    std::string labels;
    for (const PlanAxis& a : plan.axes) labels.append(labels.empty() ? "" : ", ").append(a.label);
    node.fail("not a matrix label (" + (labels.empty() ? "the plan has no matrix" : "labels: " + labels) + ")");
  }
  node.expectMap({"below", "above", "equals"});
  if (node.keys().empty()) node.fail("needs below, above or equals");
  VerdictCondition c;
  c.axis = static_cast<size_t>(axis - plan.axes.begin());
  if (node.has("below")) c.below = node.get("below").asDouble();
  if (node.has("above")) c.above = node.get("above").asDouble();
  if (node.has("equals")) {
    const ConfigNode e = node.get("equals");
    if (c.below || c.above) e.fail("cannot be combined with below or above");
    if (e.isNull()) e.fail("expected a value, got nothing");
    c.equals = e.yaml().IsScalar() ? e.yaml().Scalar() : flowYaml(e.yaml());
  }
  double number = 0;
  for (const std::string& v : axis->values) {
    if ((c.below || c.above) && !planValueNumber(v, &number))
      node.fail(label + " takes \"" + v + "\", not a number: below and above compare numbers");
  }
  if (std::none_of(axis->values.begin(), axis->values.end(),
                   [&](const std::string& v) { return conditionHolds(c, v); }))
    node.fail("no value of " + label + " is " + describeCondition(c) + " (its " +
              std::to_string(axis->values.size()) + " values go " + axis->values.front() + " ... " +
              axis->values.back() + ")");
  return c;
}

VerdictRule readVerdictRule(const ConfigNode& entry, const CampaignPlan& plan) {
  entry.expectMap({"when", "verdict"});
  VerdictRule rule;
  rule.plan_key = entry.keyPath();
  rule.line = entry.line();
  const ConfigNode when = entry.require("when");
  if (!when.isMap() || when.keys().empty())
    when.fail("expected matrix labels with a condition each, e.g. {effectiveness: {below: 0.5}}");
  for (const std::string& label : when.keys())
    rule.when.push_back(readVerdictCondition(when.get(label), label, plan));
  const ConfigNode verdict = entry.require("verdict");
  rule.verdict = verdict.asString();
  if (rule.verdict != "pass" && rule.verdict != "fail")
    verdict.fail("expected pass or fail, got \"" + rule.verdict + "\"");
  return rule;
}

void readVerdictRules(const ConfigNode& rules, CampaignPlan* plan) {
  if (rules.size() == 0) rules.fail("needs at least one rule (or leave expect_verdict out)");
  for (size_t i = 0; i < rules.size(); ++i) plan->verdict_rules.push_back(readVerdictRule(rules[i], *plan));
}

// The verdict the plan expects of a case: the first rule that matches it, else pass.
std::string expectedVerdict(const CampaignPlan& plan, const CampaignCase& c) {
  for (const VerdictRule& rule : plan.verdict_rules) {
    const bool matches = std::all_of(rule.when.begin(), rule.when.end(), [&](const VerdictCondition& w) {
      return conditionHolds(w, plan.axes[w.axis].values[c.value_index[w.axis]]);
    });
    if (matches) return rule.verdict;
  }
  return "pass";
}

}  // namespace

CampaignPlan parseCampaignPlan(const ConfigNode& root) {
  root.expectMap({"name", "description", "scenarios", "matrix", "seeds", "metrics", "expect_verdict"});
  CampaignPlan plan;
  plan.file = root.file();
  // The name is the default output folder runs/<name>: it must be one file name.
  plan.name = root.has("name") ? root.get("name").asFileName() : fs::path(root.file()).stem().string();
  root.getString("description", "");
  readPlanScenarios(root.require("scenarios"), &plan);
  if (root.has("metrics")) readPlanMetrics(root.get("metrics"), &plan);

  size_t total = plan.scenarios.size();
  if (root.has("matrix")) {
    const ConfigNode matrix = root.get("matrix");
    std::map<std::string, std::string> keys, labels;  // of the axes so far -> their plan key
    for (size_t i = 0; i < matrix.size(); ++i) {
      plan.axes.push_back(readPlanAxis(matrix[i], plan, &keys, &labels));
      total *= plan.axes.back().values.size();
      if (total > kMaxCampaignCases)
        matrix[i].fail("the matrix gives more than " + std::to_string(kMaxCampaignCases) + " cases");
    }
  }
  if (root.has("seeds")) {
    const ConfigNode seeds = root.get("seeds");
    // Counted before they are read: a list longer than the cases a plan may have is refused.
    if (seeds.size() > kMaxCampaignCases / total)
      seeds.fail("the plan gives more than " + std::to_string(kMaxCampaignCases) + " cases");
    readPlanSeeds(seeds, &plan);
  }
  if (root.has("expect_verdict")) readVerdictRules(root.get("expect_verdict"), &plan);
  return plan;
}

CampaignPlan loadCampaignPlan(const std::string& path) {
  return parseCampaignPlan(ConfigNode::loadFile(path));
}

std::vector<CampaignCase> enumerateCases(const CampaignPlan& plan) {
  // Mixed-radix counting: the seed is the fastest digit, the scenario the slowest.
  std::vector<size_t> radix;
  radix.push_back(plan.scenarios.size());
  for (const PlanAxis& a : plan.axes) radix.push_back(a.values.size());
  radix.push_back(plan.seeds.empty() ? 1 : plan.seeds.size());
  size_t total = 1;
  for (size_t r : radix) total *= r;
  const size_t width = std::max<size_t>(4, std::to_string(total > 0 ? total - 1 : 0).size());

  std::vector<CampaignCase> cases;
  cases.reserve(total);
  std::vector<size_t> digit(radix.size(), 0);
  for (size_t k = 0; k < total; ++k) {
    size_t rest = k;
    for (size_t d = radix.size(); d-- > 0;) {
      digit[d] = rest % radix[d];
      rest /= radix[d];
    }
    CampaignCase c;
    c.index = k;
    c.scenario = digit[0];
    std::string index = std::to_string(k);
    c.id.assign(width - std::min(width, index.size()), '0').append(index);
    if (plan.scenarios.size() > 1)
      c.id.append("_").append(idPart(fs::path(plan.scenarios[c.scenario]).stem().string()));
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      const PlanAxis& axis = plan.axes[a];
      const size_t v = digit[a + 1];
      c.value_index.push_back(v);
      c.id.append("_").append(axis.label).append("-").append(idPart(axis.values[v]));
      c.overrides.push_back(axis.key + "=" + axis.overrides[v]);
    }
    if (!plan.seeds.empty()) {
      c.seed = plan.seeds[digit.back()];
      c.id.append("_seed-").append(std::to_string(*c.seed));
      c.overrides.push_back("seed=" + std::to_string(*c.seed));
    }
    c.expected = expectedVerdict(plan, c);
    cases.push_back(std::move(c));
  }
  return cases;
}

std::vector<uint64_t> validateCases(const CampaignPlan& plan, const std::vector<CampaignCase>& cases) {
  std::vector<uint64_t> seeds;
  seeds.reserve(cases.size());
  for (const CampaignCase& c : cases) {
    size_t rotors = 0;
    std::string vehicle;
    try {
      const ScenarioConfig sc = loadScenario(plan.scenario_paths[c.scenario], c.overrides);
      seeds.push_back(sc.seed);
      rotors = sc.vehicle.rotors.size();
      vehicle = sc.vehicle.name;
    } catch (const InputError& e) {
      const Culprit at = culpritOf(e, plan, c);
      std::string problem = "case ";
      problem.append(c.id).append(": ").append(e.what());
      throw InputError(plan.file, at.line, at.key, problem);
    }
    for (size_t m = 0; m < plan.metrics.size(); ++m) {
      if (isKnownMetric(plan.metrics[m], rotors)) continue;
      std::string problem = "case ";
      problem.append(c.id).append(": ").append(vehicle).append(" has no rotor for ")
          .append(plan.metrics[m]).append(" (channels 0..").append(std::to_string(rotors - 1)).append(")");
      throw InputError(plan.file, plan.metric_lines[m], "metrics[" + std::to_string(m) + "]", problem);
    }
  }
  return seeds;
}

std::string planFingerprint(const CampaignPlan& plan, const std::vector<CampaignCase>& cases) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a 64 offset basis
  auto mix = [&h](const std::string& s) {
    for (unsigned char ch : s) {
      h ^= ch;
      h *= 1099511628211ULL;
    }
    h ^= 0xff;  // field separator
    h *= 1099511628211ULL;
  };
  mix(plan.name);
  for (const PlanAxis& a : plan.axes) mix(a.label);
  for (const std::string& m : plan.metrics) mix(m);
  for (const CampaignCase& c : cases) {
    mix(c.id);
    mix(plan.scenarios[c.scenario]);
    for (const std::string& o : c.overrides) mix(o);
    mix(c.expected);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace quadsim
