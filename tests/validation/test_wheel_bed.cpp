// SPDX-License-Identifier: GPL-3.0-or-later
// The rig on a small grain bed: the trends every wheel-soil test shows. A half-size cleated
// wheel (r = 65 mm) on a bed of 10 mm spheres keeps this within the CI budget.
#include <gtest/gtest.h>

#include "bed/prepare.hpp"
#include "wheel/rig.hpp"

using namespace interlock;

namespace {
struct SmallBed {
  bed::BedSpec spec;
  std::string bytes;  // the prepared bed, so every run starts from the same state
};

const SmallBed& smallBed() {
  static SmallBed b = [] {
    SmallBed s;
    s.spec.grain.kind = bed::GrainKind::Sphere;
    s.spec.grain.size.d_m = 0.01;
    s.spec.length_m = 0.34, s.spec.width_m = 0.12, s.spec.depth_m = 0.04;
    s.spec.layers = 1;
    s.spec.closed_loop = false;  // one loose deposit at the settling friction, then mu = 0.5
    s.spec.run_friction = 0.5;
    s.spec.threads = 1;
    bed::BedReport rep;
    auto w = bed::prepareBed(s.spec, rep);
    binio::Writer wr;
    w->save(wr);
    s.bytes = wr.bytes();
    return s;
  }();
  return b;
}

wheel::Summary run(double slip) {
  const SmallBed& b = smallBed();
  binio::Reader r(b.bytes.data(), b.bytes.size(), "small bed");
  auto w = World::load(r, 1);
  wheel::RigParams p;
  p.geometry.radius_m = 0.065, p.geometry.width_m = 0.08;
  p.geometry.cleats = 16, p.geometry.cleat_height_m = 0.004, p.geometry.segments = 72;
  p.load_N = 30;
  p.slip = slip;
  p.omega_rad_s = 6;  // fast, so that many cleats pass in a short run
  p.ramp_time_s = 0.05, p.spinup_time_s = 0.03, p.drive_time_s = 0.3;
  p.margin_m = 0.1;  // the sunken wheel's rear arc must stay clear of the end wall: grains
                     // dragged into that corner by the cleats jam and are crushed
  p.vertical_damping_Ns_m = 300;
  p.grain_size_m = b.spec.grain.size.d_m;
  wheel::Rig rig(std::move(w), p, b.spec.length_m, b.spec.width_m);
  while (rig.advance(1000)) {
  }
  return rig.summary();
}
}  // namespace

TEST(WheelOnBed, DrawbarPullRisesWithSlipFromZeroToPointThree) {
  const auto s0 = run(0.0), s3 = run(0.3);
  // More slip mobilises more shear: DP(0.3) above DP(0) by more than both standard errors.
  EXPECT_GT(s3.dp_N - s0.dp_N, 2 * std::hypot(s0.dp_se_N, s3.dp_se_N))
      << "DP(0) = " << s0.dp_N << " +- " << s0.dp_se_N << ", DP(0.3) = " << s3.dp_N << " +- " << s3.dp_se_N;
  EXPECT_GT(s3.torque_Nm, s0.torque_Nm);
}

TEST(WheelOnBed, SinkageIsLargerAtHighSlip) {
  const auto s1 = run(0.1), s9 = run(0.9);
  // At i = 0.9 the cleats dig the soil out from under the wheel (slip sinkage).
  EXPECT_GT(s9.sinkage_m - s1.sinkage_m, 2 * std::hypot(s1.sinkage_se_m, s9.sinkage_se_m))
      << "sinkage(0.1) = " << s1.sinkage_m << " +- " << s1.sinkage_se_m << ", sinkage(0.9) = " << s9.sinkage_m
      << " +- " << s9.sinkage_se_m;
}
