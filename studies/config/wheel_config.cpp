// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/config/wheel_config.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "bed/presets.hpp"
#include "contact/mesh_io.hpp"
#include "studies/config/bed_config.hpp"
#include "studies/config/yaml_check.hpp"

namespace interlock::studies {

using yamlcheck::relativeTo;
using yamlcheck::ConfigError;
using yamlcheck::Reader;

WheelRunConfig presetWheel(const std::string& name) {
  WheelRunConfig c;
  c.preset = name;
  c.source = "preset " + name;
  c.bed_spec = bed::presetBed(name);  // throws on an unknown name
  c.slips = {0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99};
  c.omegas = {2.0};
  c.rig.load_N = 110;
  c.rig.wheel_material.friction = 0.8;
  c.rig.grain_size_m = c.bed_spec.grain.size.d_m;
  if (name == "quick") {
    // Wheel centre from 0.18 m towards 0.34 m: at high slip the cleats push soil backwards
    // while the wheel hardly advances, and with the back wall close that soil jammed and a
    // grain was crushed (the guard stopped the run: seen at i = 0.9 starting at 0.07 m and at
    // i = 0.99 starting at 0.12 m).
    c.rig.ramp_time_s = 0.08, c.rig.spinup_time_s = 0.04, c.rig.drive_time_s = 0.45;
    // Seven cases of ~2,000 grains on a 2-core machine: two at a time on one thread each finish
    // sooner than one at a time on two (a second thread speeds such a case up only ~1.3x).
    c.jobs = 2, c.threads = 1;
    c.rig.margin_m = 0.12;
    c.rig.start_x_m = 0.18;
    c.out_dir = "out/wheel-quick";
  } else {
    c.rig.ramp_time_s = 0.2, c.rig.spinup_time_s = 0.1, c.rig.drive_time_s = 3.0;
    c.rig.margin_m = 0.2;
    c.out_dir = "out/wheel-paper";
  }
  return c;
}

WheelRunConfig loadWheelConfig(const std::string& path) { return loadWheelConfig(Reader::load(path), path); }

WheelRunConfig loadWheelConfig(const Reader& r, const std::string& path) {
  r.onlyKeys({"preset", "bed", "wheel", "rig", "contact", "grain_contact", "output", "threads", "jobs"});
  WheelRunConfig c;
  try {
    c = presetWheel(r.text("preset", "quick"));
  } catch (const std::invalid_argument& e) {
    r.fail("preset", e.what());
  }
  c.source = path;
  // A config file runs its cases one at a time on `threads` unless it asks for jobs.
  c.jobs = 1, c.threads = 2;
  if (r.has("bed")) {
    const Reader b = r.child("bed");
    if (b.has("file")) {
      b.onlyKeys({"file"});
      c.bed_file = relativeTo(path, b.text("file"));
    } else {
      c.bed_spec = readBedSpec(b);
    }
  }
  c.rig.grain_size_m = c.bed_spec.grain.size.d_m;
  if (r.has("wheel")) {
    const Reader w = r.child("wheel");
    w.onlyKeys({"radius_m", "width_m", "cleats", "cleat_height_m", "cleat_thickness_m", "segments", "tie_down_patch",
                "tie_down_span_deg", "tie_down_depth_m", "stl", "stl_scale"});
    auto& g = c.rig.geometry;
    g.radius_m = w.number("radius_m", 0.01, 5, "m", g.radius_m);
    g.width_m = w.number("width_m", 0.005, 5, "m", g.width_m);
    g.cleats = static_cast<int>(w.number("cleats", 0, 200, "(count)", g.cleats));
    g.cleat_height_m = w.number("cleat_height_m", 0, 0.5, "m", g.cleat_height_m);
    g.cleat_thickness_m = w.number("cleat_thickness_m", 1e-4, 0.1, "m", g.cleat_thickness_m);
    g.segments = static_cast<int>(w.number("segments", 24, 2000, "(count)", g.segments));
    g.tie_down_patch = w.flag("tie_down_patch", g.tie_down_patch);
    g.tie_down_span_deg = w.number("tie_down_span_deg", 1, 90, "deg", g.tie_down_span_deg);
    g.tie_down_depth_m = w.number("tie_down_depth_m", 1e-4, 0.1, "m", g.tie_down_depth_m);
    if (w.has("stl")) {
      c.stl_path = relativeTo(path, w.text("stl"));
      c.stl_scale = w.number("stl_scale", 1e-6, 1e3, "(file units to metres; 1e-3 for mm)", 1.0);
    }
    try {
      g.validate(path);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  }
  if (r.has("rig")) {
    const Reader g = r.child("rig");
    g.onlyKeys({"slips", "omegas_rad_s", "load_N", "ramp_time_s", "spinup_time_s", "drive_time_s", "margin_m",
                "start_x_m", "lane_y_m", "output_interval_s", "vertical_damping_Ns_m", "damping_window_s", "steady_fraction", "batches",
                "dt_scale", "fz_tolerance", "min_independent_samples"});
    if (g.has("batches"))
      g.fail("batches", "is no longer used: standard errors now come from the integrated autocorrelation time of the "
                        "samples (wheel/series_stats.hpp), not from a fixed count of batches; delete the line");
    if (g.has("slips")) c.slips = g.numbers("slips", -0.999, 1, "(slip; braking < 0)");
    if (g.has("omegas_rad_s")) c.omegas = g.numbers("omegas_rad_s", 1e-3, 100, "rad/s");
    auto& p = c.rig;
    p.load_N = g.number("load_N", 1e-3, 1e5, "N", p.load_N);
    p.ramp_time_s = g.number("ramp_time_s", 1e-3, 100, "s", p.ramp_time_s);
    p.spinup_time_s = g.number("spinup_time_s", 0, 100, "s", p.spinup_time_s);
    p.drive_time_s = g.number("drive_time_s", 1e-3, 1000, "s", p.drive_time_s);
    p.margin_m = g.number("margin_m", 1e-3, 100, "m", p.margin_m);
    p.start_x_m = g.number("start_x_m", 0, 100, "m (0: margin_m)", p.start_x_m);
    p.lane_y_m = g.number("lane_y_m", 0, 100, "m (0: the middle of the bed)", p.lane_y_m);
    p.output_interval_s = g.number("output_interval_s", 1e-5, 10, "s", p.output_interval_s);
    p.vertical_damping_Ns_m = g.number("vertical_damping_Ns_m", 0, 1e6, "N s/m", p.vertical_damping_Ns_m);
    p.damping_window_s = g.number("damping_window_s", 1e-4, 10, "s", p.damping_window_s);
    p.steady_fraction = g.number("steady_fraction", 0.05, 1, "(fraction of the drive)", p.steady_fraction);
    p.fz_tolerance = g.number("fz_tolerance", 1e-3, 0.5, "(fraction of the load)", p.fz_tolerance);
    p.min_independent_samples =
        g.number("min_independent_samples", 2, 1e4, "(samples' worth, n / tau)", p.min_independent_samples);
    // The bed's time step suits grain-grain contacts; a stiff wheel pressing angular grains can
    // need less (polyhedra at i = 0.1 on the quick bed overlapped 0.54 d at the bed's dt).
    p.dt_scale = g.number("dt_scale", 0.06, 1, "(fraction of the bed's time step)", p.dt_scale);
  }
  auto sorted = c.slips;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) r.fail("rig", "a slip is listed twice in 'slips'");
  if (c.slips.empty()) r.fail("rig", "'slips' is empty");
  if (r.has("contact")) {
    const Reader k = r.child("contact");
    k.onlyKeys({"wheel_friction", "wheel_E_Pa", "wheel_poisson", "wheel_restitution", "wheel_cohesion_Jm3"});
    auto& m = c.rig.wheel_material;
    m.friction = k.number("wheel_friction", 0, 5, "(coefficient)", m.friction);
    m.E_Pa = k.number("wheel_E_Pa", 1e5, 1e13, "Pa", m.E_Pa);
    m.nu = k.number("wheel_poisson", 0, 0.5, "(ratio)", m.nu);
    m.restitution = k.number("wheel_restitution", 0.01, 1, "(coefficient)", m.restitution);
    // The wheel's own cohesion energy density: grain-wheel cohesion is the geometric mean of the
    // two (contact/laws.hpp), so a wheel without it never sticks, whatever the grains'.
    m.cohesion_Jm3 = k.number("wheel_cohesion_Jm3", 0, 1e9, "J/m^3", m.cohesion_Jm3);
  }
  if (r.has("grain_contact")) {
    const Reader k = r.child("grain_contact");
    k.onlyKeys({"friction", "rolling_friction", "rolling_damping", "cohesion_Jm3"});
    auto& g = c.rig.grain_contact;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    g.friction = k.number("friction", 0, 5, "(coefficient)", nan);
    g.rolling_friction = k.number("rolling_friction", 0, 1, "(coefficient mu_r)", nan);
    g.rolling_damping = k.number("rolling_damping", 0, 10, "(ratio eta_r)", nan);
    g.cohesion_Jm3 = k.number("cohesion_Jm3", 0, 1e9, "J/m^3", nan);
  }
  if (r.has("output")) {
    const Reader o = r.child("output");
    o.onlyKeys({"dir", "checkpoint_every_s", "vtk_snapshots"});
    c.out_dir = relativeTo(path, o.text("dir", c.out_dir));
    c.checkpoint_every_s = o.number("checkpoint_every_s", 0, 1e6, "s (wall clock)", c.checkpoint_every_s);
    c.vtk_snapshots = static_cast<int>(o.number("vtk_snapshots", 0, 1000, "(count)", c.vtk_snapshots));
  }
  c.threads = static_cast<int>(r.number("threads", 1, 256, "(count)", c.threads));
  c.jobs = static_cast<int>(r.number("jobs", 1, 256, "(count)", c.jobs));
  if (!c.stl_path.empty()) {
    try {
      StlOptions so;
      so.scale = c.stl_scale;
      c.rig.mesh = std::make_shared<TriangleMesh>(readStlMesh(c.stl_path, so));
    } catch (const std::exception& e) {
      throw ConfigError(std::string(e.what()) + " (wheel.stl in " + path + ")");
    }
  }
  return c;
}

}  // namespace interlock::studies
