// TickPeriod (engine/tick_period.h) answers tick % period == 0 for any sequence of ticks.
#include "engine/core/tick_period.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace quadsim {
namespace {

// Every answer against the modulo, over ticks that step by one, repeat, jump forward past
// several multiples, go back, and start negative.
TEST(TickPeriod, AgreesWithTheModuloOnAnyTickSequence) {
  for (const int64_t period : {int64_t{1}, int64_t{2}, int64_t{3}, int64_t{10}, int64_t{97}}) {
    TickPeriod p(period);
    std::vector<int64_t> ticks;
    for (int64_t t = -5; t < 300; ++t) ticks.push_back(t);             // consecutive
    for (int64_t t = 300; t < 2000; t += 7) ticks.push_back(t);        // jumps of 7
    for (int64_t t = 2000; t < 3000; t += 10) ticks.push_back(t);      // onto multiples of 10
    for (int64_t t : {int64_t{2999}, int64_t{2999}, int64_t{3000}, int64_t{3000}, int64_t{100},
                      int64_t{0}, int64_t{0}, int64_t{5}, int64_t{1000000}, int64_t{1000001}})
      ticks.push_back(t);  // repeats, backwards, far ahead
    for (const int64_t t : ticks) ASSERT_EQ(p.due(t), t % period == 0) << "period " << period << ", tick " << t;
  }
}

}  // namespace
}  // namespace quadsim
