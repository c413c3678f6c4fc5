// The parts of Slurm campaigns that need no Slurm: shard sizing, the batch script,
// slurm.json, parsing what sbatch, squeue and sacct print, the lost-shard report.
// Running sbatch and squeue and waiting is in campaign_slurm_run.cc.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "app/campaign_slurm.h"
#include "engine/core/errors.h"

namespace quadsim {
namespace fs = std::filesystem;
namespace {

// Single quotes for bash: 'it'\''s'.
std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q.append(c == '\'' ? "'\\''" : std::string(1, c));
  return q.append("'");
}

// The plan name as a job name: characters other than letters, digits, - _ . become _.
std::string jobName(const std::string& name) {
  std::string out = name;
  for (char& ch : out)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') ch = '_';
  return out;
}

}  // namespace

unsigned casesPerTask(double total_sim_s, size_t cases, unsigned cpus, unsigned override_cases) {
  if (override_cases > 0) return override_cases;
  if (cases == 0 || !(total_sim_s > 0)) return 1;
  const double mean_case_s = total_sim_s / static_cast<double>(cases);
  const double per_task = kSlurmTaskTarget_s * kSlurmAssumedRealTimeFactor * std::max(1u, cpus) / mean_case_s;
  if (per_task >= 1e9) return 1000000000u;
  return std::max(1u, static_cast<unsigned>(std::floor(per_task)));
}

unsigned slurmShardCount(size_t cases, unsigned cases_per_task) {
  QUADSIM_DEMAND(cases_per_task >= 1);
  const size_t shards = (cases + cases_per_task - 1) / cases_per_task;
  return static_cast<unsigned>(std::clamp<size_t>(shards, 1, kSlurmMaxArrayTasks));
}

std::string slurmBatchScript(const SlurmCampaign& c, const SlurmOptions& o) {
  const std::string out = c.out_dir;
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by quadsim campaign --slurm: array task K runs shard K/" << c.shards << " of plan "
    << jobName(c.plan_name) << "\n# (" << c.total_cases << " cases, at most " << c.cases_per_task
    << " per task) into shards/K/; quadsim campaign status|collect " << shellQuote(out) << " follow it.\n"
    << "#SBATCH --job-name=quadsim-" << jobName(c.plan_name) << "\n"
    << "#SBATCH --array=1-" << c.shards;
  if (c.array_max > 0) s << "%" << c.array_max;
  s << "\n#SBATCH --cpus-per-task=" << c.cpus_per_task << "\n"
    << "#SBATCH --output=" << out << "/logs/slurm-%A_%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  for (const std::string& extra : o.sbatch_options) s << "#SBATCH " << extra << "\n";
  s << "set -u\n"
    << "shard=\"$SLURM_ARRAY_TASK_ID\"\n"
    << "out=" << shellQuote(out) << "/shards/\"$shard\"\n"
    << "mkdir -p \"$out\" && rm -f \"$out/campaign.json\"\n"
    << shellQuote(c.binary) << " campaign " << shellQuote(c.plan_file) << " --shard \"$shard/" << c.shards
    << "\" --out \"$out\" --jobs " << c.cpus_per_task << " --quiet\n"
    << "rc=$?\n"
    << "# 0 all as expected, 1 a case deviates, 3 a case errored: the shard's results are\n"
    << "# complete once campaign.json exists; quadsim campaign collect judges the verdicts.\n"
    << "[ -f \"$out/campaign.json\" ] && exit 0\n"
    << "exit \"$rc\"\n";
  return s.str();
}

void checkSlurmTime(const std::string& time) {
  static const std::regex kFormat(
      R"(\d{1,7}|\d{1,7}:\d{1,2}|\d{1,7}:\d{1,2}:\d{1,2}|\d{1,4}-\d{1,2}(:\d{1,2}(:\d{1,2})?)?)");
  if (time == "infinite" || time == "UNLIMITED" || std::regex_match(time, kFormat)) return;
  throw InputError("--time", 0, "",
                   "expected Slurm's time format (minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S), got \"" + time +
                       "\"");
}

void checkSlurmPartition(const std::string& partition) {
  static const std::regex kName(R"([A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*)");
  if (partition.size() <= 200 && std::regex_match(partition, kName)) return;
  throw InputError("--partition", 0, "",
                   "expected a partition name (letters, digits, - _ .; several separated by commas), got \"" +
                       partition + "\"");
}

std::optional<std::string> parseSbatchJobId(const std::string& output) {
  // --parsable prints "jobid" or "jobid;cluster" on its last line (warnings may come first).
  std::istringstream in(output);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  static const std::regex kId(R"((\d+)(;[A-Za-z0-9_.-]+)?\s*)");
  std::smatch m;
  if (!std::regex_match(last, m, kId)) return std::nullopt;
  return m[1].str();
}

std::map<unsigned, std::string> parseArrayStates(const std::string& output, bool sacct_ids) {
  // squeue --array -o %K|%T: "3|RUNNING"; sacct -X -P -o JobID,State: "12_3|CANCELLED by 0"
  // (a pending range "12_[4-9]" has no single index and is skipped: squeue --array lists
  // those one per line).
  static const std::regex kSqueue(R"(\s*(\d+)\|([A-Z_]+).*)");
  static const std::regex kSacct(R"(\s*\d+_(\d+)\|([A-Z_]+).*)");
  std::map<unsigned, std::string> states;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_match(line, m, sacct_ids ? kSacct : kSqueue)) continue;
    if (m[1].length() > 9) continue;
    states[static_cast<unsigned>(std::stoul(m[1].str()))] = m[2].str();
  }
  return states;
}

std::string slurmArrayList(std::vector<unsigned> tasks) {
  std::sort(tasks.begin(), tasks.end());
  tasks.erase(std::unique(tasks.begin(), tasks.end()), tasks.end());
  std::string out;
  for (size_t i = 0; i < tasks.size();) {
    size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    out.append(out.empty() ? "" : ",").append(std::to_string(tasks[i]));
    if (j > i) out.append("-").append(std::to_string(tasks[j]));
    i = j + 1;
  }
  return out;
}

std::string slurmCampaignJson(const SlurmCampaign& c) {
  nlohmann::json subs = nlohmann::json::array();
  for (const SlurmSubmission& s : c.submissions)
    subs.push_back({{"job_id", s.job_id}, {"tasks", s.tasks}});
  const nlohmann::json j = {
      {"plan", c.plan_name},       {"plan_file", c.plan_file},   {"fingerprint", c.fingerprint},
      {"binary", c.binary},        {"out_dir", c.out_dir},       {"total_cases", c.total_cases},
      {"shards", c.shards},        {"cases_per_task", c.cases_per_task},
      {"cpus_per_task", c.cpus_per_task}, {"array_max", c.array_max}, {"submissions", subs},
  };
  return j.dump(2) + "\n";
}

SlurmCampaign readSlurmCampaign(const std::string& dir) {
  const std::string path = (fs::path(dir) / "slurm.json").string();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path, 0, "", "cannot open file (not the output folder of quadsim campaign --slurm?)");
  std::stringstream text;
  text << in.rdbuf();
  SlurmCampaign c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    c.plan_name = j.at("plan").get<std::string>();
    c.plan_file = j.at("plan_file").get<std::string>();
    c.fingerprint = j.at("fingerprint").get<std::string>();
    c.binary = j.at("binary").get<std::string>();
    c.out_dir = j.at("out_dir").get<std::string>();
    c.total_cases = j.at("total_cases").get<size_t>();
    c.shards = j.at("shards").get<unsigned>();
    c.cases_per_task = j.at("cases_per_task").get<unsigned>();
    c.cpus_per_task = j.at("cpus_per_task").get<unsigned>();
    c.array_max = j.at("array_max").get<unsigned>();
    for (const auto& s : j.at("submissions"))
      c.submissions.push_back({s.at("job_id").get<std::string>(), s.at("tasks").get<std::vector<unsigned>>()});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("not a slurm.json of quadsim campaign: ") + e.what());
  }
  if (c.shards < 1 || c.shards > kSlurmMaxArrayTasks || c.submissions.empty())
    throw InputError(path, 0, "shards", "expected 1.." + std::to_string(kSlurmMaxArrayTasks) +
                                            " shards and a submission");
  return c;
}

std::vector<unsigned> lostShards(const std::vector<ShardState>& states) {
  std::vector<unsigned> lost;
  for (size_t i = 0; i < states.size(); ++i)
    if (states[i].kind == ShardState::Kind::kLost) lost.push_back(static_cast<unsigned>(i + 1));
  return lost;
}

std::vector<std::string> lostShardReport(const SlurmCampaign& c, const std::vector<CampaignCase>& cases,
                                         const std::vector<ShardState>& states) {
  std::vector<std::string> lines;
  for (unsigned k : lostShards(states)) {
    const ShardState& s = states[k - 1];
    std::string line = "shard " + std::to_string(k) + "/" + std::to_string(c.shards) + " (job " + s.job + ", " +
                       (s.state.empty() ? "ended" : s.state) + " without results): no result for ";
    const std::vector<CampaignCase> mine = shardCases(cases, k, c.shards);
    for (size_t i = 0; i < mine.size(); ++i) line.append(i ? ", " : "").append(mine[i].id);
    lines.push_back(line);
  }
  return lines;
}

}  // namespace quadsim
