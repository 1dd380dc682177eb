// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/sweep/farm.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "shapes/util/clock.hpp"
#include "studies/run/bed_study.hpp"

#ifdef INTERLOCK_HAVE_MPI
#include <mpi.h>
#endif

namespace interlock::studies {

int Farm::threadsPerCase(int configured) const {
  if (configured > 0) return configured;
  if (workers() > 1 && describe().find("MPI") == std::string::npos)
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / workers());
  return 0;
}

namespace {

/// The counters a local farm's workers share (in memory mapped before the fork).
struct Shared {
  std::atomic<int> next, done, failed;
  std::atomic<int> running;  ///< workers still taking tasks (a worker leaves when none is left)
};
/// Set in a local farm's worker process only: its farm's counters, and how many workers it
/// started with (the thread budget is theirs: jobs x a case's threads).
const Shared* g_shared = nullptr;
int g_jobs = 0;

void progressLine(const std::string& what, int done, int n, const util::Stopwatch& t0) {
  const double el = t0.seconds();
  std::fprintf(stderr, "[%s] %d of %d done in %s, about %s left\n", what.c_str(), done, n, util::timeText(el).c_str(),
               util::timeText(done > 0 ? el * (n - done) / done : 0).c_str());
}

/// Runs a task, turning an escaped exception into a failure (the task should report its own).
bool guarded(const std::function<bool(int)>& task, int i, const std::string& what) {
  try {
    return task(i);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[%s] task %d failed: %s\n", what.c_str(), i, e.what());
    return false;
  }
}

class LocalFarm final : public Farm {
 public:
  explicit LocalFarm(int jobs) : jobs_(jobs) {}
  bool root() const override { return true; }
  int workers() const override { return jobs_; }
  std::string describe() const override {
    return jobs_ == 1 ? "1 job (in this process)" : std::to_string(jobs_) + " jobs (processes) on this machine";
  }
  int run(int n, const std::function<bool(int)>& task, const std::string& what) override {
    const util::Stopwatch t0;
    if (n <= 0) return 0;
    if (jobs_ == 1) {
      int failed = 0;
      for (int i = 0; i < n; ++i) {
        if (!guarded(task, i, what)) ++failed;
        progressLine(what, i + 1, n, t0);
      }
      return failed;
    }
    void* mem = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) throw std::runtime_error("Farm: cannot map shared memory for the task counter");
    auto* sh = new (mem) Shared{};
    const int nw = std::min(jobs_, n);
    sh->next = 0, sh->done = 0, sh->failed = 0, sh->running = nw;
    std::fflush(stdout), std::fflush(stderr);
    std::cout.flush(), std::cerr.flush();
    const pid_t parent = getpid();
    std::vector<pid_t> kids;
    for (int k = 0; k < nw; ++k) {
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("Farm: fork failed (too many processes?)");
      if (pid == 0) {
        // A worker dies with its parent: a killed study must not leave workers writing into the
        // folders its resumed run is about to use.
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);  // the parent died before prctl took effect
        g_shared = sh, g_jobs = jobs_;
        for (int i; (i = sh->next.fetch_add(1)) < n;) {
          if (!guarded(task, i, what)) sh->failed.fetch_add(1);
          progressLine(what, sh->done.fetch_add(1) + 1, n, t0);
        }
        // No task left for this worker: its cores go to the cases still running.
        sh->running.fetch_sub(1);
        std::cout.flush(), std::cerr.flush();
        std::fflush(nullptr);
        _exit(0);  // not exit(): the parent's atexit handlers and static destructors are not ours to run
      }
      kids.push_back(pid);
    }
    bool died = false;
    // Reap workers in the order they end, not the order they started: a worker killed while
    // others wait on its work (a bed it was preparing) must stop being a zombie at once, so that
    // their liveness check (kill(pid, 0) == ESRCH) sees it is gone instead of waiting forever.
    for (size_t left = kids.size(); left > 0;) {
      int st = 0;
      const pid_t p = waitpid(-1, &st, 0);
      if (p < 0) {
        if (errno == EINTR) continue;
        break;
      }
      if (std::find(kids.begin(), kids.end(), p) == kids.end()) continue;
      --left;
      if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        died = true;
        std::fprintf(stderr, "[%s] a worker process ended abnormally (%s %d)\n", what.c_str(),
                     WIFSIGNALED(st) ? "signal" : "status", WIFSIGNALED(st) ? WTERMSIG(st) : WEXITSTATUS(st));
      }
    }
    int failed = sh->failed.load();
    // A dead worker's task never reached 'done'.
    if (died) failed += n - sh->done.load();
    munmap(mem, sizeof(Shared));
    return failed;
  }

 private:
  int jobs_;
};

#ifdef INTERLOCK_HAVE_MPI
class MpiFarm final : public Farm {
 public:
  MpiFarm() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiFarm() override { MPI_Finalize(); }
  bool root() const override { return rank_ == 0; }
  int workers() const override { return size_; }
  std::string describe() const override { return "MPI, " + std::to_string(size_) + " ranks (this is rank " + std::to_string(rank_) + ")"; }
  int run(int n, const std::function<bool(int)>& task, const std::string& what) override {
    const util::Stopwatch t0;
    int* base = nullptr;
    MPI_Win win;
    // Counters on rank 0: next task, tasks done.
    MPI_Win_allocate(rank_ == 0 ? 2 * sizeof(int) : 0, sizeof(int), MPI_INFO_NULL, MPI_COMM_WORLD, &base, &win);
    if (rank_ == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
      base[0] = 0, base[1] = 0;
      MPI_Win_unlock(0, win);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    auto fetchAdd = [&](int slot) {
      const int one = 1;
      int old = 0;
      MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
      MPI_Fetch_and_op(&one, &old, MPI_INT, 0, slot, MPI_SUM, win);
      MPI_Win_unlock(0, win);
      return old;
    };
    int failed_here = 0;
    for (int i; (i = fetchAdd(0)) < n;) {
      if (!guarded(task, i, what + " rank " + std::to_string(rank_))) ++failed_here;
      progressLine(what, fetchAdd(1) + 1, n, t0);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_free(&win);
    int failed = 0;
    MPI_Allreduce(&failed_here, &failed, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    return failed;
  }

 private:
  int rank_ = 0, size_ = 1;
};
#endif

/// World size announced by the launcher (OpenMPI, PMIx, Slurm), or 0 when not launched by one.
int launcherSize() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return 0;
}

}  // namespace

int farmThreadsNow(int base) {
  base = std::max(1, base);
  if (!g_shared) return base;
  const int running = std::max(1, g_shared->running.load(std::memory_order_relaxed));
  return std::max(base, g_jobs * base / running);
}

bool farmHasMpi() {
#ifdef INTERLOCK_HAVE_MPI
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Farm> Farm::make(int jobs) {
  if (jobs < 1) throw std::invalid_argument("jobs must be >= 1");
  const int ranks = launcherSize();
  if (ranks > 1) {
#ifdef INTERLOCK_HAVE_MPI
    return std::make_unique<MpiFarm>();
#else
    throw std::runtime_error("started by an MPI launcher with " + std::to_string(ranks) +
                             " ranks, but this build has no MPI: every rank would run every case. Install "
                             "libopenmpi-dev (setup.sh does) and rebuild, or run without mpirun (--jobs K)");
#endif
  }
  return std::make_unique<LocalFarm>(jobs);
}

}  // namespace interlock::studies
