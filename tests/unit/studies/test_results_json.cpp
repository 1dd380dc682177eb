// SPDX-License-Identifier: GPL-3.0-or-later
// The result structs' JSON (studies/io/results_json): what is written reads back to the same
// struct, a key missing from an older file keeps the member's default, and a mistyped value is
// an error rather than a silent zero.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "studies/io/results_json.hpp"

using namespace interlock;
using nlohmann::json;

namespace {
using wheel::Summary;
// Every double member of the summary: the k-th gets k + 0.25, so a member written under another's
// key, or left out of the field list, reads back wrong.
const std::vector<double Summary::*> kSummaryDoubles = {
    &Summary::slip,         &Summary::slip_measured, &Summary::omega_rad_s,     &Summary::v_m_s,
    &Summary::load_N,       &Summary::dp_N,          &Summary::dp_se_N,         &Summary::sinkage_m,
    &Summary::sinkage_se_m, &Summary::torque_Nm,     &Summary::torque_se_Nm,    &Summary::fz_N,
    &Summary::fz_se_N,      &Summary::bounce_period_s, &Summary::tau_dp_s,      &Summary::tau_sinkage_s,
    &Summary::n_eff_dp,     &Summary::n_eff_sinkage, &Summary::sinkage_rate_m_s, &Summary::dp_rate_N_s,
    &Summary::window_t0_s,  &Summary::window_t1_s,   &Summary::travel_m};
Summary filledSummary() {
  Summary s;
  double k = 1.25;
  for (auto m : kSummaryDoubles) s.*m = k++;
  s.steady = true, s.steady_note = "a note", s.samples = 77;
  return s;
}
void expectSame(const Summary& a, const Summary& b) {
  for (std::size_t k = 0; k < kSummaryDoubles.size(); ++k) EXPECT_EQ(a.*kSummaryDoubles[k], b.*kSummaryDoubles[k]) << k;
  EXPECT_EQ(a.steady, b.steady);
  EXPECT_EQ(a.steady_note, b.steady_note);
  EXPECT_EQ(a.samples, b.samples);
}
}  // namespace

TEST(ResultsJson, ACaseSummaryReadsBackToTheSameStruct) {
  studies::CaseResult r;
  r.summary = filledSummary();
  r.grains = 1234, r.steps = 56789, r.wall_s = 12.5, r.peak_rss_mb = 99.5, r.cpu_s = 20.25, r.threads_max = 2;
  const json j = r;
  // Every Summary member is in the file under its own name (the window as one interval).
  EXPECT_EQ(j.at("dp_N").get<double>(), r.summary.dp_N);
  EXPECT_EQ(j.at("window_s").at(1).get<double>(), r.summary.window_t1_s);
  EXPECT_FALSE(j.contains("window_t0_s"));
  const auto back = json::parse(j.dump()).get<studies::CaseResult>();
  expectSame(back.summary, r.summary);
  EXPECT_EQ(back.grains, r.grains);
  EXPECT_EQ(back.steps, r.steps);
  EXPECT_EQ(back.wall_s, r.wall_s);
  EXPECT_EQ(back.peak_rss_mb, r.peak_rss_mb);
  EXPECT_EQ(back.cpu_s, r.cpu_s);
  EXPECT_EQ(back.threads_max, r.threads_max);
  EXPECT_EQ(back.slip, r.summary.slip);
  EXPECT_EQ(back.omega_rad_s, r.summary.omega_rad_s);
}

TEST(ResultsJson, KeysMissingFromAnOlderFileKeepTheirDefaults) {
  json j = filledSummary();
  for (const char* k : {"tau_dp_s", "samples", "steady_note", "window_s", "slip_measured"}) j.erase(k);
  const auto s = j.get<wheel::Summary>();
  const wheel::Summary d;
  EXPECT_EQ(s.tau_dp_s, d.tau_dp_s);
  EXPECT_EQ(s.samples, d.samples);
  EXPECT_EQ(s.steady_note, d.steady_note);
  EXPECT_EQ(s.window_t1_s, d.window_t1_s);
  // Files from before the measured slip was written: it is the commanded one.
  EXPECT_EQ(s.slip_measured, s.slip);
  EXPECT_EQ(s.dp_N, filledSummary().dp_N);  // what is there is read
}

TEST(ResultsJson, AMistypedValueIsAnErrorNotAZero) {
  json j = filledSummary();
  j["dp_N"] = "twelve";
  EXPECT_THROW(j.get<wheel::Summary>(), json::type_error);
}

TEST(ResultsJson, ABedReportWithItsLayersReadsBack) {
  bed::BedReport r;
  r.packing = 0.61, r.surface_mean_m = 0.051, r.surface_std_m = 0.002, r.coordination = 4.5, r.d_mean_m = 0.009;
  r.grains = 3000, r.wall_s = 100, r.simulated_s = 1.5, r.steps = 300000, r.peak_rss_mb = 80, r.reached = false;
  r.layers.push_back({1, 1500, 0.55, 0.3, 0.62, 0.0, 0.02, 3, true, ""});
  r.layers.push_back({2, 1500, 0.56, 0.1, 0.60, 0.02, 0.04, 5, false, "below target"});
  const json j = r;
  EXPECT_EQ(j.at("layers").at(1).at("window_z_m").at(0).get<double>(), 0.02);
  const auto b = json::parse(j.dump()).get<bed::BedReport>();
  EXPECT_EQ(json(b).dump(), j.dump());
  ASSERT_EQ(b.layers.size(), 2u);
  EXPECT_EQ(b.layers[1].z_hi_m, 0.04);
  EXPECT_EQ(b.layers[1].note, "below target");
  EXPECT_FALSE(b.reached);
}

TEST(ResultsJson, ATriaxialResultReadsBackWithoutItsCurve) {
  bed::TriaxialResult r;
  r.shape = "polyhedron", r.grains = 2000, r.peak_phi_deg = 41.5, r.peak_strain = 0.031, r.residual_phi_deg = 33.2;
  r.initial_size_m = Vec3(0.1, 0.11, 0.2), r.iso_reached = true, r.steps = 123456;
  r.curve.resize(3);
  const json j = r;
  EXPECT_FALSE(j.contains("curve"));  // the curve is curves.csv
  const auto b = j.get<bed::TriaxialResult>();
  EXPECT_EQ(json(b).dump(), j.dump());
  EXPECT_EQ(b.initial_size_m, r.initial_size_m);
  EXPECT_TRUE(b.curve.empty());
  // A file from before sigma3_held was written: judged by the default tolerance (20 %).
  json old = j;
  old.erase("sigma3_held");
  old["sigma3_max_deviation"] = 0.07;
  EXPECT_TRUE(old.get<bed::TriaxialResult>().sigma3_held);
  old["sigma3_max_deviation"] = 12.1;  // the 2,000-tri-sphere run before the servo fix
  EXPECT_FALSE(old.get<bed::TriaxialResult>().sigma3_held);
}

TEST(ResultsJson, TheSettleBenchmarkLineReadsBack) {
  studies::SettleBenchResult r;
  r.shape = "sphere", r.particles = 20000, r.steps = 20000, r.threads = 2, r.particle_steps_per_s = 3.8e6;
  r.state_hash = "bb9db6e027aca26e", r.profile.pairs = 51.3, r.profile.guard = 0.1;
  const json j = json::parse(r.json());
  EXPECT_EQ(j.at("benchmark"), "settle");
  EXPECT_EQ(j.at("profile_s").at("pairs").get<double>(), 51.3);
  const auto b = j.get<studies::SettleBenchResult>();
  EXPECT_EQ(b.json(), r.json());
}
