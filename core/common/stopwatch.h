#pragma once
// Elapsed time on the steady clock, for the timings that diagnostics and logs report.

#include <chrono>

namespace exomap::core {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;

  // Starts timing now.
  Stopwatch() : start_(Clock::now()) {}

  // Seconds since construction or the last Restart().
  double Seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  // Milliseconds since construction or the last Restart().
  double Milliseconds() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }

  // Starts timing again from now.
  void Restart() { start_ = Clock::now(); }

 private:
  Clock::time_point start_;
};

}  // namespace exomap::core
