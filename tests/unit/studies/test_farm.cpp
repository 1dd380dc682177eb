// SPDX-License-Identifier: GPL-3.0-or-later
// The local farm hands the cores of workers that have run out of tasks to the tasks still
// running (farmThreadsNow), and nothing else changes a task's threads.
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "studies/sweep/farm.hpp"

namespace interlock::studies {
namespace {

/// What the tasks saw, in memory the forked workers share with the test.
struct Seen {
  std::atomic<int> first[4];  ///< farmThreadsNow(base) when task i started
  std::atomic<int> last[4];   ///< ... when it ended (after waiting for the others to end)
};

Seen* sharedSeen() {
  void* mem = mmap(nullptr, sizeof(Seen), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  EXPECT_NE(mem, MAP_FAILED);
  return new (mem) Seen{};  // value-initialised: every counter 0
}

/// Polls farmThreadsNow(base) for up to 20 s until it returns `want`; the last value seen.
int waitFor(int base, int want) {
  int t = farmThreadsNow(base);
  for (int k = 0; k < 2000 && t != want; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    t = farmThreadsNow(base);
  }
  return t;
}

TEST(Farm, OutsideAFarmACaseKeepsItsConfiguredThreads) {
  EXPECT_EQ(farmThreadsNow(3), 3);
  EXPECT_EQ(farmThreadsNow(1), 1);
  EXPECT_EQ(farmThreadsNow(0), 1);
}

TEST(Farm, TheLastRunningCaseGetsTheCoresOfWorkersWithNoCaseLeft) {
  Seen* seen = sharedSeen();
  auto farm = Farm::make(2);
  // Task 0 ends at once; task 1 waits until its worker is the only one left, which gives it the
  // other worker's threads: 2 jobs x 3 threads / 1 running = 6.
  const int failed = farm->run(
      2,
      [&](int i) {
        seen->first[i] = farmThreadsNow(3);
        seen->last[i] = i == 0 ? farmThreadsNow(3) : waitFor(3, 6);
        return true;
      },
      "farm test");
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(seen->last[1].load(), 6) << "the worker left running never got the finished worker's threads";
  EXPECT_EQ(seen->first[0].load(), 3) << "with both workers running, a case keeps its own threads";
  EXPECT_EQ(seen->last[0].load(), 3);
  munmap(seen, sizeof(Seen));
}

TEST(Farm, OneCaseOnTwoJobsGetsBothJobsThreads) {
  // Fewer cases than jobs: the cores of the job that never starts go to the case that runs.
  Seen* seen = sharedSeen();
  auto farm = Farm::make(2);
  EXPECT_EQ(farm->run(1, [&](int i) { return seen->first[i] = farmThreadsNow(1), true; }, "farm test"), 0);
  EXPECT_EQ(seen->first[0].load(), 2);
  munmap(seen, sizeof(Seen));
}

TEST(Farm, OneJobRunsInThisProcessWithItsOwnThreads) {
  auto farm = Farm::make(1);
  int t = 0;
  EXPECT_EQ(farm->run(1, [&](int) { return t = farmThreadsNow(2), true; }, "farm test"), 0);
  EXPECT_EQ(t, 2);
}

}  // namespace
}  // namespace interlock::studies
