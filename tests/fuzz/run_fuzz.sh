#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Fuzz tier: builds the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) into
# build-fuzz and runs each for BUDGET seconds from its kept corpus (tests/fuzz/corpus/<target>,
# copied to a scratch folder so new inputs don't pile up in the tree). A crash, a sanitizer report
# or an error that doesn't name the file is a finding: its input is copied into the kept corpus
# as crash-<target>-<hash> (commit it with the fix: the normal build replays it as a regression
# test) and the tier fails. Prints executions and findings per target.
# usage: tests/fuzz/run_fuzz.sh [BUDGET_S=60] [TARGET...]
set -uo pipefail
cd "$(dirname "$0")/../.."
BUDGET=${1:-60}
shift || true
BUILD=${INTERLOCK_FUZZ_BUILD:-build-fuzz}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_COMPILER=clang++ \
  -DINTERLOCK_FUZZ=ON -DINTERLOCK_BENCHMARKS=OFF > /dev/null || exit 1
cmake --build "$BUILD" -j "$(nproc)" --target interlock-fuzz || exit 1
targets=("$@")
[ ${#targets[@]} -gt 0 ] || mapfile -t targets < <(ls tests/fuzz/corpus)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
found=0
printf '%-20s %12s %10s %8s\n' target executions exec_per_s findings
for t in "${targets[@]}"; do
  mkdir -p "$scratch/$t/corpus" "$scratch/$t/artifacts"
  cp tests/fuzz/corpus/"$t"/* "$scratch/$t/corpus/"
  INTERLOCK_FUZZ_TARGET=$t OMP_NUM_THREADS=1 "$BUILD/tests/interlock-fuzz" "$scratch/$t/corpus" \
    -max_total_time="$BUDGET" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$scratch/$t/artifacts/" > "$scratch/$t/log" 2>&1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$scratch/$t/log" | grep -o '[0-9]*$' || true)
  n=0
  for a in "$scratch/$t/artifacts"/*; do
    [ -f "$a" ] || continue
    n=$((n + 1))
    keep=tests/fuzz/corpus/$t/crash-$t-$(sha1sum "$a" | cut -c1-12)
    cp "$a" "$keep"
    echo "finding in $t: kept as $keep; log:" >&2
    grep -E "ERROR|finding|SUMMARY|runtime error" "$scratch/$t/log" | head -5 >&2
  done
  found=$((found + n))
  printf '%-20s %12s %10s %8d\n' "$t" "${execs:-?}" "$(( ${execs:-0} / BUDGET ))" "$n"
done
[ "$found" -eq 0 ] && echo "fuzz tier: no findings" || echo "fuzz tier: $found finding(s)"
[ "$found" -eq 0 ]
