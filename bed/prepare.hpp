// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Test-bed preparation: the procedure of Johnson et al. (2015), section 5.2, as a closed loop.
///
/// Layers are deposited one at a time into an open box (floor and four side walls): each layer's
/// grains start on a loose lattice above the surface with random orientations and fall under
/// gravity with a high interparticle friction (a loose layer). Then, from the bottom layer up,
/// that layer's friction is lowered until the layer settles to the target packing density:
/// regula falsi on the friction, each trial restarting from the loose layer's saved state, until
/// the packing in the layer's window is within the tolerance. A layer that cannot reach the target
/// (too loose even at the lowest friction, or too dense even at the settling friction) is reported
/// with what it reached. Finally every grain's friction is set to the run value.
///
/// Packing is measured by point sampling (bed/measure.hpp) in each layer's window: the box
/// interior one grain size from the side walls, from the previous layer's surface level to this
/// layer's surface level less one grain size (the rough top is not bulk).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bed/measure.hpp"
#include "bed/scenes.hpp"
#include "integrate/world.hpp"

namespace interlock::bed {

using scenes::GrainKind;
using scenes::grainKindFromName;
using scenes::grainKindList;
using scenes::grainKinds;
const char* grainKindName(GrainKind k);

/// Distribution of the volume-equivalent diameter, by number.
struct SizeDistribution {
  std::string kind = "mono";   ///< mono | uniform (d uniform in [d_min, d_max]) | lognormal
  double d_m = 0;              ///< mono: the diameter; uniform/lognormal: the median
  double spread = 1;           ///< uniform: d_max / d_min; lognormal: sigma of ln d
  int classes = 5;             ///< discrete size classes (quantiles) for non-mono kinds
  /// Class diameters and their number fractions (equal), median-preserving.
  std::vector<double> classDiameters() const;
  void validate(const std::string& where) const;
};

/// Grain geometry at a given volume-equivalent diameter.
struct GrainSpec {
  GrainKind kind = GrainKind::TriSphere;
  SizeDistribution size;
  double trisphere_spacing_ratio = 1.0;  ///< centre spacing / sub-radius (Johnson et al.: ~1)
  int poly_vertices = 12;                ///< angular grain generator (shapes/polyhedron.hpp)
  double poly_elongation = 0.8, poly_flatness = 0.8;
  int poly_templates = 8;                ///< distinct random polyhedra per size class
  /// Ellipsoid axis ratios b/a and c/b (Zingg's elongation and flatness), each in (0, 1].
  double ellipsoid_elongation = 0.8, ellipsoid_flatness = 0.8;
  /// Volume-equivalent diameter of a tri-sphere of circumscribed radius R with this spacing.
  double trisphereEquivalentDiameter(double R_m) const;
};

struct BedSpec {
  std::string name = "bed";
  double length_m = 0.4, width_m = 0.2, depth_m = 0.05;  ///< box x, y; bed depth (z)
  int layers = 7;
  double target_packing = 0.60;
  double tolerance = 0.01;
  double settle_friction = 0.9;      ///< high friction of the loose deposit
  double min_friction = 0.0;         ///< lowest friction tried
  double run_friction = 0.8;         ///< friction set when the bed is done
  int max_trials = 6;                ///< friction trials per layer after the loose deposit
  bool closed_loop = true;           ///< false: deposit at settle_friction only (Fig. 3 points)
  GrainSpec grain;
  laws::Material material{"soil", 0, 0.3, 2875, 0.5, 0.8, 0, 0.3, 0};  ///< E set from shear_modulus
  double shear_modulus_Pa = 0.05e9;
  double wall_friction = 0.5;
  double dt_safety = 0.2;
  double rest_energy = 1e-5;         ///< at rest: kinetic energy < rest_energy * N m g d
  double max_settle_time_s = 2.0;    ///< per settling phase
  /// Grains whose centre lies more than this many grain sizes (d) below a new layer's window are
  /// held (World::setFixed) while that layer settles, and released, with one more settle of the
  /// whole bed, after the last layer. 0: none held, every layer settles with all grains below it.
  /// Layer k then costs about the layer and a band below it instead of k layers.
  double freeze_depth_d = 0;
  std::uint64_t seed = 1;
  int threads = 1;
  void validate(const std::string& where) const;
  /// Grains per layer: target packing x layer volume / mean grain volume.
  int grainsPerLayer() const;
};

struct LayerReport {
  int layer;
  int grains;
  double loose_packing;      ///< after the deposit at settle_friction
  double friction;           ///< friction it was settled with
  double packing;            ///< reached, in its window
  double z_lo_m, z_hi_m;     ///< window
  int trials;
  bool reached;
  std::string note;          ///< why not, when not reached
};

struct BedReport {
  std::vector<LayerReport> layers;
  double packing = 0;             ///< whole-bed window (one grain size from walls, floor, surface)
  double surface_mean_m = 0, surface_std_m = 0;
  double coordination = 0;
  double d_mean_m = 0;            ///< mean volume-equivalent diameter
  int grains = 0;
  double wall_s = 0, simulated_s = 0;
  double cpu_s = 0;               ///< CPU seconds of the preparing process, all threads (0: not measured)
  long steps = 0;
  double peak_rss_mb = 0;
  bool reached = true;
};

struct Progress {
  std::function<void(const std::string&)> line;  ///< progress lines (stderr in the CLI)
};

/// Layer checkpoints of a bed preparation. With a path, the world and the report so far are
/// written there (atomically, bed-file container) after every finished layer; with `resume`
/// and the file present, preparation continues after its last layer, bit for bit as if never
/// stopped. `fingerprint` (the spec as text) must match the checkpoint's, else the file is
/// refused with the fix. The caller removes the file once the bed is written.
struct LayerCheckpoints {
  std::string path;
  std::string fingerprint;
  bool resume = false;
};

/// Builds the box world (floor at z = 0, walls at x = 0, L and y = 0, W) with no grains yet.
std::unique_ptr<World> makeBedBox(const BedSpec& spec);
/// Adds `n` grains of the spec on a loose lattice between z_lo and upward; class draws and
/// orientations from rng_seed. Material index `mat`. Returns the index of the first grain.
int depositGrains(World& w, const BedSpec& spec, int n, double z_lo_m, int mat, std::uint64_t rng_seed);
/// Runs until at rest (see BedSpec::rest_energy) or max_settle_time_s; returns steps taken.
long settle(World& w, const BedSpec& spec, const Progress& prog = {});
/// The layered closed loop. The returned world has every grain at run_friction.
std::unique_ptr<World> prepareBed(const BedSpec& spec, BedReport& report, const Progress& prog = {},
                                  const LayerCheckpoints& ck = {});
/// nx x ny copies of a prepared bed side by side, in a box nx times as long and ny times as wide:
/// a settled column tiled to a full-size floor, for measuring the cost of a full-size run when
/// preparing the full box is too slow. The box is the bed's (walls named floor, x0, x1, y0, y1,
/// as makeBedBox makes them): x1 and y1 move out, the others stay. Shapes, materials, the time
/// step and each grain's position, orientation, velocity and angular velocity are copied (copy
/// (ix, iy) shifted by (ix L, iy W)); contact histories are not, so tangential springs start
/// from zero. The copies' wall layers meet at the seams: a seam is looser than the bulk.
/// Throws std::invalid_argument if the bed's walls are not such a box.
std::unique_ptr<World> tileBed(const World& bed, int nx, int ny, int threads = 1);
/// The bed's surface height map: cells of one grain size over the whole box floor.
HeightMap bedHeightMap(const World& w, const BedSpec& spec);
/// Its mean over the interior (cell centres one grain size or more from the side walls) [m].
double interiorSurface(const HeightMap& H, const BedSpec& spec);
/// Whole-bed measurements (packing, surface, coordination) into report.
void measureBed(const World& w, const BedSpec& spec, BedReport& report);

}  // namespace interlock::bed
