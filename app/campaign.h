// Running a campaign (`quadsim campaign PLAN`): every case of a plan as a child
// `quadsim run`, at most `jobs` at a time, then campaign.csv / campaign.md / campaign.json;
// and joining the outputs of sharded runs (`quadsim campaign merge`).
//
// Outputs in the campaign folder: one folder per case (the run's log.csv, events.csv,
// summary.json and run.log, the child's stdout and stderr); campaign.csv (columns case, id,
// scenario, one per matrix label, seed, exit_code, expected (the plan's expect_verdict, pass
// or fail), verdict (pass, fail or error), then the plan's metrics; rows in case order; no
// wall-clock values, so it is byte-identical whatever --jobs is); campaign.md (the same as a
// table, plus "N cases: P pass, F fail, E error; all as expected" or "; D not as expected");
// campaign.json (plan name, fingerprint of the case list, total cases, shard, the cases
// present), which merge uses to check that shards come from the same plan.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "app/campaign_plan.h"

namespace quadsim {

struct CampaignOptions {
  std::string out_dir;
  unsigned jobs = 1;          // children running at once
  unsigned shard_index = 1;   // run the cases with index % shard_count == shard_index - 1
  unsigned shard_count = 1;
  std::string binary = "/proc/self/exe";  // the quadsim executable the cases run with
  bool progress = false;      // a progress bar on stderr (when it is a terminal)
};

/// The rows of campaign.csv as text, with what tells which plan they come from.
struct CampaignTable {
  std::string plan;         // the plan's name
  std::string fingerprint;  // planFingerprint()
  size_t total_cases = 0;   // cases in the whole plan (all shards)
  std::string shard;        // "K/N", empty when the table covers the whole plan
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // by case index; rows[i][0] is the index
};

struct CampaignReport {
  // 0 every case got its expected verdict, 1 a case deviates (a pass expected to fail, or a
  // fail expected to pass), 3 a case errored.
  int exit_code = 0;
  size_t pass = 0, fail = 0, error = 0;  // verdicts as the runs gave them
  size_t unexpected = 0;                 // cases whose verdict is not the expected one
  // One per deviating case: "<case id>: expected E, got V[: <first line of its run.log>]".
  std::vector<std::string> problems;
  double wall_time_s = 0;
};

/// Parses `--shard K/N` (1 <= K <= N); throws InputError naming --shard.
void parseShard(const std::string& text, unsigned* index, unsigned* count);

/// The cases of this shard, in case order.
std::vector<CampaignCase> shardCases(const std::vector<CampaignCase>& cases, unsigned index,
                                     unsigned count);

/// Validates every case (throws InputError before anything starts), runs this shard's
/// cases and writes the campaign outputs. Throws RuntimeFailure when an output cannot be
/// written.
CampaignReport runCampaign(const CampaignPlan& plan, const CampaignOptions& options);

/// Joins the campaign outputs in `dirs` (shards of one plan) into `out_dir`. Throws
/// InputError for a folder without campaign outputs, shards of different plans, a case
/// present twice, or (unless allow_partial) cases missing.
CampaignReport mergeCampaigns(const std::vector<std::string>& dirs, const std::string& out_dir,
                              bool allow_partial);

/// campaign.csv and campaign.md text of a table.
std::string campaignCsv(const CampaignTable& table);
std::string campaignMarkdown(const CampaignTable& table);

}  // namespace quadsim
