// CsvRow prints numbers through its own fast path; std::to_chars is the reference.
#include "engine/core/output_file.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <random>
#include <string>

namespace quadsim {
namespace {

std::string reference(double v, int decimals) {
  char buf[400];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  std::string s(buf, res.ptr);
  // CsvRow prints values that round to zero without a sign.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string printed(double v, int decimals) {
  CsvRow row;
  std::string s(row.add(v, decimals).finish());
  s.pop_back();  // the newline
  return s;
}

TEST(CsvRow, FixedDecimalsEqualToChars) {
  // GIVEN values over twenty decades, both signs, every precision the log uses and more
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 8);
  for (int k = 0; k < 20000; ++k) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    for (int d = 0; d <= 9; ++d) {
      // Halfway cases may round either way between the two methods; skip exact ties.
      const double scaled = v * std::pow(10.0, d);
      if (std::abs(scaled - std::floor(scaled) - 0.5) < 1e-6) continue;
      ASSERT_EQ(printed(v, d), reference(v, d)) << "value " << v << " decimals " << d;
    }
  }
}

TEST(CsvRow, TiesRoundAwayFromZero) {
  EXPECT_EQ(printed(0.125, 2), "0.13");  // 12.5 exactly
  EXPECT_EQ(printed(-0.125, 2), "-0.13");
  EXPECT_EQ(printed(2.5, 0), "3");
  EXPECT_EQ(printed(-2.5, 0), "-3");
  EXPECT_EQ(printed(0.49999999999999994, 0), "0");  // x + 0.5 would make it 1
  EXPECT_EQ(printed(-0.49999999999999994, 0), "0");
  EXPECT_EQ(printed(4503599627370495.5, 0), "4503599627370496");  // 2^52 - 0.5
}

TEST(CsvRow, EdgeValues) {
  EXPECT_EQ(printed(0.0, 4), "0.0000");
  EXPECT_EQ(printed(-0.0, 3), "0.000");
  EXPECT_EQ(printed(-0.00004, 4), "0.0000");
  EXPECT_EQ(printed(-0.00006, 4), "-0.0001");
  EXPECT_EQ(printed(9.99996, 4), "10.0000");
  EXPECT_EQ(printed(123.0, 0), "123");
  EXPECT_EQ(printed(-7.5e-1, 1), "-0.8");
  EXPECT_EQ(printed(1e17, 2), "100000000000000000.00");  // beyond the fast path
  EXPECT_EQ(printed(std::nan(""), 3), "nan");
  EXPECT_EQ(printed(-INFINITY, 3), "-inf");
  CsvRow row;
  EXPECT_EQ(row.add(1.5, 1).add("a,b").add(2.0, 0).finish(), "1.5,\"a,b\",2\n");
  row.clear();
  EXPECT_EQ(row.add("say \"hi\"").add(-3.25, 2).finish(), "\"say \"\"hi\"\"\",-3.25\n");
}

TEST(CsvRow, LongRowsGrowAndClearStartsAfresh) {
  // Far past the first storage: every field arrives, in order, and clear() empties the row.
  CsvRow row;
  std::string expected;
  for (int i = 0; i < 2000; ++i) {
    row.add(i * 0.5 - 300, 3).add(std::string(i % 7, 'x'));
    if (i > 0) expected += ',';
    expected.append(reference(i * 0.5 - 300, 3)).append(",").append(std::string(i % 7, 'x'));
  }
  EXPECT_EQ(row.finish(), expected + "\n");
  row.clear();
  EXPECT_EQ(row.add(1.0, 1).finish(), "1.0\n");
}

}  // namespace
}  // namespace quadsim
