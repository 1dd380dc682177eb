// SPDX-License-Identifier: GPL-3.0-or-later
// Single-wheel rig: kinematics, the rigid-floor limits, geometry, resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bed/scenes.hpp"
#include "contact/mesh_io.hpp"
#include "wheel/geometry.hpp"
#include "wheel/rig.hpp"

using namespace interlock;
using namespace interlock::wheel;

TEST(RigKinematics, CarriageSpeedGivesBackTheSetSlipDrivingAndBraking) {
  RigParams p;
  for (double i : {-0.9, -0.5, -0.1, 0.0, 0.1, 0.3, 0.5, 0.9, 0.99, 1.0}) {
    p.slip = i;
    const double v = p.carriageSpeed();
    EXPECT_NEAR(slipFrom(v, p.omega_rad_s, p.geometry.radius_m), i, 1e-14) << i;
    // Driving: the rim outruns the carriage; braking: the carriage outruns the rim.
    if (i > 0) EXPECT_LT(v, p.geometry.radius_m * p.omega_rad_s);
    if (i < 0) EXPECT_GT(v, p.geometry.radius_m * p.omega_rad_s);
  }
  p.slip = -1;
  EXPECT_THROW(p.validate("test"), std::invalid_argument);
}

// The parametric smooth wheel, written as STL and read back, passes the checks a user's STL wheel
// must: closed, consistently wound, outward (positive signed volume). The cleated wheel's cleats
// are open boxes sunk into the rim (their bottoms are missing: contact does not need them), so it
// reads back only as an open mesh.
TEST(WheelGeometry, ExportedStlIsClosedOutwardAndReadsBack) {
  for (int cleats : {0, 31}) {
    WheelGeometry g;
    g.cleats = cleats;
    const auto m = makeWheelMesh(g);
    const std::string p = ::testing::TempDir() + "wheel" + std::to_string(cleats) + ".stl";
    writeStl(p, *m, "wheel");
    StlOptions o;
    o.require_closed = cleats == 0;
    const TriangleMesh back = readStlMesh(p, o);
    EXPECT_EQ(back.triangles().size(), m->triangles().size()) << cleats << " cleats";
    std::remove(p.c_str());
  }
}

TEST(WheelGeometry, MeshHasTheRimCleatsAndPatch) {
  WheelGeometry g;
  g.cleats = 0;
  const auto smooth = makeWheelMesh(g);
  double rmin = 1, rmax = 0;
  for (const auto& v : smooth->vertices())
    if (std::abs(std::abs(v.y()) - g.width_m / 2) < 1e-12 && std::hypot(v.x(), v.z()) > 1e-9)
      rmin = std::min(rmin, std::hypot(v.x(), v.z())), rmax = std::max(rmax, std::hypot(v.x(), v.z()));
  EXPECT_NEAR(rmin, g.vertexRadius(), 1e-12);
  EXPECT_NEAR(rmax, g.vertexRadius(), 1e-12);
  // The facets' mean pivot radius is the nominal radius (the rolling radius slip is defined with).
  const double a = M_PI / g.segments;
  EXPECT_NEAR(g.vertexRadius() * std::sin(a) / a, g.radius_m, 1e-15);
  g.cleats = 31;
  const auto cleated = makeWheelMesh(g);
  double rout = 0;
  for (const auto& v : cleated->vertices()) rout = std::max(rout, std::hypot(v.x(), v.z()));
  // Cleat corners: the top face's corners are at hypot(r + h, t/2).
  EXPECT_NEAR(rout, std::hypot(g.vertexRadius() + g.cleat_height_m, g.cleat_thickness_m / 2), 1e-12);
  EXPECT_EQ(cleated->triangles().size(), smooth->triangles().size() + 31u * 10u);
  // Every rim and cleat-top triangle faces outward (away from the axis).
  for (size_t k = 0; k < cleated->triangles().size(); ++k) {
    const Triangle t = cleated->triangle(static_cast<int>(k));
    const Vec3 n = (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).normalized();
    const Vec3 c = (t.v[0] + t.v[1] + t.v[2]) / 3;
    if (std::abs(n.y()) < 1e-9 && std::abs(c.y()) < g.width_m / 2 - 1e-9) {
      const Vec3 radial = Vec3(c.x(), 0, c.z()).normalized();
      if (std::abs(n.dot(radial)) > 0.99) EXPECT_GT(n.dot(radial), 0) << "triangle " << k;
    }
  }
  g.tie_down_patch = true;
  g.cleats = 0;
  const auto patched = makeWheelMesh(g);
  double rin = 1;
  for (const auto& v : patched->vertices())
    if (std::hypot(v.x(), v.z()) > 1e-9) rin = std::min(rin, std::hypot(v.x(), v.z()));
  EXPECT_NEAR(rin, g.vertexRadius() - g.tie_down_depth_m, 1e-12);
}

namespace {
Summary rigidFloorRun(double slip, RigParams* used = nullptr) {
  auto w = scenes::makeRigidSlab(0.6, 0.3, 0.02, 0.8, 2e-5);
  RigParams p;
  p.geometry.cleats = 0;  // smooth wheel
  p.geometry.segments = 96;
  p.slip = slip;
  p.ramp_time_s = 0.04, p.spinup_time_s = 0.02, p.drive_time_s = 0.1;
  p.margin_m = 0.1;
  p.grain_size_m = 0.01;
  p.wheel_material.friction = 0.8;
  Rig rig(std::move(w), p, 0.6, 0.3);
  while (rig.advance(1000)) {
  }
  if (used) *used = p;
  return rig.summary();
}
}  // namespace

TEST(RigRigidFloor, SmoothWheelRollsFreeAtZeroSlipAndSlidesAtMuTimesLoad) {
  RigParams p;
  const Summary roll = rigidFloorRun(0.0, &p);
  const double load = p.load_N, mu = 0.8;
  // Fz carries the load (within 2 %, or 3 standard errors: the facets slap down in turn, so the
  // vertical force is noisy over a short window); the wheel neither sinks nor pulls at i = 0.
  EXPECT_NEAR(roll.fz_N, load, std::max(0.02 * load, 3 * roll.fz_se_N));
  EXPECT_LT(std::abs(roll.dp_N), 0.02 * load);
  // "No sinkage": the lowest rim vertex stands R_v (1 - cos(pi/n)) = 0.07 mm below the facets,
  // and the grain-stiff slab (and the plane under it) give elastically by a few 0.1 mm.
  const double no_sinkage = 1.2e-3;
  EXPECT_LT(std::abs(roll.sinkage_m), no_sinkage);
  EXPECT_LT(std::abs(roll.torque_Nm), 0.02 * load * p.geometry.radius_m);
  for (double i : {0.05, -0.3}) {  // any i > 0 slides; braking slides backwards
    const Summary s = rigidFloorRun(i);
    // Sliding: Coulomb friction mu Fz, forward when driving, backward when braking; the motor
    // torque is the friction force times the rim radius.
    EXPECT_NEAR(s.fz_N, load, std::max(0.02 * load, 3 * s.fz_se_N)) << i;
    EXPECT_NEAR(s.dp_N, (i > 0 ? 1 : -1) * mu * s.fz_N, 0.02 * mu * load) << i;
    EXPECT_NEAR(s.torque_Nm, s.dp_N * p.geometry.radius_m, 0.03 * mu * load * p.geometry.radius_m) << i;
    EXPECT_LT(std::abs(s.sinkage_m), no_sinkage);
    // The wheel's actual motion (pose in the world) gives back the set slip.
    EXPECT_NEAR(s.slip_measured, i, 1e-6) << i;
    EXPECT_TRUE(s.steady) << s.steady_note;
  }
}

TEST(RigResume, CheckpointThenResumeEqualsUninterruptedRunBitForBit) {
  RigParams p;
  p.geometry.cleats = 12;
  p.geometry.segments = 48;
  p.slip = 0.2;
  p.ramp_time_s = 0.02, p.spinup_time_s = 0.01, p.drive_time_s = 0.03;
  p.margin_m = 0.1;
  p.output_interval_s = 0.002;
  Rig a(scenes::makeRigidSlab(0.6, 0.3, 0.02, 0.8, 2e-5), p, 0.6, 0.3);
  a.advance(1234);  // mid-interval: the accumulators are part of the state
  const std::string ck = a.checkpoint();
  while (a.advance(1000)) {
  }
  auto b = Rig::resume(ck, "test.ilck", p, 2);
  while (b->advance(1000)) {
  }
  ASSERT_EQ(a.samples().size(), b->samples().size());
  ASSERT_GT(a.samples().size(), 20u);
  for (size_t k = 0; k < a.samples().size(); ++k) {
    const Sample &x = a.samples()[k], &y = b->samples()[k];
    for (auto f : {&Sample::t_s, &Sample::x_m, &Sample::z_m, &Sample::vz_m_s, &Sample::angle_rad, &Sample::dp_N,
                   &Sample::fz_N, &Sample::torque_Nm, &Sample::sinkage_m})
      ASSERT_EQ(std::memcmp(&(x.*f), &(y.*f), sizeof(double)), 0) << "sample " << k;
    ASSERT_EQ(x.contacts, y.contacts);
  }
  EXPECT_EQ(a.world().stateHash(), b->world().stateHash());
  // A checkpoint of another run is refused with the reason.
  RigParams q = p;
  q.slip = 0.5;
  try {
    Rig::resume(ck, "test.ilck", q, 1);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("slip 0.2"), std::string::npos) << e.what();
  }
}

TEST(RigGrainContact, OverridesActOnGrainMaterialsOnlyAndBindTheCheckpoint) {
  auto w = scenes::makeRigidSlab(0.6, 0.3, 0.02, 0.8, 2e-5);
  const int grain_mat = w->state().material[0];
  laws::Material wall = w->material(grain_mat);
  wall.friction = 0.5;
  PlaneWall pw;
  pw.name = "far floor";
  pw.X.position_m = Vec3(0, 0, -1);  // out of reach: only its material matters here
  pw.material = w->addMaterial(wall);
  const int plane = w->addPlane(pw);
  RigParams p;
  p.geometry.cleats = 0;
  p.geometry.segments = 48;
  p.ramp_time_s = 0.02, p.spinup_time_s = 0.01, p.drive_time_s = 0.02;
  p.margin_m = 0.1;
  p.grain_contact.friction = 0.3;
  p.grain_contact.cohesion_Jm3 = 5.0;
  Rig rig(std::move(w), p, 0.6, 0.3);
  const World& W = rig.world();
  EXPECT_EQ(W.material(grain_mat).friction, 0.3);
  EXPECT_EQ(W.material(grain_mat).cohesion_Jm3, 5.0);
  EXPECT_EQ(W.material(grain_mat).rolling_friction, 0.0);  // not set: the bed's value stays
  EXPECT_EQ(W.material(W.plane(plane).material).friction, 0.5);
  EXPECT_EQ(W.material(W.mesh(rig.meshIndex()).material).friction, p.wheel_material.friction);
  rig.advance(200);
  const std::string ck = rig.checkpoint();
  EXPECT_NO_THROW(Rig::resume(ck, "test.ilck", p, 1));
  RigParams q = p;
  q.grain_contact.friction = 0.4;
  try {
    Rig::resume(ck, "test.ilck", q, 1);
    FAIL() << "a checkpoint run with other grain contact parameters was resumed";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("grain_contact"), std::string::npos) << e.what();
  }
  q = p;
  q.grain_contact.friction = -1;
  EXPECT_THROW(q.validate("test"), std::invalid_argument);
}

TEST(RigLanes, TheWheelRunsOnItsLaneAndALaneOffTheBedIsRefused) {
  auto make = [](double lane) {
    RigParams p;
    p.geometry.cleats = 0;
    p.geometry.segments = 48;
    p.ramp_time_s = 0.02, p.spinup_time_s = 0.01, p.drive_time_s = 0.02;
    p.margin_m = 0.1;
    p.lane_y_m = lane;
    return std::make_unique<Rig>(scenes::makeRigidSlab(0.6, 0.3, 0.02, 0.8, 2e-5), p, 0.6, 0.3);
  };
  EXPECT_DOUBLE_EQ(make(0)->world().mesh(0).X.position_m.y(), 0.15);  // 0: the middle of the bed
  auto r = make(0.09);  // the 0.16 m wheel 10 mm from the y = 0 wall
  EXPECT_DOUBLE_EQ(r->world().mesh(r->meshIndex()).X.position_m.y(), 0.09);
  r->advance(100);
  EXPECT_DOUBLE_EQ(r->world().mesh(r->meshIndex()).X.position_m.y(), 0.09);  // lateral motion is fixed
  EXPECT_THROW(make(0.07), std::invalid_argument);   // would cross the wall at y = 0
  EXPECT_THROW(make(0.25), std::invalid_argument);   // ... or the one at y = 0.3
}
