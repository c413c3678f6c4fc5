// Error types that map to quadsim's exit codes (DESIGN.md §5).
#pragma once

#include <stdexcept>
#include <string>

namespace quadsim {

/// Bad user input (exit code 2). The message reads `file:line: key: problem`, or
/// `file: key: problem` when no line is known (a value set from the command line).
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& key,
             const std::string& problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string problem_;
};

/// A failure while running (exit code 3): a diverged state, a silent peer.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Range check of one numeric setting of a config struct: throws std::invalid_argument
/// "<owner><field>: expected <expected>, got <value>" unless ok. Callers turn that into an
/// InputError at the file and key the value came from.
void requireSetting(bool ok, const char* owner, const char* field, double value,
                    const char* expected);

/// Always-on check of quadsim's own invariants (not user input): throws std::logic_error
/// naming the condition, in release builds too.
#define QUADSIM_DEMAND(cond)                                                        \
  do {                                                                              \
    if (!(cond)) ::quadsim::internal::demandFailed(#cond, __FILE__, __LINE__);     \
  } while (0)

namespace internal {
[[noreturn]] void demandFailed(const char* cond, const char* file, int line);
}  // namespace internal

}  // namespace quadsim
