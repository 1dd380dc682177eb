// SPDX-License-Identifier: GPL-3.0-or-later
// Triaxial cell against a closed form: a simple-cubic lattice of frictionless spheres between the
// cell's six walls. Every column of n spheres carries the same force F through n - 1
// sphere-sphere Hertz contacts (R* = R / 2) and 2 sphere-wall contacts (R* = R), so the cell edge
// is L = 2 R n - (n - 1) delta_ss(F) - 2 delta_sw(F) with delta = (3 F / (4 E* sqrt(R*)))^(2/3),
// and the wall stress is n^2 F / A. The lattice has no Poisson effect: axial compression leaves
// the lateral columns and stresses as they were. This checks the wall-stress measurement (forces
// over current areas), the servo and the platen drive together.
#include <gtest/gtest.h>

#include <cmath>

#include "bed/triaxial.hpp"

using namespace interlock;
using namespace interlock::bed;

namespace {
constexpr double kR = 1e-3, kE = 1e8, kNu = 0.3;
constexpr int kN = 4;

double Estar() { return kE / (2 * (1 - kNu * kNu)); }
double deltaOf(double F, double Rstar) { return std::pow(3 * F / (4 * Estar() * std::sqrt(Rstar)), 2.0 / 3.0); }
// Edge length of the lattice cell when each column carries F [N].
double edgeAt(double F) { return 2 * kR * kN - (kN - 1) * deltaOf(F, kR / 2) - 2 * deltaOf(F, kR); }
// Column force that gives edge L (bisection: edgeAt decreases with F).
double forceAtEdge(double L) {
  double lo = 0, hi = 10;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (lo + hi);
    (edgeAt(m) > L ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

struct Lattice {
  std::unique_ptr<World> w;
  std::unique_ptr<TriaxialCell> cell;
};

Lattice makeLattice() {
  WorldConfig wc;
  wc.gravity = Vec3::Zero();
  Lattice L;
  L.w = std::make_unique<World>(wc);
  // Restitution 0.3: strong damping, so the lattice comes to rest quickly after each move.
  const int m = L.w->addMaterial(laws::Material{"g", kE, kNu, 2500, 0.3, 0.0, 0, 0.3, 0});
  const int s = L.w->addShape(Sphere(kR));
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        Pose X;
        X.position_m = 2 * kR * (Vec3(i, j, k) + Vec3::Constant(0.5));
        L.w->addParticle(s, m, X);
      }
  L.cell = std::make_unique<TriaxialCell>(*L.w, Vec3::Zero(), Vec3::Constant(2 * kR * kN), m);
  return L;
}

// Servo the walls in `axes` (bit mask of wall indices) to sigma for `steps` steps.
void servoFor(Lattice& L, int walls, double sigma, long steps) {
  ServoSettings ss;
  ss.alpha = 0.1;
  ss.max_speed_m_s = 0.01;
  for (long k = 0; k < steps; ++k) {
    for (int wl = 0; wl < 6; ++wl)
      if (walls & (1 << wl)) L.cell->servo(wl, sigma, ss);
    L.w->step(1);
  }
}
}  // namespace

TEST(TriaxialHertz, IsotropicCompressionOfASimpleCubicLatticeMatchesHertz) {
  Lattice L = makeLattice();
  const double sigma = 10e3;
  servoFor(L, 0x3f, sigma, 30000);
  const Vec3 s = L.cell->stress(), size = L.cell->size();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s[a] / sigma, 1.0, 1e-3) << "axis " << a;
  // Predicted edge: fixed point of L = edgeAt(sigma L^2 / n^2).
  double Lp = 2 * kR * kN;
  for (int it = 0; it < 50; ++it) Lp = edgeAt(sigma * Lp * Lp / (kN * kN));
  const double free = 2 * kR * kN;
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR((free - size[a]) / (free - Lp), 1.0, 0.01) << "compression along axis " << a;
}

TEST(TriaxialHertz, AxialCompressionOfASimpleCubicLatticeFollowsHertzWithConstantLateralStress) {
  Lattice L = makeLattice();
  const double sigma3 = 10e3;
  servoFor(L, 0x3f, sigma3, 30000);
  const Vec3 size0 = L.cell->size();
  // Platens in at 2.5 mm/s each for 8e-3 s: 40 um more axial compression on top of the ~36 um
  // of the isotropic state, about (76 / 36)^1.5 = 3 times the column force.
  const long steps = static_cast<long>(std::lround(8e-3 / L.w->dt()));
  L.cell->setInwardSpeed(TriaxialCell::Z0, 2.5e-3);
  L.cell->setInwardSpeed(TriaxialCell::Z1, 2.5e-3);
  for (long k = 0; k < steps; ++k) {
    servoFor(L, 0x0f, sigma3, 1);
  }
  L.cell->setInwardSpeed(TriaxialCell::Z0, 0);
  L.cell->setInwardSpeed(TriaxialCell::Z1, 0);
  servoFor(L, 0x0f, sigma3, 30000);  // hold: the lattice comes to rest
  const Vec3 s = L.cell->stress(), size = L.cell->size();
  EXPECT_LT(size.z(), size0.z() - 3.5e-5);
  const double sigma1 = kN * kN * forceAtEdge(size.z()) / (size.x() * size.y());
  EXPECT_NEAR(s.z() / sigma1, 1.0, 0.01);
  EXPECT_GT(s.z(), 2.5 * sigma3);  // a real deviatoric load, not the isotropic state
  EXPECT_NEAR(s.x() / sigma3, 1.0, 2e-3);
  EXPECT_NEAR(s.y() / sigma3, 1.0, 2e-3);
  // No Poisson effect in a simple-cubic lattice: the lateral edges keep their compression to
  // within 1 % of it (the servo's residual stress error).
  const double free = 2 * kR * kN;
  EXPECT_NEAR((free - size.x()) / (free - size0.x()), 1.0, 0.01);
  EXPECT_NEAR((free - size.y()) / (free - size0.y()), 1.0, 0.01);
}
