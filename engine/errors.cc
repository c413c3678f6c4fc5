#include "engine/errors.h"

namespace quadsim {
namespace {
std::string formatInputError(const std::string& file, int line, const std::string& key,
                             const std::string& problem) {
  std::string out;
  out.append(file);
  if (line > 0) out.append(":").append(std::to_string(line));
  out.append(": ");
  if (!key.empty()) out.append(key).append(": ");
  out.append(problem);
  return out;
}
}  // namespace

InputError::InputError(const std::string& file, int line, const std::string& key,
                       const std::string& problem)
    : std::runtime_error(formatInputError(file, line, key, problem)),
      file_(file),
      line_(line),
      key_(key),
      problem_(problem) {}

namespace internal {
void demandFailed(const char* cond, const char* file, int line) {
  throw std::logic_error(std::string("internal error: ") + cond + " failed at " + file + ":" +
                         std::to_string(line));
}
}  // namespace internal
}  // namespace quadsim
