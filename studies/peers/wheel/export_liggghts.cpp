// SPDX-License-Identifier: GPL-3.0-or-later
/// interlock-peer-export: the single-wheel case of an interlock wheel config, written out for
/// LIGGGHTS-PUBLIC 3.8 (studies/peers/wheel/in.wheel_crosscheck).
///
///   interlock-peer-export WHEEL_CONFIG.yaml --slip I [--omega W] --out DIR
///
/// It sets the case up exactly as `interlock wheel` does (studies/run/wheel_study.cpp runWheelCase:
/// the bed file, its length, width and grain size from the bed's metadata, wheel::Rig's
/// constructor, which places the wheel 0.5 mm above the highest grain under it and applies the
/// run's grain contact parameters), then writes from that very rig:
///   bed.data        LIGGGHTS read_data file (atom_style granular: id type diameter density x y z,
///                   then Velocities: id vx vy vz wx wy wz), the grains as type 1, plus two
///                   massive "dummy" atoms (type 4, ids N+1, N+2) that integrate the rig's
///                   vertical ODE in LIGGGHTS (see in.wheel_crosscheck).
///   wheel_mesh.stl  the wheel mesh in its own frame (centre at the origin, axle along y)
///   wheel_placed.stl the same, translated to the wheel's start position in the bed frame
///   params.in       LIGGGHTS `variable ... equal` lines: box, walls, materials, time step, rig
///   params.json     the same for compare.py, with the mixed pair parameters of both codes
///   surface.csv     the rig's undisturbed surface (Rig::undisturbedSurface) along x
///
/// Materials: LIGGGHTS takes E and nu per type and mixes E*, G* with the same series rule as
/// interlock; friction and restitution are given per type pair (interlock: the smaller of the
/// two). Damping: interlock's beta is the one that makes the Hertz law rebound with e
/// (laws::hertzDampingRatio), LIGGGHTS uses beta = ln e / sqrt(ln^2 e + pi^2); so LIGGGHTS is
/// given the restitution e_L whose beta equals interlock's, and both codes then use the same
/// dashpot c = -2 sqrt(5/6) beta sqrt(S m*) on the normal and tangential springs.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bed/bedfile.hpp"
#include "contact/laws.hpp"
#include "shapes/util/files.hpp"
#include "studies/config/wheel_config.hpp"
#include "studies/run/wheel_study.hpp"
#include "wheel/geometry.hpp"
#include "wheel/rig.hpp"

using namespace interlock;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "interlock-peer-export: " << why
            << "\nusage: interlock-peer-export WHEEL_CONFIG.yaml --slip I [--omega W] --out DIR\n";
  std::exit(2);
}

/// LIGGGHTS restitution whose beta = ln e / sqrt(ln^2 e + pi^2) equals `beta` (< 0).
double liggghtsRestitution(double beta) {
  if (beta >= 0) return 1.0;
  return std::exp(beta * M_PI / std::sqrt(1 - beta * beta));
}

bool sameMaterial(const laws::Material& a, const laws::Material& b) {
  return a.E_Pa == b.E_Pa && a.nu == b.nu && a.density_kgm3 == b.density_kgm3 && a.restitution == b.restitution &&
         a.friction == b.friction && a.rolling_friction == b.rolling_friction && a.cohesion_Jm3 == b.cohesion_Jm3;
}

json pairJson(const laws::PairParams& p) {
  return json{{"E_star_Pa", p.E_star},   {"G_star_Pa", p.G_star}, {"beta", p.beta},
              {"restitution", p.restitution}, {"friction", p.mu},  {"rolling_friction", p.mu_r},
              {"liggghts_restitution", liggghtsRestitution(p.beta)}};
}

}  // namespace

int main(int argc, char** argv) {
  std::string cfg_path, out;
  double slip = std::numeric_limits<double>::quiet_NaN(), omega = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto val = [&]() -> std::string {
      if (k + 1 >= argc) usage(a + " needs a value");
      return argv[++k];
    };
    if (a == "--slip") slip = std::stod(val());
    else if (a == "--omega") omega = std::stod(val());
    else if (a == "--out") out = val();
    else if (!a.empty() && a[0] == '-') usage("unknown option " + a);
    else if (cfg_path.empty()) cfg_path = a;
    else usage("more than one config given");
  }
  if (cfg_path.empty() || out.empty() || !std::isfinite(slip)) usage("a config, --slip and --out are needed");
  try {
    const studies::WheelRunConfig c = studies::loadWheelConfig(cfg_path);
    if (omega <= 0) omega = c.omegas.front();
    const std::string bed_path = studies::ensureBed(c);
    // As runWheelCase.
    wheel::RigParams p = c.rig;
    p.slip = slip;
    p.omega_rad_s = omega;
    auto b = bed::readBedFile(bed_path, 1);
    const json meta = json::parse(b.meta);
    const double L = meta["spec"]["length_m"], W = meta["spec"]["width_m"];
    const double depth = meta["spec"]["depth_m"];
    p.grain_size_m = meta["spec"]["grain"]["equivalent_diameter_m"];
    wheel::Rig rig(std::move(b.world), p, L, W);
    const World& w = rig.world();
    const ParticleState& s = w.state();
    const MeshWall& M = w.mesh(rig.meshIndex());
    fs::create_directories(out);

    // Grains: spheres of one material (the bed's layers may carry copies of it).
    int gmat = -1;
    double zmax = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      if (w.shape(s.shape[i]).kind() != ShapeKind::Sphere)
        throw std::invalid_argument("grain " + std::to_string(i) + " is not a sphere: LIGGGHTS gets spheres only");
      if (gmat < 0) gmat = s.material[i];
      if (!sameMaterial(w.material(s.material[i]), w.material(gmat)))
        throw std::invalid_argument("grains of different materials: the exporter writes one grain type");
      zmax = std::max(zmax, s.x[i].z() + s.bound_r[i]);
    }
    const laws::Material G = w.material(gmat);
    if (G.rolling_friction > 0 || G.cohesion_Jm3 > 0)
      throw std::invalid_argument("rolling friction or cohesion is on: not exported (the template has them off)");
    // Box walls: planes, one material.
    int pmat = -1;
    json planes = json::array();
    for (int k = 0; k < w.numPlanes(); ++k) {
      const PlaneWall& P = w.plane(k);
      const Vec3 n = P.X.orientation * Vec3::UnitZ();  // inward normal (solid is z <= 0 in its frame)
      planes.push_back({{"name", P.name}, {"point", {P.X.position_m.x(), P.X.position_m.y(), P.X.position_m.z()}},
                        {"inward_normal", {n.x(), n.y(), n.z()}}});
      if (pmat < 0) pmat = P.material;
      if (!sameMaterial(w.material(P.material), w.material(pmat)))
        throw std::invalid_argument("box walls of different materials");
    }
    const laws::Material Wm = w.material(pmat), Wh = w.material(M.material);
    const auto pgg = laws::PairParams::mix(G, G), pgw = laws::PairParams::mix(G, Wm), pgh = laws::PairParams::mix(G, Wh);

    // Wheel kinematics as the rig plans them.
    const Vec3 c0 = M.X.position_m;
    const double v = p.carriageSpeed(), t_end = rig.plannedTime(), dt = w.dt();
    const long steps = static_cast<long>(std::ceil(t_end / dt - 1e-9));
    const double drive = t_end - p.ramp_time_s - p.spinup_time_s;
    const double x_end = c0.x() + v * (drive + 0.5 * p.spinup_time_s);
    double rout = 0;
    for (const auto& q : M.mesh->vertices()) rout = std::max(rout, std::hypot(q.x(), q.z()));
    const int out_every = std::max(1, static_cast<int>(std::lround(p.output_interval_s / dt)));

    // Domain: the bed box plus room for the wheel at both ends and above; dummies high up.
    const double xlo = std::min(0.0, c0.x() - rout) - 0.02, xhi = std::max(L, x_end + rout) + 0.02;
    const double ylo = -0.01, yhi = W + 0.01, zlo = -0.01, zhi = c0.z() + rout + 0.3;
    const double m_rig = p.load_N / 9.81;
    const double d_dummy = 0.01, vol_dummy = M_PI / 6 * d_dummy * d_dummy * d_dummy;
    const Vec3 dummy1(0.5 * (xlo + xhi), 0.5 * W, zhi - 0.1), dummy2(0.5 * (xlo + xhi) + 0.05, 0.5 * W, zhi - 0.1);
    const double rho1 = m_rig / vol_dummy, rho2 = 1.0 / vol_dummy;  // masses: m_rig and 1 kg

    {
      std::ostringstream os;
      os.precision(17);
      const size_t n = s.size();
      os << "LIGGGHTS data file: interlock bed " << bed_path << " (" << n << " spheres) + 2 rig dummies\n\n"
         << n + 2 << " atoms\n4 atom types\n\n"
         << xlo << " " << xhi << " xlo xhi\n" << ylo << " " << yhi << " ylo yhi\n" << zlo << " " << zhi << " zlo zhi\n\n"
         << "Atoms\n\n";
      for (size_t i = 0; i < n; ++i) {
        const double r = std::get<Sphere>(w.shape(s.shape[i]).v).radius_m;
        os << i + 1 << " 1 " << 2 * r << " " << w.material(s.material[i]).density_kgm3 << " " << s.x[i].x() << " "
           << s.x[i].y() << " " << s.x[i].z() << "\n";
      }
      os << n + 1 << " 4 " << d_dummy << " " << rho1 << " " << dummy1.x() << " " << dummy1.y() << " " << dummy1.z() << "\n";
      os << n + 2 << " 4 " << d_dummy << " " << rho2 << " " << dummy2.x() << " " << dummy2.y() << " " << dummy2.z() << "\n";
      os << "\nVelocities\n\n";
      for (size_t i = 0; i < n; ++i) {
        const Vec3 om = s.omega(i);
        os << i + 1 << " " << s.v[i].x() << " " << s.v[i].y() << " " << s.v[i].z() << " " << om.x() << " " << om.y()
           << " " << om.z() << "\n";
      }
      os << n + 1 << " 0 0 0 0 0 0\n" << n + 2 << " 0 0 0 0 0 0\n";
      util::writeFileAtomic(out + "/bed.data", os.str());
    }
    wheel::writeStl(out + "/wheel_mesh.stl", *M.mesh, "wheel");
    {
      std::vector<Vec3> vs;
      for (const auto& q : M.mesh->vertices()) vs.push_back(M.X.orientation * q + c0);
      const TriangleMesh placed(vs, M.mesh->triangles(), "wheel placed");
      wheel::writeStl(out + "/wheel_placed.stl", placed, "wheel_placed");
    }
    {
      std::ostringstream os;
      os.precision(5);
      os << "# undisturbed surface under the wheel's track (interlock Rig::undisturbedSurface)\nx_m,surface_m\n";
      for (double x = 0; x <= L + 1e-12; x += 0.001) os << x << "," << rig.undisturbedSurface(x) << "\n";
      util::writeFileAtomic(out + "/surface.csv", os.str());
    }
    // Walls: the bed box as LIGGGHTS primitive planes (interlock's box: floor z = 0, x = 0, L, y = 0, W).
    std::set<std::string> names;
    for (const auto& P : planes) names.insert(P["name"].get<std::string>());
    if (names != std::set<std::string>{"floor", "x0", "x1", "y0", "y1"})
      throw std::invalid_argument("the bed's walls are not the open box floor/x0/x1/y0/y1");

    const double eL_gg = liggghtsRestitution(pgg.beta), eL_gw = liggghtsRestitution(pgw.beta),
                 eL_gh = liggghtsRestitution(pgh.beta);
    std::ostringstream v_in;
    v_in.precision(12);
    auto var = [&](const std::string& k, double x) { v_in << "variable " << k << " equal " << x << "\n"; };
    v_in << "# written by interlock-peer-export from " << cfg_path << " (slip " << slip << ", omega " << omega
         << " rad/s); bed " << bed_path << "\n";
    var("L", L), var("W", W), var("dt", dt), var("nsteps", static_cast<double>(steps)), var("nout", out_every);
    var("ngrains", static_cast<double>(s.size())), var("id_d1", static_cast<double>(s.size() + 1));
    var("id_d2", static_cast<double>(s.size() + 2));
    var("skin", w.config().skin_fraction * 0.5 * p.grain_size_m);
    var("E_g", G.E_Pa), var("nu_g", G.nu), var("E_w", Wm.E_Pa), var("nu_w", Wm.nu), var("E_h", Wh.E_Pa), var("nu_h", Wh.nu);
    var("mu_gg", pgg.mu), var("mu_gw", pgw.mu), var("mu_gh", pgh.mu);
    var("e_gg", eL_gg), var("e_gw", eL_gw), var("e_gh", eL_gh);
    var("x0", c0.x()), var("y0", c0.y()), var("z0", c0.z());
    var("v_carriage", v), var("omega", omega), var("load", p.load_N), var("m_rig", m_rig);
    var("ramp", p.ramp_time_s), var("spin", p.spinup_time_s), var("c_bounce", p.vertical_damping_Ns_m);
    var("tau_mean", p.damping_window_s);
    util::writeFileAtomic(out + "/params.in", v_in.str());

    json P{{"config", cfg_path},
           {"bed_file", bed_path},
           {"slip", slip},
           {"omega_rad_s", omega},
           {"grains", s.size()},
           {"grain_diameter_m", p.grain_size_m},
           {"box", {L, W, depth}},
           {"bed_top_m", zmax},
           {"dt_s", dt},
           {"steps", steps},
           {"t_end_s", t_end},
           {"output_every_steps", out_every},
           {"output_interval_s", p.output_interval_s},
           {"wheel",
            {{"radius_m", p.geometry.radius_m},
             {"outer_radius_m", rout},
             {"width_m", p.geometry.width_m},
             {"cleats", p.geometry.cleats},
             {"triangles", M.mesh->triangles().size()},
             {"start_centre_m", {c0.x(), c0.y(), c0.z()}}}},
           {"rig",
            {{"v_m_s", v},
             {"load_N", p.load_N},
             {"mass_kg", m_rig},
             {"ramp_time_s", p.ramp_time_s},
             {"spinup_time_s", p.spinup_time_s},
             {"drive_time_s", drive},
             {"vertical_damping_Ns_m", p.vertical_damping_Ns_m},
             {"damping_window_s", p.damping_window_s},
             {"steady_fraction", p.steady_fraction}}},
           {"materials",
            {{"grain", {{"E_Pa", G.E_Pa}, {"nu", G.nu}, {"density", G.density_kgm3}, {"e", G.restitution}, {"mu", G.friction}}},
             {"box_wall", {{"E_Pa", Wm.E_Pa}, {"nu", Wm.nu}, {"e", Wm.restitution}, {"mu", Wm.friction}}},
             {"wheel", {{"E_Pa", Wh.E_Pa}, {"nu", Wh.nu}, {"e", Wh.restitution}, {"mu", Wh.friction}}}}},
           {"pairs", {{"grain_grain", pairJson(pgg)}, {"grain_wall", pairJson(pgw)}, {"grain_wheel", pairJson(pgh)}}},
           {"walls", planes},
           {"skin_m", w.config().skin_fraction * 0.5 * p.grain_size_m},
           {"time_step_report", w.timeStepReport()}};
    util::writeFileAtomic(out + "/params.json", P.dump(2) + "\n");
    std::printf("exported %zu spheres, wheel (%zu triangles) at (%.4f, %.4f, %.4f), dt %.4g s, %ld steps, to %s\n",
                s.size(), M.mesh->triangles().size(), c0.x(), c0.y(), c0.z(), dt, steps, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "interlock-peer-export: " << e.what() << "\n";
    return 1;
  }
}
