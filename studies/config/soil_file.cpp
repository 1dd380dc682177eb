// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/config/soil_file.hpp"

#include "studies/config/yaml_check.hpp"

namespace interlock::terra {

SoilParams loadSoil(const std::string& path) {
  using yamlcheck::Reader;
  const Reader r = Reader::load(path);
  r.onlyKeys({"name", "provenance", "caveats", "cohesion_Pa", "friction_angle_deg",
              "shear_deformation_modulus_m", "pressure_sinkage", "exit_angle_deg", "theta_m",
              "density_kgm3"});
  SoilParams s;
  s.name = r.text("name");
  s.provenance = r.text("provenance");
  s.caveats = r.text("caveats", "");
  s.c_Pa = r.number("cohesion_Pa", 0, 1e6, "Pa");
  s.phi_deg = r.number("friction_angle_deg", 0, 60, "deg");
  s.K_m = r.number("shear_deformation_modulus_m", 1e-6, 1.0, "m");
  s.theta2_deg = r.number("exit_angle_deg", -45, 0, "deg", 0.0);
  s.density_kgm3 = r.number("density_kgm3", 0, 1e4, "kg/m^3", 0.0);
  const Reader ps = r.child("pressure_sinkage");
  const std::string form = ps.text("form");
  s.n = ps.number("n", 0.1, 3.0, "(dimensionless)");
  if (form == "bekker") {
    ps.onlyKeys({"form", "n", "k_c", "k_phi"});
    s.form = SoilParams::Form::Bekker;
    s.k_c = ps.number("k_c", -1e9, 1e9, "N/m^(n+1)");
    s.k_phi = ps.number("k_phi", 0, 1e12, "N/m^(n+2)");
  } else if (form == "reece") {
    ps.onlyKeys({"form", "n", "k_eq_Pa", "b_plate_m"});
    s.form = SoilParams::Form::ReeceKeq;
    s.k_eq_Pa = ps.number("k_eq_Pa", 1, 1e12, "Pa");
    s.b_plate_m = ps.number("b_plate_m", 0, 10, "m (0: the wheel width)", 0.0);
  } else {
    ps.fail("form", "'" + form + "' is not a pressure-sinkage form; use 'bekker' (k_c, k_phi, n) or 'reece' (k_eq_Pa, b_plate_m, n)");
  }
  if (r.has("theta_m")) {
    const Reader tm = r.child("theta_m");
    tm.onlyKeys({"c1", "c2"});
    s.c1 = tm.number("c1", 0, 1, "(dimensionless)");
    s.c2 = tm.number("c2", -1, 1, "(dimensionless)");
  }
  return s;
}

}  // namespace interlock::terra
