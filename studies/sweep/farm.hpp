// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Task farm for sweeps: runs tasks 0..n-1 over workers that each take the next free task
/// (a shared counter), so long and short cases balance themselves.
///  - One machine: `jobs` worker processes forked from this one (a counter in shared memory).
///    Processes, not threads: each case has its own OpenMP team, memory and peak-RSS figure.
///    The parent never runs OpenMP itself (libgomp is not fork-safe once its pool exists).
///  - MPI (launched by mpirun / srun with more than one rank; OpenMPI): every rank is a worker;
///    the counter is an MPI-3 window on rank 0 updated with MPI_Fetch_and_op.
/// Which worker ran which task does not change any result: every case is deterministic.
#include <functional>
#include <memory>
#include <string>

namespace interlock::studies {

class Farm {
 public:
  virtual ~Farm() = default;
  /// Runs task(i) for every i in [0, n) on the workers; `task` returns false on failure (it
  /// reports its own error). Every process returns the number of failed tasks (a worker that
  /// died counts its unfinished tasks as failed). `what` labels progress lines.
  virtual int run(int n, const std::function<bool(int)>& task, const std::string& what) = 0;
  /// The process that merges results (the parent, or MPI rank 0).
  virtual bool root() const = 0;
  virtual int workers() const = 0;
  virtual std::string describe() const = 0;
  /// OpenMP threads per case: `configured` when > 0; else, when several local jobs share this
  /// machine, their share of its cores; else 0 (each case keeps its config's).
  int threadsPerCase(int configured) const;
  /// MPI when this process was started by mpirun with more than one rank (and the build has
  /// MPI), else local processes (`jobs` at once; 1: in this process, no fork).
  static std::unique_ptr<Farm> make(int jobs);
};

/// OpenMP threads a running case may use now. In a local farm's worker process: `base` (the
/// case's configured threads), or, once other workers have run out of tasks, the threads they
/// no longer use shared among the workers still running (jobs x base / running, rounded down),
/// so the last cases of a sweep do not leave cores idle. Anywhere else (one job in this process,
/// MPI ranks, not in a farm): `base`. A case may change its thread count between steps: results
/// are the same bits at any thread count (integrate/world.hpp).
int farmThreadsNow(int base);

/// True when this build has MPI.
bool farmHasMpi();

}  // namespace interlock::studies
