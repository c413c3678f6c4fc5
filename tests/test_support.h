// Helpers the test suites share (library quadsim_test_support): a temporary folder,
// whole-file reads and writes, running the quadsim binary, splitting text and CSV, the
// message of an InputError, and files made from a list of lines with some edited.
// Vehicles for tests are in tests/test_vehicles.h.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace quadsim::test {

/// A fresh, empty folder under the system temp dir, removed with everything in it when the
/// test ends.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& child) const { return (path_ / child).string(); }

 private:
  std::filesystem::path path_;
};

/// The whole file, "" if it cannot be read.
std::string readFile(const std::filesystem::path& p);

/// Writes `text` to `p`, creating its folder if needed.
void writeFile(const std::filesystem::path& p, const std::string& text);

/// Single-quotes an argument for /bin/sh.
std::string shellQuote(const std::string& s);

/// The path of `relative` in the source tree (QUADSIM_SOURCE_DIR).
std::string sourcePath(const std::string& relative);

struct Result {
  int exit_code = -1;  // 128 + signal when the program was killed
  std::string out;
  std::string err;
};

/// Runs `quadsim ARGS...` with the source tree as working directory (so relative paths like
/// scenarios/open_loop_hop.yaml name the shipped files), stdout and stderr captured.
Result quadsim(const std::vector<std::string>& args);

/// The lines of `text`, without their newlines.
std::vector<std::string> splitLines(const std::string& text);

/// The comma-separated fields of one line (no quoting: quadsim's numeric CSV).
std::vector<std::string> splitCsv(const std::string& line);

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A numeric CSV file (log.csv) with its header for look-ups by column name; "nan" reads
/// as NaN.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;

  /// The index of column `name`; throws std::runtime_error if there is none.
  size_t column(const std::string& name) const;
  double at(size_t row, const std::string& name) const { return rows.at(row).at(column(name)); }
};

/// Parses CSV text whose first line is the header and every other line numbers.
Csv parseCsv(const std::string& text);

/// Runs `f` and returns the text of the InputError it throws, "(no error)" if none. Any
/// other exception fails the test (bad input must map to exit code 2) and returns
/// "(not an InputError: <its text>)".
std::string inputError(const std::function<void()>& f);

/// `base` one line each, with lines replaced (1-based; "" blanks one and keeps the
/// numbering) and `extra` lines appended after the last, so that a test knows the line
/// number of every key.
std::string editedLines(const std::vector<std::string>& base, const std::map<int, std::string>& edits,
                        const std::vector<std::string>& extra = {});

}  // namespace quadsim::test
