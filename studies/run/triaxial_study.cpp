// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/run/triaxial_study.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bed/bedfile.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "shapes/util/text.hpp"
#include "studies/io/results_json.hpp"
#include "studies/plots/run_plot.hpp"
#include "studies/run/bed_study.hpp"

namespace interlock::studies {

using nlohmann::json;
using util::fmt;

namespace {
json specJson(const bed::TriaxialSpec& s) {
  return json{{"name", s.name},
              {"shape", bed::grainKindName(s.grain.kind)},
              {"equivalent_diameter_m", s.grain.size.d_m},
              {"distribution", s.grain.size.kind},
              {"grains", s.grains},
              {"shear_modulus_Pa", s.shear_modulus_Pa},
              {"poisson", s.material.nu},
              {"density_kgm3", s.material.density_kgm3},
              {"restitution", s.material.restitution},
              {"friction", s.friction},
              {"prep_friction", s.prep_friction},
              {"confining_Pa", s.confining_Pa},
              {"strain_rate_per_s", s.strainRate()},
              {"max_strain", s.max_strain},
              {"output_strain", s.output_strain},
              {"servo_alpha", s.servo.alpha},
              {"seed", s.seed},
              {"threads", s.threads}};
}

}  // namespace

bed::TriaxialSpec presetTriaxial(const std::string& name) {
  bed::TriaxialSpec s;
  s.name = name;
  if (name == "quick") {
    // 300 grains (~6 grains across): the polyhedra (GJK/EPA per pair, ~8 ms a step for 300 on
    // this shared 2-core VM) then take ~6 min and all three shapes ~8 min. Boundary layers are
    // a large part of such a sample: the numbers compare shapes; they are not a bulk friction
    // angle (use --grains 1000+ for that). I = 5e-3: with mu(I) = mu_s + (mu_2 - mu_s) /
    // (1 + I0 / I) (GDR MiDi 2004, I0 = 0.28, mu_2 - mu_s = 0.26) the rate adds ~0.005 to the
    // friction coefficient, ~0.3 deg, against 2.5x fewer steps than I = 2e-3.
    s.grains = 300;
    s.inertial_number = 5e-3;
    s.max_strain = 0.2;
    s.output_strain = 0.002;
  } else {
    throw std::invalid_argument("unknown triaxial preset '" + name + "': use quick");
  }
  return s;
}

int runTriaxialStudy(const bed::TriaxialSpec& base, const std::vector<bed::GrainKind>& shapes, const std::string& out) {
  std::filesystem::create_directories(out);
  const util::Stopwatch t0;
  std::ostringstream csv, md, table;
  csv << "# interlock triaxial: curve samples are means over each output interval; strains from the start of "
         "shearing, compression positive\n"
      << "shape,axial_strain,volumetric_strain,sigma1_Pa,sigma3_Pa,sigma_x_Pa,sigma_y_Pa,stress_ratio,phi_deg,"
         "coordination,time_s\n";
  json per = json::array();
  std::vector<bed::TriaxialResult> results;
  bool all_reached = true;
  for (auto k : shapes) {
    bed::TriaxialSpec s = base;
    s.grain.kind = k;  // same volume-equivalent size distribution
    s.name = base.name + "-" + bed::grainKindName(k);
    bed::Progress prog;
    prog.line = [t0](const std::string& line) {
      const double el = t0.seconds();
      std::cerr << "[" << util::timeText(el) << "] " << line << std::endl;
    };
    const bed::TriaxialResult r = bed::runTriaxial(s, prog);
    all_reached = all_reached && r.iso_reached && r.sigma3_held;
    for (const auto& c : r.curve)
      csv << r.shape << "," << c.axial_strain << "," << c.volumetric_strain << "," << c.sigma1_Pa << "," << c.sigma3_Pa
          << "," << c.sigma_x_Pa << "," << c.sigma_y_Pa << "," << c.stress_ratio << "," << c.phi_deg << ","
          << c.coordination << "," << c.time_s << "\n";
    per.push_back(json{{"spec", specJson(s)}, {"result", r}});
    results.push_back(r);
    util::writeFileAtomic(out + "/curves.csv", csv.str());  // partial results survive a later failure
    util::writeFileAtomic(out + "/results.json", per.dump(2) + "\n");
  }
  const bool plotted = runPlot("plot_triaxial.py", {out + "/curves.csv", out + "/triaxial.png"});

  table << "| shape | grains | packing (start of shear) | peak phi [deg] | peak s1/s3 | e1 at peak [%] | residual phi [deg] "
           "| residual s1/s3 | max psi [deg] | max -dev/de1 | I | s3 max dev [%] | run time [s] |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results)
    table << "| " << r.shape << " | " << r.grains << " | " << fmt("%.3f", r.initial_packing) << " | "
          << fmt("%.1f", r.peak_phi_deg) << " | " << fmt("%.2f", r.peak_stress_ratio) << " | "
          << fmt("%.1f", 100 * r.peak_strain) << " | " << fmt("%.1f", r.residual_phi_deg) << " | "
          << fmt("%.2f", r.residual_stress_ratio) << " | " << fmt("%.1f", r.max_dilatancy_deg) << " | "
          << fmt("%.2f", r.max_dilatancy_rate) << " | " << fmt("%.1e", r.inertial_number) << " | "
          << fmt("%.1f", 100 * r.sigma3_max_deviation) << " | " << fmt("%.0f", r.wall_s)
          << (r.iso_reached ? "" : " (isotropic stage NOT converged)")
          << (r.sigma3_held ? "" : " (sigma3 NOT held: not a valid test)") << " |\n";
  md << "# Triaxial compression per grain shape\n\n"
     << "Cf. Johnson et al. (2015) Fig. 7 (stress ratio versus axial strain, DEM soil versus lab). Cuboid sample "
        "between six frictionless walls, gravity off; deposited under gravity at friction "
     << base.prep_friction << ", compressed isotropically to sigma3 = " << base.confining_Pa / 1e3
     << " kPa, friction then set to " << base.friction << " and sheared at a constant axial strain rate ("
     << fmt("%.3g", base.strainRate()) << " /s) to " << 100 * base.max_strain
     << " % axial strain with the lateral walls servo-held at sigma3. Same volume-equivalent grain diameter for "
        "every shape ("
     << fmt("%.2f", base.grain.size.d_m * 1e3) << " mm), shear modulus " << base.shear_modulus_Pa / 1e9
     << " GPa, density " << base.material.density_kgm3 << " kg/m^3, restitution " << base.material.restitution
     << ".\n\n"
     << (plotted ? "![stress ratio and volumetric strain versus axial strain](triaxial.png)\n\n" : "(plot failed)\n\n")
     << table.str() << "\n"
     << "- phi = asin((s1 - s3) / (s1 + s3)); the peak is that of the curve smoothed over +-0.5 % axial strain; "
        "residual = mean over the last 20 % of the strain range.\n"
     << "- psi: largest dilatancy angle, sin psi = D / (2 + D) with D = -dev/de1 the slope over a 2 % strain "
        "window (Vermeer & de Borst 1984, triaxial compression; compression positive).\n"
     << "- I = rate x d x sqrt(rho / sigma3): quasi-static for I < 1e-2 (GDR MiDi 2004).\n"
     << "- s3 max dev: largest deviation of the interval-mean lateral stress from sigma3 during shearing.\n"
     << "- No lab curve is plotted: the repository holds no digitised Fig. 7 data (plot_triaxial.py --lab "
        "takes one).\n";
  util::writeFileAtomic(out + "/report.md", md.str());
  std::cout << table.str();
  std::cout << "wrote " << out << "/curves.csv, results.json, report.md" << (plotted ? ", triaxial.png" : "") << "\n";
  return all_reached ? 0 : 5;
}

}  // namespace interlock::studies
