// SPDX-License-Identifier: GPL-3.0-or-later
// Bed measurements against lattice packings with closed-form densities, bed files, resume.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "bed/bedfile.hpp"
#include "bed/measure.hpp"
#include "bed/picture.hpp"
#include "bed/prepare.hpp"
#include "bed/scenes.hpp"

using namespace interlock;
using namespace interlock::bed;

namespace {
laws::Material grainMaterial() { return laws::Material{"g", 1e8, 0.3, 2500, 0.5, 0.5, 0, 0.3, 0}; }

// n^3 cells of a lattice with spacing a; basis points in units of a.
std::unique_ptr<World> lattice(const AnyShape& sh, double a, int n, const std::vector<Vec3>& basis) {
  auto w = std::make_unique<World>();
  const int s = w->addShape(sh);
  const int m = w->addMaterial(grainMaterial());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& b : basis) {
          Pose X;
          X.position_m = a * (Vec3(i, j, k) + b);
          w->addParticle(s, m, X);
        }
  return w;
}
}  // namespace

TEST(BedPacking, SimpleCubicSpheresArePiOverSix) {
  const double r = 1e-3, a = 2 * r;
  auto w = lattice(Sphere(r), a, 6, {Vec3(0.5, 0.5, 0.5)});
  // Window of whole unit cells away from the lattice edge: by centres it is exact.
  const Box3 win{Vec3::Constant(a), Vec3::Constant(5 * a)};
  EXPECT_NEAR(packingByCentres(*w, win), M_PI / 6, 1e-12);
  // Sampling: midpoint grid of 40 points per cell; error well below 1e-2 of the value.
  EXPECT_NEAR(packingBySampling(*w, win, a / 40), M_PI / 6, 3e-3);
}

TEST(BedPacking, FaceCentredCubicSpheresArePiOverThreeRootTwo) {
  const double r = 1e-3, a = 2 * std::sqrt(2.0) * r;  // touching along face diagonals
  auto w = lattice(Sphere(r), a, 6, {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)});
  const double phi = M_PI / (3 * std::sqrt(2.0));
  const Box3 win{Vec3::Constant(a - 1e-9), Vec3::Constant(5 * a - 1e-9)};
  EXPECT_NEAR(packingByCentres(*w, win), phi, 1e-9);
  // A grid not commensurate with the lattice (an aligned one samples the same chords in every cell).
  EXPECT_NEAR(packingBySampling(*w, win, a / 41.7), phi, 3e-3);
}

TEST(BedPacking, TriSphereSamplingMatchesItsExactUnionVolume) {
  // Overlapping sub-spheres: the sampled fraction must count the overlaps once, as the exact
  // union volume does (a sum of three sphere volumes would be 20 % too high here).
  const TriSphere t = TriSphere::fromCircumscribedRadius(2e-3);
  const double a = 2.05 * t.boundingRadius();
  auto w = lattice(t, a, 5, {Vec3(0.5, 0.5, 0.5)});
  const Box3 win{Vec3::Constant(a), Vec3::Constant(4 * a)};
  const double phi = t.volume() / (a * a * a);
  EXPECT_NEAR(packingByCentres(*w, win), phi, 1e-12);
  EXPECT_NEAR(packingBySampling(*w, win, a / 40), phi, 3e-3);
  EXPECT_LT(phi, 3 * 4.0 / 3 * M_PI * std::pow(t.subRadius(), 3) / (a * a * a) - 0.02);
}

TEST(BedPacking, SpaceFillingCubesPackToOne) {
  const double e = 2e-3;
  auto w = lattice(ConvexPolyhedron::box(Vec3::Constant(e)), e, 5, {Vec3(0.5, 0.5, 0.5)});
  const Box3 win{Vec3::Constant(e * 1.3), Vec3::Constant(e * 3.7)};  // cuts through cubes
  EXPECT_NEAR(packingBySampling(*w, win, e / 7.3), 1.0, 1e-12);
}

TEST(BedSurface, HeightMapOfOneLayerIsItsTop) {
  const double r = 1e-3;
  auto w = std::make_unique<World>();
  const int s = w->addShape(Sphere(r)), m = w->addMaterial(grainMaterial());
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      Pose X;
      X.position_m = Vec3((i + 0.5) * 2 * r, (j + 0.5) * 2 * r, 0.01);
      w->addParticle(s, m, X);
    }
  const HeightMap H = heightMap(*w, 0, 20 * r, 0, 20 * r, 10, 10);
  EXPECT_NEAR(H.mean(), 0.01 + r, 1e-15);
  EXPECT_NEAR(H.stddev(), 0, 1e-15);
  // Finer than the grains: each covered cell holds the exact cap height of its sphere.
  const int n = 40;
  const HeightMap F = heightMap(*w, 0, 20 * r, 0, 20 * r, n, n);
  int covered = 0;
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const double x = (ix + 0.5) * 20 * r / n, y = (iy + 0.5) * 20 * r / n;
      const double cx = (std::floor(x / (2 * r)) + 0.5) * 2 * r, cy = (std::floor(y / (2 * r)) + 0.5) * 2 * r;
      const double rho2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (rho2 >= r * r) continue;  // between the spheres: a hole, filled from neighbours
      ++covered;
      EXPECT_NEAR(F.z[iy * n + ix], 0.01 + std::sqrt(r * r - rho2), 1e-12);
    }
  EXPECT_GT(covered, n * n / 2);
}

TEST(BedSurface, PolyhedronTopIsItsUpperFace) {
  // A cube turned 30 degrees about z: every vertical line through its footprint leaves it
  // through the top face at z + e/2.
  const double e = 4e-3;
  auto w = std::make_unique<World>();
  const int s = w->addShape(ConvexPolyhedron::box(Vec3::Constant(e))), m = w->addMaterial(grainMaterial());
  Pose X;
  X.position_m = Vec3(0, 0, 0.02);
  X.orientation = Quat(Eigen::AngleAxisd(M_PI / 6, Vec3::UnitZ()));
  w->addParticle(s, m, X);
  for (double x : {-1e-3, 0.0, 1.3e-3})
    for (double y : {-1.1e-3, 0.4e-3}) EXPECT_NEAR(grainTopAt(*w, 0, x, y), 0.02 + e / 2, 1e-15);
  EXPECT_EQ(grainTopAt(*w, 0, 3e-3, 3e-3), -std::numeric_limits<double>::infinity());  // misses it
}

namespace {
// A small settling scene with every kind of state a checkpoint must carry: tri-spheres (3x3
// histories), polyhedra (warm directions), plane walls and a moving, rotating mesh wall.
std::unique_ptr<World> resumeScene(int threads) {
  scenes::SettleBoxParams p;
  p.kind = scenes::GrainKind::TriSphere;
  p.particles = 120;
  p.size_m = 3e-3;
  p.world.threads = threads;
  auto w = scenes::makeSettleBox(p);
  const int cube = w->addShape(ConvexPolyhedron::box(Vec3::Constant(4e-3)));
  for (int k = 0; k < 20; ++k) {
    Pose X;
    X.position_m = Vec3(0.006 + 0.0055 * (k % 5), 0.006 + 0.0055 * (k / 5), 0.045);
    std::uint64_t st = 99 + k;
    X.orientation = scenes::randomRotation(st);
    w->addParticle(cube, 0, X);
  }
  std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(0.03, 0, 0), Vec3(0, 0.03, 0), Vec3(0.03, 0.03, 0)};
  MeshWall mw;
  mw.name = "paddle";
  mw.mesh = std::make_shared<TriangleMesh>(v, std::vector<std::array<int, 3>>{{0, 1, 2}, {1, 3, 2}});
  mw.X.position_m = Vec3(0, 0, 0.0005);
  mw.velocity = Vec3(0, 0, 0.005);
  mw.omega = Vec3(0, 0, 0.2);
  w->addMesh(mw);
  return w;
}
}  // namespace

TEST(BedResume, SaveLoadContinueEqualsUninterruptedRunBitForBit) {
  auto a = resumeScene(1);
  a->step(4000);  // 39 ms: the lattice has collapsed onto the floor, contacts carry history
  const std::string bytes = packBed(*a, "{\"test\":1}");
  a->step(1500);
  const auto b = unpackBed(bytes, "memory", 2, "fix");  // and at another thread count
  EXPECT_EQ(b.meta, "{\"test\":1}");
  b.world->step(1500);
  EXPECT_GT(a->contactsPerParticle(), 0.3);  // the histories mattered
  EXPECT_EQ(a->stateHash(), b.world->stateHash());
  EXPECT_EQ(a->stepCount(), b.world->stepCount());
  EXPECT_EQ(a->time(), b.world->time());
  EXPECT_EQ(a->mesh(0).X.position_m, b.world->mesh(0).X.position_m);
}

TEST(BedResume, FileRoundTripKeepsEveryBit) {
  auto a = resumeScene(1);
  a->step(200);
  const std::string path = testing::TempDir() + "/roundtrip.ilbed";
  writeBedFile(path, *a, "meta");
  const auto b = readBedFile(path, 1);
  EXPECT_EQ(b.world->stateHash(), a->stateHash());
  EXPECT_EQ(packBed(*b.world, "meta"), packBed(*a, "meta"));  // the whole state, not just the hash
  std::remove(path.c_str());
}

namespace {
std::string errorOf(const std::string& bytes) {
  try {
    unpackBed(bytes, "bad.ilbed", 1, "FIX-IT");
  } catch (const BedFileError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(BedFile, DamagedFilesAreClearErrors) {
  auto a = resumeScene(1);
  a->step(10);
  const std::string good = packBed(*a, "m");
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_NE(errorOf(flipped).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(errorOf(good.substr(0, good.size() - 100)).find("truncated"), std::string::npos);
  EXPECT_NE(errorOf(good.substr(0, 10)).find("truncated header"), std::string::npos);
  EXPECT_NE(errorOf("hello world, not a bed").find("not an interlock bed file"), std::string::npos);
  std::string newer = good;
  newer[8] = 7;  // format version 7
  const std::string e = errorOf(newer);
  EXPECT_NE(e.find("version 7"), std::string::npos);
  EXPECT_NE(e.find("FIX-IT with this build"), std::string::npos);  // each error ends with the caller's fix
  EXPECT_NE(errorOf(flipped).find("corrupt; FIX-IT"), std::string::npos);
  EXPECT_NE(errorOf(good).find("bad.ilbed"), 0u);  // no error for the good one
  EXPECT_EQ(errorOf(good), "");
}

TEST(BedFile, FailedWriteKeepsThePreviousFile) {
  auto a = resumeScene(1);
  const std::string path = testing::TempDir() + "/keep.ilbed";
  writeBedFile(path, *a, "first");
  EXPECT_THROW(writeBedFile(testing::TempDir() + "/no/such/dir/x.ilbed", *a, "second"), BedFileError);
  EXPECT_EQ(readBedFile(path).meta, "first");
  std::remove(path.c_str());
}

namespace {
BedSpec smallSpec(int layers, double target, int threads) {
  BedSpec s;
  s.grain.kind = GrainKind::Sphere;
  s.grain.size.d_m = 8e-3;
  s.length_m = s.width_m = 0.08;
  s.depth_m = 0.025 * layers;
  s.layers = layers;
  s.target_packing = target;
  s.tolerance = 0.012;
  s.max_trials = 5;
  s.max_settle_time_s = 0.6;  // 10 mm-scale grains are at rest well within this
  s.threads = threads;
  return s;
}
}  // namespace

TEST(BedPrepare, LayeredSettlingReachesTheTargetPackingInEveryLayer) {
  const BedSpec s = smallSpec(2, 0.60, 1);
  BedReport rep;
  auto w = prepareBed(s, rep);
  ASSERT_EQ(rep.layers.size(), 2u);
  for (const auto& L : rep.layers) {
    EXPECT_TRUE(L.reached) << "layer " << L.layer << ": " << L.note;
    EXPECT_NEAR(L.packing, s.target_packing, s.tolerance);
    // The loose deposit at high friction was looser than the target: friction was lowered.
    EXPECT_LT(L.loose_packing, s.target_packing - s.tolerance);
    EXPECT_LT(L.friction, s.settle_friction);
  }
  EXPECT_TRUE(rep.reached);
  // The bed is done at the run friction, at rest, and its bulk is near the target.
  for (int m = 1; m < w->numMaterials(); ++m) EXPECT_EQ(w->material(m).friction, s.run_friction);
  EXPECT_NEAR(rep.packing, s.target_packing, 2 * s.tolerance);
  EXPECT_GT(rep.coordination, 3.0);
  EXPECT_GT(rep.surface_mean_m, 0.8 * s.depth_m);
  EXPECT_LT(rep.surface_mean_m, 1.3 * s.depth_m);
}

TEST(BedPrepare, UnreachableTargetIsReportedWithWhatTheLayerReached) {
  BedSpec s = smallSpec(1, 0.72, 1);  // denser than any random packing of spheres
  s.max_trials = 1;
  BedReport rep;
  prepareBed(s, rep);
  ASSERT_EQ(rep.layers.size(), 1u);
  EXPECT_FALSE(rep.reached);
  EXPECT_FALSE(rep.layers[0].reached);
  EXPECT_NE(rep.layers[0].note.find("reached only"), std::string::npos) << rep.layers[0].note;
  EXPECT_LT(rep.layers[0].packing, 0.70);
}

TEST(BedPrepare, SameSeedGivesTheSameBedAtOneAndTwoThreads) {
  BedSpec s = smallSpec(1, 0.62, 1);
  s.max_trials = 2;
  BedReport r1, r2;
  auto w1 = prepareBed(s, r1);
  s.threads = 2;
  auto w2 = prepareBed(s, r2);
  EXPECT_EQ(w1->stateHash(), w2->stateHash());
  EXPECT_EQ(r1.layers[0].friction, r2.layers[0].friction);
  EXPECT_GE(r1.layers[0].trials, 1);
}

// A preparation stopped after layer 1 (its checkpoint is what a killed run leaves) and resumed
// ends in the same bits as one never stopped, with the same per-layer report; the closed loop's
// trials (snapshots, restores) sit inside the checkpointed span.
TEST(BedPrepare, ResumedFromALayerCheckpointGivesTheSameBed) {
  BedSpec s = smallSpec(2, 0.62, 1);
  s.max_trials = 2;
  const std::string ck = testing::TempDir() + "/layers.ilck";
  std::remove(ck.c_str());
  BedReport r1, r2;
  auto w1 = prepareBed(s, r1, {}, LayerCheckpoints{ck, "spec A", false});
  ASSERT_TRUE(std::ifstream(ck).good());  // written after layer 1 (the caller removes it at the end)
  std::vector<std::string> said;
  Progress p;
  p.line = [&](const std::string& l) { said.push_back(l); };
  auto w2 = prepareBed(s, r2, p, LayerCheckpoints{ck, "spec A", true});
  ASSERT_FALSE(said.empty());
  EXPECT_NE(said.front().find("resuming from"), std::string::npos) << said.front();
  EXPECT_NE(said.front().find("after layer 1/2"), std::string::npos) << said.front();
  EXPECT_EQ(w1->stateHash(), w2->stateHash());
  EXPECT_EQ(packBed(*w1, ""), packBed(*w2, ""));
  ASSERT_EQ(r2.layers.size(), 2u);
  EXPECT_EQ(r1.layers[0].friction, r2.layers[0].friction);
  EXPECT_EQ(r1.layers[0].packing, r2.layers[0].packing);
  EXPECT_EQ(r1.packing, r2.packing);
  // A checkpoint of another spec is refused, naming the file and the fix.
  try {
    BedReport r3;
    prepareBed(s, r3, {}, LayerCheckpoints{ck, "spec B", true});
    FAIL() << "a checkpoint of another spec was used";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("layers.ilck"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another bed spec"), std::string::npos) << e.what();
  }
  std::remove(ck.c_str());
}

// Holding the grains well below the layer being settled (freeze_depth_d) is what makes a deep bed
// affordable: layer k then costs about its own grains, not k layers' worth. The bed it gives must
// be the bed the full procedure gives, within the procedure's own tolerance: every layer reached,
// and the whole-bed packing, surface and coordination as close as the bounds below.
TEST(BedPrepare, HoldingTheLowerLayersGivesTheSameBedWithinTheTolerance) {
  BedSpec s = smallSpec(3, 0.60, 1);
  BedReport full, held;
  auto w_full = prepareBed(s, full);
  s.freeze_depth_d = 1.0;
  std::vector<std::string> said;
  Progress p;
  p.line = [&](const std::string& l) { said.push_back(l); };
  auto w_held = prepareBed(s, held, p);
  // Grains were held for layers 2 and 3, and none is held in the finished bed.
  int holds = 0;
  for (const auto& l : said) holds += l.find("held while it settles") != std::string::npos && l.find(": 0 grains") == std::string::npos;
  EXPECT_EQ(holds, 2);
  for (unsigned char f : w_held->state().fixed) EXPECT_EQ(f, 0);
  ASSERT_EQ(held.layers.size(), 3u);
  for (const auto& L : held.layers) EXPECT_TRUE(L.reached) << "layer " << L.layer << ": " << L.note;
  // Within the procedure's tolerance in packing, a quarter grain in surface height, half a contact
  // in coordination. (Beds from other seeds of this spec spread by 0.005 in packing and 0.17 in
  // coordination: seeds 1-3 with all grains free gave 0.6024, 0.6019, 0.5975 and 5.31, 5.31, 5.15.)
  std::printf("bed packing full %.4f held %.4f; surface [mm] %.2f %.2f; coordination %.2f %.2f\n", full.packing,
              held.packing, 1e3 * full.surface_mean_m, 1e3 * held.surface_mean_m, full.coordination, held.coordination);
  EXPECT_NEAR(held.packing, full.packing, s.tolerance);
  EXPECT_NEAR(held.surface_mean_m, full.surface_mean_m, 0.25 * s.grain.size.d_m);
  EXPECT_NEAR(held.coordination, full.coordination, 0.5);
  // The finished bed is at rest after the release and the last settle.
  const auto& st = w_held->state();
  double mass = 0;
  for (double m : st.mass) mass += m;
  EXPECT_LT(w_held->kineticEnergy(), s.rest_energy * mass * 9.81 * s.grain.size.d_m);
}

// A tiled bed is the bed, copied: copy (ix, iy) is every grain shifted by (ix L, iy W) with its
// orientation and velocity, the far walls moved out, and the seams (where the copies' wall layers
// meet) add no overlap deeper than the bed already had: a grain lies against its wall with a
// micrometre overlap at most, so two copies' grains meet with about twice that.
TEST(BedTile, CopiesAreTheBedShiftedByItsBoxAndTheSeamsAddNoDeepOverlap) {
  BedSpec s = smallSpec(1, 0.6, 1);
  auto bed = makeBedBox(s);
  const int mat = bed->addMaterial(bed->material(0));
  depositGrains(*bed, s, s.grainsPerLayer(), 0.5 * s.grain.size.d_m, mat, 5);
  bed->step(6000);  // the lattice has fallen onto the floor and against the walls
  const int n = static_cast<int>(bed->state().size());
  const int nx = 3, ny = 2;
  auto t = tileBed(*bed, nx, ny, 2);
  ASSERT_EQ(static_cast<int>(t->state().size()), nx * ny * n);
  EXPECT_EQ(t->dt(), bed->dt());
  for (int iy = 0, j = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix)
      for (int i = 0; i < n; ++i, ++j) {
        ASSERT_EQ(t->state().x[j], bed->state().x[i] + Vec3(ix * s.length_m, iy * s.width_m, 0)) << j;
        // addParticle normalises the orientation: equal to the last bits of a unit quaternion.
        ASSERT_TRUE(t->state().q[j].isApprox(bed->state().q[i], 1e-15)) << j;
        ASSERT_EQ(t->state().v[j], bed->state().v[i]) << j;
        ASSERT_EQ(t->state().material[j], bed->state().material[i]) << j;
      }
  for (int p = 0; p < t->numPlanes(); ++p) {
    const auto& w = t->plane(p);
    if (w.name == "x1") EXPECT_EQ(w.X.position_m.x(), nx * s.length_m);
    if (w.name == "y1") EXPECT_EQ(w.X.position_m.y(), ny * s.width_m);
    if (w.name != "x1" && w.name != "y1") EXPECT_EQ(w.X.position_m, bed->plane(p).X.position_m) << w.name;
  }
  bed->step();
  t->step();
  EXPECT_LE(t->maxOverlapFraction(), std::max(1.01 * bed->maxOverlapFraction(), 1e-3));
  // Not a bed box: refused with what it needs.
  World other;
  PlaneWall lid;
  lid.name = "lid";
  other.addPlane(lid);
  EXPECT_THROW(tileBed(other, 2, 2), std::invalid_argument);
}

TEST(BedPrepare, BadSpecNamesTheFieldAndTheFix) {
  BedSpec s = smallSpec(4, 0.6, 1);
  s.depth_m = 0.04;  // 10 mm layers of 8 mm grains
  try {
    s.validate("quick.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use fewer layers"), std::string::npos) << e.what();
  }
}

TEST(BedPicture, PngAndVtkFilesAreWellFormed) {
  auto w = resumeScene(1);
  w->step(50);
  const std::string dir = testing::TempDir();
  writeSection(dir + "/sec.png", *w, 0.02, 0, 0.05, 0, 0.05, SectionColour::ContactForce, 200);
  std::ifstream f(dir + "/sec.png", std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(f)), {});
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
  const auto files = writeVtk(dir + "/grains", *w);
  ASSERT_EQ(files.size(), 3u);  // spheres (tri-sphere subs), polyhedra, mesh walls
  std::ifstream p(files[1]);
  std::string line;
  std::getline(p, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
}
