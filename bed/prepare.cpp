// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/prepare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "bed/bedfile.hpp"
#include "bed/measure.hpp"
#include "shapes/grain.hpp"
#include "shapes/util/binio.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "shapes/util/resources.hpp"
#include "shapes/util/rng.hpp"

namespace interlock::bed {

const char* grainKindName(GrainKind k) { return shapeKindName(k); }

std::vector<double> SizeDistribution::classDiameters() const {
  if (kind == "mono") return {d_m};
  std::vector<double> d;
  for (int k = 0; k < classes; ++k) {
    const double u = (k + 0.5) / classes;  // class quantile (equal number fractions)
    if (kind == "uniform") {
      const double dmin = 2 * d_m / (1 + spread), dmax = spread * dmin;  // median d_m
      d.push_back(dmin + u * (dmax - dmin));
    } else {
      // lognormal: inverse normal CDF by bisection on erf (exact enough for class centres)
      double lo = -8, hi = 8;
      for (int it = 0; it < 100; ++it) {
        const double m = 0.5 * (lo + hi);
        (0.5 * std::erfc(-m / std::sqrt(2.0)) < u ? lo : hi) = m;
      }
      d.push_back(d_m * std::exp(spread * 0.5 * (lo + hi)));
    }
  }
  return d;
}

void SizeDistribution::validate(const std::string& where) const {
  if (kind != "mono" && kind != "uniform" && kind != "lognormal")
    throw std::invalid_argument(where + ": size distribution '" + kind + "' is unknown; use mono, uniform or lognormal");
  if (!(d_m > 0)) throw std::invalid_argument(where + ": grain diameter must be > 0 m");
  if (kind == "uniform" && !(spread >= 1 && spread <= 10))
    throw std::invalid_argument(where + ": uniform spread (d_max/d_min) must be in [1, 10]");
  if (kind == "lognormal" && !(spread > 0 && spread <= 1))
    throw std::invalid_argument(where + ": lognormal spread (sigma of ln d) must be in (0, 1]");
  if (kind != "mono" && !(classes >= 2 && classes <= 32))
    throw std::invalid_argument(where + ": size classes must be in [2, 32]");
}

double GrainSpec::trisphereEquivalentDiameter(double R) const {
  const TriSphere t = TriSphere::fromCircumscribedRadius(R, trisphere_spacing_ratio);
  return std::cbrt(6.0 * t.volume() / M_PI);
}

void BedSpec::validate(const std::string& where) const {
  grain.size.validate(where);
  const double d = grain.size.classDiameters().back();
  auto need = [&](bool ok, const std::string& msg) {
    if (!ok) throw std::invalid_argument(where + ": " + msg);
  };
  need(length_m > 4 * d && width_m > 4 * d, "the box must be at least 4 grain sizes long and wide");
  need(layers >= 1 && layers <= 50, "layers must be in [1, 50]");
  // A layer's window is its thickness less one grain size at the rough top: keep >= 1 d of bulk.
  need(depth_m / layers >= 2 * d,
       "layer thickness depth/layers = " + std::to_string(depth_m / layers) + " m is below 2 grain sizes (" +
           std::to_string(2 * d) + " m): use fewer layers or a deeper bed");
  need(target_packing > 0.3 && target_packing < 0.74, "target_packing must be in (0.3, 0.74)");
  need(tolerance > 0 && tolerance < 0.1, "tolerance must be in (0, 0.1)");
  need(settle_friction >= 0 && min_friction >= 0 && min_friction <= settle_friction,
       "frictions must satisfy 0 <= min_friction <= settle_friction");
  need(run_friction >= 0 && wall_friction >= 0, "run_friction and wall_friction must be >= 0");
  need(shear_modulus_Pa > 0, "shear_modulus_Pa must be > 0");
  need(max_trials >= 1 && max_trials <= 20, "max_trials must be in [1, 20]");
  need(rest_energy > 0 && max_settle_time_s > 0, "rest_energy and max_settle_time_s must be > 0");
  need(freeze_depth_d >= 0, "freeze_depth_d must be >= 0 (grain sizes; 0 holds no grains)");
  need(grain.trisphere_spacing_ratio > 0 && grain.trisphere_spacing_ratio <= 2, "trisphere spacing ratio must be in (0, 2]");
  need(grain.poly_vertices >= 4 && grain.poly_templates >= 1, "polyhedra need >= 4 vertices and >= 1 template");
  need(grain.ellipsoid_elongation > 0 && grain.ellipsoid_elongation <= 1 && grain.ellipsoid_flatness > 0 &&
           grain.ellipsoid_flatness <= 1,
       "ellipsoid elongation (b/a) and flatness (c/b) must be in (0, 1]");
  need(threads >= 1, "threads must be >= 1");
}

namespace {
double meanGrainVolume(const BedSpec& spec) {
  double v = 0;
  const auto ds = spec.grain.size.classDiameters();
  for (double d : ds) v += M_PI / 6 * d * d * d;
  return v / ds.size();
}

laws::Material soil(const BedSpec& spec, double friction) {
  laws::Material m = spec.material;
  m.E_Pa = 2 * spec.shear_modulus_Pa * (1 + m.nu);
  m.friction = friction;
  return m;
}

// Shapes of one spec, added once per world: per size class one sphere / tri-sphere, or
// poly_templates polyhedra. Returns shape indices per class.
std::vector<std::vector<int>> addGrainShapes(World& w, const BedSpec& spec) {
  std::vector<std::vector<int>> cls;
  const auto ds = spec.grain.size.classDiameters();
  const double tri1 = spec.grain.trisphereEquivalentDiameter(1.0);  // d_eq of R = 1 m
  for (size_t c = 0; c < ds.size(); ++c) {
    std::vector<int> ids;
    switch (spec.grain.kind) {
      case GrainKind::Sphere: ids.push_back(w.addShape(Sphere(0.5 * ds[c]))); break;
      case GrainKind::TriSphere:
        ids.push_back(w.addShape(TriSphere::fromCircumscribedRadius(ds[c] / tri1, spec.grain.trisphere_spacing_ratio)));
        break;
      case GrainKind::Ellipsoid:
        ids.push_back(w.addShape(Ellipsoid::fromEquivalentDiameter(ds[c], spec.grain.ellipsoid_elongation,
                                                                   spec.grain.ellipsoid_flatness)));
        break;
      case ShapeKind::Plane:
      case ShapeKind::Triangle:
      case ShapeKind::Count: throw std::invalid_argument("bed: a wall is not a grain shape");
      case GrainKind::Polyhedron:
        for (int t = 0; t < spec.grain.poly_templates; ++t) {
          AngularGrainParams gp;
          gp.n_vertices = spec.grain.poly_vertices;
          gp.elongation = spec.grain.poly_elongation;
          gp.flatness = spec.grain.poly_flatness;
          gp.equivalent_diameter_m = ds[c];
          gp.seed = spec.seed * 1000003ull + c * 101 + t;
          ids.push_back(w.addShape(generateAngularGrain(gp)));
        }
    }
    cls.push_back(ids);
  }
  return cls;
}
}  // namespace

int BedSpec::grainsPerLayer() const {
  return std::max(1, static_cast<int>(std::lround(target_packing * length_m * width_m * (depth_m / layers) /
                                                  meanGrainVolume(*this))));
}

std::unique_ptr<World> makeBedBox(const BedSpec& spec) {
  WorldConfig wc;
  wc.dt_safety = spec.dt_safety;
  wc.threads = spec.threads;
  auto w = std::make_unique<World>(wc);
  const int wall = w->addMaterial(soil(spec, spec.wall_friction));
  scenes::addBoxWalls(*w, Vec3(spec.length_m, spec.width_m, spec.depth_m), wall, false);
  addGrainShapes(*w, spec);
  // Time step from the smallest Hertz radius among the shapes (not only those present yet).
  double rh = std::numeric_limits<double>::infinity();
  for (int k = 0; k < w->numShapes(); ++k) {
    // Walls (the box) set no grain time scale.
    rh = std::min(rh, visitGrain(w->shape(k), rh, [](const auto& g) { return timeStepRadius(g); }));
  }
  const auto m = soil(spec, spec.settle_friction);
  w->setTimeStep(spec.dt_safety * laws::rayleighTime(rh, m.density_kgm3, m.shearModulus(), m.nu));
  return w;
}

int depositGrains(World& w, const BedSpec& spec, int n, double z_lo, int mat, std::uint64_t seed) {
  // Shapes were added by makeBedBox in class order; recover the per-class lists.
  const auto ds = spec.grain.size.classDiameters();
  const int per = spec.grain.kind == GrainKind::Polyhedron ? spec.grain.poly_templates : 1;
  double rmax = 0;
  for (int s = 0; s < w.numShapes(); ++s) rmax = std::max(rmax, w.shape(s).ref().boundingRadius());
  const double a = 2.05 * rmax;  // lattice spacing: no two grains touch at the start
  const int nx = std::max(1, static_cast<int>((spec.length_m - 2 * rmax) / a));
  const int ny = std::max(1, static_cast<int>((spec.width_m - 2 * rmax) / a));
  const double ox = 0.5 * (spec.length_m - (nx - 1) * a), oy = 0.5 * (spec.width_m - (ny - 1) * a);
  Rng rng(seed);
  const int first = static_cast<int>(w.state().size());
  for (int k = 0; k < n; ++k) {
    const int layer = k / (nx * ny), rem = k % (nx * ny);
    Pose X;
    // A square lattice with a small jitter (+-2 % of the spacing). Nearly regular: frictionless
    // monodisperse grains settling from it can order (see the Fig. 3 study's caveat).
    const double jx = rng.uniform(-0.02, 0.02) * a, jy = rng.uniform(-0.02, 0.02) * a;
    X.position_m = Vec3(ox + (rem % nx) * a + jx, oy + (rem / nx) * a + jy, z_lo + rmax + layer * a);
    std::uint64_t st = rng.next();
    X.orientation = scenes::randomRotation(st);
    const int c = static_cast<int>(rng.uniform() * ds.size()) % static_cast<int>(ds.size());
    const int t = static_cast<int>(rng.uniform() * per) % per;
    const Vec3 v(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), 0);
    w.addParticle(c * per + t, mat, X, v);
  }
  return first;
}

long settle(World& w, const BedSpec& spec, const Progress& prog) {
  const auto& s = w.state();
  const double g = w.config().gravity.norm();
  const double d = spec.grain.size.d_m;
  double mass = 0;
  for (double m : s.mass) mass += m;
  const double e_rest = spec.rest_energy * mass * g * d;
  w.step(1);
  const double dt = w.dt();
  const long check = std::max(50L, static_cast<long>(0.005 / dt));  // every 5 ms
  const long max_steps = static_cast<long>(spec.max_settle_time_s / dt);
  const long min_steps = static_cast<long>(0.05 / dt);  // let the fall start (50 ms)
  long steps = 1;
  // A paper-size layer settles for an hour or more: say where it is every half minute, with the
  // time left if it runs to max_settle_time_s (it stops sooner once at rest).
  const util::Stopwatch clock;
  double said_at = 0;
  while (steps < max_steps) {
    w.step(static_cast<int>(check));
    steps += check;
    const double ke = w.kineticEnergy();
    if (steps >= min_steps && ke < e_rest) break;
    if (prog.line && clock.seconds() - said_at >= 30) {
      said_at = clock.seconds();
      std::ostringstream os;
      os << "  settling " << s.size() << " grains: " << steps * dt << " of at most " << spec.max_settle_time_s
         << " s simulated, KE/(M g d) = " << ke / (mass * g * d) << " (at rest below " << spec.rest_energy
         << "), at most " << util::timeText(said_at / steps * (max_steps - steps)) << " left";
      prog.line(os.str());
    }
  }
  if (prog.line) {
    std::ostringstream os;
    int held = 0;
    for (unsigned char f : s.fixed) held += f != 0;
    os << "  settled " << s.size() << " grains" << (held ? " (" + std::to_string(held) + " held)" : std::string()) << " in "
       << steps << " steps (" << steps * dt << " s), KE/(M g d) = " << w.kineticEnergy() / (mass * g * d);
    prog.line(os.str());
  }
  return steps;
}

namespace {
std::string snapshot(const World& w) {
  binio::Writer wr;
  w.save(wr);
  return std::move(wr.bytes());
}
std::unique_ptr<World> restore(const std::string& bytes, int threads) {
  binio::Reader r(bytes.data(), bytes.size(), "in-memory snapshot");
  return World::load(r, threads);
}

// Surface level: the mean top of the grains over the interior, less half a grain size.
double surfaceLevel(const World& w, const BedSpec& spec) {
  return interiorSurface(bedHeightMap(w, spec), spec) - 0.5 * spec.grain.size.d_m;
}

Box3 interiorWindow(const BedSpec& spec, double z_lo, double z_hi) {
  const double d = spec.grain.size.d_m;
  return Box3{Vec3(d, d, z_lo), Vec3(spec.length_m - d, spec.width_m - d, z_hi)};
}
}  // namespace

std::unique_ptr<World> tileBed(const World& bed, int nx, int ny, int threads) {
  if (nx < 1 || ny < 1) throw std::invalid_argument("tileBed: copies along x and y must be >= 1");
  int x1 = -1, y1 = -1;
  for (int p = 0; p < bed.numPlanes(); ++p) {
    const std::string& name = bed.plane(p).name;
    if (name == "x1") x1 = p;
    if (name == "y1") y1 = p;
    if (name != "floor" && name != "x0" && name != "x1" && name != "y0" && name != "y1")
      throw std::invalid_argument("tileBed: wall '" + name + "' is not one of a bed box's (floor, x0, x1, y0, y1)");
  }
  if (x1 < 0 || y1 < 0 || bed.numMeshes() > 0)
    throw std::invalid_argument("tileBed: the bed needs its box's x1 and y1 walls and no mesh walls");
  const double L = bed.plane(x1).X.position_m.x(), W = bed.plane(y1).X.position_m.y();
  WorldConfig wc = bed.config();
  wc.threads = threads;
  auto w = std::make_unique<World>(wc);
  for (int k = 0; k < bed.numShapes(); ++k) w->addShape(bed.shape(k));
  for (int m = 0; m < bed.numMaterials(); ++m) w->addMaterial(bed.material(m));
  for (int p = 0; p < bed.numPlanes(); ++p) {
    PlaneWall pw = bed.plane(p);
    if (p == x1) pw.X.position_m.x() = nx * L;
    if (p == y1) pw.X.position_m.y() = ny * W;
    w->addPlane(pw);
  }
  w->setTimeStep(bed.dt());
  const auto& s = bed.state();
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      for (int i = 0; i < static_cast<int>(s.size()); ++i) {
        Pose X;
        X.position_m = s.x[i] + Vec3(ix * L, iy * W, 0);
        X.orientation = s.q[i];
        const int j = w->addParticle(s.shape[i], s.material[i], X, s.v[i], s.omega(i));
        if (s.fixed[i]) w->setFixed(j);
      }
  return w;
}

HeightMap bedHeightMap(const World& w, const BedSpec& spec) {
  const double d = spec.grain.size.d_m;
  const int nx = std::max(2, static_cast<int>(spec.length_m / d)), ny = std::max(2, static_cast<int>(spec.width_m / d));
  return heightMap(w, 0, spec.length_m, 0, spec.width_m, nx, ny);
}

double interiorSurface(const HeightMap& H, const BedSpec& spec) {
  const double d = spec.grain.size.d_m;
  return H.meanIn(d, spec.length_m - d, d, spec.width_m - d);
}

void measureBed(const World& w, const BedSpec& spec, BedReport& rep) {
  const double d = spec.grain.size.d_m;
  const HeightMap H = bedHeightMap(w, spec);
  const int nx = H.nx, ny = H.ny;
  rep.surface_mean_m = interiorSurface(H, spec);
  double s2 = 0;
  int n = 0;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x = (ix + 0.5) * spec.length_m / nx, y = (iy + 0.5) * spec.width_m / ny;
      if (x < d || x > spec.length_m - d || y < d || y > spec.width_m - d) continue;
      s2 += std::pow(H.z[iy * nx + ix] - rep.surface_mean_m, 2), ++n;
    }
  rep.surface_std_m = n ? std::sqrt(s2 / n) : 0;
  const Box3 win = interiorWindow(spec, d, rep.surface_mean_m - d);
  rep.packing = packingBySampling(w, win, d / 8);
  rep.coordination = coordinationNumber(w, win);
  rep.grains = static_cast<int>(w.state().size());
  double dm = 0;
  for (int i = 0; i < rep.grains; ++i) dm += grainEquivalentDiameter(w, i);
  rep.d_mean_m = rep.grains ? dm / rep.grains : 0;
}

namespace {
constexpr std::uint32_t kLayerCheckpointVersion = 1;

std::string packLayers(const World& w, const LayerCheckpoints& ck, int layers_done, double level,
                       const BedReport& rep) {
  binio::Writer m;
  m.pod(kLayerCheckpointVersion);
  m.str(ck.fingerprint);
  m.pod(layers_done), m.pod(level), m.pod(rep.reached);
  m.pod<std::uint64_t>(rep.layers.size());
  for (const auto& L : rep.layers) {
    m.pod(L.layer), m.pod(L.grains), m.pod(L.loose_packing), m.pod(L.friction), m.pod(L.packing);
    m.pod(L.z_lo_m), m.pod(L.z_hi_m), m.pod(L.trials), m.pod(L.reached);
    m.str(L.note);
  }
  return packBed(w, m.bytes());
}

// Returns the world and fills layers_done, level and rep from a checkpoint (bed-file checks
// first: magic, version, size, checksum, each naming the file).
std::unique_ptr<World> unpackLayers(const std::string& path, const LayerCheckpoints& ck, int threads, int& layers_done,
                                    double& level, BedReport& rep) {
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  LoadedBed b = unpackBed(bytes, path, threads, "delete the layer checkpoint to prepare the bed afresh");
  binio::Reader r(b.meta.data(), b.meta.size(), path);
  r.section("bed layer checkpoint");
  if (r.pod<std::uint32_t>() != kLayerCheckpointVersion)
    r.fail("layer checkpoint version differs from this build's; delete it to prepare the bed afresh");
  if (r.str() != ck.fingerprint)
    r.fail("layer checkpoint was written for another bed spec; restore the config or delete the checkpoint to "
           "prepare the bed afresh");
  layers_done = r.pod<int>();
  level = r.pod<double>();
  rep.reached = r.pod<bool>();
  const auto n = r.pod<std::uint64_t>();
  if (n != static_cast<std::uint64_t>(layers_done)) r.fail("layer count disagrees with the layers done (damaged checkpoint)");
  for (std::uint64_t k = 0; k < n; ++k) {
    LayerReport L{};
    L.layer = r.pod<int>(), L.grains = r.pod<int>(), L.loose_packing = r.pod<double>(), L.friction = r.pod<double>();
    L.packing = r.pod<double>(), L.z_lo_m = r.pod<double>(), L.z_hi_m = r.pod<double>(), L.trials = r.pod<int>();
    L.reached = r.pod<bool>();
    L.note = r.str();
    rep.layers.push_back(L);
  }
  return std::move(b.world);
}
}  // namespace

std::unique_ptr<World> prepareBed(const BedSpec& spec, BedReport& rep, const Progress& prog,
                                  const LayerCheckpoints& ck) {
  spec.validate("bed '" + spec.name + "'");
  const util::Stopwatch t0;
  const double cpu0 = util::processCpuSeconds();
  const double d = spec.grain.size.d_m;
  const int per_layer = spec.grainsPerLayer();
  const double sample = d / 8;
  double level = 0.5 * d;  // bottom of the first window: half a grain above the floor
  rep = BedReport{};
  auto say = [&](const std::string& s) {
    if (prog.line) prog.line(s);
  };
  int first_layer = 0;
  std::unique_ptr<World> w;
  if (ck.resume && !ck.path.empty() && std::ifstream(ck.path).good()) {
    w = unpackLayers(ck.path, ck, spec.threads, first_layer, level, rep);
    say("resuming from " + ck.path + " after layer " + std::to_string(first_layer) + "/" + std::to_string(spec.layers));
  } else {
    w = makeBedBox(spec);
  }
  // Held grains: those well below the layer being settled (BedSpec::freeze_depth_d). A grain
  // once held stays held (the windows only rise) until all are released after the last layer.
  auto hold_below = [&](double z_m) {
    auto& st = w->state();
    int held = 0;
    for (int i = 0; i < static_cast<int>(st.size()); ++i) {
      if (!st.fixed[i] && st.x[i].z() < z_m) w->setFixed(i);
      held += st.fixed[i] != 0;
    }
    return held;
  };
  for (int k = first_layer; k < spec.layers; ++k) {
    if (spec.freeze_depth_d > 0 && k > 0) {
      const double z = level - spec.freeze_depth_d * d;
      const int held = hold_below(z);
      std::ostringstream os;
      os << "layer " << k + 1 << ": " << held << " grains below z = " << z << " m held while it settles";
      say(os.str());
    }
    const int mat = w->addMaterial(soil(spec, spec.settle_friction));
    double top = 0;
    for (int i = 0; i < static_cast<int>(w->state().size()); ++i) top = std::max(top, grainTop(*w, i));
    depositGrains(*w, spec, per_layer, top + 0.5 * d, mat, spec.seed * 7919 + k);
    {
      std::ostringstream os;
      os << "layer " << k + 1 << "/" << spec.layers << ": " << per_layer << " grains deposited at friction "
         << spec.settle_friction;
      say(os.str());
    }
    settle(*w, spec, prog);
    LayerReport L{};
    L.layer = k + 1;
    L.grains = per_layer;
    auto measure = [&](const World& W, double& z_hi) {
      z_hi = surfaceLevel(W, spec) - 0.5 * d;
      return packingBySampling(W, interiorWindow(spec, level, z_hi), sample);
    };
    double z_hi;
    L.loose_packing = measure(*w, z_hi);
    L.friction = spec.settle_friction;
    L.packing = L.loose_packing;
    L.trials = 0;
    const double target = spec.target_packing, tol = spec.tolerance;
    if (spec.closed_loop && std::abs(L.packing - target) > tol) {
      if (L.packing > target + tol) {
        L.note = "denser than the target even at the settling friction " + std::to_string(spec.settle_friction) +
                 "; raise settle_friction or the target";
      } else {
        const std::string loose = snapshot(*w);
        double mu_hi = spec.settle_friction, phi_hi = L.packing;  // loose end
        double mu_lo = spec.min_friction, phi_lo = 0;
        std::unique_ptr<World> best;
        double best_err = std::abs(L.packing - target), best_phi = L.packing, best_mu = mu_hi, best_zhi = z_hi;
        auto trial = [&](double mu) {
          auto t = restore(loose, spec.threads);
          laws::Material m = t->material(mat);
          m.friction = mu;
          t->setMaterial(mat, m);
          settle(*t, spec, prog);
          double zh;
          const double phi = measure(*t, zh);
          ++L.trials;
          {
            std::ostringstream os;
            os << "  layer " << k + 1 << " trial " << L.trials << ": friction " << mu << " -> packing " << phi;
            say(os.str());
          }
          if (std::abs(phi - target) < best_err) best_err = std::abs(phi - target), best_phi = phi, best_mu = mu, best_zhi = zh, best = std::move(t);
          return phi;
        };
        // First trial at a third of the settling friction (Fig. 3: most of the packing range lies
        // below it); while still too loose, halve the friction (frictionless settling, the
        // slowest to come to rest, is tried last, as min_friction).
        double mu = std::max(spec.min_friction, spec.settle_friction / 3);
        bool bracketed = false;
        for (;;) {
          const double phi = trial(mu);
          if (phi >= target - tol) {
            mu_lo = mu, phi_lo = phi, bracketed = true;
            break;
          }
          mu_hi = mu, phi_hi = phi;
          if (mu <= spec.min_friction || L.trials >= spec.max_trials) break;
          mu = mu > 2 * spec.min_friction + 0.02 ? 0.5 * mu : spec.min_friction;
        }
        if (!bracketed) {
          std::ostringstream os;
          os << "reached only " << best_phi << " (lowest friction tried " << mu_hi
             << "); lower min_friction, raise max_trials, or lower the target";
          L.note = os.str();
        } else {
          // Regula falsi (Illinois) on packing(mu) - target, decreasing in mu.
          int side = 0;
          while (best_err > tol && L.trials < spec.max_trials) {
            double mu = mu_lo + (phi_lo - target) * (mu_hi - mu_lo) / (phi_lo - phi_hi);
            if (!(mu > mu_lo && mu < mu_hi)) mu = 0.5 * (mu_lo + mu_hi);
            const double phi = trial(mu);
            if (phi > target) {
              mu_lo = mu, phi_lo = phi;
              if (side == -1) phi_hi = target + 0.5 * (phi_hi - target);
              side = -1;
            } else {
              mu_hi = mu, phi_hi = phi;
              if (side == 1) phi_lo = target + 0.5 * (phi_lo - target);
              side = 1;
            }
          }
          if (best_err > tol) {
            std::ostringstream os;
            os << "closest after " << L.trials << " trials: " << best_phi << " at friction " << best_mu
               << "; raise max_trials or the tolerance";
            L.note = os.str();
          }
        }
        if (best) w = std::move(best);
        L.packing = best_phi, L.friction = best_mu, z_hi = best_zhi;
      }
    }
    L.z_lo_m = level, L.z_hi_m = z_hi;
    L.reached = !spec.closed_loop || std::abs(L.packing - target) <= tol;
    rep.reached = rep.reached && L.reached;
    {
      std::ostringstream os;
      os << "layer " << k + 1 << ": packing " << L.packing << " at friction " << L.friction
         << (L.reached ? "" : "  NOT REACHED: " + L.note);
      say(os.str());
    }
    rep.layers.push_back(L);
    level = z_hi;  // windows tile the bed: the next starts where this one ends
    // A checkpoint only between layers: a killed run loses at most the layer in progress. The
    // world is saved as it is now, so the next layer starts from the same bits whether or not
    // the run was stopped here.
    if (!ck.path.empty() && k + 1 < spec.layers) util::writeFileAtomic(ck.path, packLayers(*w, ck, k + 1, level, rep));
  }
  if (spec.freeze_depth_d > 0) {
    // Release the held grains and let the whole bed settle once more: they have not yet felt
    // the layers laid on them since they were held.
    int released = 0;
    for (int i = 0; i < static_cast<int>(w->state().size()); ++i)
      if (w->state().fixed[i]) w->setFixed(i, false), ++released;
    if (released > 0) {
      say("releasing " + std::to_string(released) + " held grains; the whole bed settles once more");
      settle(*w, spec, prog);
    }
  }
  // The run friction for every grain (materials 1..layers); the walls keep theirs.
  for (int m = 1; m < w->numMaterials(); ++m) {
    laws::Material mm = w->material(m);
    mm.friction = spec.run_friction;
    w->setMaterial(m, mm);
  }
  measureBed(*w, spec, rep);
  rep.simulated_s = w->time();
  rep.steps = w->stepCount();
  rep.wall_s = t0.seconds();
  rep.cpu_s = util::processCpuSeconds() - cpu0;
  rep.peak_rss_mb = util::peakRssMb();
  return w;
}

}  // namespace interlock::bed
