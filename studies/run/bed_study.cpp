// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/run/bed_study.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bed/bedfile.hpp"
#include "bed/measure.hpp"
#include "bed/picture.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "shapes/util/text.hpp"
#include "studies/io/results_json.hpp"
#include "studies/plots/run_plot.hpp"

namespace interlock::studies {

using nlohmann::json;
using util::fmt;

namespace {
json specToJson(const bed::BedSpec& s) {
  json j{{"name", s.name},
              {"length_m", s.length_m},
              {"width_m", s.width_m},
              {"depth_m", s.depth_m},
              {"layers", s.layers},
              {"target_packing", s.target_packing},
              {"tolerance", s.tolerance},
              {"settle_friction", s.settle_friction},
              {"min_friction", s.min_friction},
              {"run_friction", s.run_friction},
              {"closed_loop", s.closed_loop},
              {"seed", s.seed},
              {"grain",
               {{"shape", bed::grainKindName(s.grain.kind)},
                {"equivalent_diameter_m", s.grain.size.d_m},
                {"distribution", s.grain.size.kind},
                {"spread", s.grain.size.spread},
                {"classes", s.grain.size.classes},
                {"class_diameters_m", s.grain.size.classDiameters()},
                {"trisphere_spacing_ratio", s.grain.trisphere_spacing_ratio},
                {"polyhedron",
                 {{"vertices", s.grain.poly_vertices},
                  {"elongation", s.grain.poly_elongation},
                  {"flatness", s.grain.poly_flatness},
                  {"templates", s.grain.poly_templates}}}}},
              {"material",
               {{"shear_modulus_Pa", s.shear_modulus_Pa},
                {"poisson", s.material.nu},
                {"density_kgm3", s.material.density_kgm3},
                {"restitution", s.material.restitution},
                {"rolling_friction", s.material.rolling_friction},
                {"cohesion_Jm3", s.material.cohesion_Jm3},
                {"wall_friction", s.wall_friction}}},
              {"grains_per_layer", s.grainsPerLayer()}};
  // Only ellipsoid beds carry their axis ratios: the spec (and so the fingerprint that decides
  // whether a cached bed is reused) of every other bed stays what it was before ellipsoids.
  // Likewise the hold depth, only where grains are held.
  if (s.freeze_depth_d > 0) j["freeze_depth_d"] = s.freeze_depth_d;
  if (s.grain.kind == bed::GrainKind::Ellipsoid)
    j["grain"]["ellipsoid"] = {{"elongation", s.grain.ellipsoid_elongation}, {"flatness", s.grain.ellipsoid_flatness}};
  return j;
}

}  // namespace

std::string bedSpecJson(const bed::BedSpec& s) { return specToJson(s).dump(2); }
std::string bedReportJson(const bed::BedSpec& s, const bed::BedReport& r) {
  return json{{"spec", specToJson(s)}, {"report", r}}.dump(2);
}

bed::Progress stderrProgress(const bed::BedSpec& spec) {
  const util::Stopwatch clock;
  auto done = std::make_shared<int>(0);
  const int layers = spec.layers;
  // Held grains below (freeze_depth_d) cost little, so each layer then costs about its own grains
  // and a band below them, taken as two layers' worth from the third on.
  const bool held = spec.freeze_depth_d > 0;
  bed::Progress p;
  p.line = [clock, done, layers, held](const std::string& s) {
    const double el = clock.seconds();
    std::string eta;
    if (s.rfind("layer ", 0) == 0 && s.find(": packing ") != std::string::npos) {
      ++*done;
      // Layer k costs about k times the first (all grains below settle with it): sum_{k>d} k / sum_{k<=d} k.
      double a = 0, b = 0;
      for (int k = 1; k <= layers; ++k) (k <= *done ? a : b) += held ? std::min(k, 2) : k;
      eta = ", about " + util::timeText(el * b / a) + " left";
    }
    std::cerr << "[" << util::timeText(el) << eta << "] " << s << std::endl;
  };
  return p;
}

int runBedTile(const std::string& in, int nx, int ny, const std::string& out) {
  const auto b = bed::readBedFile(in, 1);
  json meta;
  try {
    meta = json::parse(b.meta);
    (void)meta.at("spec").at("length_m").get<double>(), (void)meta.at("spec").at("width_m").get<double>();
    (void)meta.at("spec").at("grains_per_layer").get<int>();
  } catch (const std::exception&) {
    throw std::invalid_argument(in + ": its metadata has no bed spec (spec.length_m, width_m, grains_per_layer); "
                                "tile a bed written by interlock bed");
  }
  std::unique_ptr<World> w;
  try {
    w = bed::tileBed(*b.world, nx, ny);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in + ": " + e.what() + "; tile a bed written by interlock bed");
  }
  auto& sp = meta["spec"];
  sp["length_m"] = nx * sp["length_m"].get<double>();
  sp["width_m"] = ny * sp["width_m"].get<double>();
  sp["grains_per_layer"] = nx * ny * sp["grains_per_layer"].get<int>();
  sp["name"] = sp.value("name", std::string("bed")) + "-tiled";
  meta["tiled"] = {{"from", in}, {"nx", nx}, {"ny", ny},
                   {"note", "copies of one prepared bed side by side; the report is the copied bed's; contact "
                            "histories start afresh; the seams are the copies' wall layers"}};
  std::filesystem::create_directories(out);
  bed::writeBedFile(out + "/bed.ilbed", *w, meta.dump(2));
  util::writeFileAtomic(out + "/bed.json", meta.dump(2) + "\n");
  std::printf("wrote %s/bed.ilbed: %zu grains, %g x %g m\n", out.c_str(), w->state().size(), sp["length_m"].get<double>(),
              sp["width_m"].get<double>());
  return 0;
}

int runBed(const bed::BedSpec& spec, const std::string& out, bool resume) {
  std::filesystem::create_directories(out);
  std::cerr << "interlock bed '" << spec.name << "': " << spec.layers << " layers of " << spec.grainsPerLayer() << " "
            << bed::grainKindName(spec.grain.kind) << " grains (d_eq " << spec.grain.size.d_m * 1e3
            << " mm), target packing " << spec.target_packing << " +- " << spec.tolerance << ", " << spec.threads
            << " threads\n";
  bed::BedReport rep;
  const bed::LayerCheckpoints ck{out + "/bed.ilck", json::parse(bedSpecJson(spec)).dump(), resume};
  auto w = bed::prepareBed(spec, rep, stderrProgress(spec), ck);
  const std::string meta = bedReportJson(spec, rep);
  bed::writeBedFile(out + "/bed.ilbed", *w, meta);
  std::filesystem::remove(ck.path);
  util::writeFileAtomic(out + "/bed.json", meta + "\n");
  const double d = spec.grain.size.d_m;
  // Packing profile with depth (interior, one grain size from the walls) and the height map.
  {
    const bed::Box3 reg{Vec3(d, d, 0), Vec3(spec.length_m - d, spec.width_m - d, rep.surface_mean_m)};
    const int bins = std::max(2, static_cast<int>(rep.surface_mean_m / d));
    std::ostringstream os;
    os << "z_lo_m,z_hi_m,packing\n";
    for (const auto& b : bed::packingProfile(*w, reg, bins, d / 8))
      os << b.z_lo_m << "," << b.z_hi_m << "," << b.packing << "\n";
    util::writeFileAtomic(out + "/profile.csv", os.str());
    const auto H = bed::bedHeightMap(*w, spec);
    const int nx = H.nx, ny = H.ny;
    std::ostringstream hs;
    hs << "x_m,y_m,z_m\n";
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        hs << (ix + 0.5) * spec.length_m / nx << "," << (iy + 0.5) * spec.width_m / ny << "," << H.z[iy * nx + ix] << "\n";
    util::writeFileAtomic(out + "/heightmap.csv", hs.str());
  }
  const double zt = rep.surface_mean_m + 2 * d;
  bed::writeSection(out + "/section_packing.png", *w, 0.5 * spec.width_m, 0, spec.length_m, 0, zt,
                    bed::SectionColour::Packing);
  bed::writeSection(out + "/section_force.png", *w, 0.5 * spec.width_m, 0, spec.length_m, 0, zt,
                    bed::SectionColour::ContactForce);
  bed::writeVtk(out + "/bed", *w);
  std::printf("%6s %7s %10s %9s %9s %7s  %s\n", "layer", "grains", "loose_PD", "friction", "PD", "trials", "reached");
  for (const auto& L : rep.layers)
    std::printf("%6d %7d %10.4f %9.4f %9.4f %7d  %s\n", L.layer, L.grains, L.loose_packing, L.friction, L.packing,
                L.trials, L.reached ? "yes" : ("NO: " + L.note).c_str());
  std::printf("bed: %d grains, packing %.4f (target %.3f), surface %.4f m +- %.4f, coordination %.2f\n", rep.grains,
              rep.packing, spec.target_packing, rep.surface_mean_m, rep.surface_std_m, rep.coordination);
  std::printf("time %.1f s wall for %.3f s simulated (%ld steps), peak memory %.0f MB; wrote %s/bed.ilbed\n",
              rep.wall_s, rep.simulated_s, rep.steps, rep.peak_rss_mb, out.c_str());
  return rep.reached ? 0 : 5;
}

bed::BedSpec withShape(const bed::BedSpec& base, bed::GrainKind k) {
  bed::BedSpec s = base;
  s.grain.kind = k;  // the size distribution is in volume-equivalent diameter: unchanged
  s.name = base.name + "-" + bed::grainKindName(k);
  return s;
}

int runFig3(const bed::BedSpec& base, const std::vector<bed::GrainKind>& shapes, const std::vector<double>& frictions,
            const std::string& out) {
  std::filesystem::create_directories(out);
  std::ostringstream csv;
  csv << "# interlock Fig. 3 study: packing reached vs the friction a loose layer (deposited at settle_friction) "
         "settles with\nshape,friction,packing,wall_s\n";
  for (auto k : shapes) {
    bed::BedSpec s = withShape(base, k);
    s.layers = 1;
    s.depth_m = base.depth_m / base.layers;
    s.closed_loop = false;
    const util::Stopwatch t0;
    auto w = bed::makeBedBox(s);
    const int mat = w->addMaterial(w->material(0));
    {
      laws::Material m = w->material(mat);
      m.friction = s.settle_friction;
      w->setMaterial(mat, m);
    }
    bed::depositGrains(*w, s, s.grainsPerLayer(), 0.5 * s.grain.size.d_m, mat, s.seed * 7919);
    bed::settle(*w, s);
    binio::Writer snap;
    w->save(snap);
    const double d = s.grain.size.d_m;
    for (double mu : frictions) {
      const util::Stopwatch t1;
      binio::Reader r(snap.bytes().data(), snap.bytes().size(), "snapshot");
      auto t = World::load(r, s.threads);
      laws::Material m = t->material(mat);
      m.friction = mu;
      t->setMaterial(mat, m);
      if (mu != s.settle_friction) bed::settle(*t, s);
      const double surface = bed::interiorSurface(bed::bedHeightMap(*t, s), s);
      const bed::Box3 win{Vec3(d, d, 0.5 * d), Vec3(s.length_m - d, s.width_m - d, surface - d)};
      const double phi = bed::packingBySampling(*t, win, d / 8);
      const double ws = t1.seconds();
      csv << bed::grainKindName(k) << "," << mu << "," << phi << "," << ws << "\n";
      std::cerr << bed::grainKindName(k) << ": friction " << mu << " -> packing " << phi << " (" << ws << " s)\n";
    }
    std::cerr << bed::grainKindName(k) << " done in "
              << t0.seconds() << " s\n";
  }
  util::writeFileAtomic(out + "/fig3.csv", csv.str());
  runPlot("plot_lines.py", {out + "/fig3.csv", out + "/fig3.png", "--x", "friction", "--y", "packing", "--group",
                            "shape", "--xlabel", "interparticle friction while settling", "--ylabel",
                            "packing density (solid fraction)", "--title", "packing vs settling friction (cf. Johnson et al. 2015 Fig. 3)"});
  std::cout << csv.str();
  return 0;
}

int runMatched(const bed::BedSpec& base, const std::vector<bed::GrainKind>& shapes, const std::string& out) {
  std::filesystem::create_directories(out);
  json rows = json::array();
  std::ostringstream csv, md;
  csv << "shape,grains,d_mean_m,packing,surface_mean_m,surface_std_m,coordination,reached,wall_s,peak_rss_mb\n";
  md << "# Matched beds\n\nSame box, layers, target packing (" << base.target_packing << " +- " << base.tolerance
     << "), volume-equivalent size distribution (" << base.grain.size.kind << ", d = " << base.grain.size.d_m * 1e3
     << " mm) and grains per layer (" << base.grainsPerLayer()
     << "), so the same solid volume: the surface height then differs only by the packing residual.\n\n"
     << "| shape | grains | d_mean [mm] | packing | surface [mm] | roughness [mm] | coordination | reached | wall [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<bed::BedReport> reps;
  for (auto k : shapes) {
    bed::BedSpec s = withShape(base, k);
    bed::BedReport rep;
    auto w = bed::prepareBed(s, rep, stderrProgress(s));
    bed::writeBedFile(out + "/" + bed::grainKindName(k) + ".ilbed", *w, bedReportJson(s, rep));
    reps.push_back(rep);
    csv << bed::grainKindName(k) << "," << rep.grains << "," << rep.d_mean_m << "," << rep.packing << ","
        << rep.surface_mean_m << "," << rep.surface_std_m << "," << rep.coordination << "," << rep.reached << ","
        << rep.wall_s << "," << rep.peak_rss_mb << "\n";
    md << "| " << bed::grainKindName(k) << " | " << rep.grains << " | " << fmt("%.3f", rep.d_mean_m * 1e3) << " | "
       << fmt("%.4f", rep.packing) << " | " << fmt("%.2f", rep.surface_mean_m * 1e3) << " | "
       << fmt("%.2f", rep.surface_std_m * 1e3) << " | " << fmt("%.2f", rep.coordination) << " | "
       << (rep.reached ? "yes" : "no") << " | " << fmt("%.0f", rep.wall_s) << " |\n";
    rows.push_back(json::parse(bedReportJson(s, rep)));
  }
  double pmin = 1, pmax = 0, hmin = 1e9, hmax = -1e9;
  for (const auto& r : reps)
    pmin = std::min(pmin, r.packing), pmax = std::max(pmax, r.packing), hmin = std::min(hmin, r.surface_mean_m),
    hmax = std::max(hmax, r.surface_mean_m);
  md << "\nResiduals across shapes: packing spread " << fmt("%.4f", pmax - pmin) << ", surface height spread "
     << fmt("%.2f", (hmax - hmin) * 1e3) << " mm.\n";
  util::writeFileAtomic(out + "/matched.csv", csv.str());
  util::writeFileAtomic(out + "/matched.json", json{{"beds", rows}, {"packing_spread", pmax - pmin}, {"surface_spread_m", hmax - hmin}}.dump(2) + "\n");
  util::writeFileAtomic(out + "/matched.md", md.str());
  std::cout << md.str();
  bool ok = true;
  for (const auto& r : reps) ok = ok && r.reached;
  return ok ? 0 : 5;
}

}  // namespace interlock::studies
