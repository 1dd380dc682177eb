// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The contact interaction: named sub-models (contact/interaction/*.hpp, one file each, each a
/// parameter struct or the pair's mixed parameters, a per-contact history where it needs one, and
/// a pure force function) composed into the force and torques of one contact. integrate/ calls
/// `interaction::interact` inline in its pair loop (no virtual call) and keeps each contact's
/// `interaction::History` as an opaque value, saved and loaded by the functions here.
///
/// Composition, per contact (sign conventions in contact/interaction/parts.hpp):
///   normal part (hertz_mindlin | linear_spring_dashpot) -> F_n, S_n, S_t, c_t
///   F_n clamped at zero (the dashpot never pulls the grains together)
///   tangential_coulomb on (S_t, c_t, mu F_n)           -> F_t   (always)
///   rolling_epsd on (S_n, mu_r, eta_r, F_n)            -> M_r   (when mu_r > 0)
///   cohesion_sjkr on (k_coh, R, delta)                 -> F_coh (when k_coh > 0)
///   force on B = (F_n - F_coh) n + F_t; torque on B = r_B x F + M_r, on A = -r_A x F - M_r.
///
/// Adding a sub-model: one file in contact/interaction/ (its parameters in PairParams::mix if they
/// come from materials), one row in kSubModels, one line in the composition below, and its tests
/// in tests/unit/contact/.
#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "contact/interaction/cohesion_sjkr.hpp"
#include "contact/interaction/hertz_mindlin.hpp"
#include "contact/interaction/linear_spring_dashpot.hpp"
#include "contact/interaction/material.hpp"
#include "contact/interaction/rolling_epsd.hpp"
#include "contact/interaction/tangential_coulomb.hpp"
#include "contact/narrowphase.hpp"
#include "shapes/util/binio.hpp"

namespace interlock {

/// The normal sub-model a run uses.
enum class NormalModel { Hertz, Linear };

/// Name table of NormalModel: parse and print read the same rows; the static_assert in
/// normalModelName keeps it as long as the enum.
inline constexpr std::array<std::pair<NormalModel, const char*>, 2> kNormalModelNames{{
    {NormalModel::Hertz, laws::HertzMindlin::kName},
    {NormalModel::Linear, laws::LinearSpringDashpot::kName},
}};
inline const char* normalModelName(NormalModel m) {
  static_assert(kNormalModelNames.size() == static_cast<size_t>(NormalModel::Linear) + 1,
                "kNormalModelNames: one row per NormalModel");
  for (const auto& [k, name] : kNormalModelNames)
    if (k == m) return name;
  throw std::logic_error("normalModelName: NormalModel " + std::to_string(static_cast<int>(m)) + " has no name");
}
/// Throws std::invalid_argument listing the valid names.
inline NormalModel parseNormalModel(const std::string& s) {
  std::string valid;
  for (const auto& [k, name] : kNormalModelNames) {
    if (s == name) return k;
    valid += std::string(valid.empty() ? "" : ", ") + name;
  }
  throw std::invalid_argument("unknown normal model '" + s + "' (valid: " + valid + ")");
}

struct ContactModel {
  NormalModel normal = NormalModel::Hertz;
  /// Linear model only: collision time [s] from which k and c follow per pair (with the pair's
  /// restitution and effective mass); tangential stiffness = kt_over_kn * k_n.
  double linear_collision_time_s = 1e-4;
  double kt_over_kn = 2.0 / 7.0;
};

namespace interaction {

/// What a sub-model is for, in the order the composition applies them.
enum class Role { Normal, Tangential, Rolling, Cohesion };

struct SubModelInfo {
  const char* name;
  Role role;
  const char* active_when;  ///< which setting switches it on
  const char* header;
};

/// Every sub-model, by name: the documentation of the composition and what tests iterate over.
inline constexpr std::array<SubModelInfo, 5> kSubModels{{
    {laws::HertzMindlin::kName, Role::Normal, "ContactModel::normal = Hertz (the default)",
     "contact/interaction/hertz_mindlin.hpp"},
    {laws::LinearSpringDashpot::kName, Role::Normal, "ContactModel::normal = Linear",
     "contact/interaction/linear_spring_dashpot.hpp"},
    {laws::TangentialMindlin::kName, Role::Tangential, "always (mu = the smaller material friction)",
     "contact/interaction/tangential_coulomb.hpp"},
    {laws::RollingEPSD::kName, Role::Rolling, "mu_r = the smaller rolling_friction > 0",
     "contact/interaction/rolling_epsd.hpp"},
    {laws::CohesionSJKR::kName, Role::Cohesion, "k_coh = sqrt(cohesion_Jm3 a x b) > 0",
     "contact/interaction/cohesion_sjkr.hpp"},
}};

/// Kinematics of one side of a contact (world frame): centre of mass x [m], velocity v [m/s],
/// angular velocity w [rad/s], mass m [kg] and mean principal inertia I [kg m^2]. A wall has
/// infinite m and I.
struct Body {
  Vec3 x, v, w;
  double m, I;
};

/// Force on B [N] and torques on A and B [N m] (about their centres) of one contact. Zero by
/// default: the world stores one per listed pair and checkpoints them all, so an entry that was
/// never written must be zeros, not whatever the stack held (which made a resumed bed's file
/// differ from an uninterrupted one's in those unused bytes).
struct Wrench {
  Vec3 F_B = Vec3::Zero(), tau_A = Vec3::Zero(), tau_B = Vec3::Zero();
};

/// Per-contact history of every sub-model that keeps one.
struct History {
  laws::TangentialMindlin::History tangential;
  laws::RollingEPSD::History rolling;
  void save(binio::Writer& w) const { w.vec3(tangential.xi), w.vec3(rolling.M_spring); }
  void load(binio::Reader& r) { tangential.xi = r.vec3(), rolling.M_spring = r.vec3(); }
};

/// The normal part the model names. Exhaustive over NormalModel: a new model without a case
/// here is a compiler warning (-Wswitch) and, if reached, a logic_error.
inline laws::NormalResponse normalPart(const ContactModel& model, const laws::PairParams& pp, double R,
                                       double delta, double v_n, double m_eff) {
  switch (model.normal) {
    case NormalModel::Hertz:
      return laws::HertzMindlin::respond(pp, R, delta, v_n, m_eff);
    case NormalModel::Linear:
      return laws::LinearSpringDashpot::respond(pp, {model.linear_collision_time_s, model.kt_over_kn}, delta,
                                                v_n, m_eff);
  }
  throw std::logic_error("interaction: NormalModel " + std::to_string(static_cast<int>(model.normal)) +
                         " has no normal part");
}

/// The composed interaction of one contact c (normal A -> B, depth, point) between bodies A and
/// B with effective Hertz radius R [m], over a step dt [s]; updates h.
/// Always inlined: GCC at -O3 kept it out of line in the pair loop (too large by its measure), so
/// every contact passed both Body records through memory and the loop spilled its registers
/// around the call. Inlining changes no result (no FMA contraction in the baseline x86-64 build).
[[gnu::always_inline]] inline Wrench interact(const Contact& c, const Body& A, const Body& B, double R, const laws::PairParams& pp,
                       const ContactModel& model, double dt, History& h) {
  const Vec3& n = c.normal;
  const double delta = c.depth_m;
  const Vec3 rA = c.point_m - A.x, rB = c.point_m - B.x;
  const Vec3 vrel = (B.v + B.w.cross(rB)) - (A.v + A.w.cross(rA));
  const double vn = vrel.dot(n);
  const Vec3 vt = vrel - vn * n;
  const double m = 1.0 / (1.0 / A.m + 1.0 / B.m);
  const laws::NormalResponse N = normalPart(model, pp, R, delta, vn, m);
  // Damping may not pull the grains together: the dashpot only ever pushes apart.
  const double Fn_rep = std::max(N.Fn, 0.0);
  const double Fcoh = pp.k_coh > 0 ? laws::CohesionSJKR::force(pp.k_coh, R, delta) : 0.0;
  const Vec3 Ft = laws::TangentialMindlin::force(h.tangential, n, vt, dt, N.S_t, N.c_t, pp.mu, Fn_rep);
  Vec3 Mr = Vec3::Zero();
  if (pp.mu_r > 0) {
    const double IA = A.I + A.m * rA.squaredNorm(), IB = B.I + B.m * rB.squaredNorm();
    const double Ir = 1.0 / (1.0 / IA + 1.0 / IB);
    Mr = laws::RollingEPSD::torque(h.rolling, n, B.w - A.w, dt, N.S_n, R, pp.mu_r, pp.eta_r, Ir, Fn_rep);
  }
  Wrench o;
  o.F_B = (Fn_rep - Fcoh) * n + Ft;
  o.tau_B = rB.cross(o.F_B) + Mr;
  o.tau_A = -rA.cross(o.F_B) - Mr;
  return o;
}

}  // namespace interaction
}  // namespace interlock
