// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/config/bed_config.hpp"

#include "bed/presets.hpp"

namespace interlock::studies {

using yamlcheck::Reader;

bed::BedSpec readBedSpec(const Reader& r) {
  r.onlyKeys({"preset", "bed", "grain", "material", "run"});
  const std::string preset = r.text("preset", "quick");
  bed::BedSpec s;
  try {
    s = bed::presetBed(preset);
  } catch (const std::invalid_argument& e) {
    r.fail("preset", e.what());
  }
  if (r.has("bed")) {
    const Reader b = r.child("bed");
    b.onlyKeys({"name", "length_m", "width_m", "depth_m", "layers", "target_packing", "tolerance", "settle_friction",
                "min_friction", "run_friction", "max_trials", "closed_loop", "seed"});
    s.name = b.text("name", s.name);
    s.length_m = b.number("length_m", 1e-3, 100, "m", s.length_m);
    s.width_m = b.number("width_m", 1e-3, 100, "m", s.width_m);
    s.depth_m = b.number("depth_m", 1e-3, 100, "m", s.depth_m);
    s.layers = static_cast<int>(b.number("layers", 1, 50, "(count)", s.layers));
    s.target_packing = b.number("target_packing", 0.3, 0.74, "(solid fraction)", s.target_packing);
    s.tolerance = b.number("tolerance", 1e-4, 0.1, "(solid fraction)", s.tolerance);
    s.settle_friction = b.number("settle_friction", 0, 5, "(coefficient)", s.settle_friction);
    s.min_friction = b.number("min_friction", 0, 5, "(coefficient)", s.min_friction);
    s.run_friction = b.number("run_friction", 0, 5, "(coefficient)", s.run_friction);
    s.max_trials = static_cast<int>(b.number("max_trials", 1, 20, "(count)", s.max_trials));
    if (b.has("closed_loop")) {
      const std::string v = b.text("closed_loop");
      if (v != "true" && v != "false") b.fail("closed_loop", "must be true or false");
      s.closed_loop = v == "true";
    }
    s.seed = static_cast<std::uint64_t>(b.number("seed", 0, 9.007e15, "(integer)", static_cast<double>(s.seed)));
  }
  if (r.has("grain")) {
    const Reader g = r.child("grain");
    g.onlyKeys({"shape", "equivalent_diameter_m", "circumscribed_radius_m", "distribution", "spread", "classes",
                "trisphere_spacing_ratio", "polyhedron", "ellipsoid"});
    if (g.has("shape")) {
      const std::string sh = g.text("shape");
      try {
        s.grain.kind = bed::grainKindFromName(sh);
      } catch (const std::invalid_argument&) {
        g.fail("shape", "'" + sh + "' is not a grain shape; use " + bed::grainKindList());
      }
    }
    s.grain.trisphere_spacing_ratio = g.number("trisphere_spacing_ratio", 0.05, 2, "(spacing / sub-radius)",
                                               s.grain.trisphere_spacing_ratio);
    if (g.has("equivalent_diameter_m") && g.has("circumscribed_radius_m"))
      g.fail("circumscribed_radius_m", "give either equivalent_diameter_m or circumscribed_radius_m, not both");
    if (g.has("equivalent_diameter_m")) s.grain.size.d_m = g.number("equivalent_diameter_m", 1e-5, 1, "m");
    if (g.has("circumscribed_radius_m")) {
      if (s.grain.kind != bed::GrainKind::TriSphere)
        g.fail("circumscribed_radius_m", "only tri-spheres are sized by circumscribed radius; use equivalent_diameter_m");
      s.grain.size.d_m = s.grain.trisphereEquivalentDiameter(g.number("circumscribed_radius_m", 1e-5, 1, "m"));
    }
    s.grain.size.kind = g.text("distribution", s.grain.size.kind);
    if (s.grain.size.kind != "mono" && s.grain.size.kind != "uniform" && s.grain.size.kind != "lognormal")
      g.fail("distribution", "'" + s.grain.size.kind + "' is unknown; use mono, uniform or lognormal");
    s.grain.size.spread = g.number("spread", 0, 10, "(d_max/d_min for uniform; sigma of ln d for lognormal)", s.grain.size.spread);
    s.grain.size.classes = static_cast<int>(g.number("classes", 2, 32, "(count)", s.grain.size.classes));
    if (g.has("polyhedron")) {
      const Reader p = g.child("polyhedron");
      p.onlyKeys({"vertices", "elongation", "flatness", "templates"});
      s.grain.poly_vertices = static_cast<int>(p.number("vertices", 4, 64, "(count)", s.grain.poly_vertices));
      s.grain.poly_elongation = p.number("elongation", 0.2, 1, "(b/a)", s.grain.poly_elongation);
      s.grain.poly_flatness = p.number("flatness", 0.2, 1, "(c/b)", s.grain.poly_flatness);
      s.grain.poly_templates = static_cast<int>(p.number("templates", 1, 64, "(count)", s.grain.poly_templates));
    }
    if (g.has("ellipsoid")) {
      const Reader e = g.child("ellipsoid");
      e.onlyKeys({"elongation", "flatness"});
      s.grain.ellipsoid_elongation = e.number("elongation", 0.2, 1, "(b/a)", s.grain.ellipsoid_elongation);
      s.grain.ellipsoid_flatness = e.number("flatness", 0.2, 1, "(c/b)", s.grain.ellipsoid_flatness);
    }
  }
  if (r.has("material")) {
    const Reader m = r.child("material");
    m.onlyKeys({"shear_modulus_Pa", "poisson", "density_kgm3", "restitution", "rolling_friction", "rolling_damping",
                "cohesion_Jm3", "wall_friction"});
    s.shear_modulus_Pa = m.number("shear_modulus_Pa", 1e3, 1e12, "Pa", s.shear_modulus_Pa);
    s.material.nu = m.number("poisson", 0, 0.5, "(ratio)", s.material.nu);
    s.material.density_kgm3 = m.number("density_kgm3", 1, 3e4, "kg/m^3", s.material.density_kgm3);
    s.material.restitution = m.number("restitution", 0.01, 1, "(coefficient)", s.material.restitution);
    s.material.rolling_friction = m.number("rolling_friction", 0, 1, "(coefficient)", s.material.rolling_friction);
    s.material.rolling_damping = m.number("rolling_damping", 0, 1, "(ratio)", s.material.rolling_damping);
    s.material.cohesion_Jm3 = m.number("cohesion_Jm3", 0, 1e9, "J/m^3", s.material.cohesion_Jm3);
    s.wall_friction = m.number("wall_friction", 0, 5, "(coefficient)", s.wall_friction);
  }
  if (r.has("run")) {
    const Reader u = r.child("run");
    u.onlyKeys({"dt_safety", "rest_energy", "max_settle_time_s", "freeze_depth_d"});
    s.dt_safety = u.number("dt_safety", 0.01, 0.5, "(fraction of the Rayleigh time)", s.dt_safety);
    s.rest_energy = u.number("rest_energy", 1e-9, 1e-1, "(kinetic energy / (M g d))", s.rest_energy);
    s.max_settle_time_s = u.number("max_settle_time_s", 0.01, 100, "s", s.max_settle_time_s);
    s.freeze_depth_d = u.number("freeze_depth_d", 0, 1000, "(grain sizes below the new layer; 0: hold none)",
                                s.freeze_depth_d);
  }
  try {
    s.validate(r.file());
  } catch (const std::invalid_argument& e) {
    throw yamlcheck::ConfigError(e.what());
  }
  return s;
}

bed::BedSpec loadBedSpec(const std::string& path) { return readBedSpec(Reader::load(path)); }

}  // namespace interlock::studies
