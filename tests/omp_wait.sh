#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# ctest `cli.openmp_waits_are_bounded_unless_the_user_sets_them`: the CLI runs itself once more
# with GOMP_SPINCOUNT=1000 when neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set (libgomp's
# default spin made runs 7-32x slower beside other busy processes: docs/engine.md), runs its
# command once, and leaves a user's own setting alone. libgomp prints its settings each time it
# loads (OMP_DISPLAY_ENV=verbose), so the number of prints counts the program images.
# usage: tests/omp_wait.sh INTERLOCK_CLI
set -uo pipefail
CLI=$1
fails=0
fail() { echo "omp_wait: FAIL: $*"; fails=$((fails + 1)); }
spins() { grep -o "GOMP_SPINCOUNT = '[0-9]*'" "$1" | grep -o "[0-9]*" | tr '\n' ' '; }

env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose "$CLI" --help > out.txt 2> err.txt ||
  fail "--help exited $? without a user setting"
[ "$(spins err.txt)" = "300000 1000 " ] || fail "without a user setting: libgomp loaded with spin counts '$(spins err.txt)', want '300000 1000 ' (the default, then the CLI's)"
[ "$(grep -c "^interlock: DEM" out.txt)" = 1 ] || fail "the help was printed $(grep -c "^interlock: DEM" out.txt) times, want once"

env -u OMP_WAIT_POLICY GOMP_SPINCOUNT=7 OMP_DISPLAY_ENV=verbose "$CLI" --help > out.txt 2> err.txt || fail "--help exited $? with GOMP_SPINCOUNT=7"
[ "$(spins err.txt)" = "7 " ] || fail "with GOMP_SPINCOUNT=7: spin counts '$(spins err.txt)', want '7 ' (one image, the user's value)"

env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=verbose "$CLI" --help > out.txt 2> err.txt || fail "--help exited $? with OMP_WAIT_POLICY=active"
[ "$(grep -c "OMP_WAIT_POLICY = 'ACTIVE'" err.txt)" = 1 ] && [ "$(grep -c "GOMP_SPINCOUNT = " err.txt)" = 1 ] ||
  fail "with OMP_WAIT_POLICY=active: want one image with the active policy, got: $(grep -E "WAIT_POLICY|SPINCOUNT" err.txt | tr '\n' ' ')"

# A subcommand's exit status and output come through the second image unchanged.
env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$CLI" contact /nonexistent.json > /dev/null 2> err.txt
rc=$?
[ "$rc" -ne 0 ] && grep -q "nonexistent.json" err.txt || fail "a bad input file gave exit $rc and '$(head -2 err.txt)'"
[ "$fails" -eq 0 ] && echo "omp_wait: the CLI bounds libgomp's spin once and leaves user settings alone"
[ "$fails" -eq 0 ]
