// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What a run costs the machine, for reports and benchmarks.

namespace interlock::util {

/// Peak resident set size of this process so far [MB = 2^20 bytes] (getrusage ru_maxrss).
double peakRssMb();
/// CPU seconds this process has used so far, all its threads together (CLOCK_PROCESS_CPUTIME_ID):
/// a case's cost in core-seconds even when other processes share the cores.
double processCpuSeconds();

}  // namespace interlock::util
