// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Wall-clock time for progress lines, reports and cost figures (never for results: nothing a
/// simulation computes may depend on it).
#include <chrono>
#include <string>

namespace interlock::util {

/// Seconds of wall time since construction or the last restart().
class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  void restart() { t0_ = std::chrono::steady_clock::now(); }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// "42 s", "3.5 min", "2.1 h": durations in progress lines and reports.
std::string timeText(double seconds);

}  // namespace interlock::util
