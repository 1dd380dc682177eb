// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/io/results_json.hpp"

using nlohmann::json;

/// One field list per struct, both directions: fieldsToJson writes every member under its own
/// name, fieldsFromJson reads each back, keeping the default when the key is missing.
#define INTERLOCK_JSON_FIELDS(Type, ...)                                                                \
  void fieldsToJson(json& nlohmann_json_j, const Type& nlohmann_json_t) {                             \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(NLOHMANN_JSON_TO, __VA_ARGS__))                          \
  }                                                                                                   \
  void fieldsFromJson(const json& nlohmann_json_j, Type& nlohmann_json_t) {                           \
    const Type nlohmann_json_default_obj{};                                                           \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(NLOHMANN_JSON_FROM_WITH_DEFAULT, __VA_ARGS__))           \
  }

namespace {
/// [a, b] of two members (a window, an interval).
void pairFromJson(const json& j, const char* key, double& a, double& b) {
  if (!j.contains(key)) return;
  a = j.at(key).at(0).get<double>(), b = j.at(key).at(1).get<double>();
}
}  // namespace

namespace interlock::wheel {
namespace {
INTERLOCK_JSON_FIELDS(Summary, slip, slip_measured, omega_rad_s, v_m_s, load_N, dp_N, dp_se_N, sinkage_m,
                      sinkage_se_m, torque_Nm, torque_se_Nm, fz_N, fz_se_N, bounce_period_s, tau_dp_s, tau_sinkage_s,
                      n_eff_dp, n_eff_sinkage, sinkage_rate_m_s, dp_rate_N_s, steady, steady_note, travel_m, samples)
}  // namespace
void to_json(json& j, const Summary& s) {
  fieldsToJson(j, s);
  j["window_s"] = {s.window_t0_s, s.window_t1_s};  // the averaging window [t0, t1] as one interval
}
void from_json(const json& j, Summary& s) {
  fieldsFromJson(j, s);
  if (!j.contains("slip_measured")) s.slip_measured = s.slip;  // files from before it was measured
  pairFromJson(j, "window_s", s.window_t0_s, s.window_t1_s);
}
}  // namespace interlock::wheel

namespace interlock::bed {
namespace {
INTERLOCK_JSON_FIELDS(LayerReport, layer, grains, loose_packing, friction, packing, trials, reached, note)
INTERLOCK_JSON_FIELDS(BedReport, layers, packing, surface_mean_m, surface_std_m, coordination, d_mean_m, grains,
                      wall_s, cpu_s, simulated_s, steps, peak_rss_mb, reached)
INTERLOCK_JSON_FIELDS(TriaxialResult, shape, grains, d_m, dt_s, strain_rate_per_s, inertial_number, confining_Pa,
                      friction, prep_friction, settled_packing, initial_packing, iso_reached, iso_stress_error,
                      initial_coordination, sigma3_max_deviation, sigma3_held, peak_phi_deg, peak_stress_ratio, peak_strain,
                      residual_phi_deg, residual_stress_ratio, max_dilatancy_rate, max_dilatancy_deg,
                      strain_at_max_dilatancy, steps, simulated_s, prep_wall_s, iso_wall_s, shear_wall_s, wall_s)
}  // namespace
void to_json(json& j, const LayerReport& r) {
  fieldsToJson(j, r);
  j["window_z_m"] = {r.z_lo_m, r.z_hi_m};  // the height window the packing was measured in
}
void from_json(const json& j, LayerReport& r) {
  fieldsFromJson(j, r);
  pairFromJson(j, "window_z_m", r.z_lo_m, r.z_hi_m);
}
void to_json(json& j, const BedReport& r) { fieldsToJson(j, r); }
void from_json(const json& j, BedReport& r) { fieldsFromJson(j, r); }
void to_json(json& j, const TriaxialResult& r) {
  fieldsToJson(j, r);
  j["initial_size_m"] = {r.initial_size_m.x(), r.initial_size_m.y(), r.initial_size_m.z()};
}
void from_json(const json& j, TriaxialResult& r) {
  fieldsFromJson(j, r);
  // Files from before sigma3_held was recorded: judged by the default tolerance.
  if (!j.contains("sigma3_held")) r.sigma3_held = r.sigma3_max_deviation <= TriaxialSpec{}.sigma3_tolerance;
  if (j.contains("initial_size_m"))
    for (int k = 0; k < 3; ++k) r.initial_size_m[k] = j.at("initial_size_m").at(k).get<double>();
}
}  // namespace interlock::bed

namespace interlock {
namespace {
INTERLOCK_JSON_FIELDS(World::Profile, integrate, neighbours, pairs, particles, serial, guard, mesh_thread, mesh_queries)
}  // namespace
void to_json(json& j, const World::Profile& p) { fieldsToJson(j, p); }
void from_json(const json& j, World::Profile& p) { fieldsFromJson(j, p); }
}  // namespace interlock

namespace interlock::studies {
namespace {
INTERLOCK_JSON_FIELDS(CaseResult, grains, steps, wall_s, cpu_s, peak_rss_mb, threads_max)
INTERLOCK_JSON_FIELDS(SettleBenchResult, shape, particles, steps, threads, dt_s, setup_s, wall_s, particle_steps_per_s,
                      dense_particle_steps_per_s, contacts_per_particle, neighbour_rebuilds, peak_rss_mb, state_hash)
INTERLOCK_JSON_FIELDS(WheelBenchResult, shape, backend, grains, threads, slip, dt_s, warmup_s, warmup_steps, steps,
                      wall_s, us_per_grain_step, contacts_per_particle, wheel_contacts, neighbour_rebuilds,
                      generic_queries, epa_fallbacks, sat_queries, sat_fallbacks, sat_coherent, sat_hinted, wheel_x_m, sinkage_m, peak_rss_mb, warm_state, state_hash)
}  // namespace
void to_json(json& j, const CaseResult& r) {
  j = r.summary;
  fieldsToJson(j, r);
}
void from_json(const json& j, CaseResult& r) {
  r.summary = j.get<wheel::Summary>();
  fieldsFromJson(j, r);
  r.slip = r.summary.slip, r.omega_rad_s = r.summary.omega_rad_s;
}
void to_json(json& j, const SettleBenchResult& r) {
  fieldsToJson(j, r);
  j["benchmark"] = "settle";
  j["profile_s"] = r.profile;  // wall seconds per phase
  for (const auto& [part, b] : r.bytes_per_particle) j["bytes_per_particle"][part] = b;
  j["pairs_per_particle"] = r.pairs_per_particle;
}
void from_json(const json& j, SettleBenchResult& r) {
  fieldsFromJson(j, r);
  if (j.contains("profile_s")) r.profile = j.at("profile_s").get<World::Profile>();
}
void to_json(json& j, const WheelBenchResult& r) {
  fieldsToJson(j, r);
  j["benchmark"] = "wheel";
  j["profile_s"] = r.profile;  // wall seconds per phase over the timed steps (mesh_thread: thread-seconds)
}
void from_json(const json& j, WheelBenchResult& r) {
  fieldsFromJson(j, r);
  if (j.contains("profile_s")) r.profile = j.at("profile_s").get<World::Profile>();
}
}  // namespace interlock::studies
