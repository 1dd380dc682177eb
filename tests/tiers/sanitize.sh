#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Sanitizer tiers. MODE asan: the whole suite except the science and kill tiers (their physics is
# run by the default build) built with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DINTERLOCK_SANITIZE=ON, gcc) into build-asan; any report fails the test that made it.
# MODE tsan: the threaded tests (OpenMP pair loops, beds and rigs at 2 threads) built with
# ThreadSanitizer (clang, LLVM's OpenMP runtime with its TSan annotations via libarcher) into
# build-tsan.
# usage: tests/tiers/sanitize.sh asan|tsan [CTEST_ARGS...]
set -uo pipefail
cd "$(dirname "$0")/../.."
MODE=${1:?asan or tsan}
shift
case "$MODE" in
  asan)
    INTERLOCK_BUILD_DIR=build-asan INTERLOCK_CMAKE_ARGS="-DINTERLOCK_SANITIZE=ON -DINTERLOCK_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS_RELEASE=-O1" \
      bash setup.sh || exit 1
    # halt_on_error: the first report ends the test with a non-zero exit; leaks are reported too.
    export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
    export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
    ctest --test-dir build-asan --output-on-failure -j2 -LE "science|kill" "$@"
    ;;
  tsan)
    cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DINTERLOCK_TSAN=ON -DINTERLOCK_BENCHMARKS=OFF > /dev/null || exit 1
    cmake --build build-tsan -j "$(nproc)" || exit 1
    # ignore_noninstrumented_modules: libomp itself is not built with TSan; its own mutexes
    # (initialised by one thread, locked by another) are otherwise reported as races in libomp.
    export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1"
    # libarcher tells TSan about OpenMP's barriers and tasks (without it, every parallel loop
    # is a false report).
    archer=$(find /usr/lib/llvm-14 -name 'libarcher.so' | head -1)
    [ -n "$archer" ] || { echo "tsan: libarcher.so not found (Debian package libomp-14-dev)"; exit 1; }
    export OMP_TOOL_LIBRARIES=$archer
    # The canary: a planted race must be reported under these options, or the tier sees nothing.
    clang++ -fsanitize=thread -fopenmp -g -O1 tests/tiers/tsan_canary.cpp -o build-tsan/tsan_canary || exit 1
    if build-tsan/tsan_canary > build-tsan/tsan_canary.log 2>&1 || ! grep -q "ThreadSanitizer: data race" build-tsan/tsan_canary.log; then
      echo "tsan: the planted race in tests/tiers/tsan_canary.cpp was not reported; the tier cannot see races"
      exit 1
    fi
    echo "tsan: canary race reported, as it must be"
    # The tests that run the same work at 1 and 2 threads, and the bit-for-bit resumes.
    ctest --test-dir build-tsan --output-on-failure -j2 -R "AtOneAndTwoThreads|BitForBit|AnyThreadCount" "$@"
    ;;
  *) echo "usage: $0 asan|tsan"; exit 2 ;;
esac
