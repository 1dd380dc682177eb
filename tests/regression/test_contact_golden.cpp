// SPDX-License-Identifier: GPL-3.0-or-later
// Golden contacts of the production narrowphase on a fixed seeded scene set. Regenerate only on
// purpose:  INTERLOCK_REGEN=1 ./test_regression   (then review the diff before committing).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "contact/scenes.hpp"

using namespace interlock;

namespace {
const char* kGolden = INTERLOCK_GOLDEN_DIR "/narrowphase_default.csv";

std::vector<std::vector<double>> compute() {
  std::vector<std::vector<double>> rows;
  scenes::RandomPairConfig rc;
  rc.seed = 77;
  std::vector<scenes::PairCase> cases;
  // Pair types added later (the ellipsoid's, 2026-12-18) come after the hard cases, so that the
  // rows of the older types keep their indices in the golden file.
  const auto all = scenes::allPairTypes();
  const std::vector<scenes::PairType> first(all.begin(), all.begin() + 6), later(all.begin() + 6, all.end());
  for (auto t : first)
    for (auto& pc : scenes::randomPairs(t, 25, rc)) cases.push_back(std::move(pc));
  for (auto& h : scenes::hardCases()) cases.push_back(std::move(h));
  for (auto t : later)
    for (auto& pc : scenes::randomPairs(t, 25, rc)) cases.push_back(std::move(pc));
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& pc = cases[i];
    Manifold m;
    collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, {}, m);
    for (int k = 0; k < m.n; ++k) {
      const Contact& c = m.c[k];
      rows.push_back({double(i), double(c.sub_a), c.depth_m, c.normal.x(), c.normal.y(),
                      c.normal.z(), c.point_m.x(), c.point_m.y(), c.point_m.z(), pc.size_m});
    }
    if (m.n == 0) rows.push_back({double(i), -1, 0, 0, 0, 0, 0, 0, 0, pc.size_m});
  }
  return rows;
}
}  // namespace

TEST(Regression, DefaultNarrowphaseMatchesGoldenContacts) {
  const auto rows = compute();
  if (std::getenv("INTERLOCK_REGEN")) {
    std::ofstream f(kGolden);
    f << "# pair,sub_a,depth_m,nx,ny,nz,px,py,pz,size_m  (sub_a -1: no contact)\n";
    f << std::setprecision(17);
    for (const auto& r : rows) {
      for (size_t j = 0; j < r.size(); ++j) f << (j ? "," : "") << r[j];
      f << "\n";
    }
    GTEST_SKIP() << "regenerated " << kGolden;
  }
  std::ifstream f(kGolden);
  ASSERT_TRUE(f) << "missing golden file " << kGolden << " (INTERLOCK_REGEN=1 writes it)";
  std::string line;
  std::vector<std::vector<double>> gold;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<double> r;
    std::string tok;
    while (std::getline(ss, tok, ',')) r.push_back(std::stod(tok));
    gold.push_back(r);
  }
  ASSERT_EQ(rows.size(), gold.size());
  // Epsilon: 1e-9 of the grain size for lengths, 1e-9 for normal components.
  for (size_t i = 0; i < rows.size(); ++i) {
    const double L = gold[i][9];
    EXPECT_EQ(rows[i][0], gold[i][0]);
    EXPECT_EQ(rows[i][1], gold[i][1]) << "pair " << rows[i][0];
    EXPECT_NEAR(rows[i][2], gold[i][2], 1e-9 * L) << "depth, pair " << rows[i][0];
    for (int j = 3; j < 6; ++j) EXPECT_NEAR(rows[i][j], gold[i][j], 1e-9) << "normal, pair " << rows[i][0];
    for (int j = 6; j < 9; ++j) EXPECT_NEAR(rows[i][j], gold[i][j], 1e-9 * L) << "point, pair " << rows[i][0];
  }
}
