// SPDX-License-Identifier: GPL-3.0-or-later
// A planted data race: tests/tiers/sanitize.sh tsan builds and runs this first and requires
// ThreadSanitizer to report it with the same runtime options as the suite, so a tier that
// silently stopped seeing races (options, libarcher, runtime) fails instead of passing.
#include <cstdio>

int main() {
  double sum = 0;
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 100000; ++i) sum += i;  // unsynchronised read-modify-write from two threads
  std::printf("%g\n", sum);
  return 0;
}
