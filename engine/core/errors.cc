#include "engine/core/errors.h"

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
void requireSetting(bool ok, const char* owner, const char* field, double value,
                    const char* expected) {
  if (ok) return;
  std::string msg(owner);
  msg.append(field).append(": expected ").append(expected).append(", got ");
  msg.append(std::to_string(value));
  throw std::invalid_argument(msg);
}

}  // namespace quadsim
