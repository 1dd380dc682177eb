// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock wheel` with `jobs` > 1: the sweep's cases as a task farm (forked processes, or MPI
/// ranks under mpirun), each case with `threads` threads, the bed first on all of them. The same
/// outputs as the sequential sweep, bit for bit (results depend neither on the worker nor on the
/// thread count); on 2 cores, 2 cases at 1 thread each beat 1 case at 2 threads (the pair loop
/// of a 2,000-grain bed gains only ~1.3x from a second thread).
#include "studies/run/wheel_study.hpp"

namespace interlock::studies {

/// jobs <= 1 or stop_after_steps > 0: runWheelSweep itself.
int runWheelSweepJobs(const WheelRunConfig& c, bool resume);

}  // namespace interlock::studies
