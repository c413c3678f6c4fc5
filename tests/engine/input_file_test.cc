// Opening the files a user names (engine/config/input_file.h): regular files only, up to a
// size limit, never blocking on a FIFO, with messages that name the file.
#include "engine/config/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>
#include <string>

#include "engine/config/config_node.h"
#include "engine/core/errors.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {
using test::TempDir;
using test::writeFile;

std::string inputError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(InputFile, ReadsARegularFileWhole) {
  TempDir dir;
  writeFile(dir.path() / "a.yaml", "name: a\n");
  EXPECT_EQ(readInputFile(dir.str("a.yaml"), 100, "YAML file"), "name: a\n");
  EXPECT_NO_THROW(checkInputFile(dir.str("a.yaml"), 100, "log"));
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  TempDir dir;
  EXPECT_EQ(inputError([&] { readInputFile(dir.path().string(), 100, "YAML file"); }),
            dir.path().string() + ": not a regular file (a folder)");
  EXPECT_EQ(inputError([] { readInputFile("/dev/zero", 100, "YAML file"); }),
            "/dev/zero: not a regular file (a character device)");
  // GIVEN a FIFO nobody writes to, WHEN it is read, THEN it is refused at once (opening it
  // for reading the ordinary way waits for a writer forever).
  const std::string fifo = dir.str("pipe.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(inputError([&] { readInputFile(fifo, 100, "YAML file"); }), fifo + ": not a regular file (a FIFO)");
  EXPECT_EQ(inputError([&] { checkInputFile(fifo, 100, "log"); }), fifo + ": not a regular file (a FIFO)");
}

TEST(InputFile, RefusesAFileOverTheLimitBeforeReadingIt) {
  TempDir dir;
  writeFile(dir.path() / "big.csv", std::string(2049, 'x'));
  EXPECT_EQ(inputError([&] { readInputFile(dir.str("big.csv"), 2048, "log"); }),
            dir.str("big.csv") + ": is 2049 bytes, more than the 2 KiB a log may have");
  EXPECT_EQ(inputError([&] { checkInputFile(dir.str("big.csv"), 2048, "log"); }),
            dir.str("big.csv") + ": is 2049 bytes, more than the 2 KiB a log may have");
  writeFile(dir.path() / "fits.csv", std::string(2048, 'x'));
  EXPECT_EQ(readInputFile(dir.str("fits.csv"), 2048, "log").size(), 2048u);
}

TEST(InputFile, AFileWhoseSizeReadsZeroIsStillBounded) {
  // /proc files report size 0 and have content: the limit holds for what is read.
  EXPECT_EQ(inputError([] { readInputFile("/proc/self/maps", 16, "YAML file"); }),
            "/proc/self/maps: is longer than the 16 bytes a YAML file may have");
}

TEST(InputFile, AMissingFileKeepsTheShortMessage) {
  EXPECT_EQ(inputError([] { readInputFile("no/such.yaml", 100, "YAML file"); }), "no/such.yaml: cannot open file");
}

TEST(InputFile, LimitsAreStatedInWholeUnits) {
  EXPECT_EQ(describeBytes(kMaxYamlFileBytes), "16 MiB");
  EXPECT_EQ(describeBytes(kMaxLogFileBytes), "1 GiB");
  EXPECT_EQ(describeBytes(2048), "2 KiB");
  EXPECT_EQ(describeBytes(1000), "1000 bytes");
}

TEST(InputFile, ConfigNodeLoadFileReadsThroughIt) {
  EXPECT_EQ(inputError([] { ConfigNode::loadFile("/dev/zero"); }), "/dev/zero: not a regular file (a character device)");
}

}  // namespace
}  // namespace quadsim
