#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The CI tiers after the default suite (README, second command; .ci/run). Measured costs on the
# 2-core VM: docs/reliability.md.
#   1. sanitizers: gcc AddressSanitizer + UndefinedBehaviorSanitizer (-DINTERLOCK_SANITIZE=ON,
#      -O1 with assertions) into build-asan. Under it the physics runs 15-70x slower, so CI runs
#      the tests that took <= 0.5 s in the default run just before (build/Testing's cost data:
#      191 of 231 tests), which keeps all of CI within 45 min; `tests/tiers/sanitize.sh asan`
#      runs the whole suite, `... tsan` the threaded tests under ThreadSanitizer.
#   2. fuzz: every target of tests/fuzz for FUZZ_BUDGET_S seconds (default 10), clang libFuzzer
#      build in build-fuzz; a finding fails the tier and is kept in the corpus.
# usage: tests/tiers/ci_tiers.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
t0=$(date +%s)
INTERLOCK_BUILD_DIR=build-asan INTERLOCK_EXTRA_PKGS="clang libclang-rt-14-dev libomp-14-dev" \
  INTERLOCK_CMAKE_ARGS="-DINTERLOCK_SANITIZE=ON -DINTERLOCK_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS_RELEASE=-O1" bash setup.sh
t1=$(date +%s)
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
costs=build/Testing/Temporary/CTestCostData.txt
if [ -f "$costs" ]; then
  # Lines are "NAME RUNS COST" (a parameterised test's NAME goes on with "# GetParam() = ..."):
  # prefixes, as ctest's (CMake) regex has no anchors inside a group.
  slow=$(awk '/^---/ { exit } NF >= 3 && ($NF > 0.5 || $(NF - 1) == 0) { printf "%s^%s", sep, $1; sep = "|" }' "$costs")
  echo "ci_tiers: under ASan+UBSan, all but the $(awk '/^---/ { exit } NF >= 3 && ($NF > 0.5 || $(NF - 1) == 0)' "$costs" | wc -l) tests that took > 0.5 s (or never ran)"
  ctest --test-dir build-asan --output-on-failure -j2 -LE "science|kill" -E "$slow"
else
  ctest --test-dir build-asan --output-on-failure -j2 -L "unit|regression" -E "^cli\.(diagnose|sweep)|BedPrepare|Triaxial"
fi
t2=$(date +%s)
bash tests/fuzz/run_fuzz.sh "${FUZZ_BUDGET_S:-10}"
t3=$(date +%s)
echo "ci_tiers: ASan+UBSan build $((t1 - t0)) s, tests under it $((t2 - t1)) s, fuzz build and run $((t3 - t2)) s"
