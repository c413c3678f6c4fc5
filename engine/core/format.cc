#include "engine/core/format.h"

#include <locale>
#include <sstream>

namespace quadsim {

std::string formatNumber(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());  // a decimal point whatever the user's locale
  out << v;
  return out.str();
}

std::string joinNumbers(std::span<const double> values) {
  std::string out;
  for (size_t i = 0; i < values.size(); ++i) out.append(i ? " " : "").append(formatNumber(values[i]));
  return out;
}

}  // namespace quadsim
