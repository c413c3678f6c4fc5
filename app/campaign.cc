#include "app/campaign.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/progress_bar.h"
#include "engine/core/errors.h"
#include "engine/core/output_file.h"

extern char** environ;

namespace quadsim {
namespace fs = std::filesystem;
namespace {

constexpr int kExitOk = 0;
constexpr int kExitFail = 1;
constexpr int kExitError = 3;
constexpr const char* kPartial = "partial";  // CampaignTable::shard of a partial merge

const char* verdictOf(int exit_code) {
  if (exit_code == kExitOk) return "pass";
  if (exit_code == kExitFail) return "fail";
  return "error";
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first non-empty line of a child's run.log (its reason for not passing).
std::string firstLine(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) return line;
  return "(no message)";
}

// A metric from summary.json as campaign.csv shows it: true/false, 6 significant digits,
// nan for a metric without a value.
std::string metricText(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return formatPlanNumber(v.get<double>());
  return "nan";
}

// Splits one CSV line as CsvRow writes it (fields quoted when they hold , or ").
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(field);
  return out;
}

size_t columnOf(const CampaignTable& t, const std::string& name) {
  const auto it = std::find(t.header.begin(), t.header.end(), name);
  QUADSIM_DEMAND(it != t.header.end());
  return static_cast<size_t>(it - t.header.begin());
}

// Counts verdicts and the cases whose verdict is not the expected one, and sets the exit
// code: an error outranks a deviation.
void tally(const CampaignTable& t, CampaignReport* r) {
  const size_t v = columnOf(t, "verdict");
  const size_t e = columnOf(t, "expected");
  for (const auto& row : t.rows) {
    if (row[v] != row[e]) ++r->unexpected;
    if (row[v] == "pass") {
      ++r->pass;
    } else if (row[v] == "fail") {
      ++r->fail;
    } else {
      ++r->error;
    }
  }
  r->exit_code = r->error > 0 ? kExitError : (r->unexpected > 0 ? kExitFail : kExitOk);
}

void writeOutputs(const CampaignTable& t, const std::vector<size_t>& indices, const fs::path& dir) {
  nlohmann::json cases = nlohmann::json::array();
  for (size_t i : indices) cases.push_back(i);
  const nlohmann::json meta = {
      {"plan", t.plan},
      {"fingerprint", t.fingerprint},
      {"total_cases", t.total_cases},
      {"shard", t.shard.empty() ? nlohmann::json() : nlohmann::json(t.shard)},
      {"columns", t.header},
      {"cases", cases},
  };
  OutputFile csv((dir / "campaign.csv").string());
  csv.write(campaignCsv(t));
  OutputFile md((dir / "campaign.md").string());
  md.write(campaignMarkdown(t));
  OutputFile json((dir / "campaign.json").string());
  json.write(meta.dump(2) + "\n");
  csv.commit();
  md.commit();
  json.commit();  // last: its presence says the others are complete
}

// A running child: which case, and its pid.
struct Child {
  pid_t pid = -1;
  size_t slot = 0;  // into the shard's case list
};

// Starts `binary run SCENARIO --quiet --out DIR --set ...` with stdout and stderr in
// DIR/run.log. Returns the pid, or -1 with *why set.
pid_t spawnCase(const std::string& binary, const std::string& scenario, const fs::path& dir,
                const std::vector<std::string>& overrides, std::string* why) {
  std::vector<std::string> args = {binary, "run", scenario, "--quiet", "--out", dir.string()};
  for (const std::string& o : overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "run.log").string();

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    *why = "cannot start " + binary + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

// The exit code of a waited-for child; a signal counts as 128 + its number, like a shell.
int exitCodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return kExitError;
}

}  // namespace

void parseShard(const std::string& text, unsigned* index, unsigned* count) {
  const size_t slash = text.find('/');
  auto number = [](const std::string& s, unsigned* out) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
      return false;
    *out = static_cast<unsigned>(std::stoul(s));
    return true;
  };
  if (slash == std::string::npos || !number(text.substr(0, slash), index) ||
      !number(text.substr(slash + 1), count) || *count == 0 || *index < 1 || *index > *count)
    throw InputError("--shard", 0, "", "expected K/N with 1 <= K <= N, got \"" + text + "\"");
}

std::vector<CampaignCase> shardCases(const std::vector<CampaignCase>& cases, unsigned index,
                                     unsigned count) {
  std::vector<CampaignCase> out;
  for (const CampaignCase& c : cases)
    if (c.index % count == index - 1) out.push_back(c);
  return out;
}

std::string campaignCsv(const CampaignTable& t) {
  std::string out;
  CsvRow row;
  for (const std::string& h : t.header) row.add(h);
  out.append(row.finish());
  for (const auto& r : t.rows) {
    row.clear();
    for (const std::string& field : r) row.add(field);
    out.append(row.finish());
  }
  return out;
}

std::string campaignMarkdown(const CampaignTable& t) {
  auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out.empty() ? std::string(" ") : out;
  };
  std::string out = "# Campaign ";
  out.append(t.plan).append("\n\n");
  if (!t.shard.empty()) {
    if (t.shard == kPartial) {
      out.append("Partial merge");
    } else {
      out.append("Shard ").append(t.shard);
    }
    out.append(": ")
        .append(std::to_string(t.rows.size())).append(" of the plan's ")
        .append(std::to_string(t.total_cases)).append(" cases.\n\n");
  }
  std::string rule = "|";
  out.append("|");
  for (const std::string& h : t.header) {
    out.append(" ").append(cell(h)).append(" |");
    rule.append(" --- |");
  }
  out.append("\n").append(rule).append("\n");
  const size_t v = columnOf(t, "verdict");
  const size_t e = columnOf(t, "expected");
  for (const auto& r : t.rows) {
    out.append("|");
    for (size_t i = 0; i < r.size(); ++i) {
      // Verdicts other than the expected one stand out.
      const bool loud = i == v && r[i] != r[e];
      out.append(" ").append(loud ? "**" : "").append(cell(r[i])).append(loud ? "**" : "").append(" |");
    }
    out.append("\n");
  }
  CampaignReport counts;
  tally(t, &counts);
  out.append("\n")
      .append(std::to_string(t.rows.size())).append(" cases: ")
      .append(std::to_string(counts.pass)).append(" pass, ")
      .append(std::to_string(counts.fail)).append(" fail, ")
      .append(std::to_string(counts.error)).append(" error; ")
      .append(counts.unexpected == 0 ? "all" : std::to_string(counts.unexpected) + " not")
      .append(" as expected\n");
  return out;
}

namespace {

// Empties (or makes) each case's folder, so a stale summary.json can never be read as this
// run's.
void prepareCaseFolders(const fs::path& out_dir, const std::vector<CampaignCase>& cases) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + out_dir.string() + ": " + ec.message());
  for (const CampaignCase& c : cases) {
    const fs::path dir = out_dir / c.id;
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    if (ec) throw RuntimeFailure("cannot create " + dir.string() + ": " + ec.message());
  }
}

// What the children of a shard gave, by slot in the shard's case list.
struct ChildResults {
  std::vector<int> exit_codes;
  std::vector<std::string> spawn_errors;  // empty unless the child could not start
};

// Keeps up to `jobs` children going; results land by slot whatever finishes first. The
// progress bar counts as not passing every case whose verdict is not its expected one.
ChildResults runChildren(const CampaignPlan& plan, const std::vector<CampaignCase>& cases,
                         const CampaignOptions& options, const fs::path& out_dir) {
  ChildResults res{std::vector<int>(cases.size(), kExitError), std::vector<std::string>(cases.size())};
  auto unexpected = [&](size_t slot) { return verdictOf(res.exit_codes[slot]) != cases[slot].expected; };
  std::map<pid_t, size_t> running;
  size_t next = 0, done = 0, not_passing = 0;
  ProgressBar bar(plan.name, cases.size(), options.progress);
  bar.update(0, 0, 0);
  while (next < cases.size() || !running.empty()) {
    while (next < cases.size() && running.size() < options.jobs) {
      const CampaignCase& c = cases[next];
      const pid_t pid = spawnCase(options.binary, plan.scenario_paths[c.scenario], out_dir / c.id,
                                  c.overrides, &res.spawn_errors[next]);
      if (pid < 0) {
        ++done;
        ++not_passing;
      } else {
        running[pid] = next;
      }
      ++next;
    }
    bar.update(done, not_passing, running.size());
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw RuntimeFailure(std::string("waitpid failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    res.exit_codes[it->second] = exitCodeOf(status);
    if (unexpected(it->second)) ++not_passing;
    running.erase(it);
    ++done;
    bar.update(done, not_passing, running.size());
  }
  bar.finish();
  return res;
}

// The header of campaign.csv for a plan.
std::vector<std::string> campaignHeader(const CampaignPlan& plan) {
  std::vector<std::string> header = {"case", "id", "scenario"};
  for (const PlanAxis& a : plan.axes) header.push_back(a.label);
  header.insert(header.end(), {"seed", "exit_code", "expected", "verdict"});
  header.insert(header.end(), plan.metrics.begin(), plan.metrics.end());
  return header;
}

// One case's row of campaign.csv from its folder; a case that deviates from its expected
// verdict adds "<id>: expected E, got V[: first line of its run.log]" to *problems.
std::vector<std::string> caseRow(const CampaignPlan& plan, const CampaignCase& c, uint64_t seed,
                                 const fs::path& dir, int code, std::string why,
                                 std::vector<std::string>* problems) {
  nlohmann::json metrics;
  const std::string summary_text = readText(dir / "summary.json");
  if (!summary_text.empty()) {
    try {
      metrics = nlohmann::json::parse(summary_text).at("metrics");
    } catch (const nlohmann::json::exception& e) {
      metrics = nlohmann::json();
      if (code == kExitOk || code == kExitFail) {
        code = kExitError;
        why = "unreadable summary.json: " + std::string(e.what());
      }
    }
  } else if (code == kExitOk || code == kExitFail) {
    code = kExitError;
    why = "the run wrote no summary.json";
  }
  std::vector<std::string> row = {std::to_string(c.index), c.id, plan.scenarios[c.scenario]};
  for (size_t a = 0; a < plan.axes.size(); ++a) row.push_back(plan.axes[a].values[c.value_index[a]]);
  row.insert(row.end(), {std::to_string(seed), std::to_string(code), c.expected, verdictOf(code)});
  for (const std::string& m : plan.metrics)
    row.push_back(metrics.is_object() && metrics.contains(m) ? metricText(metrics[m]) : "");
  if (verdictOf(code) != c.expected) {
    std::string problem = c.id;
    problem.append(": expected ").append(c.expected).append(", got ").append(verdictOf(code));
    if (code != kExitOk) {
      if (why.empty()) why = firstLine(readText(dir / "run.log"));
      problem.append(": ").append(why);
    }
    problems->push_back(problem);
  }
  return row;
}

}  // namespace

CampaignReport runCampaign(const CampaignPlan& plan, const CampaignOptions& options) {
  QUADSIM_DEMAND(options.jobs >= 1);
  QUADSIM_DEMAND(options.shard_count >= 1 && options.shard_index >= 1 &&
                 options.shard_index <= options.shard_count);
  // Everything is checked before the first child starts.
  const std::vector<CampaignCase> all = enumerateCases(plan);
  const std::vector<uint64_t> seeds = validateCases(plan, all);
  const std::vector<CampaignCase> cases = shardCases(all, options.shard_index, options.shard_count);
  const fs::path out_dir(options.out_dir);
  prepareCaseFolders(out_dir, cases);

  const auto wall_start = std::chrono::steady_clock::now();
  const ChildResults results = runChildren(plan, cases, options, out_dir);

  // Collect: one row per case, in case order.
  CampaignTable table;
  table.plan = plan.name;
  table.fingerprint = planFingerprint(plan, all);
  table.total_cases = all.size();
  if (options.shard_count > 1)
    table.shard = std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
  table.header = campaignHeader(plan);
  CampaignReport report;
  std::vector<size_t> indices;
  for (size_t i = 0; i < cases.size(); ++i) {
    const CampaignCase& c = cases[i];
    table.rows.push_back(caseRow(plan, c, seeds[c.index], out_dir / c.id, results.exit_codes[i],
                                 results.spawn_errors[i], &report.problems));
    indices.push_back(c.index);
  }
  writeOutputs(table, indices, out_dir);
  tally(table, &report);
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

namespace {

// The identity and columns of one campaign output (its campaign.json), without rows.
CampaignTable readCampaignMeta(const std::string& json_path) {
  const std::string json_text = readText(json_path);
  if (json_text.empty())
    throw InputError(json_path, 0, "", "cannot open file (not the output folder of quadsim campaign?)");
  CampaignTable t;
  try {
    const nlohmann::json meta = nlohmann::json::parse(json_text);
    t.plan = meta.at("plan").get<std::string>();
    t.fingerprint = meta.at("fingerprint").get<std::string>();
    t.total_cases = meta.at("total_cases").get<size_t>();
    t.header = meta.at("columns").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(json_path, 0, "", std::string("not a campaign.json: ") + e.what());
  }
  for (const char* column : {"id", "expected", "verdict"})
    if (std::find(t.header.begin(), t.header.end(), column) == t.header.end())
      throw InputError(json_path, 0, "columns",
                       std::string("no ") + column + " column (written by an older quadsim? run it again)");
  return t;
}

// The rows of one output's campaign.csv into *rows by case index, checked against the
// merged header; *owner remembers the folder each case came from (a case twice is refused).
void readCampaignRows(const std::string& csv_path, const std::string& json_path, const CampaignTable& merged,
                      const std::string& folder, std::map<size_t, std::string>* owner,
                      std::map<size_t, std::vector<std::string>>* rows) {
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) throw InputError(csv_path, 0, "", "cannot open file");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::vector<std::string> fields = splitCsv(line);
    if (line_no == 1) {
      if (fields != merged.header)
        throw InputError(csv_path, 1, "", "header does not match " + json_path);
      continue;
    }
    if (fields.size() != merged.header.size())
      throw InputError(csv_path, line_no, "", "expected " + std::to_string(merged.header.size()) +
                                                  " fields, got " + std::to_string(fields.size()));
    const std::string& idx = fields[0];
    if (idx.empty() || idx.size() > 9 || idx.find_first_not_of("0123456789") != std::string::npos ||
        std::stoul(idx) >= merged.total_cases)
      throw InputError(csv_path, line_no, "case", "expected a case index below " +
                                                       std::to_string(merged.total_cases) + ", got \"" + idx + "\"");
    const size_t k = std::stoul(idx);
    if (owner->count(k))
      throw InputError(csv_path, line_no, "case",
                       "case " + idx + " (" + fields[1] + ") is also in " + (*owner)[k]);
    (*owner)[k] = folder;
    (*rows)[k] = std::move(fields);
  }
}

}  // namespace

CampaignReport mergeCampaigns(const std::vector<std::string>& dirs, const std::string& out_dir,
                              bool allow_partial) {
  if (dirs.empty()) throw InputError("campaign merge", 0, "", "no folders given");
  CampaignTable merged;
  std::map<size_t, std::string> owner;  // case index -> folder it came from
  std::map<size_t, std::vector<std::string>> rows;
  for (size_t d = 0; d < dirs.size(); ++d) {
    const fs::path dir(dirs[d]);
    const std::string json_path = (dir / "campaign.json").string();
    const CampaignTable t = readCampaignMeta(json_path);
    if (d == 0) {
      merged.plan = t.plan;
      merged.fingerprint = t.fingerprint;
      merged.total_cases = t.total_cases;
      merged.header = t.header;
    } else if (t.plan != merged.plan || t.fingerprint != merged.fingerprint ||
               t.total_cases != merged.total_cases || t.header != merged.header) {
      throw InputError(json_path, 0, "fingerprint",
                       "comes from another plan than " + dirs[0] + " (plan " + t.plan + ", " +
                           t.fingerprint + " vs plan " + merged.plan + ", " + merged.fingerprint + ")");
    }
    readCampaignRows((dir / "campaign.csv").string(), json_path, merged, dirs[d], &owner, &rows);
  }
  if (!allow_partial && rows.size() != merged.total_cases) {
    std::string missing;
    size_t listed = 0;
    for (size_t k = 0; k < merged.total_cases && listed < 10; ++k) {
      if (rows.count(k)) continue;
      missing.append(listed ? ", " : "").append(std::to_string(k));
      ++listed;
    }
    if (merged.total_cases - rows.size() > listed) missing.append(", ...");
    throw InputError("campaign merge", 0, "",
                     std::to_string(merged.total_cases - rows.size()) + " of " +
                         std::to_string(merged.total_cases) + " cases are missing (case " + missing +
                         "); merge every shard, or pass --partial");
  }
  std::vector<size_t> indices;
  for (auto& [k, r] : rows) {
    indices.push_back(k);
    merged.rows.push_back(std::move(r));
  }
  if (rows.size() != merged.total_cases)
    merged.shard = kPartial;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + out_dir + ": " + ec.message());
  writeOutputs(merged, indices, fs::path(out_dir));
  CampaignReport report;
  tally(merged, &report);
  const size_t id = columnOf(merged, "id"), e = columnOf(merged, "expected"), v = columnOf(merged, "verdict");
  for (const auto& r : merged.rows)
    if (r[v] != r[e]) report.problems.push_back(r[id] + ": expected " + r[e] + ", got " + r[v]);
  return report;
}

}  // namespace quadsim
