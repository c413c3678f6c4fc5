// `quadsim check` and `quadsim run` give the same verdict on bad input (DESIGN.md §5, STYLE.md
// "one validation step"): every file of tests/app/data/bad/ with an `# expect:` line is
// refused by both, exit 2, with that line first (check prints it after "bad "), a line that
// names the file and a line of it; and the refused run leaves no output folder. The files
// without an `# expect:` line are vehicles the scenarios fly.
//
// To add a case: write the scenario with `# expect: TODO`, run `quadsim check` on it from the
// source tree, read the message (does it name the culprit, the key and the bad value?), and
// put it in the file with FILE for the file's own path and DIR for its folder. A line ending in
// "..." is a prefix (for messages that list what exists, like the shipped vehicles).
//
// Files that cannot live in the tree (a FIFO, /dev/zero, a file over the size limit) are made
// by the tests at the end.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace quadsim {
namespace {
namespace fs = std::filesystem;
using test::quadsim;
using test::readFile;
using test::Result;
using test::TempDir;
using test::writeFile;

const char* kCorpusDir = "tests/app/data/bad";

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// `line` is `expected`, or starts with it when it ends in "..." (the "..." left out).
::testing::AssertionResult matches(const std::string& line, const std::string& expected) {
  const bool prefix = expected.size() >= 3 && expected.compare(expected.size() - 3, 3, "...") == 0;
  const std::string want = prefix ? expected.substr(0, expected.size() - 3) : expected;
  if (prefix ? line.rfind(want, 0) == 0 : line == want) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\n  got:      " << line << "\n  expected: " << expected;
}

void replaceAll(std::string* s, const std::string& from, const std::string& to) {
  for (size_t at = s->find(from); at != std::string::npos; at = s->find(from, at + to.size()))
    s->replace(at, from.size(), to);
}

// The corpus files that are cases (have an `# expect:` line), relative to the source tree.
std::vector<std::string> corpusCases() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(QUADSIM_SOURCE_DIR) / kCorpusDir)) {
    if (e.path().extension() != ".yaml") continue;
    if (readFile(e.path()).find("\n# expect: ") == std::string::npos) continue;
    out.push_back((fs::path(kCorpusDir) / e.path().filename()).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The expected first line of a case, FILE and DIR filled in.
std::string expectedLine(const std::string& relative) {
  const std::string text = readFile(fs::path(QUADSIM_SOURCE_DIR) / relative);
  const std::string tag = "\n# expect: ";
  const size_t at = text.find(tag) + tag.size();
  std::string line = text.substr(at, text.find('\n', at) - at);
  replaceAll(&line, "FILE", relative);
  replaceAll(&line, "DIR", kCorpusDir);
  return line;
}

class BadInputCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInputCorpus, CheckAndRunRefuseItWithTheSameLine) {
  const std::string file = GetParam();
  const std::string expected = expectedLine(file);
  ASSERT_NE(expected.find("TODO"), 0u) << file << ": fill in its # expect: line";
  // GIVEN the message names a file (this one or the vehicle it flies) and a line of it
  EXPECT_TRUE(std::regex_search(expected, std::regex("^[^ :]+\\.yaml:[0-9]+: "))) << expected;

  // WHEN it is checked, THEN it is bad with the expected message
  const Result check = quadsim({"check", file});
  EXPECT_EQ(check.exit_code, 2) << check.out << check.err;
  EXPECT_TRUE(matches(firstLine(check.out), "bad " + expected));
  EXPECT_EQ(check.err, "");

  // WHEN it is run, THEN it is refused with the same line, and no output folder appears
  TempDir dir;
  const Result run = quadsim({"run", file, "--out", dir.str("out"), "--quiet"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(matches(firstLine(run.err), expected));
  EXPECT_FALSE(fs::exists(dir.path() / "out")) << "a refused run made its output folder";
}

std::string caseName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = fs::path(info.param).stem().string();
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Files, BadInputCorpus, ::testing::ValuesIn(corpusCases()), caseName);

TEST(BadInputCorpusFiles, HelperVehiclesOfTheCorpusAreValidOrSayWhyNot) {
  // The vehicles the cases fly are good files, except the two whose own problem a case shows.
  for (const auto& e : fs::directory_iterator(fs::path(QUADSIM_SOURCE_DIR) / kCorpusDir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".vehicle.yaml") == std::string::npos) continue;
    const Result r = quadsim({"check", (fs::path(kCorpusDir) / name).string()});
    const bool bad_on_purpose = name == "long_name.vehicle.yaml" || name == "zero_axis.vehicle.yaml";
    EXPECT_EQ(r.exit_code, bad_on_purpose ? 2 : 0) << name << ": " << r.out;
  }
}

TEST(BadInputCorpusFiles, OpenLoopFliesAnAirframeNoControllerCould) {
  // The negative control of the airframe cases: all rotors ccw is refused for a controller,
  // not for open loop, which flies any airframe.
  TempDir dir;
  const std::string file = dir.str("ccw_open_loop.yaml");
  writeFile(file, "vehicle: " + (fs::path(QUADSIM_SOURCE_DIR) / kCorpusDir / "all_ccw.vehicle.yaml").string() +
                      "\nduration_s: 0.2\ncontroller: {type: open_loop}\n");
  const Result check = quadsim({"check", file});
  EXPECT_EQ(check.exit_code, 0) << check.out;
  const Result run = quadsim({"run", file, "--out", dir.str("out"), "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST(BadInputCorpusFiles, CheckReportsEveryFileAfterABadOne) {
  const std::string bad = std::string(kCorpusDir) + "/external_without_link.yaml";
  const Result r = quadsim({"check", bad, "scenarios/open_loop_hop.yaml", bad});
  EXPECT_EQ(r.exit_code, 2);
  const std::string line = "bad " + expectedLine(bad) + "\n";
  EXPECT_EQ(r.out, line + "ok  scenarios/open_loop_hop.yaml (scenario)\n" + line);
}

// ---------------------------------------------------------------------------- made files

// Both verbs refuse `file` with exit 2 and `expected` as first line; the run makes no folder.
void expectRefusedByBoth(const std::string& file, const std::string& expected) {
  const Result check = quadsim({"check", file});
  EXPECT_EQ(check.exit_code, 2) << check.out << check.err;
  EXPECT_EQ(firstLine(check.out), "bad " + expected);
  TempDir dir;
  const Result run = quadsim({"run", file, "--out", dir.str("out"), "--quiet"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(firstLine(run.err), expected);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(BadInputFiles, ADeviceIsNotReadButRefused) {
  // Without the check, /dev/zero is read until memory runs out.
  expectRefusedByBoth("/dev/zero", "/dev/zero: not a regular file (a character device)");
}

TEST(BadInputFiles, AFifoIsNotWaitedOnButRefused) {
  // Opening a FIFO without a writer blocks forever, unless it is opened without blocking.
  TempDir dir;
  const std::string fifo = dir.str("scenario.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expectRefusedByBoth(fifo, fifo + ": not a regular file (a FIFO)");
}

TEST(BadInputFiles, AFolderIsRefused) {
  TempDir dir;
  fs::create_directories(dir.path() / "flight.yaml");
  expectRefusedByBoth(dir.str("flight.yaml"), dir.str("flight.yaml") + ": not a regular file (a folder)");
}

TEST(BadInputFiles, AFileOverTheSizeLimitIsNotRead) {
  // 16 MiB and one byte of comment: refused by its size, before any of it is parsed.
  TempDir dir;
  const std::string big = dir.str("big.yaml");
  writeFile(big, "vehicle: iris\nduration_s: 1\n#" + std::string((16u << 20) + 1 - 30, 'x') + "\n");
  ASSERT_EQ(fs::file_size(big), (16u << 20) + 1);
  expectRefusedByBoth(big, big + ": is 16777217 bytes, more than the 16 MiB a YAML file may have");
}

}  // namespace
}  // namespace quadsim
