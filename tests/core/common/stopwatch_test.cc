#include "core/common/stopwatch.h"

#include <gtest/gtest.h>

namespace exomap::core {
namespace {

// Busy-waits (no sleep) until the steady clock has moved by at least `d`.
void SpinFor(std::chrono::steady_clock::duration d) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < until) {
  }
}

TEST(Stopwatch, MeasuresAtLeastTheTimeThatPassed) {
  const Stopwatch watch;
  SpinFor(std::chrono::milliseconds(2));
  EXPECT_GE(watch.Milliseconds(), 2.0);
  EXPECT_GE(watch.Seconds(), 0.002);
}

TEST(Stopwatch, SecondsAndMillisecondsAgree) {
  const Stopwatch watch;
  SpinFor(std::chrono::milliseconds(1));
  const double seconds = watch.Seconds();
  const double ms = watch.Milliseconds();
  EXPECT_LE(seconds * 1000.0, ms);  // read later, so never less
}

TEST(Stopwatch, RestartStartsFromZeroAgain) {
  const Stopwatch since_start;
  Stopwatch watch;
  SpinFor(std::chrono::milliseconds(3));
  watch.Restart();
  const double restarted = watch.Milliseconds();
  EXPECT_LT(restarted + 3.0, since_start.Milliseconds());  // read later, started 3 ms earlier
}

}  // namespace
}  // namespace exomap::core
