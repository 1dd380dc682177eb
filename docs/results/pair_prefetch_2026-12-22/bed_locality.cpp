// SPDX-License-Identifier: GPL-3.0-or-later
// How local a bed's neighbour list is in memory: the spread of j - i over its listed pairs (pairs
// are sorted by i, so a grain's own record is near; the second grain's is j - i records away),
// and how far apart consecutive grains lie. A throwaway reader used once on the paper bed
// (docs/engine.md, "Pair histories"), kept for the figures it gave. Built against a Release build:
//   g++ -O2 -std=c++20 -fopenmp -I. -I/usr/include/eigen3 docs/results/pair_prefetch_2026-12-22/bed_locality.cpp \
//     -o /tmp/bed_locality build/bed/libinterlock_bed.a build/integrate/libinterlock_integrate.a \
//     build/contact/libinterlock_contact.a build/shapes/libinterlock_shapes.a build/shapes/libinterlock_util.a \
//     -lfcl -lccd -lgmp -lmpfr
//   /tmp/bed_locality out/paper-tiled/bed.ilbed
// Its output on the paper bed (387,800 tri-spheres, tiled 10 x 4 from one column) is in locality.txt.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include "bed/bedfile.hpp"
using namespace interlock; using namespace interlock::bed;
int main(int argc, char** argv) {
  auto b = readBedFile(argv[1], 2);
  World& w = *b.world;
  const auto pairs = w.neighbourPairs();
  const auto cc = w.contactCounts();
  std::vector<long> d;
  d.reserve(pairs.size());
  for (auto& [i, j] : pairs) d.push_back(j - i);
  std::sort(d.begin(), d.end());
  auto q = [&](double f) { return d[std::min(d.size() - 1, size_t(f * d.size()))]; };
  std::printf("n %zu pairs %zu (%.2f per grain)\n", w.state().size(), pairs.size(), double(pairs.size()) / w.state().size());
  std::printf("j-i quantiles: 10%% %ld 25%% %ld 50%% %ld 75%% %ld 90%% %ld 99%% %ld max %ld\n", q(.1), q(.25), q(.5), q(.75), q(.9), q(.99), d.back());
  long far = 0; for (long x : d) far += x > 20000; std::printf("pairs with j-i > 20000: %.3f\n", double(far) / d.size());
  // spatial coherence of index order: mean distance between grains i and i+1
  double s = 0; const auto& x = w.state().x; for (size_t i = 1; i < x.size(); ++i) s += (x[i] - x[i-1]).norm();
  std::printf("mean |x[i+1]-x[i]| %.4g m\n", s / (x.size() - 1));
  std::printf("x[0] %g %g %g  x[1000] %g %g %g x[100000] %g %g %g\n", x[0].x(), x[0].y(), x[0].z(), x[1000].x(), x[1000].y(), x[1000].z(), x[100000].x(), x[100000].y(), x[100000].z());
}
