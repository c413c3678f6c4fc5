// Slurm campaigns without a Slurm (app/campaign_slurm.h): shard sizing, the batch script,
// what sbatch / squeue / sacct print, slurm.json, the lost-shard report; and `quadsim
// campaign --slurm` end to end against a stand-in sbatch on PATH that runs each array task
// in turn (tests/app/data/fake_slurm/), so that submit, collect, a task that leaves no
// result and --resume are checked here too. The real Slurm is in slurm_campaign_test.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/campaign_slurm.h"
#include "engine/core/errors.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::contains;
using test::readFile;
using test::TempDir;
using test::writeFile;

// --- shard sizing -------------------------------------------------------------------------

TEST(SlurmSizingTest, CasesPerTaskIsFiveMinutesAtTwentyTimesRealTime) {
  // 44 cases of 20 s: 300 s x 20 x 1 CPU / 20 s = 300 cases per task -> one task.
  EXPECT_EQ(casesPerTask(44 * 20.0, 44, 1, 0), 300u);
  EXPECT_EQ(slurmShardCount(44, casesPerTask(44 * 20.0, 44, 1, 0)), 1u);
  // Two CPUs per task fly twice as many.
  EXPECT_EQ(casesPerTask(44 * 20.0, 44, 2, 0), 600u);
  // The issue's 6600 flights of 20 s: 22 tasks of 300.
  EXPECT_EQ(slurmShardCount(6600, casesPerTask(6600 * 20.0, 6600, 1, 0)), 22u);
  // Hour-long flights: one per task, never zero.
  EXPECT_EQ(casesPerTask(10 * 36000.0, 10, 1, 0), 1u);
  // The override wins; shards round up; never more than an array holds.
  EXPECT_EQ(casesPerTask(44 * 20.0, 44, 1, 4), 4u);
  EXPECT_EQ(slurmShardCount(44, 4), 11u);
  EXPECT_EQ(slurmShardCount(45, 4), 12u);
  EXPECT_EQ(slurmShardCount(0, 4), 1u);
  EXPECT_EQ(slurmShardCount(100000, 1), kSlurmMaxArrayTasks);
}

// --- the batch script -----------------------------------------------------------------------

SlurmCampaign sampleCampaign() {
  SlurmCampaign c;
  c.out_dir = "/shared/runs/sweep";
  c.plan_file = "/shared/plans/it's.yaml";
  c.plan_name = "motor loss";
  c.fingerprint = "0123456789abcdef";
  c.binary = "/shared/opt/quadsim/bin/quadsim";
  c.total_cases = 44;
  c.shards = 11;
  c.cases_per_task = 4;
  c.cpus_per_task = 2;
  c.array_max = 3;
  c.submissions = {{"812", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}}, {"815", {3, 7}}};
  return c;
}

TEST(SlurmScriptTest, OneArrayTaskPerShardRunningTheSameBinaryAndPlan) {
  SlurmOptions o;
  o.partition = "short";
  o.time = "0:30:00";
  o.sbatch_options = {"--account=lab"};
  const std::string s = slurmBatchScript(sampleCampaign(), o);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line : {"#SBATCH --job-name=quadsim-motor_loss\n", "#SBATCH --array=1-11%3\n",
                           "#SBATCH --cpus-per-task=2\n", "#SBATCH --output=/shared/runs/sweep/logs/slurm-%A_%a.out\n",
                           "#SBATCH --partition=short\n", "#SBATCH --time=0:30:00\n", "#SBATCH --account=lab\n",
                           "out='/shared/runs/sweep'/shards/\"$shard\"\n",
                           "'/shared/opt/quadsim/bin/quadsim' campaign '/shared/plans/it'\\''s.yaml' --shard "
                           "\"$shard/11\" --out \"$out\" --jobs 2 --quiet\n",
                           "[ -f \"$out/campaign.json\" ] && exit 0\n"})
    EXPECT_TRUE(contains(s, line)) << line << "\nnot in\n" << s;
  // Every #SBATCH line comes before the first command (sbatch stops reading them there).
  EXPECT_LT(s.rfind("#SBATCH"), s.find("set -u"));
  // No partition or time: the cluster's defaults.
  const std::string plain = slurmBatchScript(sampleCampaign(), SlurmOptions{});
  EXPECT_FALSE(contains(plain, "--partition")) << plain;
  EXPECT_FALSE(contains(plain, "--time")) << plain;
}

TEST(SlurmScriptTest, TimeAndPartitionAreCheckedAtTheDoor) {
  for (const char* good : {"30", "5:00", "1:00:00", "2-0", "2-12:00", "1-00:00:00", "infinite"})
    EXPECT_NO_THROW(checkSlurmTime(good)) << good;
  EXPECT_EQ(test::inputError([] { checkSlurmTime("1h"); }),
            "--time: expected Slurm's time format (minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S), got \"1h\"");
  for (const char* bad : {"", "-5", "1:2:3:4", "1-"}) EXPECT_THROW(checkSlurmTime(bad), InputError) << bad;
  EXPECT_NO_THROW(checkSlurmPartition("gpu-long"));
  EXPECT_NO_THROW(checkSlurmPartition("short,long"));
  EXPECT_EQ(test::inputError([] { checkSlurmPartition("a b"); }),
            "--partition: expected a partition name (letters, digits, - _ .; several separated by commas), got "
            "\"a b\"");
}

// --- what Slurm prints -------------------------------------------------------------------------

TEST(SlurmParseTest, SbatchParsableJobIds) {
  EXPECT_EQ(parseSbatchJobId("4242\n"), "4242");
  EXPECT_EQ(parseSbatchJobId("4242;cluster_a\n"), "4242");
  EXPECT_EQ(parseSbatchJobId("sbatch: warning: can't honor --ntasks-per-node\n77\n"), "77");
  EXPECT_EQ(parseSbatchJobId("sbatch: error: invalid partition specified: nope\n"), std::nullopt);
  EXPECT_EQ(parseSbatchJobId(""), std::nullopt);
}

TEST(SlurmParseTest, ArrayTaskStatesFromSqueueAndSacct) {
  // squeue --array -t all -h -o %K|%T
  const auto q = parseArrayStates("3|PENDING\n1|RUNNING\n2|COMPLETED\nN/A|PENDING\n", false);
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.at(1), "RUNNING");
  EXPECT_EQ(q.at(2), "COMPLETED");
  EXPECT_EQ(q.at(3), "PENDING");
  // sacct -X -n -P -o JobID,State: a range still pending has no single task; "by 0" dropped.
  const auto a = parseArrayStates("12_1|COMPLETED\n12_2|CANCELLED by 0\n12_[3-5]|PENDING\n12_6|TIMEOUT\n", true);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a.at(2), "CANCELLED");
  EXPECT_EQ(a.at(6), "TIMEOUT");
  EXPECT_EQ(a.count(3), 0u);
}

TEST(SlurmParseTest, ArrayListsForResubmission) {
  EXPECT_EQ(slurmArrayList({1, 2, 3, 5, 7, 8}), "1-3,5,7-8");
  EXPECT_EQ(slurmArrayList({9, 2, 2, 3}), "2-3,9");
  EXPECT_EQ(slurmArrayList({4}), "4");
  EXPECT_EQ(slurmArrayList({}), "");
}

// --- slurm.json and the report -----------------------------------------------------------------

TEST(SlurmStateTest, SlurmJsonRoundTripsAndBadFilesAreNamed) {
  TempDir dir;
  SlurmCampaign c = sampleCampaign();
  writeFile(dir.path() / "slurm.json", slurmCampaignJson(c));
  const SlurmCampaign back = readSlurmCampaign(dir.path().string());
  EXPECT_EQ(slurmCampaignJson(back), slurmCampaignJson(c));
  EXPECT_EQ(back.submissions.size(), 2u);
  EXPECT_EQ(back.submissions[1].tasks, (std::vector<unsigned>{3, 7}));

  writeFile(dir.path() / "slurm.json", "{\"plan\": 3}");
  EXPECT_TRUE(contains(test::inputError([&] { readSlurmCampaign(dir.path().string()); }),
                       dir.str("slurm.json") + ": not a slurm.json of quadsim campaign"));
  TempDir empty;
  EXPECT_EQ(test::inputError([&] { readSlurmCampaign(empty.path().string()); }),
            empty.str("slurm.json") + ": cannot open file (not the output folder of quadsim campaign --slurm?)");
}

TEST(SlurmStateTest, LostShardsAreReportedWithTheirCases) {
  SlurmCampaign c = sampleCampaign();
  c.shards = 3;
  std::vector<CampaignCase> cases(7);
  for (size_t i = 0; i < cases.size(); ++i) {
    cases[i].index = i;
    cases[i].id = "000" + std::to_string(i) + "_x";
  }
  std::vector<ShardState> st(3);
  st[0] = {ShardState::Kind::kDone, "812_1", "COMPLETED"};
  st[1] = {ShardState::Kind::kLost, "815_2", "CANCELLED"};
  st[2] = {ShardState::Kind::kLost, "812_3", ""};
  EXPECT_EQ(lostShards(st), (std::vector<unsigned>{2, 3}));
  // Shard 2 of 3 holds cases 1 and 4; shard 3 cases 2 and 5.
  EXPECT_EQ(lostShardReport(c, cases, st),
            (std::vector<std::string>{
                "shard 2/3 (job 815_2, CANCELLED without results): no result for 0001_x, 0004_x",
                "shard 3/3 (job 812_3, ended without results): no result for 0002_x, 0005_x"}));
  st[1].kind = ShardState::Kind::kActive;
  EXPECT_EQ(lostShards(st), (std::vector<unsigned>{3}));
}

// --- quadsim campaign --slurm against a stand-in sbatch ------------------------------------------

// An open-loop hop of 1 s; 3 starts x 2 seeds = 6 cases.
constexpr const char* kBase = R"(name: slurm_hop
vehicle: iris
duration_s: 1
seed: 3
controller: {type: open_loop}
timeline:
  - {at_s: 0.1, motors: [0.8, 0.8, 0.8, 0.8]}
expect:
  - {metric: crashed, equals: false}
)";
constexpr const char* kPlan = R"(name: slurm_hop
scenarios: [base.yaml]
matrix:
  - {key: "timeline[0].at_s", values: [0.1, 0.3, 0.5], label: start}
seeds: [1, 2]
metrics: [crashed, max_altitude_m]
)";

// A plan in a temp folder, a bin/ with the stand-in sbatch, squeue and sacct first on PATH, and
// the folder the stand-ins keep their state in.
class FakeSlurmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    writeFile(dir_.path() / "base.yaml", kBase);
    writeFile(dir_.path() / "plan.yaml", kPlan);
    const fs::path bin = dir_.path() / "bin";
    fs::create_directories(bin);
    fs::create_directories(dir_.path() / "state");
    for (const char* tool : {"sbatch", "squeue", "sacct"}) {
      fs::copy_file(test::sourcePath(std::string("tests/app/data/fake_slurm/") + tool), bin / tool);
      fs::permissions(bin / tool, fs::perms::owner_all);
    }
    old_path_ = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin";
    setenv("PATH", (bin.string() + ":" + old_path_).c_str(), 1);
    setenv("FAKE_SLURM_DIR", dir_.str("state").c_str(), 1);
    unsetenv("FAKE_SLURM_SKIP");
    unsetenv("FAKE_SBATCH_REFUSE");
    unsetenv("FAKE_SQUEUE_FAIL");
    unsetenv("FAKE_SQUEUE_INTERRUPT");
  }
  void TearDown() override { setenv("PATH", old_path_.c_str(), 1); }

  std::string plan() const { return dir_.str("plan.yaml"); }
  std::string out(const std::string& name) const { return dir_.str(name); }

  TempDir dir_;
  std::string old_path_;
};

TEST_F(FakeSlurmTest, SubmitsOneArrayWaitsAndMergesToTheLocalResult) {
  const test::Result local = test::quadsim({"campaign", plan(), "--jobs", "2", "-q", "--out", out("local")});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const test::Result r =
      test::quadsim({"campaign", plan(), "--slurm", "--cases-per-task", "2", "--poll", "0.05", "--out", out("s")});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "slurm_hop: submitted job 101: 3 array task(s) of up to 2 case(s) (6 cases) -> " +
                                  out("s")))
      << r.out;
  EXPECT_TRUE(contains(r.out, "slurm_hop: 6 cases: 6 pass, 0 fail, 0 error; all as expected -> " + out("s") +
                                  "/campaign.md"))
      << r.out;
  EXPECT_TRUE(contains(r.err, "slurm_hop: job 101: 3/3 shards done (6/6 cases), 0 running, 0 pending, 0 lost"))
      << r.err;
  // One sbatch, the array from the script.
  EXPECT_EQ(readFile(dir_.path() / "state" / "sbatch.args"), "--parsable " + out("s") + "/slurm.sh\n");
  for (const char* f : {"campaign.csv", "campaign.md", "campaign.json"})
    EXPECT_EQ(readFile(fs::path(out("s")) / f), readFile(fs::path(out("local")) / f)) << f;
  // The case folders where a local run has them.
  EXPECT_TRUE(fs::exists(fs::path(out("s")) / "0003_start-0.3_seed-2" / "summary.json"));
  EXPECT_FALSE(fs::exists(fs::path(out("s")) / "shards" / "2" / "0003_start-0.3_seed-2"));
  // status afterwards: everything done.
  const test::Result st = test::quadsim({"campaign", "status", out("s")});
  EXPECT_EQ(st.exit_code, 0) << st.err;
  EXPECT_EQ(st.out, "slurm_hop: job 101: 3/3 shards done (6/6 cases), 0 running, 0 pending, 0 lost\n");
}

TEST_F(FakeSlurmTest, ALostTaskIsNamedByCaseAndResumeResubmitsOnlyIt) {
  const test::Result local = test::quadsim({"campaign", plan(), "--jobs", "2", "-q", "--out", out("local")});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  // GIVEN array task 2 of 3 never leaves a result (cancelled before it wrote campaign.json)
  setenv("FAKE_SLURM_SKIP", "2", 1);
  const test::Result r = test::quadsim(
      {"campaign", plan(), "--slurm", "--cases-per-task", "2", "--array-max", "1", "--poll", "0.05", "--out",
       out("s")});
  // THEN the command names the shard and its cases and exits 3, merging nothing
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "shard 2/3 (job 101_2, ended without results): no result for 0001_start-0.1_seed-2, "
                              "0004_start-0.5_seed-1\n"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "1 of 3 shards have no result; resubmit them with: quadsim campaign collect " +
                                  out("s") + " --resume"))
      << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out("s")) / "campaign.csv"));
  const test::Result st = test::quadsim({"campaign", "status", out("s")});
  EXPECT_EQ(st.exit_code, 3);
  EXPECT_TRUE(contains(st.out, "2/3 shards done (4/6 cases), 0 running, 0 pending, 1 lost")) << st.out;

  // WHEN collect --resume runs with the task working again
  unsetenv("FAKE_SLURM_SKIP");
  const test::Result c = test::quadsim({"campaign", "collect", out("s"), "--resume", "--poll", "0.05"});
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_TRUE(contains(c.out, "slurm_hop: resubmitted 1 shard(s) (2) as job 102\n")) << c.out;
  // THEN only shard 2 went again (with the array limit kept), and the result is the local one
  EXPECT_EQ(readFile(dir_.path() / "state" / "sbatch.args"),
            "--parsable " + out("s") + "/slurm.sh\n--parsable --array=2%1 " + out("s") + "/slurm.sh\n");
  for (const char* f : {"campaign.csv", "campaign.md", "campaign.json"})
    EXPECT_EQ(readFile(fs::path(out("s")) / f), readFile(fs::path(out("local")) / f)) << f;
  // A resume with nothing lost submits nothing.
  const test::Result again = test::quadsim({"campaign", plan(), "--slurm", "--resume", "--no-wait", "--out", out("s")});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, "slurm_hop: no shard to resubmit\n");
}

// The lines of `text` that start with a case id ("0003_...: expected pass, got fail: ...").
std::vector<std::string> caseLines(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& line : test::splitLines(text))
    if (!line.empty() && line[0] == '0') out.push_back(line);
  return out;
}

TEST_F(FakeSlurmTest, DeviatingCasesAreNamedAsALocalRunNamesThem) {
  // GIVEN a hop that cannot reach 3 m from the later starts, every case expected to pass
  writeFile(dir_.path() / "base.yaml", std::string(kBase) + "  - {metric: max_altitude_m, above: 3}\n");
  const test::Result local = test::quadsim({"campaign", plan(), "--jobs", "2", "--out", out("local")});
  ASSERT_EQ(local.exit_code, 1) << local.err;
  ASSERT_FALSE(caseLines(local.err).empty()) << local.err;
  const test::Result r =
      test::quadsim({"campaign", plan(), "--slurm", "--cases-per-task", "2", "--poll", "0.05", "--out", out("s")});
  // THEN the same exit code and the same lines, with each run's first message
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(caseLines(r.err), caseLines(local.err));
  EXPECT_TRUE(contains(r.err, ": expected pass, got fail: ")) << r.err;
  EXPECT_EQ(readFile(fs::path(out("s")) / "campaign.csv"), readFile(fs::path(out("local")) / "campaign.csv"));
}

TEST_F(FakeSlurmTest, ASilentControllerEndsTheWaitAfterACountOfPollsLeavingTheJob) {
  // GIVEN a task not done and squeue failing at every look
  setenv("FAKE_SLURM_SKIP", "1", 1);
  setenv("FAKE_SQUEUE_FAIL", "1", 1);
  const test::Result r =
      test::quadsim({"campaign", plan(), "--slurm", "--cases-per-task", "3", "--poll", "0.05", "--out", out("s")});
  // THEN the wait ends with squeue's words (31 failed polls), and status says what it knows
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "quadsim campaign: squeue failed 31 times in a row (squeue: error: Unable to contact "
                              "slurm controller (connect failure)); the job may still run: quadsim campaign "
                              "collect " + out("s") + " later"))
      << r.err;
  const test::Result st = test::quadsim({"campaign", "status", out("s")});
  EXPECT_EQ(st.exit_code, 0) << st.err;
  EXPECT_EQ(st.out, "slurm_hop: job 101: 1/2 shards done (3/6 cases), 0 running, 1 pending, 0 lost\n"
                    "(squeue did not answer for 1 shard(s): counted as pending)\n");
}

TEST_F(FakeSlurmTest, CtrlCStopsTheWaitingNotTheJob) {
  // GIVEN task 1 still running when the user presses Ctrl-C
  setenv("FAKE_SLURM_SKIP", "1", 1);
  setenv("FAKE_SQUEUE_INTERRUPT", "1", 1);
  const test::Result r =
      test::quadsim({"campaign", plan(), "--slurm", "--cases-per-task", "3", "--poll", "0.05", "--out", out("s")});
  // THEN exit 130 with the way back, and nothing cancelled or merged
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_TRUE(contains(r.err, "quadsim campaign: stopped waiting (signal 2); job 101 goes on: quadsim campaign "
                              "collect " + out("s") + "\n"))
      << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out("s")) / "campaign.csv"));
}

TEST_F(FakeSlurmTest, DryRunPrintsTheScriptAndTouchesNothing) {
  const test::Result r = test::quadsim({"campaign", plan(), "--slurm", "--dry-run", "--partition", "short",
                                        "--time", "10", "--out", out("s")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_TRUE(contains(r.out, "#SBATCH --array=1-1\n")) << r.out;  // 6 one-second cases: one task
  EXPECT_TRUE(contains(r.out, "#SBATCH --partition=short\n#SBATCH --time=10\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "campaign '" + plan() + "' --shard \"$shard/1\"")) << r.out;
  EXPECT_FALSE(fs::exists(out("s")));
  EXPECT_FALSE(fs::exists(dir_.path() / "state" / "sbatch.args"));
}

TEST_F(FakeSlurmTest, SbatchMissingOrRefusingIsExit3WithItsWords) {
  setenv("FAKE_SBATCH_REFUSE", "invalid partition specified: nope", 1);
  const test::Result refused = test::quadsim({"campaign", plan(), "--slurm", "--partition", "nope", "--out", out("s")});
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_TRUE(contains(refused.err, "quadsim campaign: sbatch refused the job (exit 1): sbatch: error: invalid "
                                    "partition specified: nope; nothing submitted (script: " +
                                        out("s") + "/slurm.sh)"))
      << refused.err;
  EXPECT_FALSE(fs::exists(fs::path(out("s")) / "slurm.json"));

  const TempDir nothing;
  setenv("PATH", nothing.path().c_str(), 1);
  const test::Result missing = test::quadsim({"campaign", plan(), "--slurm", "--out", out("m")});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_TRUE(contains(missing.err, "quadsim campaign: sbatch not found (No such file or directory): a --slurm "
                                    "campaign needs Slurm's client commands on PATH (Debian: slurm-client); "
                                    "nothing submitted"))
      << missing.err;
}

TEST_F(FakeSlurmTest, SlurmOptionsAreBadInputWithoutSlurmOrOutOfForm) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"--time", "10"}, "--time: needs --slurm"},
      {{"--no-wait"}, "--no-wait: needs --slurm"},
      {{"--slurm", "--time", "1h"}, "--time: expected Slurm's time format"},
      {{"--slurm", "--array-max", "0"}, "--array-max: expected a positive integer, got \"0\""},
      {{"--slurm", "--shard", "1/2"}, "--shard: --slurm shards the plan itself (see --cases-per-task)"},
      {{"--slurm", "--sbatch-option", "account=lab"}, "--sbatch-option: expected one sbatch option"},
      {{"--slurm", "--out", "my runs"}, "--out: \"my runs\": a --slurm output folder cannot hold spaces"},
  };
  for (const auto& [extra, message] : bad) {
    std::vector<std::string> args = {"campaign", plan()};
    if (std::find(extra.begin(), extra.end(), "--out") == extra.end()) args.insert(args.end(), {"--out", out("s")});
    args.insert(args.end(), extra.begin(), extra.end());
    const test::Result r = test::quadsim(args);
    EXPECT_EQ(r.exit_code, 2) << message;
    EXPECT_TRUE(contains(r.err, message)) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_.path() / "state" / "sbatch.args"));
  const test::Result none = test::quadsim({"campaign", "collect", out("nowhere")});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(contains(none.err, out("nowhere") + "/slurm.json: cannot open file")) << none.err;
  const test::Result help = test::quadsim({"campaign", "status", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(contains(help.out, "usage: quadsim campaign status DIR")) << help.out;
}

}  // namespace
}  // namespace quadsim
