// Slurm campaigns against the scheduler: sbatch, squeue and sacct as child processes, the
// wait with its progress line, and the merge once every shard is done. The text and
// parsing parts are in campaign_slurm.cc.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include "app/campaign_slurm.h"
#include "app/interrupt.h"
#include "app/scenario/scenario.h"
#include "engine/core/errors.h"
#include "engine/core/output_file.h"

extern char** environ;

namespace quadsim {
namespace fs = std::filesystem;
namespace {

constexpr int kExitRuntime = 3;

struct CommandResult {
  bool found = true;  // false: the program is not on PATH
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs argv[0] (looked up on PATH) with stdin from /dev/null and collects what it prints.
CommandResult runCommand(const std::vector<std::string>& args) {
  CommandResult r;
  int fds[2];
  if (pipe(fds) != 0) throw RuntimeFailure(std::string("pipe failed: ") + std::strerror(errno));
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    r.found = false;
    r.output = std::strerror(rc);
    return r;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) r.output.append(buf, static_cast<size_t>(n));
    if (n == 0 || (n < 0 && errno != EINTR)) break;
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// A shard's results are complete once its campaign.json exists (opened, not stat'ed: on
// NFS an open revalidates what another node wrote).
bool shardDone(const SlurmCampaign& c, unsigned k) {
  std::ifstream in(fs::path(c.out_dir) / "shards" / std::to_string(k) / "campaign.json");
  return static_cast<bool>(in);
}

// States Slurm keeps a task in until it has run (or may run again).
bool activeState(const std::string& s) {
  static const std::set<std::string> kActive = {
      "PENDING",  "RUNNING",   "CONFIGURING", "COMPLETING",  "REQUEUED",  "REQUEUE_FED", "REQUEUE_HOLD",
      "RESIZING", "SUSPENDED", "SIGNALING",   "STAGE_OUT",   "RESV_DEL_HOLD", "STOPPED"};
  return kActive.count(s) > 0;
}

// What Slurm says of one job's array tasks: squeue (also ended tasks, while the controller
// remembers them), then sacct for those it no longer lists. `reachable` is false when
// squeue failed for another reason than not knowing the job.
struct JobStates {
  std::map<unsigned, std::string> tasks;
  bool reachable = true;
  std::string error;  // what squeue said when it failed
};

JobStates queryJob(const std::string& job_id, const std::vector<unsigned>& wanted) {
  JobStates js;
  const CommandResult q = runCommand({"squeue", "--array", "-t", "all", "-h", "-j", job_id, "-o", "%K|%T"});
  if (!q.found) throw RuntimeFailure("squeue not found: a --slurm campaign needs Slurm's client commands on PATH");
  if (q.exit_code == 0) {
    js.tasks = parseArrayStates(q.output, false);
  } else if (q.output.find("Invalid job id") == std::string::npos) {
    js.reachable = false;
    js.error = trimmed(q.output);
  }
  bool all_known = true;
  for (unsigned k : wanted) all_known = all_known && js.tasks.count(k);
  if (all_known) return js;
  const CommandResult a = runCommand({"sacct", "-X", "-n", "-P", "-j", job_id, "-o", "JobID,State"});
  if (a.found && a.exit_code == 0)
    for (const auto& [k, s] : parseArrayStates(a.output, true)) js.tasks.emplace(k, s);
  return js;
}

// The state of every shard: Slurm is asked first and the folder second, so a task that
// ends between the two looks is seen done, never lost. `unknown` counts shards whose job
// squeue could not answer for (they are neither done nor lost yet); *error is its message.
std::vector<ShardState> shardStates(const SlurmCampaign& c, size_t* unknown, std::string* error = nullptr) {
  std::vector<ShardState> st(c.shards);
  std::vector<size_t> latest(c.shards, 0);  // submission that ran each shard last
  std::map<size_t, std::vector<unsigned>> by_submission;
  for (size_t s = 0; s < c.submissions.size(); ++s)
    for (unsigned k : c.submissions[s].tasks)
      if (k >= 1 && k <= c.shards) latest[k - 1] = s;
  for (unsigned k = 1; k <= c.shards; ++k) by_submission[latest[k - 1]].push_back(k);
  *unknown = 0;
  for (const auto& [s, tasks] : by_submission) {
    const JobStates js = queryJob(c.submissions[s].job_id, tasks);
    if (error && !js.reachable) *error = js.error;
    for (unsigned k : tasks) {
      ShardState& x = st[k - 1];
      x.job = c.submissions[s].job_id + "_" + std::to_string(k);
      if (js.tasks.count(k)) x.state = js.tasks.at(k);
      if (shardDone(c, k)) {
        x.kind = ShardState::Kind::kDone;
      } else if (activeState(x.state) || (x.state.empty() && !js.reachable)) {
        x.kind = ShardState::Kind::kActive;
        if (x.state.empty()) ++*unknown;
      } else {
        x.kind = ShardState::Kind::kLost;
      }
    }
  }
  return st;
}

struct Counts {
  size_t done = 0, running = 0, pending = 0, lost = 0, done_cases = 0;
  bool operator!=(const Counts& o) const {
    return done != o.done || running != o.running || pending != o.pending || lost != o.lost;
  }
};

Counts countStates(const SlurmCampaign& c, const std::vector<ShardState>& st) {
  Counts n;
  for (size_t i = 0; i < st.size(); ++i) {
    if (st[i].kind == ShardState::Kind::kDone) {
      ++n.done;
      // Shard K holds the cases with index % N == K-1.
      n.done_cases += c.total_cases / c.shards + (i < c.total_cases % c.shards ? 1 : 0);
    } else if (st[i].kind == ShardState::Kind::kLost) {
      ++n.lost;
    } else if (st[i].state == "RUNNING" || st[i].state == "COMPLETING") {
      ++n.running;
    } else {
      ++n.pending;
    }
  }
  return n;
}

std::string countsLine(const SlurmCampaign& c, const Counts& n) {
  char line[256];
  std::snprintf(line, sizeof line, "%s: job %s: %zu/%u shards done (%zu/%zu cases), %zu running, %zu pending, %zu lost",
                c.plan_name.c_str(), c.submissions.back().job_id.c_str(), n.done, c.shards, n.done_cases,
                c.total_cases, n.running, n.pending, n.lost);
  return line;
}

// Polls in a row that squeue may fail (the controller restarting, say) before the waiting
// gives up; the job is not touched.
constexpr int kMaxFailedPolls = 30;

// Sleeps `poll_s` in steps, so that a signal ends the wait soon; false when one came.
bool pollPause(double poll_s, const std::atomic<int>& interrupt) {
  constexpr double kStep_s = 0.1;
  for (double slept_s = 0; slept_s < poll_s; slept_s += kStep_s) {
    if (interrupt.load() != 0) return false;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(kStep_s, poll_s - slept_s)));
  }
  return interrupt.load() == 0;
}

// Waits until no shard is pending or running. The progress line is redrawn on a terminal
// and printed when it changes otherwise (a log). SIGINT or SIGTERM ends the wait (nullopt),
// not the job.
std::optional<std::vector<ShardState>> waitForShards(const SlurmCampaign& c, const SlurmOptions& o) {
  const std::atomic<int>& interrupt = watchInterrupts();
  const bool tty = isatty(STDERR_FILENO) == 1;
  const auto start = std::chrono::steady_clock::now();
  Counts last;
  bool printed = false;
  int failed_polls = 0;
  for (;;) {
    size_t unknown = 0;
    std::string error;
    std::vector<ShardState> st = shardStates(c, &unknown, &error);
    failed_polls = unknown > 0 ? failed_polls + 1 : 0;
    if (failed_polls > kMaxFailedPolls)
      throw RuntimeFailure("squeue failed " + std::to_string(failed_polls) + " times in a row (" + error +
                           "); the job may still run: quadsim campaign collect " + c.out_dir + " later");
    const Counts n = countStates(c, st);
    const bool finished = n.running == 0 && n.pending == 0;
    if (!o.quiet && (tty || !printed || n != last)) {
      const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "%s%s, %.0f s%s", tty ? "\r\033[K" : "", countsLine(c, n).c_str(), elapsed_s,
                   tty && !finished ? "" : "\n");
      std::fflush(stderr);
      printed = true;
      last = n;
    }
    if (finished) return st;
    if (!pollPause(o.poll_s, interrupt)) return std::nullopt;
  }
}

// The plan of a Slurm campaign, checked to be the one it was submitted with.
std::vector<CampaignCase> campaignCases(const SlurmCampaign& c) {
  const CampaignPlan plan = loadCampaignPlan(c.plan_file);
  std::vector<CampaignCase> cases = enumerateCases(plan);
  if (planFingerprint(plan, cases) != c.fingerprint)
    throw InputError(c.plan_file, 0, "",
                     "the plan changed since it was submitted into " + c.out_dir + " (fingerprint " +
                         planFingerprint(plan, cases) + ", submitted " + c.fingerprint +
                         "): submit it again without --resume");
  return cases;
}

// The case folders from DIR/shards/K/<id>/ to DIR/<id>/, where a local run has them.
void moveCaseFolders(const SlurmCampaign& c, const std::vector<CampaignCase>& cases) {
  const fs::path out(c.out_dir);
  for (const CampaignCase& cc : cases) {
    const fs::path from = out / "shards" / std::to_string(cc.index % c.shards + 1) / cc.id;
    std::error_code ec;
    if (!fs::is_directory(from, ec)) continue;
    fs::remove_all(out / cc.id, ec);
    fs::rename(from, out / cc.id, ec);
    if (ec)
      throw RuntimeFailure("cannot move " + from.string() + " to " + (out / cc.id).string() + ": " + ec.message());
  }
}

// A deviating case that did not pass says why, as in a local run: "<id>: expected pass, got
// fail: <the first line of its run.log>".
void addRunMessages(const SlurmCampaign& c, CampaignReport* r) {
  for (std::string& problem : r->problems) {
    if (problem.size() >= 10 && problem.compare(problem.size() - 10, 10, ", got pass") == 0) continue;
    std::ifstream log(fs::path(c.out_dir) / problem.substr(0, problem.find(':')) / "run.log");
    std::string line;
    while (std::getline(log, line) && line.empty()) {
    }
    problem.append(": ").append(line.empty() ? "(no message)" : line);
  }
}

// sbatch --parsable [--array=LIST] SCRIPT; the job id, or RuntimeFailure with sbatch's words.
std::string sbatch(const std::string& script, const std::string& array) {
  std::vector<std::string> args = {"sbatch", "--parsable"};
  if (!array.empty()) args.push_back("--array=" + array);
  args.push_back(script);
  const CommandResult r = runCommand(args);
  if (!r.found)
    throw RuntimeFailure("sbatch not found (" + r.output +
                         "): a --slurm campaign needs Slurm's client commands on PATH (Debian: slurm-client); "
                         "nothing submitted");
  const std::optional<std::string> id = parseSbatchJobId(r.output);
  if (r.exit_code != 0 || !id)
    throw RuntimeFailure("sbatch refused the job (exit " + std::to_string(r.exit_code) + "): " + trimmed(r.output) +
                         "; nothing submitted (script: " + script + ")");
  return *id;
}

void writeText(const fs::path& p, const std::string& text) {
  OutputFile f(p.string());
  f.write(text);
  f.commit();
}

// Resubmits the lost shards as one array job (the script as it stands in DIR) and records
// the submission in slurm.json. Returns how many shards were resubmitted.
size_t resubmitLost(SlurmCampaign* c, const std::vector<ShardState>& st, bool quiet) {
  const std::vector<unsigned> lost = lostShards(st);
  if (lost.empty()) return 0;
  for (unsigned k : lost) {
    std::error_code ec;
    fs::remove_all(fs::path(c->out_dir) / "shards" / std::to_string(k), ec);
  }
  std::string array = slurmArrayList(lost);
  if (c->array_max > 0) array += "%" + std::to_string(c->array_max);
  const std::string job = sbatch((fs::path(c->out_dir) / "slurm.sh").string(), array);
  c->submissions.push_back({job, lost});
  writeText(fs::path(c->out_dir) / "slurm.json", slurmCampaignJson(*c));
  if (!quiet)
    std::printf("%s: resubmitted %zu shard(s) (%s) as job %s\n", c->plan_name.c_str(), lost.size(),
                slurmArrayList(lost).c_str(), job.c_str());
  return lost.size();
}

// The lost shards, each with its cases, on stderr; exit 3.
SlurmOutcome reportLost(const SlurmCampaign& c, const std::vector<CampaignCase>& cases,
                        const std::vector<ShardState>& st) {
  for (const std::string& line : lostShardReport(c, cases, st)) std::cerr << line << "\n";
  std::cerr << "quadsim campaign: " << lostShards(st).size() << " of " << c.shards
            << " shards have no result; resubmit them with: quadsim campaign collect " << c.out_dir
            << " --resume\n";
  return {kExitRuntime, std::nullopt};
}

SlurmOutcome waitAndMerge(SlurmCampaign c, const SlurmOptions& o, const std::vector<CampaignCase>& cases) {
  const std::optional<std::vector<ShardState>> waited = waitForShards(c, o);
  if (!waited) {
    const int signal = watchInterrupts().load();
    std::cerr << "\nquadsim campaign: stopped waiting (signal " << signal << "); job "
              << c.submissions.back().job_id << " goes on: quadsim campaign collect " << c.out_dir << "\n";
    return {interruptedExitCode(signal), std::nullopt};
  }
  const std::vector<ShardState>& st = *waited;
  if (!lostShards(st).empty()) return reportLost(c, cases, st);
  std::vector<std::string> dirs;
  for (unsigned k = 1; k <= c.shards; ++k)
    dirs.push_back((fs::path(c.out_dir) / "shards" / std::to_string(k)).string());
  CampaignReport r = mergeCampaigns(dirs, c.out_dir, false);
  moveCaseFolders(c, cases);
  addRunMessages(c, &r);
  return {r.exit_code, r};
}

// The total simulated seconds of the cases: each base scenario loaded once, or each case
// when the matrix sets duration_s.
double totalSimSeconds(const CampaignPlan& plan, const std::vector<CampaignCase>& cases) {
  bool per_case = false;
  for (const PlanAxis& a : plan.axes) per_case = per_case || a.key.find("duration_s") != std::string::npos;
  std::vector<double> base(plan.scenario_paths.size(), -1);
  double total_s = 0;
  for (const CampaignCase& cc : cases) {
    if (per_case) {
      total_s += loadScenario(plan.scenario_paths[cc.scenario], cc.overrides).duration_s;
      continue;
    }
    if (base[cc.scenario] < 0) base[cc.scenario] = loadScenario(plan.scenario_paths[cc.scenario]).duration_s;
    total_s += base[cc.scenario];
  }
  return total_s;
}

// Clears what an earlier campaign into DIR left that could be taken for this one's.
void clearEarlierOutputs(const fs::path& out, const std::vector<CampaignCase>& cases) {
  std::error_code ec;
  for (const char* name : {"shards", "campaign.csv", "campaign.md", "campaign.json", "slurm.json"})
    fs::remove_all(out / name, ec);
  for (const CampaignCase& cc : cases) fs::remove_all(out / cc.id, ec);
  fs::create_directories(out / "logs", ec);
  if (ec) throw RuntimeFailure("cannot create " + (out / "logs").string() + ": " + ec.message());
}

// Refuses to start over a campaign in DIR whose tasks are still queued or running.
void refuseActive(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out / "slurm.json", ec)) return;
  const SlurmCampaign earlier = readSlurmCampaign(out.string());
  size_t unknown = 0;
  const Counts n = countStates(earlier, shardStates(earlier, &unknown));
  if (n.running + n.pending > 0)
    throw InputError("--out", 0, "",
                     out.string() + " holds a Slurm campaign still running (job " +
                         earlier.submissions.back().job_id + "): wait for it (quadsim campaign collect " +
                         out.string() + "), cancel it (scancel " + earlier.submissions.back().job_id +
                         ") or give another --out");
}

SlurmCampaign describeCampaign(const CampaignPlan& plan, const std::string& plan_file, const std::string& out_dir,
                               const std::string& binary, const SlurmOptions& o,
                               const std::vector<CampaignCase>& cases) {
  SlurmCampaign c;
  c.out_dir = fs::absolute(out_dir).lexically_normal().string();
  while (c.out_dir.size() > 1 && c.out_dir.back() == '/') c.out_dir.pop_back();
  c.plan_file = fs::absolute(plan_file).lexically_normal().string();
  c.plan_name = plan.name;
  c.fingerprint = planFingerprint(plan, cases);
  c.binary = binary;
  c.total_cases = cases.size();
  c.cpus_per_task = o.cpus_per_task;
  c.array_max = o.array_max;
  c.cases_per_task = casesPerTask(totalSimSeconds(plan, cases), cases.size(), o.cpus_per_task, o.cases_per_task);
  c.shards = slurmShardCount(cases.size(), c.cases_per_task);
  // Few cases per task over many tasks are rounded the other way: every task gets its share.
  c.cases_per_task = static_cast<unsigned>((cases.size() + c.shards - 1) / c.shards);
  return c;
}

}  // namespace

SlurmOutcome submitSlurmCampaign(const CampaignPlan& plan, const std::string& plan_file, const std::string& out_dir,
                                 const std::string& binary, const SlurmOptions& o, bool dry_run, bool no_wait,
                                 bool resume) {
  const std::vector<CampaignCase> cases = enumerateCases(plan);
  validateCases(plan, cases);
  SlurmCampaign c = describeCampaign(plan, plan_file, out_dir, binary, o, cases);
  if (dry_run) {
    std::cout << slurmBatchScript(c, o);
    return {0, std::nullopt};
  }
  const fs::path out(c.out_dir);
  if (resume) {
    const SlurmCampaign earlier = readSlurmCampaign(c.out_dir);
    campaignCases(earlier);  // the plan must be the one submitted
    c.shards = earlier.shards;
    c.cases_per_task = earlier.cases_per_task;
    c.submissions = earlier.submissions;
    c.array_max = o.array_max > 0 ? o.array_max : earlier.array_max;
    writeText(out / "slurm.sh", slurmBatchScript(c, o));  // the options given now (a longer --time, say)
    size_t unknown = 0;
    const std::vector<ShardState> st = shardStates(c, &unknown);
    if (resubmitLost(&c, st, o.quiet) == 0 && !o.quiet)
      std::printf("%s: no shard to resubmit\n", c.plan_name.c_str());
  } else {
    refuseActive(out);
    clearEarlierOutputs(out, cases);
    writeText(out / "slurm.sh", slurmBatchScript(c, o));
    c.submissions.push_back({sbatch((out / "slurm.sh").string(), ""), {}});
    for (unsigned k = 1; k <= c.shards; ++k) c.submissions.back().tasks.push_back(k);
    writeText(out / "slurm.json", slurmCampaignJson(c));
    if (!o.quiet)
      std::printf("%s: submitted job %s: %u array task(s) of up to %u case(s) (%zu cases) -> %s\n",
                  c.plan_name.c_str(), c.submissions.back().job_id.c_str(), c.shards, c.cases_per_task,
                  c.total_cases, c.out_dir.c_str());
  }
  std::fflush(stdout);
  if (no_wait) return {0, std::nullopt};
  return waitAndMerge(c, o, cases);
}

SlurmOutcome slurmCampaignStatus(const std::string& dir, const SlurmOptions& o, bool resume) {
  SlurmCampaign c = readSlurmCampaign(dir);
  const std::vector<CampaignCase> cases = campaignCases(c);
  size_t unknown = 0;
  const std::vector<ShardState> st = shardStates(c, &unknown);
  std::printf("%s\n", countsLine(c, countStates(c, st)).c_str());
  if (unknown > 0) std::printf("(squeue did not answer for %zu shard(s): counted as pending)\n", unknown);
  if (resume) {
    if (resubmitLost(&c, st, o.quiet) == 0) std::printf("%s: no shard to resubmit\n", c.plan_name.c_str());
    return {0, std::nullopt};
  }
  if (lostShards(st).empty()) return {0, std::nullopt};
  return reportLost(c, cases, st);
}

SlurmOutcome collectSlurmCampaign(const std::string& dir, const SlurmOptions& o, bool resume) {
  SlurmCampaign c = readSlurmCampaign(dir);
  const std::vector<CampaignCase> cases = campaignCases(c);
  if (resume) {
    size_t unknown = 0;
    resubmitLost(&c, shardStates(c, &unknown), o.quiet);
  }
  std::fflush(stdout);
  return waitAndMerge(c, o, cases);
}

}  // namespace quadsim
