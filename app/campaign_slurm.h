// Campaigns through Slurm (`quadsim campaign PLAN --slurm`, `campaign status DIR`,
// `campaign collect DIR`): the plan's cases split into N shards, one task of ONE Slurm job
// array per shard, each task running `quadsim campaign PLAN --shard K/N --out
// DIR/shards/K` with the same absolute binary and plan; then the shards merged into
// DIR/campaign.csv/.md/.json (byte-identical to a local run: mergeCampaigns) and the case
// folders moved up to DIR/<case id>/, where a local run puts them.
//
// The shared output folder is the only coupling: a shard is done when
// DIR/shards/K/campaign.json exists (written last, by rename); otherwise squeue (then
// sacct) says whether its task is still pending or running. A task that ended without it
// (failed, cancelled, timed out, node lost) is reported with the cases it had, and
// `--resume` resubmits exactly those shards (sbatch --array=LIST).
//
// State between the submitting command and later `status` / `collect` is DIR/slurm.json
// (plan, binary, fingerprint, shard count, every submission's job id and tasks).
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/campaign.h"
#include "app/campaign_plan.h"

namespace quadsim {

/// Shard sizing (see casesPerTask): a task should run about this long ...
constexpr double kSlurmTaskTarget_s = 300;
/// ... on one CPU that flies this many simulated seconds per wall second (measured ~200x
/// for the shipped iris hover on this project's 2-core machine; 20x leaves room for slower
/// nodes and heavier scenarios).
constexpr double kSlurmAssumedRealTimeFactor = 20;
/// Most tasks in one array (Slurm's default MaxArraySize is 1001, indices 0..1000).
constexpr unsigned kSlurmMaxArrayTasks = 1000;

/// What the user sets for a Slurm campaign.
struct SlurmOptions {
  std::string partition;                   // --partition; empty: the cluster's default
  std::string time;                        // --time per task, Slurm's format; empty: default
  unsigned array_max = 0;                  // --array-max: tasks running at once (0: no limit)
  unsigned cases_per_task = 0;             // --cases-per-task (0: estimated, casesPerTask)
  unsigned cpus_per_task = 1;              // --jobs: CPUs per task = cases flown at once
  std::vector<std::string> sbatch_options;  // --sbatch-option, each one #SBATCH line
  double poll_s = 10;                       // seconds between looks at the folder and squeue
  bool quiet = false;
};

/// One sbatch of the campaign's array: the job id and the array indices (shards) it ran.
struct SlurmSubmission {
  std::string job_id;
  std::vector<unsigned> tasks;
};

/// DIR/slurm.json: everything `status` and `collect` need later.
struct SlurmCampaign {
  std::string out_dir;    // absolute
  std::string plan_file;  // absolute
  std::string plan_name;
  std::string fingerprint;  // planFingerprint(): the plan must not change under a campaign
  std::string binary;       // absolute path of the quadsim every task runs
  size_t total_cases = 0;
  unsigned shards = 1;
  unsigned cases_per_task = 1;
  unsigned cpus_per_task = 1;
  unsigned array_max = 0;  // as submitted (0: no limit); a resubmission keeps it
  std::vector<SlurmSubmission> submissions;
};

/// Cases per task: the estimate kSlurmTaskTarget_s * kSlurmAssumedRealTimeFactor * cpus /
/// (mean simulated seconds per case), at least 1; `override_cases` (> 0) wins.
unsigned casesPerTask(double total_sim_s, size_t cases, unsigned cpus, unsigned override_cases);

/// Shards for `cases` at `cases_per_task`: ceil(cases / cases_per_task), at most
/// kSlurmMaxArrayTasks, at least 1.
unsigned slurmShardCount(size_t cases, unsigned cases_per_task);

/// The batch script (bash with #SBATCH lines) whose array task K runs shard K/N.
std::string slurmBatchScript(const SlurmCampaign& c, const SlurmOptions& o);

/// Checks --time against Slurm's formats (M, M:S, H:M:S, D-H, D-H:M, D-H:M:S); InputError.
void checkSlurmTime(const std::string& time);
/// Checks a partition name (letters, digits, - _ . and commas between names); InputError.
void checkSlurmPartition(const std::string& partition);

/// The job id from `sbatch --parsable` output ("123" or "123;cluster"), or nullopt.
std::optional<std::string> parseSbatchJobId(const std::string& output);

/// Array task states from `squeue --array -h -o %K|%T` or `sacct -X -n -P -o JobID,State`
/// lines ("3|RUNNING", "12_3|CANCELLED by 0"): task index -> first word of the state.
/// Lines of other jobs' steps or without a task index are skipped.
std::map<unsigned, std::string> parseArrayStates(const std::string& output, bool sacct_ids);

/// "1-3,5,7-8" for {1,2,3,5,7,8} (sorted, duplicates dropped), as sbatch --array takes.
std::string slurmArrayList(std::vector<unsigned> tasks);

/// slurm.json text and back; readSlurmCampaign throws InputError naming the file.
std::string slurmCampaignJson(const SlurmCampaign& c);
SlurmCampaign readSlurmCampaign(const std::string& dir);

/// What became of one shard.
struct ShardState {
  enum class Kind { kDone, kActive, kLost } kind = Kind::kLost;
  std::string job;    // "12_3": the task of the latest submission that ran it
  std::string state;  // Slurm's state (PENDING, RUNNING, CANCELLED, ...); "" when unknown
};

/// Shards (index 1..N) with no DIR/shards/K/campaign.json and their task not active: the
/// ones --resume resubmits.
std::vector<unsigned> lostShards(const std::vector<ShardState>& states);

/// "shard 3/11 (job 12_3, CANCELLED): no result for 0002_..., 0013_..." for each lost
/// shard, naming its cases in case order.
std::vector<std::string> lostShardReport(const SlurmCampaign& c, const std::vector<CampaignCase>& cases,
                                         const std::vector<ShardState>& states);

/// What a Slurm verb ends with: its exit code and, once merged, the campaign's report.
struct SlurmOutcome {
  int exit_code = 0;
  std::optional<CampaignReport> report;
};

/// `quadsim campaign PLAN --slurm`: writes DIR/slurm.sh and DIR/slurm.json, submits the
/// array (or, with `resume`, only the shards an earlier submission into DIR lost), then
/// unless `no_wait` waits and merges as collectSlurmCampaign does. `dry_run` prints the
/// script and writes and submits nothing.
SlurmOutcome submitSlurmCampaign(const CampaignPlan& plan, const std::string& plan_file,
                                 const std::string& out_dir, const std::string& binary, const SlurmOptions& o,
                                 bool dry_run, bool no_wait, bool resume);

/// `quadsim campaign status DIR [--resume]`: one line per state; exit 0 when no shard is
/// lost, 3 when one is (each named with its cases). With `resume` the lost shards are
/// resubmitted (exit 0).
SlurmOutcome slurmCampaignStatus(const std::string& dir, const SlurmOptions& o, bool resume);

/// `quadsim campaign collect DIR [--resume]`: waits until no task is pending or running,
/// then merges (every shard done) or names the lost shards' cases (exit 3).
SlurmOutcome collectSlurmCampaign(const std::string& dir, const SlurmOptions& o, bool resume);

}  // namespace quadsim
