#include "tests/test_support.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/core/errors.h"

namespace quadsim::test {

TempDir::TempDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "quadsim_test_XXXXXX").string();
  if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = templ;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const std::filesystem::path& p, const std::string& text) {
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string sourcePath(const std::string& relative) {
  return (std::filesystem::path(QUADSIM_SOURCE_DIR) / relative).string();
}

Result quadsim(const std::vector<std::string>& args) {
  TempDir capture;
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string cmd = "cd ";
  cmd.append(shellQuote(QUADSIM_SOURCE_DIR)).append(" && ").append(shellQuote(QUADSIM_BINARY));
  for (const std::string& a : args) cmd.append(" ").append(shellQuote(a));
  cmd.append(" >").append(shellQuote(capture.str("out")));
  cmd.append(" 2>").append(shellQuote(capture.str("err")));
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readFile(capture.path() / "out");
  r.err = readFile(capture.path() / "err");
  return r;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
  return fields;
}

size_t Csv::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("no column " + name);
}

Csv parseCsv(const std::string& text) {
  Csv csv;
  const std::vector<std::string> lines = splitLines(text);
  if (lines.empty()) return csv;
  csv.header = splitCsv(lines[0]);
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<double> row;
    for (const std::string& f : splitCsv(lines[i])) row.push_back(std::stod(f));
    csv.rows.push_back(row);
  }
  return csv;
}

std::string inputError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return std::string("(not an InputError: ") + e.what() + ")";
  }
  return "(no error)";
}

std::string editedLines(const std::vector<std::string>& base, const std::map<int, std::string>& edits,
                        const std::vector<std::string>& extra) {
  std::string out;
  for (size_t i = 0; i < base.size(); ++i) {
    const auto it = edits.find(static_cast<int>(i) + 1);
    out += (it == edits.end() ? base[i] : it->second) + "\n";
  }
  for (const std::string& line : extra) out += line + "\n";
  return out;
}

}  // namespace quadsim::test
