// Numbers in messages and event details: the shortest form with 6 significant digits, as
// printf's %g writes it ("0.5", "1e-06", "1.23457e+07"). Log columns use CsvRow instead.
#pragma once

#include <span>
#include <string>

namespace quadsim {

std::string formatNumber(double v);

/// The values separated by one space: "0.5 0.5 0 1".
std::string joinNumbers(std::span<const double> values);

}  // namespace quadsim
