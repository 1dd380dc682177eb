// SPDX-License-Identifier: GPL-3.0-or-later
// The production narrowphase must be exact at grain scale: against the separating-axis
// reference on thousands of seeded pairs (most within 2 % of touching, some deep, up to 1 m from
// the origin) and the hard cases, the default backend makes no wrong touch decision, reports no
// failure, and every depth is within 1 % (+1e-9 of the grain size).
#include <gtest/gtest.h>

#include <iostream>

#include "contact/scorecard.hpp"

using namespace interlock;

TEST(NarrowphaseScorecard, DefaultBackendIsExactOnPolytopePairs) {
  ScorecardConfig cfg;
  cfg.pairs_per_type = 2000;
  cfg.seed = 2026;
  cfg.backends = {kDefaultBackend};
  cfg.types = {scenes::PairType::PolyPoly, scenes::PairType::PolyTriangle};
  const auto rows = runScorecard(cfg);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    EXPECT_GE(r.pairs, 2000) << r.pair_type;
    EXPECT_EQ(r.failures, 0) << r.pair_type;
    EXPECT_EQ(r.wrong_decisions, 0) << r.pair_type;
    EXPECT_EQ(r.depth_over_tol, 0) << r.pair_type;
    EXPECT_LT(r.normal_err_max, 1e-3) << r.pair_type << " (degrees)";
    for (const auto& e : r.failure_examples) ADD_FAILURE() << r.pair_type << ": " << e;
  }
}

TEST(NarrowphaseScorecard, RawCoordinatesAreWorseThanTheLocalFrame) {
  // Why the local frame exists: the same libccd solver in raw SI coordinates far from the
  // origin misjudges touching. If this ever passes cleanly, the local-frame cost can be revisited.
  ScorecardConfig cfg;
  cfg.pairs_per_type = 400;
  cfg.seed = 3;
  cfg.hard_cases = false;
  cfg.backends = {Backend::CcdGjkEpaRaw, kDefaultBackend};
  cfg.types = {scenes::PairType::PolyPoly};
  const auto rows = runScorecard(cfg);
  EXPECT_GT(rows[0].wrong_decisions + rows[0].depth_over_tol, 0);
  EXPECT_EQ(rows[1].wrong_decisions + rows[1].depth_over_tol, 0);
}

TEST(NarrowphaseScorecard, BackendFailuresAreCountedAndSurfaced) {
  ScorecardConfig cfg;
  cfg.pairs_per_type = 50;
  cfg.backends = allBackends();
  cfg.types = {scenes::PairType::PolyPoly};
  const auto rows = runScorecard(cfg);
  ASSERT_EQ(rows.size(), allBackends().size());
  for (const auto& r : rows) {
    EXPECT_EQ(r.pairs, 50 + 10) << r.backend;  // every pair scored, none dropped
    // Every failure is accounted for by an example or a count, never lost.
    if (r.failures + r.wrong_decisions + r.depth_over_tol > 0) EXPECT_FALSE(r.failure_examples.empty());
  }
}

TEST(NarrowphaseScorecard, EllipsoidPairsAgreeWithTheDirectMinimumOfTheOverlap) {
  // Ellipsoids have no exact SAT. Scored against certificates (contact/scorecard.cpp): the
  // reference is the minimum of the projected overlap over 600+ refined directions (an upper
  // bound on the depth), decisions against an ellipsoid-triangle test that is exact. Without the
  // refinement of EPA's answer (contact/overlap_reference.cpp) 34 of 300 ellipsoid-polyhedron
  // depths were off by more than 1 % (up to 90 %).
  ScorecardConfig cfg;
  cfg.pairs_per_type = 300;
  cfg.seed = 2027;
  cfg.hard_cases = false;
  cfg.backends = {kDefaultBackend};
  cfg.types = {scenes::PairType::EllipsoidEllipsoid, scenes::PairType::EllipsoidPoly, scenes::PairType::EllipsoidTriangle};
  const auto rows = runScorecard(cfg);
  printScorecard(rows, std::cout);
  ASSERT_EQ(rows.size(), 3u);
  // Two smooth bodies: Newton on the sphere reaches the minimum to rounding.
  EXPECT_LT(rows[0].depth_err_max, 1e-9) << rows[0].pair_type;
  for (const auto& r : rows) {
    EXPECT_EQ(r.failures, 0) << r.pair_type;
    EXPECT_EQ(r.wrong_decisions, 0) << r.pair_type;
    EXPECT_EQ(r.depth_over_tol, 0) << r.pair_type;
    for (const auto& e : r.failure_examples) ADD_FAILURE() << r.pair_type << ": " << e;
  }
}
