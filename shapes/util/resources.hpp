// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What a run costs the machine, for reports and benchmarks.

namespace interlock::util {

/// Peak resident set size of this process so far [MB = 2^20 bytes] (getrusage ru_maxrss).
double peakRssMb();

}  // namespace interlock::util
