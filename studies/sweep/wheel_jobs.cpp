// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/sweep/wheel_jobs.hpp"

#include <iostream>

#include "shapes/util/clock.hpp"
#include "studies/sweep/farm.hpp"

namespace interlock::studies {

int runWheelSweepJobs(const WheelRunConfig& c, bool resume) {
  if (c.jobs <= 1 || c.stop_after_steps > 0) return runWheelSweep(c, resume);
  const util::Stopwatch t0;
  auto farm = Farm::make(c.jobs);
  // The bed in a worker too: the parent must not start OpenMP before it forks the case workers
  // (farm.hpp). One bed, so it gets every core.
  {
    WheelRunConfig b = c;
    b.threads = c.threads * farm->workers();
    if (farm->run(1, [&](int) { return !ensureBed(b, resume).empty(); }, "bed") > 0)
      throw std::runtime_error("interlock wheel: the bed could not be prepared (see the message above)");
  }
  const std::string bed_path = bedPath(c);  // what the worker's ensureBed returned
  WheelRunConfig cc = c;
  cc.threads_now = farmThreadsNow;  // the last cases get the cores of workers with none left
  const auto cases = wheelCases(c);
  if (farm->root())
    std::cerr << "interlock wheel: " << cases.size() << " cases on " << farm->describe() << ", " << c.threads
              << " thread(s) each\n";
  // Each case writes its own folder (summary.json last); the parent reads them back. Results do
  // not depend on which worker ran a case, nor on the thread count.
  const int failed = farm->run(
      static_cast<int>(cases.size()),
      [&](int k) {
        const auto& kc = cases[k];
        if (resume && caseFinished(kc.dir)) {
          std::cerr << kc.label << " finished earlier: " << kc.dir << "/summary.json\n";
          return true;
        }
        const CaseResult r = runWheelCase(cc, bed_path, kc.slip, kc.omega, kc.dir, resume, kc.label);
        std::cerr << kc.label << " done in " << util::timeText(r.wall_s) << "\n";
        return true;
      },
      "cases");
  if (!farm->root()) return 0;
  if (failed > 0)
    throw std::runtime_error("interlock wheel: " + std::to_string(failed) +
                             " case(s) failed (messages above); finished cases are kept, rerun with --resume");
  std::vector<CaseResult> res;
  for (const auto& kc : cases) res.push_back(readCaseSummary(kc.dir));
  return writeWheelSweep(c, res, bed_path, t0.seconds());
}

}  // namespace interlock::studies
