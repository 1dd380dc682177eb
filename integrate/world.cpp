// SPDX-License-Identifier: GPL-3.0-or-later
#include "integrate/world.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <sstream>

#include "contact/analytic.hpp"
#include "integrate/rotation.hpp"
#include "shapes/grain.hpp"

namespace interlock {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

int maxSub(ShapeKind k) { return k == ShapeKind::TriSphere ? 3 : 1; }

// Per-contact history, carried from step to step while the contact persists. A pair's slots are
// found through its occupancy mask (World::Impl::slot_mask), so the pair loop reads only the
// slots that hold a contact.
struct HistSlot {
  int key = -1;  // sub_a * 3 + sub_b; -1 empty
  interaction::History hist;  // the composed interaction's, opaque here
};

// One grain's contact with one wall surface, carried while it persists. Stored sparsely: only
// grains that touch a wall hold any (the dense table of 4 slots per sub-body it replaced was
// 544 B per sphere and 1.6 kB per tri-sphere, nearly all of it empty).
struct WallSlot {
  int wall = -1;   // plane w: w; mesh w: kMeshBase + w
  int owner = -1;  // the grain
  // The slot's number within its grain: slots are matched and summed in this order, and a new
  // contact takes the lowest free number, which is the order the dense table (first empty slot)
  // had, so the sparse store reproduces its results bit for bit.
  std::uint16_t idx = 0;
  unsigned char sub_a = 0;  // the grain's sub-body (tri-sphere: 0..2)
  bool touched = false;
  Vec3 normal = Vec3::Zero();
  Vec3 F = Vec3::Zero();      // force on the particle this step
  Vec3 point = Vec3::Zero();
  interaction::History hist;  // the composed interaction's, opaque here
};
constexpr int kMeshBase = 1 << 20;

struct Pair {
  int i, j;
  int hist_off, cap;
};

// What the pair loop reads of a particle, packed into one record (two cache lines) and rebuilt
// each force evaluation: the SoA arrays would cost a cache line each per neighbour visit. The
// first line holds what decides whether a pair touches (position, radii, kind, finiteness), the
// second what only a touching pair reads (velocities, mass, inertia): most listed pairs in a
// sphere bed do not touch (the skin), and each of those used to cost both lines of its second
// grain, whose kind sat in the second.
struct alignas(64) Hot {
  Vec3 x;           // position (world) [m]
  double sphere_r;  // radius when kind == Sphere; the sub-spheres' radius when kind == TriSphere
  double bound_r, hertz_r;
  ShapeKind kind;
  int material;
  // x finite and, for a tri-sphere, its three sub-centres: decided once per grain here (Eigen's
  // allFinite, called six times per listed tri-sphere pair, was 4 % of a quick wheel step).
  bool finite;
  bool fixed;  // held (World::setFixed): a pair of two held grains is not evaluated
  alignas(64) Vec3 v;  // velocity (world) [m/s]
  Vec3 w;              // angular velocity (world) [rad/s]
  double m, I;         // mass, mean principal inertia
};
static_assert(sizeof(Hot) == 128, "Hot: two cache lines");

inline bool finite3(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

Pose poseOf(const ParticleState& s, int i) {
  Pose X;
  X.position_m = s.x[i];
  X.orientation = s.q[i];
  return X;
}
}  // namespace

namespace {
// A raw, cache-line aligned block whose pages stay mapped from one neighbour-list build to the
// next. The list's arrays used to be allocated afresh at every build; each build then touched
// ~10 MB of new pages for 20,000 spheres, and the page faults were half of its time (with the
// one-pass search, 22 ms a build; with glibc keeping freed blocks mapped, 11 ms, but the heap's
// holes raised peak memory).
// Growing does not keep the contents: only a region whose contents are dead is ever grown.
class Region {
 public:
  Region() = default;
  Region(const Region&) = delete;
  Region& operator=(const Region&) = delete;
  ~Region() { release(); }
  std::byte* room(size_t bytes) {
    if (bytes > cap_) {
      release();
      // An eighth more than asked: a settling bed's list grows a little at most builds. Pages
      // not yet written are not resident, so the margin costs address space, not memory.
      cap_ = bytes + bytes / 8 + 4096;
      p_ = static_cast<std::byte*>(::operator new(cap_, std::align_val_t(64)));
    }
    return p_;
  }
  size_t capacity() const { return cap_; }
  void swap(Region& o) noexcept { std::swap(p_, o.p_), std::swap(cap_, o.cap_); }

 private:
  void release() {
    if (p_) ::operator delete(p_, std::align_val_t(64));
    p_ = nullptr, cap_ = 0;
  }
  std::byte* p_ = nullptr;
  size_t cap_ = 0;
};

// n values of T inside a Region (the region owns the memory).
template <class T>
struct Span {
  T* p = nullptr;
  size_t n = 0;
  size_t size() const { return n; }
  bool empty() const { return n == 0; }
  T* data() const { return p; }
  T& operator[](size_t k) const { return p[k]; }
  T* begin() const { return p; }
  T* end() const { return p + n; }
};

constexpr size_t alignUp(size_t b) { return (b + 63) / 64 * 64; }
// Bytes of a list region for np pairs with nslots history slots: pairs, histories, contact
// counts, and the pairs' occupancy masks where some pair has more than one slot (nslots > np).
constexpr size_t listBytes(size_t np, size_t nslots) {
  return alignUp(np * sizeof(Pair)) + alignUp(nslots * sizeof(HistSlot)) + alignUp(np * sizeof(int)) +
         alignUp((nslots > np ? np : 0) * sizeof(std::uint16_t));
}
// Bytes of a force region for np pairs: each pair's wrench, and the per-grain lists (two entries a pair).
constexpr size_t forceBytes(size_t np) { return alignUp(np * sizeof(interaction::Wrench)) + alignUp(2 * np * sizeof(int)); }
}  // namespace

struct World::Impl {
  // The pair arrays, in two regions that trade roles at each neighbour-list build. The list
  // region holds the pairs (sorted by (i, j)), their history slots and contact counts; the force
  // region each pair's last wrench and the per-grain pair lists. A build writes the new list into
  // the force region, whose contents it does not need, carrying histories over from the list
  // region; the old list's region then holds the new forces. No memory is allocated once the
  // list has stopped growing, and the two regions hold what the old list and the new one held
  // side by side at a build.
  Region list_mem, force_mem;
  Span<Pair> pairs;
  Span<HistSlot> hist;
  Span<int> pair_contacts;
  // Per pair, which of its history slots hold a contact: bit e for slot e (a tri-sphere pair has
  // 9). The pair loop used to scan all of a touching pair's slots twice a step, to clear their
  // `touched` flags and then to drop the untouched ones, and that read 504 B (8 cache lines) per
  // touching tri-sphere pair where its one or two contacts need 56 B each: the first slot's
  // cache miss was 44 % of the paper case's pair loop (perf, 2026-12-22). Read and written only
  // for pairs of several slots; a pair of one slot holds a contact when pair_contacts > 0, and
  // in worlds whose pairs all have one slot (spheres, polyhedra) the array is empty.
  Span<std::uint16_t> slot_mask;
  // The slots pair k holds a contact in: its mask, or for a pair of one slot whether it touches.
  unsigned heldSlots(int k) const { return pairs[k].cap == 1 ? (pair_contacts[k] > 0 ? 1u : 0u) : slot_mask[k]; }
  Span<interaction::Wrench> pair_out;
  Span<int> adj;  // per particle: its pairs, 2 * pair + (0: as i, 1: as j), in pair order (adj_off)
  std::vector<int> adj_off;
  // The list region's arrays for np pairs and nslots slots, laid out in `R` (not constructed).
  static void carveList(Region& R, size_t np, size_t nslots, Span<Pair>& P, Span<HistSlot>& H, Span<int>& C,
                        Span<std::uint16_t>& M) {
    std::byte* b = R.room(listBytes(np, nslots));
    P = {reinterpret_cast<Pair*>(b), np};
    b += alignUp(np * sizeof(Pair));
    H = {reinterpret_cast<HistSlot*>(b), nslots};
    b += alignUp(nslots * sizeof(HistSlot));
    C = {reinterpret_cast<int*>(b), np};
    b += alignUp(np * sizeof(int));
    M = {reinterpret_cast<std::uint16_t*>(b), nslots > np ? np : 0};
  }
  // The force region's arrays for the current list, the wrenches zero (a checkpoint writes every
  // one, touching or not) and the per-grain lists built. Held pairs' wrenches are zeroed too, so
  // the next force evaluation computes them once (held_wrenches_zeroed).
  void carveForces(int n, int threads) {
    held_wrenches_zeroed = true;
    const size_t np = pairs.size();
    std::byte* b = force_mem.room(forceBytes(np));
    pair_out = {reinterpret_cast<interaction::Wrench*>(b), np};
    adj = {reinterpret_cast<int*>(b + alignUp(np * sizeof(interaction::Wrench))), 2 * np};
    interaction::Wrench* W = pair_out.data();
    const long long m = static_cast<long long>(np);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long long k = 0; k < m; ++k) new (W + k) interaction::Wrench();
    buildAdjacency(n);
  }
  // Per listed pair, the narrowphase's warm-start direction (GJK, SAT). Empty in worlds whose
  // pairs all go through analytic cells (spheres and tri-spheres), which never read it: 24 B a pair.
  std::vector<Vec3> warm;
  // The guard's worst overlap, as a fraction of the grain size, per chunk of kPairChunk listed
  // pairs (the pair loop's unit of work): the largest and the first pair holding it. A per-pair
  // array cost 8 B a pair for a value read once per step.
  static constexpr int kPairChunk = 256;
  struct ChunkWorst {
    double value = 0;
    int first = -1;  // pair (pair chunks) or grain (wall chunks) with `value`, the first if tied
    int with = -1;   // wall chunks: the wall (plane w: w; mesh w: kMeshBase + w)
  };
  std::vector<ChunkWorst> pair_worst;
  std::vector<Vec3> x_at_build;
  // The plane screen's certificate, a speed-only cache (never checkpointed: it cannot change an
  // answer). plane_gap[i]: how far grain i's bounding sphere stood from the nearest plane, at its
  // position at the last list build (x_at_build) and the planes as they were when it was found
  // (gap_plane_n, gap_plane_o), less a rounding margin. Between builds every grain stays within
  // skin / 2 of x_at_build (step() rebuilds otherwise), and a plane whose normal is unchanged has
  // moved by |offset now - offset then| along it: a grain whose gap exceeds both cannot reach a
  // plane, and its per-plane tests are skipped. Stale after a build, a load, or a plane turned,
  // added or removed.
  std::vector<float> plane_gap;  // rounded down to a float: 4 B a grain, and still a lower bound
  std::vector<Vec3> gap_plane_n;
  std::vector<double> gap_plane_o;
  bool plane_gap_stale = true;
  // Polyhedron pairs apart along their warm direction: a speed-only cache, never checkpointed
  // (it cannot change an answer), kept only in worlds with polyhedra. travel[i] bounds how far
  // any point of grain i has moved since the run (or load) began: the sum over steps of |dx| plus
  // the chord of the step's rotation at the bounding radius [m]. A pair found apart by a gap g
  // along its (fixed, world) warm direction stays apart along it while the two grains' travel
  // since then is below g; apart[k] holds g + both travels at that check, less a margin, or -inf.
  std::vector<double> travel, apart;
  // Polyhedron pairs: last step's minimum facet (NarrowphaseOptions::sat_facet), tried first by
  // the SAT cell. Another speed-only cache, kept in the same worlds: any value gives the same
  // answer (only a certified facet is taken), so it is carried over at a rebuild but never
  // checkpointed, and a loaded world starts without it. 4 B a listed pair.
  std::vector<int> facet;
  // Where each grain was left by the last drift: a pose changed from outside between steps
  // (state() is writable) would escape `travel`, so it clears every pair's certificate.
  std::vector<Vec3> x_end;
  std::vector<Quat> q_end;
  // Set where every pair's wrench is zeroed (carveForces: a rebuild, a load), held pairs' too: the
  // next force evaluation computes the pairs of two held grains once more, so their wrenches stay
  // whole. A load that copies the saved wrenches back clears it.
  bool held_wrenches_zeroed = true;
  bool track_travel = false;
  size_t tracked_n = static_cast<size_t>(-1);  // the grain count track_travel was decided for
  double skin = 0;
  // Wall contacts, per chunk of kWallChunk consecutive grains: the chunk's grains' slots in grain
  // order, each grain's in slot-number order (a grain's are found by walking its chunk's list in
  // step with the grains: no per-grain index). A chunk is one unit of the per-particle loop, so a
  // thread rebuilds its chunks' lists alone (into wall_next, then swapped): no shared growth, and
  // the lists' order, hence every sum over them, is independent of the thread count.
  // 128: a small bed still splits evenly between threads (the quick bed's 2,176 grains are 17
  // chunks; at 512 they were 5, 3 for one thread and 2 for the other).
  static constexpr int kWallChunk = 128;
  std::vector<std::vector<WallSlot>> wall_chunk, wall_next;
  std::vector<laws::PairParams> pp;  // material pair table
  std::vector<ChunkWorst> wall_worst;  // per wall chunk: the worst wall overlap, its grain and wall
  std::vector<Hot> hot;
  // A tri-sphere's three sub-sphere centres in world [m] (3 per particle; empty in worlds without
  // tri-spheres), placed once per force evaluation with the pair table's own expression
  // (Pose::toWorld of the body-frame centre): a tri-sphere pair used to place all six per pair.
  std::vector<Vec3> sub_x;
  // A polyhedron's rotation matrix (body -> world), from its quaternion once per force evaluation
  // (empty in worlds without polyhedra): each polyhedron pair built both of its grains' matrices,
  // ~5,300 pairs a step for 2,176 grains in the quick wheel bed. 72 B a grain. The same
  // expression as the pair cell's own (Quat::toRotationMatrix), so the same bits.
  std::vector<Mat3> rot;
  int nmat = 0;
  std::vector<std::pair<Vec3, Vec3>> mesh_aabb;  // mesh frame
  const laws::PairParams& params(int a, int b) const { return pp[a * nmat + b]; }
  // Room for n grains; the slots of grains already there stay where they are (a grain's chunk is
  // i / kWallChunk whatever n is).
  void resizeWalls(int n) {
    const size_t chunks = (static_cast<size_t>(n) + kWallChunk - 1) / kWallChunk;
    wall_chunk.resize(chunks), wall_next.resize(chunks);
  }
  // Every wall slot, in grain order and each grain's in slot order.
  template <class F>
  void forEachWallSlot(F&& f) const {
    for (const auto& c : wall_chunk)
      for (const auto& e : c) f(e);
  }
  // Places loaded slots (grain order, then slot order: checked by the loader) into their chunks.
  void placeWalls(int n, const std::vector<WallSlot>& slots) {
    wall_chunk.clear(), wall_next.clear();
    resizeWalls(n);
    for (const auto& e : slots) wall_chunk[e.owner / kWallChunk].push_back(e);
  }
  void buildAdjacency(int n) {
    adj_off.assign(n + 1, 0);
    for (const auto& p : pairs) ++adj_off[p.i + 1], ++adj_off[p.j + 1];
    for (int i = 0; i < n; ++i) adj_off[i + 1] += adj_off[i];
    std::vector<int> fill(adj_off.begin(), adj_off.end() - 1);
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
      adj[fill[pairs[k].i]++] = 2 * k;
      adj[fill[pairs[k].j]++] = 2 * k + 1;
    }
  }
};

World::World(WorldConfig cfg) : cfg_(std::move(cfg)), impl_(std::make_unique<Impl>()) {
  dt_ = cfg_.dt;
  if (cfg_.threads < 1) cfg_.threads = 1;
}
World::~World() = default;

void World::setThreads(int t) { cfg_.threads = std::max(1, t); }

int World::addShape(AnyShape s) {
  shapes_.push_back(std::move(s));
  refs_.clear();
  for (const auto& sh : shapes_) refs_.push_back(sh.ref());
  ready_ = false;
  return static_cast<int>(shapes_.size()) - 1;
}

int World::addMaterial(const laws::Material& m) {
  m.validate("world");
  materials_.push_back(m);
  ready_ = false;
  return static_cast<int>(materials_.size()) - 1;
}

int World::addParticle(int shape, int material, const Pose& X, const Vec3& v, const Vec3& omega) {
  if (shape < 0 || shape >= static_cast<int>(shapes_.size()))
    throw std::invalid_argument("addParticle: unknown shape index " + std::to_string(shape));
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw std::invalid_argument("addParticle: unknown material index " + std::to_string(material));
  const AnyShape& sh = shapes_[shape];
  const double rho = materials_[material].density_kgm3;
  if (!isGrainKind(sh.kind())) throw std::invalid_argument("addParticle: walls are added with addPlane/addMesh");
  MassProperties mp;
  double hertz_r = 0;
  visitGrain(sh, 0, [&](const auto& g) {
    mp = g.massProperties(rho);
    hertz_r = hertzRadius(g);
    return 0;
  });
  s_.x.push_back(X.position_m);
  s_.q.push_back(X.orientation.normalized());
  s_.v.push_back(v);
  // Body frames are principal, so I is diagonal there; L = R I R^T omega.
  const Vec3 I = mp.inertia_kgm2.diagonal();
  const Mat3 R = X.orientation.normalized().toRotationMatrix();
  s_.L.push_back(R * I.cwiseProduct(R.transpose() * omega));
  s_.f.push_back(Vec3::Zero());
  s_.tau.push_back(Vec3::Zero());
  s_.inv_mass.push_back(1.0 / mp.mass_kg);
  s_.inv_inertia.push_back(I.cwiseInverse());
  s_.shape.push_back(shape);
  s_.material.push_back(material);
  s_.mass.push_back(mp.mass_kg);
  s_.bound_r.push_back(sh.ref().boundingRadius());
  s_.hertz_r.push_back(hertz_r);
  s_.inertia_mean.push_back(I.mean());
  s_.inertia.push_back(I);
  s_.fixed.push_back(0);
  ready_ = false;
  return static_cast<int>(s_.size()) - 1;
}

void World::setFixed(int i, bool fixed) {
  if (i < 0 || i >= static_cast<int>(s_.size())) throw std::invalid_argument("setFixed: unknown particle " + std::to_string(i));
  const bool was = s_.fixed[i] != 0;
  s_.fixed[i] = fixed;
  if (fixed) {
    s_.inv_mass[i] = 0;
    s_.inv_inertia[i] = Vec3::Zero();
    s_.v[i] = s_.L[i] = Vec3::Zero();
  } else {
    s_.inv_mass[i] = 1.0 / s_.mass[i];
    s_.inv_inertia[i] = s_.inertia[i].cwiseInverse();
    // Released at rest. While held, the kicks still add the torques to L (the zero inverse
    // inertia keeps it from turning), so L holds the torque impulse of the whole hold.
    if (was) s_.v[i] = s_.L[i] = Vec3::Zero();
  }
}

int World::addPlane(PlaneWall w) {
  planes_.push_back(std::move(w));
  plane_load_.emplace_back();
  ready_ = false;
  return static_cast<int>(planes_.size()) - 1;
}

int World::addMesh(MeshWall w) {
  if (!w.mesh) throw std::invalid_argument("addMesh: no mesh");
  meshes_.push_back(std::move(w));
  mesh_load_.emplace_back();
  ready_ = false;
  return static_cast<int>(meshes_.size()) - 1;
}

double World::minRayleighTime() const {
  double t = kInf;
  for (size_t i = 0; i < s_.size(); ++i) {
    const auto& m = materials_[s_.material[i]];
    t = std::min(t, laws::rayleighTime(s_.hertz_r[i], m.density_kgm3, m.shearModulus(), m.nu));
  }
  return t;
}

std::string World::timeStepReport() const {
  std::ostringstream os;
  const double tr = minRayleighTime();
  os << "time step " << dt_ << " s = " << dt_ / tr << " x the smallest Rayleigh time " << tr
     << " s (safety factor " << cfg_.dt_safety << " when chosen automatically)";
  return os.str();
}

void World::prepareTables() {
  if (materials_.empty()) throw std::logic_error("world: add a material first");
  Impl& I = *impl_;
  I.nmat = static_cast<int>(materials_.size());
  I.pp.assign(I.nmat * I.nmat, {});
  for (int a = 0; a < I.nmat; ++a)
    for (int b = 0; b < I.nmat; ++b) I.pp[a * I.nmat + b] = laws::PairParams::mix(materials_[a], materials_[b]);
  for (const auto& p : planes_)
    if (p.material < 0 || p.material >= I.nmat) throw std::invalid_argument("plane '" + p.name + "': unknown material");
  I.mesh_aabb.clear();
  for (const auto& m : meshes_) {
    if (m.material < 0 || m.material >= I.nmat) throw std::invalid_argument("mesh '" + m.name + "': unknown material");
    Vec3 lo = Vec3::Constant(kInf), hi = -lo;
    for (const auto& v : m.mesh->vertices()) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    I.mesh_aabb.emplace_back(lo, hi);
  }
  I.resizeWalls(static_cast<int>(s_.size()));
}

void World::ensureReady() {
  if (ready_) return;
  // Particles arrive one push_back at a time, which leaves each array's capacity up to twice its
  // size (326 B a sphere held for 249 B used, at 400k): give the slack back once they are in.
  auto fit = [](auto&... v) { (v.shrink_to_fit(), ...); };
  fit(s_.x, s_.q, s_.v, s_.L, s_.f, s_.tau, s_.inv_mass, s_.inv_inertia, s_.shape, s_.material, s_.mass, s_.bound_r,
      s_.hertz_r, s_.inertia_mean, s_.inertia, s_.fixed);
  prepareTables();
  if (dt_ <= 0) dt_ = suggestTimeStep();
  ready_ = true;
  rebuildNeighbours();
  computeForces();
}

void World::setMaterial(int idx, const laws::Material& m) {
  if (idx < 0 || idx >= static_cast<int>(materials_.size()))
    throw std::invalid_argument("setMaterial: unknown material index " + std::to_string(idx));
  m.validate("world");
  materials_[idx] = m;
  Impl& I = *impl_;
  if (ready_)
    for (int a = 0; a < I.nmat; ++a) {
      I.pp[a * I.nmat + idx] = laws::PairParams::mix(materials_[a], materials_[idx]);
      I.pp[idx * I.nmat + a] = laws::PairParams::mix(materials_[idx], materials_[a]);
    }
}

void World::rebuildNeighbours() {
  Impl& I = *impl_;
  const int n = static_cast<int>(s_.size());
  // The polyhedron gap certificates are per pair of the old list and not carried: free them first.
  I.apart = {};
  double rmax = 0;
  for (double r : s_.bound_r) rmax = std::max(rmax, r);
  I.skin = cfg_.skin_fraction * rmax;
  const double h = 2 * rmax + I.skin;
  Vec3 lo = Vec3::Constant(kInf), hi = -lo;
  for (const auto& x : s_.x) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  const Span<Pair> old_pairs = I.pairs;
  const Span<HistSlot> old_hist = I.hist;
  const Span<int> old_contacts = I.pair_contacts;
  const Span<std::uint16_t> old_mask = I.slot_mask;
  const bool warm_on = needsWarm();
  std::vector<Vec3> warm;
  std::vector<int> facet;
  // History slots a pair of grains i and j needs: one per pair of their sub-bodies.
  auto capOf = [&](int i, int j) { return maxSub(refs_[s_.shape[i]].kind) * maxSub(refs_[s_.shape[j]].kind); };
  // The new list goes into the force region: its wrenches and per-grain lists are rebuilt below
  // anyway. Until it is laid out, the old list (in the list region) is all that is read.
  Span<Pair> pairs;
  Span<HistSlot> hist;
  Span<int> contacts;  // carried too: the pair loop reads it as "has history"
  Span<std::uint16_t> mask;  // carried: which slots hold a contact (pairs of several slots)
  if (n <= 1) {
    Impl::carveList(I.force_mem, 0, 0, pairs, hist, contacts, mask);
  } else {
    // Cell grid; if particles are spread far apart, coarsen so the grid stays O(N).
    double cell = h;
    Eigen::Array3i dims;
    for (;;) {
      dims = (((hi - lo) / cell).array().floor().cast<int>() + 1).max(1);
      if (static_cast<double>(dims.prod()) <= 8.0 * n + 64) break;
      cell *= 1.5;
    }
    const int nx = dims.x(), ny = dims.y(), nz = dims.z();
    const int ncell = dims.prod();
    // Each grain's cell, as (x, y, z) and linear (x fastest). The clamp keeps a grain whose
    // coordinate rounds onto the upper face inside the grid.
    std::vector<Eigen::Array3i> cxyz(n);
    std::vector<int> start(ncell + 1, 0);
#pragma omp parallel for schedule(static) num_threads(cfg_.threads)
    for (int i = 0; i < n; ++i) cxyz[i] = (((s_.x[i] - lo) / cell).array().floor().cast<int>()).max(0).min(dims - 1);
    auto lin = [&](int x, int y, int z) { return (z * ny + y) * nx + x; };
    for (int i = 0; i < n; ++i) ++start[lin(cxyz[i].x(), cxyz[i].y(), cxyz[i].z()) + 1];
    for (int c = 0; c < ncell; ++c) start[c + 1] += start[c];
    // The grains again in cell order (ascending index within a cell), each with what the
    // distance test reads, in one 32 B record: a row of three cells along x is then one run of
    // consecutive records. Reading x and bound_r through an index array (the list's first form)
    // cost a cache line per candidate.
    struct Cand {
      double x, y, z, r;
      int idx;
    };
    std::vector<Cand> sorted(n);
    {
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (int i = 0; i < n; ++i) {
        const Vec3& x = s_.x[i];
        sorted[fill[lin(cxyz[i].x(), cxyz[i].y(), cxyz[i].z())]++] = {x.x(), x.y(), x.z(), s_.bound_r[i], i};
      }
    }
    // Each thread lists the pairs (i, j > i) of its own contiguous range of i into its own
    // buffer; then, once the list is laid out, it writes them to their place with their history
    // offsets and carries over their histories. Every i gets its pairs sorted by j, so the list is
    // the same, in the same order, at any thread count; each pair's slots are copied or cleared
    // whoever does it. (Nothing that can throw runs inside a parallel region: an exception there
    // would end the program, so the layout is between the two, and a failed buffer is rethrown.)
    std::vector<int> cnt(n + 1, 0);
    const int nthreads = std::max(1, std::min(cfg_.threads, n));
    std::vector<std::vector<int>> js_of(nthreads);
    std::vector<long long> slots_of(nthreads + 1, 0);  // history slots of each thread's pairs, then offsets
    std::vector<std::exception_ptr> failed(nthreads);
    const double skin = I.skin;
    int team = 1;
    auto rangeOf = [&](int t, int nt) {
      return std::pair<int, int>(static_cast<int>(static_cast<long long>(n) * t / nt),
                                 static_cast<int>(static_cast<long long>(n) * (t + 1) / nt));
    };
#pragma omp parallel num_threads(nthreads)
    {
      const int nt = omp_get_num_threads(), t = omp_get_thread_num();
      if (t == 0) team = nt;
      const auto [i0, i1] = rangeOf(t, nt);
      std::vector<int>& js = js_of[t];
      long long my_slots = 0;
      try {
        js.reserve(static_cast<size_t>(8) * (i1 - i0));
        for (int i = i0; i < i1; ++i) {
          const size_t first = js.size();
          const Vec3& xi = s_.x[i];
          const double ri = s_.bound_r[i] + skin;
          const Eigen::Array3i& c = cxyz[i];
          const int x0 = std::max(c.x() - 1, 0), x1 = std::min(c.x() + 1, nx - 1);
          for (int z = std::max(c.z() - 1, 0); z <= std::min(c.z() + 1, nz - 1); ++z)
            for (int y = std::max(c.y() - 1, 0); y <= std::min(c.y() + 1, ny - 1); ++y) {
              const int k_end = start[lin(x1, y, z) + 1];
              for (int k = start[lin(x0, y, z)]; k < k_end; ++k) {
                const Cand& q = sorted[k];
                if (q.idx <= i) continue;
                const double dx = q.x - xi.x(), dy = q.y - xi.y(), dz = q.z - xi.z();
                const double rr = ri + q.r;
                // The same expression as Eigen's squaredNorm (x, y, z summed left to right) and
                // the same radius sum, so the list is the one the first form built.
                if (dx * dx + dy * dy + dz * dz < rr * rr) js.push_back(q.idx);
              }
            }
          std::sort(js.begin() + first, js.end());
          for (size_t e = first; e < js.size(); ++e) my_slots += capOf(i, js[e]);
          cnt[i + 1] = static_cast<int>(js.size() - first);
        }
      } catch (...) {
        failed[t] = std::current_exception();
      }
      slots_of[t + 1] = my_slots;
    }
    for (const auto& e : failed)
      if (e) std::rethrow_exception(e);
    for (int i = 0; i < n; ++i) cnt[i + 1] += cnt[i];
    for (int u = 0; u < team; ++u) slots_of[u + 1] += slots_of[u];
    Impl::carveList(I.force_mem, cnt[n], static_cast<size_t>(slots_of[team]), pairs, hist, contacts, mask);
    warm.assign(warm_on ? pairs.size() : 0, Vec3::Zero());
    facet.assign(I.facet.empty() ? 0 : pairs.size(), 0);
    // One iteration per range of the first region, whatever team this region gets.
#pragma omp parallel for schedule(static, 1) num_threads(team)
    for (int t = 0; t < team; ++t) {
      // Where the old list's pairs of this range's first grain begin (both lists are sorted by (i, j)).
      const auto [i0, i1] = rangeOf(t, team);
      const std::vector<int>& js = js_of[t];
      const int k0 = cnt[i0];
      size_t o = std::lower_bound(old_pairs.begin(), old_pairs.end(), i0, [](const Pair& p, int i) { return p.i < i; }) -
                 old_pairs.begin();
      int off = static_cast<int>(slots_of[t]);
      for (int i = i0; i < i1; ++i)
        for (int k = cnt[i]; k < cnt[i + 1]; ++k) {
          Pair& p = pairs[k];
          p.i = i, p.j = js[k - k0], p.hist_off = off, p.cap = capOf(i, p.j);
          off += p.cap;
          while (o < old_pairs.size() && (old_pairs[o].i < p.i || (old_pairs[o].i == p.i && old_pairs[o].j < p.j))) ++o;
          HistSlot* dst = hist.data() + p.hist_off;
          if (o < old_pairs.size() && old_pairs[o].i == p.i && old_pairs[o].j == p.j) {
            std::uninitialized_copy_n(old_hist.data() + old_pairs[o].hist_off, p.cap, dst);
            if (!warm.empty() && !I.warm.empty()) warm[k] = I.warm[o];
            if (!facet.empty() && o < I.facet.size()) facet[k] = I.facet[o];
            contacts[k] = old_contacts[o];
            // A pair of several slots had them in the old list too, which then had masks.
            if (p.cap > 1) mask[k] = old_mask[o];
          } else {
            std::uninitialized_value_construct_n(dst, p.cap);
            contacts[k] = 0;
            if (p.cap > 1) mask[k] = 0;
          }
        }
    }
  }
  // The new list now lives in what was the force region: the regions trade roles, and the old
  // list's memory takes the new wrenches and per-grain lists.
  I.list_mem.swap(I.force_mem);
  I.pairs = pairs, I.hist = hist, I.pair_contacts = contacts, I.slot_mask = mask;
  I.warm = std::move(warm);
  I.facet = std::move(facet);
  if (I.track_travel) I.apart.assign(I.pairs.size(), -kInf);
  I.x_at_build = s_.x;
  I.plane_gap_stale = true;
  // Per-particle pair lists in pair order: the force sum then runs in parallel over particles
  // and still adds each particle's terms in one fixed order (bit-identical at any thread count).
  I.carveForces(n, cfg_.threads);
  ++rebuilds_;
}

bool World::needsWarm() const {
  if (!cfg_.narrowphase.analytic) return true;
  for (const auto& r : refs_)
    if (r.kind != ShapeKind::Sphere && r.kind != ShapeKind::TriSphere) return true;
  return false;
}

void World::fillHot(int i) {
  Hot& h = impl_->hot[i];
  h.x = s_.x[i];
  h.v = s_.v[i];
  h.m = s_.mass[i];
  h.I = s_.inertia_mean[i];
  h.hertz_r = s_.hertz_r[i];
  h.bound_r = s_.bound_r[i];
  h.material = s_.material[i];
  h.kind = refs_[s_.shape[i]].kind;
  h.sphere_r = 0.0;
  h.finite = finite3(h.x);
  h.fixed = s_.fixed[i] != 0;
  if (h.kind == ShapeKind::Sphere) {
    h.sphere_r = refs_[s_.shape[i]].as<Sphere>().radius_m;
  } else if (h.kind == ShapeKind::TriSphere) {
    const TriSphere& T = refs_[s_.shape[i]].as<TriSphere>();
    h.sphere_r = T.subRadius();
    const Pose X = poseOf(s_, i);
    Vec3* sub = &impl_->sub_x[3 * static_cast<size_t>(i)];
    for (int k = 0; k < 3; ++k) sub[k] = X.toWorld(T.subCentre(k));
    h.finite = finite3(sub[0]) && finite3(sub[1]) && finite3(sub[2]);
  } else if (h.kind == ShapeKind::Polyhedron && !impl_->rot.empty()) {
    impl_->rot[i] = s_.q[i].toRotationMatrix();
    h.w = s_.omega(i, impl_->rot[i]);  // the matrix omega(i) would build again
    return;
  }
  h.w = s_.omega(i);
}

void World::computeForces() {
  Impl& I = *impl_;
  const int n = static_cast<int>(s_.size());
  const double dt = dt_;
  I.hot.resize(n);
  bool any_tri = false, any_poly = false;
  for (const auto& r : refs_) {
    any_tri = any_tri || r.kind == ShapeKind::TriSphere;
    any_poly = any_poly || r.kind == ShapeKind::Polyhedron;
  }
  I.sub_x.resize(any_tri ? 3 * static_cast<size_t>(n) : 0);
  I.rot.resize(any_poly ? static_cast<size_t>(n) : 0);
#pragma omp parallel for schedule(static) num_threads(cfg_.threads)
  for (int i = 0; i < n; ++i) fillHot(i);
  auto kin = [&](int i) {
    const Hot& h = I.hot[i];
    return interaction::Body{h.x, h.v, h.w, h.m, h.I};
  };
  const int np = static_cast<int>(I.pairs.size());
  if (I.tracked_n != static_cast<size_t>(n)) {  // a new world, a load, or grains added
    I.tracked_n = n;
    I.track_travel = false;
    for (int i = 0; i < n; ++i) I.track_travel = I.track_travel || refs_[s_.shape[i]].kind == ShapeKind::Polyhedron;
    I.travel.assign(I.track_travel ? n : 0, 0.0);
    I.x_end = I.track_travel ? s_.x : std::vector<Vec3>{};
    I.q_end = I.track_travel ? s_.q : std::vector<Quat>{};
    I.apart.assign(I.track_travel ? np : 0, -kInf);
    I.facet.assign(I.track_travel ? np : 0, 0);
  }
  if (I.track_travel && I.apart.size() != static_cast<size_t>(np)) I.apart.assign(np, -kInf);
  if (I.track_travel && I.facet.size() != static_cast<size_t>(np)) I.facet.assign(np, 0);
  // Analytic cells switched off since the list was built (a benchmark comparing backends): the
  // generic path warm-starts from here, as from a new list.
  if (needsWarm() && I.warm.size() != static_cast<size_t>(np)) I.warm.assign(np, Vec3::Zero());
  const int npc = (np + Impl::kPairChunk - 1) / Impl::kPairChunk;
  I.pair_worst.resize(npc);
  const double tp0 = omp_get_wtime();
  const bool held_fresh = I.held_wrenches_zeroed;
  constexpr int kAhead = 8;  // pairs: a few contacts' work, enough to hide a miss to memory
  // Prefetch only where the list is far larger than a cache. In the 20,000-sphere benchmark A
  // (an 11 MB list) the prefetches cost the pair phase 18 % (17.5 -> 20.7 s), and the quick
  // sphere wheel scene's 9 %; in the paper case (1.1 GB) they gained 1.26x on the whole step
  // (docs/engine.md, "Pair histories"). 32 MB is about one L3 slice of a recent EPYC (this VM
  // reports its host's whole L3), with both measured cases far from it on either side.
  constexpr size_t kPrefetchAboveBytes = size_t(32) << 20;
  const bool ahead = I.list_mem.capacity() > kPrefetchAboveBytes;
#pragma omp parallel num_threads(cfg_.threads)
  {
  Manifold m;  // one per thread, cleared per pair (not re-initialised: nine contacts' worth)
  // Static: each thread takes the same chunks every step, so a chunk's contact records stay in
  // the cache of the core that wrote them. Dynamic scheduling moved them between cores each step:
  // at 2 threads on the 2,176-grain quick wheel scene the work inside the pair loop grew 46 %
  // (perf samples), and the static schedules (with the 128-grain wall chunks and the finiteness
  // flag) made the step 1.39x (spheres), 1.23x (tri-spheres), 1.07x (polyhedra) faster
  // (docs/engine.md, "Threads"). Which thread runs a chunk never changes a bit.
#pragma omp for schedule(static)
  for (int pc = 0; pc < npc; ++pc) {
  Impl::ChunkWorst cw;
  const int k_end = std::min(np, (pc + 1) * Impl::kPairChunk);
  for (int k = pc * Impl::kPairChunk; k < k_end; ++k) {
    // What the pair kAhead further on will read and is likely not in cache: its second grain's
    // record and sub-sphere centres (pairs are sorted by i, so the first grain's are near), and
    // the history slot it held last step. In a bed larger than the cache these were the pair
    // loop's time: the first read of a touching pair's slot was 44 % of its samples and of the
    // second grain's record 8 % (perf, the paper case, 2026-12-22). Prefetching changes no
    // result. Only this chunk's pairs: the next chunk may be another thread's, which writes its
    // contact counts and masks meanwhile.
    if (ahead && k + kAhead < k_end) {
      const int ka = k + kAhead;
      const Pair& q = I.pairs[ka];
      __builtin_prefetch(&I.hot[q.j]);
      if (!I.sub_x.empty()) __builtin_prefetch(&I.sub_x[3 * static_cast<size_t>(q.j)]);
      if (I.pair_contacts[ka] > 0) {
        __builtin_prefetch(reinterpret_cast<const char*>(&I.hot[q.j]) + 64);  // velocities, mass
        const unsigned hq = I.heldSlots(ka);
        const char* slot = reinterpret_cast<const char*>(I.hist.data() + q.hist_off + (hq ? __builtin_ctz(hq) : 0));
        __builtin_prefetch(slot, 1), __builtin_prefetch(slot + sizeof(HistSlot) - 1, 1);
      }
    }
    const Pair& p = I.pairs[k];
    const Hot& hi = I.hot[p.i];
    const Hot& hj = I.hot[p.j];
    // Two held grains (a settled bed's lower layers while the next one settles, bed/prepare.hpp):
    // neither moves, so their contact would return what it returned when they were held (zero
    // relative velocity: no damping, no tangential increment). Its history, contact count and
    // wrench are kept as they are, so releasing the grains picks the contact up unchanged. After a
    // list rebuild, which zeroes the wrenches, such a pair is computed once (held_fresh).
    if (hi.fixed && hj.fixed && !held_fresh) continue;
    // Most listed pairs are not in contact (the skin): touch their memory as little as possible.
    // A pair holds history exactly when it touched last step (slots not found again are cleared
    // at the end of each step), and only in the slots its mask names: pairs that did not touch
    // skip their slots' cache lines entirely, and those that did read only their contacts' slots.
    HistSlot* hs = I.hist.data() + p.hist_off;
    const unsigned had = I.heldSlots(k);  // slots held last step
    m.clear();
    Status st = Status::Ok;
    const bool poly_poly = hi.kind == ShapeKind::Polyhedron && hj.kind == ShapeKind::Polyhedron && cfg_.narrowphase.analytic;
    if (hi.kind == ShapeKind::Sphere && hj.kind == ShapeKind::Sphere && cfg_.narrowphase.analytic) {
      // Sphere pairs (most of a sphere bed): the table's analytic cell, called directly.
      Contact c;
      c.sub_a = c.sub_b = c.feature_b = 0;
      if (analytic::sphereSphere(hi.sphere_r, hi.x, hj.sphere_r, hj.x, c)) m.push(c);
      if (!hi.finite || !hj.finite) st = Status::NotFinite;
    } else if (hi.kind == ShapeKind::TriSphere && hj.kind == ShapeKind::TriSphere && cfg_.narrowphase.analytic) {
      // Tri-sphere pairs (most of a tri-sphere bed): the table's cell (contact/dispatch.cpp,
      // trisphereTrisphere) with the centres placed once per grain, and without the dispatch and
      // the two poses: the same reach test, the same nine sub-pairs, the same bits. A non-finite
      // position or orientation makes the centres non-finite (x + q c with c != 0), which the
      // table reports as such.
      const Vec3* xa = &I.sub_x[3 * static_cast<size_t>(p.i)];
      const Vec3* xb = &I.sub_x[3 * static_cast<size_t>(p.j)];
      const double reach = hi.bound_r + hj.bound_r;
      if (!(hi.finite && hj.finite))  // the six centres, as found once per grain (fillHot)
        st = Status::NotFinite;
      else if ((hj.x - hi.x).squaredNorm() <= reach * reach * (1 + 1e-9))
        analytic::trisphereTrisphere(hi.sphere_r, xa, hj.sphere_r, xb, m);
    } else if (poly_poly && (I.apart[k] > I.travel[p.i] + I.travel[p.j] ||
                             (hi.x - hj.x).squaredNorm() > (hi.bound_r + hj.bound_r) * (hi.bound_r + hj.bound_r) * (1 + 1e-9))) {
      // Still apart along the warm direction (the gap found then exceeds both grains' travel
      // since), or bounding spheres apart: no contact, and nothing for the pair cell to find
      // (it would only leave the warm direction as it is, or replace it, which orders its
      // searches and never changes an answer). In the quick wheel bed 73 % of the listed
      // polyhedron pairs are apart; each would otherwise build two rotation matrices and ask two
      // support queries of the warm direction.
    } else {
      NarrowphaseOptions opt = cfg_.narrowphase;
      opt.warm_dir = I.warm.empty() ? nullptr : &I.warm[k];
      double gap = 0;
      if (poly_poly) {
        opt.warm_gap = &gap, opt.sat_facet = I.facet.empty() ? nullptr : &I.facet[k];
        opt.rot_a = &I.rot[p.i], opt.rot_b = &I.rot[p.j];
      }
      st = collide(refs_[s_.shape[p.i]], poseOf(s_, p.i), refs_[s_.shape[p.j]], poseOf(s_, p.j), opt, m);
      // Margin 1e-9 of the grains' size: the early out's own rounding is ~1e-16 of it.
      if (poly_poly)
        I.apart[k] = gap > 0 ? gap - 1e-9 * (hi.bound_r + hj.bound_r) + I.travel[p.i] + I.travel[p.j] : -kInf;
    }
    double worst = st == Status::Ok ? 0.0 : kInf;  // a failed query stops the run (guard)
    unsigned taken = had;  // slots holding a contact: last step's, and those begun now
    unsigned found = 0;     // slots of the contacts found now
    if (m.n > 0) {
      interaction::Wrench sum{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      const interaction::Body A = kin(p.i), B = kin(p.j);
      const auto& pp = I.params(hi.material, hj.material);
      const double Ri = hi.hertz_r, Rj = hj.hertz_r;
      const double R = Ri * Rj / (Ri + Rj);
      for (int c = 0; c < m.n; ++c) {
        // The slot holding this sub-pair's contact, else the lowest free one: the slot a scan of
        // every slot in order found (keys are distinct within a pair, and at most cap of them).
        const int key = m.c[c].sub_a * 3 + m.c[c].sub_b;
        int e = -1;
        for (unsigned b = taken; b != 0 && e < 0; b &= b - 1)
          if (hs[__builtin_ctz(b)].key == key) e = __builtin_ctz(b);
        if (e < 0) {
          e = __builtin_ctz(~taken);
          // Cannot happen while the contacts' sub-bodies are the grains' own (at most cap distinct
          // keys). A contact naming one they lack stops the run (guard) instead of writing the
          // next pair's slots.
          if (e >= p.cap) {
            worst = kInf;
            break;
          }
          hs[e] = HistSlot{};
          hs[e].key = key;
          taken |= 1u << e;
        }
        found |= 1u << e;
        HistSlot* h = &hs[e];
        const interaction::Wrench f = interaction::interact(m.c[c], A, B, R, pp, cfg_.model, dt, h->hist);
        sum.F_B += f.F_B;
        sum.tau_A += f.tau_A;
        sum.tau_B += f.tau_B;
        worst = std::max(worst, m.c[c].depth_m / std::min(hi.bound_r, hj.bound_r));
      }
      I.pair_out[k] = sum;
    } else if (had != 0) {
      I.pair_out[k] = interaction::Wrench{};  // the contact ended: a pair not touching holds zero
    }
    for (unsigned b = had & ~found; b != 0; b &= b - 1) hs[__builtin_ctz(b)] = HistSlot{};  // ended: its history goes
    if (p.cap > 1) I.slot_mask[k] = static_cast<std::uint16_t>(found);
    I.pair_contacts[k] = m.n;
    if (worst > cw.value) cw.value = worst, cw.first = k;
  }
  I.pair_worst[pc] = cw;
  }
  }
  const double tp1 = omp_get_wtime();
  I.held_wrenches_zeroed = false;
  prof_.pairs += tp1 - tp0;
  // Per particle, in parallel: gravity, then its pair terms in pair order, then its walls.
  // Each particle owns its sums and wall slots: bit-identical whatever the thread count.
  // Plane normals and offsets once per step (not once per particle and plane).
  std::vector<Vec3> plane_n(planes_.size());
  std::vector<double> plane_o(planes_.size());
  for (size_t w = 0; w < planes_.size(); ++w) {
    plane_n[w] = planes_[w].X.orientation * Vec3::UnitZ();
    plane_o[w] = plane_n[w].dot(planes_[w].X.position_m);
  }
  const bool walls = !planes_.empty() || !meshes_.empty();
  const Vec3* const pl_n = plane_n.data();
  const double* const pl_o = plane_o.data();
  const int n_planes = static_cast<int>(planes_.size()), n_meshes = static_cast<int>(meshes_.size());
  // Whether grain i's bounding sphere reaches plane w, or mesh w's box: the tests that decide
  // which walls the grain is tested against, one expression each for the screen below and the
  // wall loops.
  auto reachesPlane = [&](int w, const Vec3& x, double r) { return !(pl_n[w].dot(x) - pl_o[w] > r); };
  // The plane screen's gaps (Impl::plane_gap), found again where stale.
  bool gaps_stale = I.plane_gap_stale || I.gap_plane_n.size() != planes_.size() || I.x_at_build.size() != static_cast<size_t>(n);
  for (int w = 0; !gaps_stale && w < n_planes; ++w) gaps_stale = plane_n[w] != I.gap_plane_n[w];
  if (gaps_stale && n_planes > 0) {
    I.gap_plane_n = plane_n, I.gap_plane_o = plane_o;
    I.plane_gap.resize(n);
    double o_max = 0;  // m: the largest plane offset, for the margin
    for (int w = 0; w < n_planes; ++w) o_max = std::max(o_max, std::abs(pl_o[w]));
#pragma omp parallel for schedule(static) num_threads(cfg_.threads)
    for (int i = 0; i < n; ++i) {
      const Vec3& xb = I.x_at_build[i];
      double g = std::numeric_limits<double>::infinity();
      for (int w = 0; w < n_planes; ++w) g = std::min(g, pl_n[w].dot(xb) - pl_o[w]);
      // The margin covers the rounding of these dots and of reachesPlane's later ones (a few
      // ulps of |x| + |offset|), and |n| = 1 only to rounding, times how far the grain moves.
      const double r = s_.bound_r[i];
      const double gap = g - r - 1e-9 * (xb.cwiseAbs().maxCoeff() + o_max + r + I.skin);
      float f = static_cast<float>(gap);
      if (f > gap) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
      I.plane_gap[i] = f;
    }
    I.plane_gap_stale = false;
  }
  double plane_shift = 0;  // m: how far any plane has moved along its normal since the gaps
  for (int w = 0; w < n_planes; ++w) plane_shift = std::max(plane_shift, std::abs(pl_o[w] - I.gap_plane_o[w]));
  // A grain whose gap exceeds this cannot reach any plane: it moved at most skin / 2 since the
  // build, and the planes at most plane_shift.
  const double plane_clear = 0.5 * I.skin + plane_shift;
  auto reachesMesh = [&](int w, const Vec3& x, double r) {
    const Vec3 xm = meshes_[w].X.toBody(x);
    const auto& bb = I.mesh_aabb[w];
    return !((xm.array() < bb.first.array() - r).any() || (xm.array() > bb.second.array() + r).any());
  };
  double mesh_s = 0;
  long mesh_q = 0;
  const int nchunk = static_cast<int>(I.wall_chunk.size());
  I.wall_worst.assign(nchunk, {});
  // Static, as the pair loop: a chunk's grains and wall contacts stay with one core.
#pragma omp parallel for schedule(static) num_threads(cfg_.threads) reduction(+ : mesh_s, mesh_q)
  for (int chunk = 0; chunk < nchunk; ++chunk) {
  // This chunk's wall slots: read from the last step's list, written to the next one.
  const std::vector<WallSlot>& prev = I.wall_chunk[chunk];
  std::vector<WallSlot>& out = I.wall_next[chunk];
  out.clear();
  size_t cursor = 0;  // prev is in grain order: the grains' slots are met in turn
  Impl::ChunkWorst cw;
  const int i_end = std::min(n, (chunk + 1) * Impl::kWallChunk);
  for (int i = chunk * Impl::kWallChunk; i < i_end; ++i) {
    Vec3 fi = s_.mass[i] * cfg_.gravity, ti = Vec3::Zero();
    for (int a = I.adj_off[i]; a < I.adj_off[i + 1]; ++a) {
      const int k = I.adj[a] >> 1;
      const interaction::Wrench& o = I.pair_out[k];
      // Every listed pair, touching or not: one that is not holds a zero wrench (written when its
      // contact ended), and +0 added to a sum that starts at m g and 0, so is never -0 (unless
      // gravity has a -0 component: docs/engine.md, "The per-grain pass"), changes no bit. With a
      // branch on pair_contacts instead, which follows no pattern where most pairs touch, this
      // pass took 11.5 s on benchmark A, against 7.9 s. The side is selected, not branched on:
      // fi - F is fi + (-1 F) in IEEE arithmetic, the same bits.
      const bool as_j = I.adj[a] & 1;
      fi += (as_j ? 1.0 : -1.0) * o.F_B;
      ti += as_j ? o.tau_B : o.tau_A;
    }
    s_.f[i] = fi;
    s_.tau[i] = ti;
    // Most grains are far from every wall and held no wall contact last step: for them the wall
    // code below would find nothing and change nothing, so a screen of the reach tests alone
    // skips it. (Run for every grain, the wall block's set-up and its plane loop, which reloaded
    // the planes through the closure at every test, were about 16 % of benchmark A's samples:
    // perf, 2026-12-22.)
    const bool held_walls = cursor < prev.size() && prev[cursor].owner == i;
    bool near_wall = held_walls;
    if (walls && !near_wall) {
      const Vec3 xi = s_.x[i];
      const double ri = s_.bound_r[i];
      if (n_planes > 0 && !(I.plane_gap[i] > plane_clear))
        for (int w = 0; w < n_planes && !near_wall; ++w) near_wall = reachesPlane(w, xi, ri);
      for (int w = 0; w < n_meshes && !near_wall; ++w) near_wall = reachesMesh(w, xi, ri);
      // What the wall block adds for such a grain: zero, which still turns a -0 sum into +0.
      if (!near_wall) s_.f[i] += Vec3::Zero(), s_.tau[i] += Vec3::Zero();
    }
    if (near_wall) {
      // The grain's slots from the last step, untouched so far, become the tail of `out`
      // (out[base, end)); contacts found now update them or are inserted in slot-number order,
      // and those not found again are dropped at the end. Most grains touch no wall and copy
      // nothing.
      const int base = static_cast<int>(out.size());
      if (held_walls) {
        size_t last = cursor;
        while (last < prev.size() && prev[last].owner == i) ++last;
        out.insert(out.end(), prev.begin() + cursor, prev.begin() + last);
        for (int e = base; e < static_cast<int>(out.size()); ++e) out[e].touched = false;
        cursor = last;
      }
      const interaction::Body A = kin(i);
      const ShapeRef& ref = refs_[s_.shape[i]];
      const Pose Xi = poseOf(s_, i);
      Vec3 F = Vec3::Zero(), T = Vec3::Zero();
      double worst = 0;
      int worst_id = -1;
      auto apply = [&](int wall, const Contact& c, const interaction::Body& W, int mat) {
        // Match the surface contact of the previous step: same wall and sub-body, normal within
        // 30 degrees (a grain sliding across mesh triangles keeps its tangential history); the
        // first of equally good matches in slot order (a face on a plane: several contacts, one
        // normal).
        const int end = static_cast<int>(out.size());
        int s = -1;
        double best = std::cos(M_PI / 6);
        for (int e = base; e < end; ++e)
          if (out[e].wall == wall && out[e].sub_a == c.sub_a && !out[e].touched && out[e].normal.dot(c.normal) > best)
            best = out[e].normal.dot(c.normal), s = e;
        if (s < 0) {
          // A new contact: the lowest slot number not held (numbers are sorted and distinct, so
          // the first gap), inserted in its place.
          int e = base;
          while (e < end && out[e].idx == e - base) ++e;
          if (e - base > std::numeric_limits<std::uint16_t>::max()) {
            worst = kInf, worst_id = wall;  // 65,536 contacts of one grain: reported by the guard
            return;
          }
          WallSlot fresh;
          fresh.wall = wall, fresh.owner = i, fresh.idx = static_cast<std::uint16_t>(e - base);
          fresh.sub_a = static_cast<unsigned char>(c.sub_a);
          out.insert(out.begin() + e, fresh);
          s = e;
        }
        WallSlot& S = out[s];
        S.touched = true;
        S.normal = c.normal;
        const auto& pp = I.params(s_.material[i], mat);
        const interaction::Wrench f = interaction::interact(c, A, W, s_.hertz_r[i], pp, cfg_.model, dt, S.hist);
        S.F = -f.F_B;
        S.point = c.point_m;
        F -= f.F_B;
        T += f.tau_A;
        if (c.depth_m / s_.bound_r[i] > worst) worst = c.depth_m / s_.bound_r[i], worst_id = wall;
      };
      for (int w = 0; w < static_cast<int>(planes_.size()); ++w) {
        const PlaneWall& P = planes_[w];
        if (!reachesPlane(w, s_.x[i], s_.bound_r[i])) continue;
        Manifold m;
        if (ref.kind == ShapeKind::Sphere) {
          Contact c;
          c.sub_a = c.sub_b = c.feature_b = 0;
          if (analytic::spherePlane(ref.as<Sphere>().radius_m, s_.x[i], P.X, c)) m.push(c);
        } else {
          collide(ref, Xi, ShapeRef(Plane{}), P.X, cfg_.narrowphase, m);
        }
        const interaction::Body W{Vec3::Zero(), P.velocity, Vec3::Zero(), kInf, kInf};
        for (int c = 0; c < m.n; ++c) {
          interaction::Body Wc = W;
          Wc.x = m.c[c].point_m;
          apply(w, m.c[c], Wc, P.material);
        }
      }
      for (int w = 0; w < static_cast<int>(meshes_.size()); ++w) {
        const MeshWall& M = meshes_[w];
        if (!reachesMesh(w, s_.x[i], s_.bound_r[i])) continue;
        std::vector<Contact> cs;
        const double tm0 = omp_get_wtime();
        const Status st = collideMesh(ref, Xi, *M.mesh, M.X, cfg_.narrowphase, cs, M.options);
        mesh_s += omp_get_wtime() - tm0;
        ++mesh_q;
        if (st != Status::Ok) worst = kInf, worst_id = kMeshBase + w;
        for (const auto& c : cs) {
          // The wall is rigid: its material velocity at the contact is that of its own surface
          // point, a half depth from the mid-depth point towards the grain (n points grain ->
          // wall). Shifting the reference by +n delta/2 makes r_B end there. Without it a turning
          // wheel would creep against the ground at omega delta / 2 while rolling freely.
          const interaction::Body W{M.X.position_m + 0.5 * c.depth_m * c.normal, M.velocity, M.omega, kInf, kInf};
          apply(kMeshBase + w, c, W, M.material);
        }
      }
      // Contacts not found again end, and their history with them.
      out.erase(std::remove_if(out.begin() + base, out.end(), [](const WallSlot& e) { return !e.touched; }), out.end());
      s_.f[i] += F;
      s_.tau[i] += T;
      if (worst > cw.value) cw.value = worst, cw.first = i, cw.with = worst_id;
    }
  }
  I.wall_worst[chunk] = cw;
  std::swap(I.wall_chunk[chunk], I.wall_next[chunk]);
  }
  const double tp2 = omp_get_wtime();
  prof_.particles += tp2 - tp1;
  prof_.mesh_thread += mesh_s;
  prof_.mesh_queries += mesh_q;
  // Worst overlap: a max, independent of order. Chunks are in pair (grain) order and each holds
  // its first pair (grain) at its maximum, so the first chunk at the maximum names the first pair
  // (grain) at it, whatever the thread count.
  double worst = 0;
  for (const auto& c : I.pair_worst) worst = std::max(worst, c.value);
  for (const auto& c : I.wall_worst) worst = std::max(worst, c.value);
  max_overlap_frac_ = worst;
  worst_particle_ = -1;
  worst_with_.clear();
  if (worst > cfg_.max_overlap_fraction) {
    for (const auto& c : I.pair_worst)
      if (c.value == worst) {
        worst_particle_ = I.pairs[c.first].i, worst_with_ = "particle " + std::to_string(I.pairs[c.first].j);
        break;
      }
    for (const auto& c : I.wall_worst)
      if (worst_particle_ < 0 && c.value == worst) {
        worst_particle_ = c.first;
        worst_with_ = c.with >= kMeshBase ? "mesh wall " + std::to_string(c.with - kMeshBase) : "plane wall " + std::to_string(c.with);
        break;
      }
  }
  // Wall loads, summed in particle order.
  for (auto& l : plane_load_) l = WallLoad{};
  for (auto& l : mesh_load_) l = WallLoad{};
  I.forEachWallSlot([&](const WallSlot& s) {
    const bool mesh = s.wall >= kMeshBase;
    const int w = mesh ? s.wall - kMeshBase : s.wall;
    WallLoad& L = mesh ? mesh_load_[w] : plane_load_[w];
    const Vec3 ref = mesh ? meshes_[w].X.position_m : planes_[w].X.position_m;
    L.force -= s.F;
    L.torque += (s.point - ref).cross(-s.F);
    ++L.contacts;
  });
  prof_.serial += omp_get_wtime() - tp2;
}

void World::guard(int first) {
  const int n = static_cast<int>(s_.size());
  auto fail = [&](int i, const std::string& what) {
    std::ostringstream os;
    os << "unstable at step " << steps_ << " (t = " << t_ << " s), particle " << i << ": " << what
       << ". Try a smaller time step: dt = " << 0.5 * dt_ << " s (now " << dt_
       << " s; the smallest Rayleigh time is " << minRayleighTime() << " s, and "
       << cfg_.dt_safety << " of it is " << suggestTimeStep() << " s).";
    throw InstabilityError(os.str(), steps_, t_, i, what);
  };
  // `first` is the first bad particle, found by the step's last pass (n: none).
  if (first < n) {
    const int i = first;
    if (!s_.x[i].allFinite() || !s_.v[i].allFinite() || !s_.L[i].allFinite())
      fail(i, "position or velocity is NaN/infinite");
    fail(i, "speed " + std::to_string(s_.v[i].norm()) + " m/s exceeds max_speed_m_s (energy blow-up)");
  }
  if (max_overlap_frac_ > cfg_.max_overlap_fraction) {
    if (std::isinf(max_overlap_frac_))
      fail(worst_particle_, "narrowphase failure" + (worst_with_.empty() ? std::string() : " (with " + worst_with_ + ")"));
    fail(worst_particle_, "overlap " + std::to_string(max_overlap_frac_) + " of the grain size" +
                              (worst_with_.empty() ? "" : " (with " + worst_with_ + ")") + " exceeds max_overlap_fraction " +
                              std::to_string(cfg_.max_overlap_fraction));
  }
}

void World::step(int nsteps) {
  ensureReady();
  Impl& I = *impl_;
  const int n = static_cast<int>(s_.size());
  for (int st = 0; st < nsteps; ++st) {
    const double h = dt_;
    const double t0 = omp_get_wtime();
    // Kick, drift and the largest displacement since the list was built, in one pass.
    double maxd2 = 0;
    const bool track = I.track_travel && I.travel.size() == static_cast<size_t>(n);
    bool moved_outside = false;
#pragma omp parallel num_threads(cfg_.threads)
    {
#pragma omp for schedule(static) reduction(max : maxd2) reduction(|| : moved_outside) nowait
    for (int i = 0; i < n; ++i) {
      s_.v[i] += (0.5 * h * s_.inv_mass[i]) * s_.f[i];
      s_.L[i] += (0.5 * h) * s_.tau[i];
      if (track && !(s_.x[i] == I.x_end[i] && s_.q[i].coeffs() == I.q_end[i].coeffs())) moved_outside = true;
      s_.x[i] += h * s_.v[i];
      maxd2 = std::max(maxd2, (s_.x[i] - I.x_at_build[i]).squaredNorm());
      if (track) {
        const Quat q0 = s_.q[i];
        s_.q[i] = rotateFree(q0, s_.L[i], s_.inv_inertia[i], h);
        // A point at radius r turned by the step's rotation dq = q1 q0* moves 2 |vec(dq)| r (the
        // chord); the 1e-9 covers the rounding of these few products.
        const Quat dq = s_.q[i] * q0.conjugate();
        I.travel[i] += ((h * s_.v[i]).norm() + 2 * s_.bound_r[i] * dq.vec().norm()) * (1 + 1e-9);
        I.x_end[i] = s_.x[i], I.q_end[i] = s_.q[i];
      }
    }
    // The rotations in a loop of their own (the same static schedule, so each thread turns the
    // grains it kicked: no barrier needed). In the kick-and-drift loop, a sphere's rotation (two
    // square roots and seven divisions in one dependent chain) was 18 % of benchmark A's samples
    // (perf, 2026-12-22). Alone, more grains' chains can overlap: benchmark A's integrate phase
    // 6.15 -> 5.73 s.
    if (!track) {
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) s_.q[i] = rotateFree(s_.q[i], s_.L[i], s_.inv_inertia[i], h);
    }
    }
    if (moved_outside) std::fill(I.apart.begin(), I.apart.end(), -kInf);
    for (auto& p : planes_) p.X.position_m += h * p.velocity;
    for (auto& m : meshes_) {
      m.X.position_m += h * m.velocity;
      const double w = m.omega.norm();
      if (w > 0) m.X.orientation = (Quat(Eigen::AngleAxisd(w * h, m.omega / w)) * m.X.orientation).normalized();
    }
    const double t1 = omp_get_wtime();
    prof_.integrate += t1 - t0;
    if (4 * maxd2 > I.skin * I.skin) rebuildNeighbours();
    prof_.neighbours += omp_get_wtime() - t1;
    computeForces();
    const double t2 = omp_get_wtime();
    // Second kick, and the guard's scan for the first bad grain (a min: independent of order).
    // (Fusing this kick into the force loop's per-particle pass and the Hot fill into the drift,
    // or the overlap maximum into the force loops, measured 5-10 % slower on this VM.)
    int first_bad = n;
    const double vmax2 = cfg_.max_speed_m_s * cfg_.max_speed_m_s;
#pragma omp parallel for schedule(static) num_threads(cfg_.threads) reduction(min : first_bad)
    for (int i = 0; i < n; ++i) {
      s_.v[i] += (0.5 * h * s_.inv_mass[i]) * s_.f[i];
      s_.L[i] += (0.5 * h) * s_.tau[i];
      if (!(s_.v[i].squaredNorm() <= vmax2) || !s_.x[i].allFinite() || !s_.L[i].allFinite())
        first_bad = std::min(first_bad, i);
    }
    ++steps_;
    t_ += h;
    const double t3 = omp_get_wtime();
    prof_.integrate += t3 - t2;
    guard(first_bad);
    prof_.guard += omp_get_wtime() - t3;
  }
}

double World::kineticEnergy() const {
  double e = 0;
  for (size_t i = 0; i < s_.size(); ++i) {
    e += 0.5 * s_.mass[i] * s_.v[i].squaredNorm();
    e += 0.5 * s_.L[i].dot(s_.omega(i));
  }
  return e;
}

double World::potentialEnergy() const {
  double e = 0;
  for (size_t i = 0; i < s_.size(); ++i) e -= s_.mass[i] * cfg_.gravity.dot(s_.x[i]);
  return e;
}

Vec3 World::linearMomentum() const {
  Vec3 p = Vec3::Zero();
  for (size_t i = 0; i < s_.size(); ++i) p += s_.mass[i] * s_.v[i];
  return p;
}

Vec3 World::angularMomentum() const {
  Vec3 L = Vec3::Zero();
  for (size_t i = 0; i < s_.size(); ++i) L += s_.L[i] + s_.mass[i] * s_.x[i].cross(s_.v[i]);
  return L;
}

double World::contactsPerParticle() const {
  long c = 0;
  for (int k : impl_->pair_contacts) c += k;
  return s_.size() ? 2.0 * c / s_.size() : 0.0;
}

std::size_t World::listedPairs() const { return impl_->pairs.size(); }

std::vector<std::pair<int, int>> World::neighbourPairs() const {
  std::vector<std::pair<int, int>> out;
  out.reserve(impl_->pairs.size());
  for (const Pair& p : impl_->pairs) out.emplace_back(p.i, p.j);
  return out;
}

std::uint64_t World::stateHash() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, size_t nbytes) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < nbytes; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  for (size_t i = 0; i < s_.size(); ++i) {
    mix(s_.x[i].data(), 24);
    mix(s_.q[i].coeffs().data(), 32);
    mix(s_.v[i].data(), 24);
    mix(s_.L[i].data(), 24);
  }
  return h;
}


namespace {
template <class T>
std::size_t held(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::vector<std::pair<std::string, std::size_t>> World::memoryUse() const {
  const Impl& I = *impl_;
  const ParticleState& s = s_;
  const std::size_t particles = held(s.x) + held(s.q) + held(s.v) + held(s.L) + held(s.f) + held(s.tau) +
                                held(s.inv_mass) + held(s.inv_inertia) + held(s.shape) + held(s.material) + held(s.mass) +
                                held(s.bound_r) + held(s.hertz_r) + held(s.inertia_mean) + held(s.inertia) + held(s.fixed);
  const std::size_t pairs = I.list_mem.capacity() + I.force_mem.capacity() + held(I.warm) + held(I.pair_worst) +
                            held(I.apart) + held(I.facet) + held(I.adj_off);
  std::size_t walls = held(I.wall_worst) + held(I.wall_chunk) + held(I.wall_next);
  for (const auto& c : I.wall_chunk) walls += held(c);
  for (const auto& c : I.wall_next) walls += held(c);
  return {{"particles", particles},
          {"pair_loop_copy", held(I.hot) + held(I.sub_x) + held(I.rot)},
          {"pairs", pairs},
          {"wall_contacts", walls},
          {"other", held(I.x_at_build) + held(I.travel) + held(I.x_end) + held(I.q_end) + held(I.plane_gap)}};
}

std::vector<WallContact> World::meshContacts(int w) const {
  const Impl& I = *impl_;
  std::vector<WallContact> out;
  I.forEachWallSlot([&](const WallSlot& e) {
    if (e.wall == kMeshBase + w) out.push_back({e.owner, e.point, -e.F});
  });
  return out;
}

std::vector<int> World::contactCounts() const {
  const Impl& I = *impl_;
  std::vector<int> c(s_.size(), 0);
  for (size_t k = 0; k < I.pairs.size(); ++k)
    if (I.pair_contacts[k] > 0) ++c[I.pairs[k].i], ++c[I.pairs[k].j];
  return c;
}

std::vector<double> World::contactForceMagnitudes() const {
  const Impl& I = *impl_;
  std::vector<double> f(s_.size(), 0.0);
  for (size_t k = 0; k < I.pairs.size(); ++k)
    if (I.pair_contacts[k] > 0) {
      const double m = I.pair_out[k].F_B.norm();
      f[I.pairs[k].i] += m, f[I.pairs[k].j] += m;
    }
  I.forEachWallSlot([&](const WallSlot& e) { f[e.owner] += e.F.norm(); });
  return f;
}

namespace {
// 2: wall contacts stored sparsely (owner and slot number per contact); 1: a dense table of
// wall_slots_per_sub slots per sub-body, still read (converted: same contacts, same order).
constexpr std::uint32_t kStateVersion = 2;

void writeMaterial(binio::Writer& w, const laws::Material& m) {
  w.str(m.name);
  for (double v : {m.E_Pa, m.nu, m.density_kgm3, m.restitution, m.friction, m.rolling_friction,
                   m.rolling_damping, m.cohesion_Jm3})
    w.pod(v);
}
laws::Material readMaterial(binio::Reader& r) {
  laws::Material m;
  m.name = r.str();
  for (double* v : {&m.E_Pa, &m.nu, &m.density_kgm3, &m.restitution, &m.friction, &m.rolling_friction,
                    &m.rolling_damping, &m.cohesion_Jm3})
    *v = r.pod<double>();
  return m;
}
void writePose(binio::Writer& w, const Pose& X) {
  w.vec3(X.position_m);
  w.quat(X.orientation);
}
Pose readPose(binio::Reader& r) {
  Pose X;
  X.position_m = r.vec3();
  X.orientation = r.quat();
  return X;
}
}  // namespace

void World::save(binio::Writer& w) const {
  const_cast<World*>(this)->ensureReady();  // a saved world always carries its forces and list
  const Impl& I = *impl_;
  w.pod(kStateVersion);
  // configuration
  w.vec3(cfg_.gravity);
  w.pod(cfg_.dt), w.pod(cfg_.dt_safety), w.pod(cfg_.skin_fraction);
  w.pod(static_cast<int>(cfg_.model.normal)), w.pod(cfg_.model.linear_collision_time_s), w.pod(cfg_.model.kt_over_kn);
  w.pod(static_cast<int>(cfg_.narrowphase.backend)), w.pod(cfg_.narrowphase.analytic), w.pod(cfg_.narrowphase.rel_tol);
  w.pod(cfg_.max_overlap_fraction), w.pod(cfg_.max_speed_m_s);
  // shapes
  w.pod<std::uint64_t>(shapes_.size());
  for (const auto& sh : shapes_) {
    if (!isGrainKind(sh.kind())) throw std::logic_error("save: walls are not particle shapes");
    w.pod(static_cast<int>(sh.kind()));
    visitGrain(sh, 0, [&](const auto& g) {
      saveGrain(g, w);
      return 0;
    });
  }
  w.pod<std::uint64_t>(materials_.size());
  for (const auto& m : materials_) writeMaterial(w, m);
  w.pod<std::uint64_t>(planes_.size());
  for (const auto& p : planes_) {
    w.str(p.name), writePose(w, p.X), w.vec3(p.velocity), w.pod(p.material);
  }
  w.pod<std::uint64_t>(meshes_.size());
  for (const auto& m : meshes_) {
    w.str(m.name), w.vec3s(m.mesh->vertices()), w.podVec(m.mesh->triangles());
    writePose(w, m.X), w.vec3(m.velocity), w.vec3(m.omega), w.pod(m.material), w.pod(m.options.merge_angle_deg);
  }
  // particles
  w.vec3s(s_.x), w.quats(s_.q), w.vec3s(s_.v), w.vec3s(s_.L), w.vec3s(s_.f), w.vec3s(s_.tau);
  w.podVec(s_.shape), w.podVec(s_.material), w.podVec(s_.fixed);
  // run state
  w.pod(dt_), w.pod(t_), w.pod(steps_), w.pod(rebuilds_);
  w.podArray(I.pairs.data(), I.pairs.size());
  w.pod<std::uint64_t>(I.hist.size());
  // Each slot's "touched" flag, which the format keeps from when the pair loop cleared and set it
  // per step: after a step it is set exactly where the slot holds a contact.
  for (const auto& h : I.hist) w.pod(h.key), w.pod(h.key >= 0), h.hist.save(w);
  w.vec3s(I.warm), w.vec3s(I.x_at_build);
  std::uint64_t nwall = 0;
  for (const auto& c : I.wall_chunk) nwall += c.size();
  w.pod(nwall);
  I.forEachWallSlot([&](const WallSlot& e) {
    w.pod(e.owner), w.pod(e.idx), w.pod(e.wall), w.pod(e.sub_a), w.pod(e.touched);
    w.vec3(e.normal), w.vec3(e.F), w.vec3(e.point);
    e.hist.save(w);
  });
  // last step's pair forces (diagnostics after a reload: coordination, force pictures)
  w.podArray(I.pair_contacts.data(), I.pair_contacts.size());
  w.pod<std::uint64_t>(I.pair_out.size());
  for (const auto& o : I.pair_out) w.vec3(o.F_B), w.vec3(o.tau_A), w.vec3(o.tau_B);
  w.pod(max_overlap_frac_);
  w.pod(worst_particle_);
}

std::unique_ptr<World> World::load(binio::Reader& r, int threads) {
  r.section("world state");
  const auto ver = r.pod<std::uint32_t>();
  if (ver != kStateVersion && ver != 1)
    r.fail("world state version " + std::to_string(ver) + ", this build reads versions 1 and " +
           std::to_string(kStateVersion) + "; re-create the file with this build");
  WorldConfig cfg;
  r.section("configuration");
  cfg.gravity = r.vec3();
  cfg.dt = r.pod<double>(), cfg.dt_safety = r.pod<double>(), cfg.skin_fraction = r.pod<double>();
  const int nm = r.pod<int>();
  if (nm < 0 || nm >= static_cast<int>(kNormalModelNames.size())) r.fail("unknown normal model");
  cfg.model.normal = static_cast<NormalModel>(nm);
  cfg.model.linear_collision_time_s = r.pod<double>(), cfg.model.kt_over_kn = r.pod<double>();
  const int be = r.pod<int>();
  if (be < 0 || be >= static_cast<int>(Backend::Count)) r.fail("unknown narrowphase backend");
  cfg.narrowphase.backend = static_cast<Backend>(be);
  cfg.narrowphase.analytic = r.pod<bool>(), cfg.narrowphase.rel_tol = r.pod<double>();
  cfg.max_overlap_fraction = r.pod<double>(), cfg.max_speed_m_s = r.pod<double>();
  int v1_slots_per_sub = 0;  // version 1's dense wall table: slots per sub-body
  if (ver == 1) {
    v1_slots_per_sub = r.pod<int>();
    if (v1_slots_per_sub < 1 || v1_slots_per_sub > 64) r.fail("wall_slots_per_sub out of range");
  }
  cfg.threads = threads;
  auto W = std::make_unique<World>(cfg);
  r.section("shapes");
  const auto ns = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < ns; ++k) {
    const int kind = r.pod<int>();
    if (kind < 0 || kind >= kShapeKinds || !isGrainKind(static_cast<ShapeKind>(kind)))
      r.fail("unknown shape kind " + std::to_string(kind));
    W->addShape(loadGrain(static_cast<ShapeKind>(kind), r));
  }
  r.section("materials");
  const auto nmat = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nmat; ++k) {
    const auto m = readMaterial(r);
    try {
      W->addMaterial(m);
    } catch (const std::exception& e) {
      r.fail(std::string("material is invalid: ") + e.what());
    }
  }
  r.section("walls");
  const auto npl = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < npl; ++k) {
    PlaneWall p;
    p.name = r.str(), p.X = readPose(r), p.velocity = r.vec3(), p.material = r.pod<int>();
    W->addPlane(p);
  }
  const auto nme = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nme; ++k) {
    MeshWall m;
    m.name = r.str();
    auto verts = r.vec3s();
    auto tris = r.podVec<std::array<int, 3>>();
    for (const auto& t : tris)
      for (int v : t)
        if (v < 0 || v >= static_cast<int>(verts.size())) r.fail("mesh triangle index out of range");
    m.mesh = std::make_shared<TriangleMesh>(std::move(verts), std::move(tris), m.name);
    m.X = readPose(r), m.velocity = r.vec3(), m.omega = r.vec3(), m.material = r.pod<int>();
    m.options.merge_angle_deg = r.pod<double>();
    W->addMesh(m);
  }
  r.section("particles");
  const auto x = r.vec3s();
  const auto q = r.quats();
  const auto v = r.vec3s(), L = r.vec3s(), f = r.vec3s(), tau = r.vec3s();
  const auto shape = r.podVec<int>(), mat = r.podVec<int>();
  const auto fixed = r.podVec<unsigned char>();
  const size_t n = x.size();
  if (q.size() != n || v.size() != n || L.size() != n || f.size() != n || tau.size() != n ||
      shape.size() != n || mat.size() != n || fixed.size() != n)
    r.fail("particle arrays have different lengths");
  for (size_t i = 0; i < n; ++i) {
    if (shape[i] < 0 || shape[i] >= static_cast<int>(ns) || mat[i] < 0 || mat[i] >= static_cast<int>(nmat))
      r.fail("particle " + std::to_string(i) + " refers to an unknown shape or material");
    Pose X;
    X.position_m = x[i];
    X.orientation = q[i];
    W->addParticle(shape[i], mat[i], X, v[i]);
  }
  for (size_t i = 0; i < n; ++i)
    if (fixed[i]) W->setFixed(static_cast<int>(i));
  // Bit for bit: the stored orientation (addParticle normalises), L, forces and torques.
  W->s_.q = q, W->s_.L = L, W->s_.f = f, W->s_.tau = tau;
  r.section("run state");
  W->dt_ = r.pod<double>(), W->t_ = r.pod<double>(), W->steps_ = r.pod<long>(), W->rebuilds_ = r.pod<int>();
  Impl& I = *W->impl_;
  const std::vector<Pair> pairs = r.podVec<Pair>();
  std::vector<HistSlot> hist(r.count(32));
  for (auto& h : hist) h.key = r.pod<int>(), r.pod<bool>(), h.hist.load(r);  // "touched": key >= 0 (save)
  I.warm = r.vec3s();
  I.x_at_build = r.vec3s();
  // Wall contacts, each checked against the walls and grains read above: in grain order, each
  // grain's in increasing slot number, on a wall that exists, from a sub-body the grain has.
  std::vector<WallSlot> walls;
  bool walls_ok = true;
  auto checkSlot = [&](const WallSlot& e) {
    const bool mesh = e.wall >= kMeshBase;
    const bool wall_ok = mesh ? e.wall - kMeshBase < static_cast<int>(nme) : e.wall >= 0 && e.wall < static_cast<int>(npl);
    const bool owner_ok = e.owner >= 0 && e.owner < static_cast<int>(n);
    walls_ok = walls_ok && wall_ok && owner_ok &&
               e.sub_a < maxSub(W->refs_[shape[e.owner]].kind) &&
               (walls.empty() || walls.back().owner < e.owner || (walls.back().owner == e.owner && walls.back().idx < e.idx));
    if (walls_ok) walls.push_back(e);
  };
  if (ver == 1) {
    // The dense table: per grain, slots_per_sub x its sub-bodies slots, empty ones marked -1.
    const auto total = r.count(64);
    size_t need = 0;
    for (size_t i = 0; i < n; ++i) need += static_cast<size_t>(v1_slots_per_sub) * maxSub(W->refs_[shape[i]].kind);
    if (total != need) r.fail("wall contact table does not fit the grains (damaged file)");
    for (size_t i = 0; i < n; ++i) {
      const int cap = v1_slots_per_sub * maxSub(W->refs_[shape[i]].kind);
      for (int k = 0; k < cap; ++k) {
        WallSlot s;
        s.wall = r.pod<int>();
        const int sub = r.pod<int>();
        s.touched = r.pod<bool>();
        s.normal = r.vec3(), s.F = r.vec3(), s.point = r.vec3(), s.hist.load(r);
        if (s.wall < 0) continue;
        if (sub < 0 || sub > 255) walls_ok = false;
        s.owner = static_cast<int>(i), s.idx = static_cast<std::uint16_t>(k), s.sub_a = static_cast<unsigned char>(sub);
        checkSlot(s);
      }
    }
  } else {
    const auto total = r.count(132);
    for (std::uint64_t k = 0; k < total; ++k) {
      WallSlot s;
      s.owner = r.pod<int>(), s.idx = r.pod<std::uint16_t>(), s.wall = r.pod<int>(), s.sub_a = r.pod<unsigned char>();
      s.touched = r.pod<bool>();
      s.normal = r.vec3(), s.F = r.vec3(), s.point = r.vec3(), s.hist.load(r);
      checkSlot(s);
    }
  }
  if (!walls_ok) r.fail("wall contacts are inconsistent with the walls and grains (damaged file)");
  const std::vector<int> contacts = r.podVec<int>();
  std::vector<interaction::Wrench> pair_out(r.count(72));
  for (auto& o : pair_out) o.F_B = r.vec3(), o.tau_A = r.vec3(), o.tau_B = r.vec3();
  W->max_overlap_frac_ = r.pod<double>();
  W->worst_particle_ = r.pod<int>();
  W->prepareTables();
  if (contacts.size() != pairs.size() || pair_out.size() != pairs.size())
    r.fail("pair force arrays are inconsistent (damaged file)");
  size_t hist_need = 0;
  I.placeWalls(static_cast<int>(n), walls);
  bool ok = (I.warm.size() == pairs.size() || I.warm.empty()) && I.x_at_build.size() == n && W->dt_ > 0;
  for (const auto& p : pairs) {
    ok = ok && p.i >= 0 && p.j > p.i && p.j < static_cast<int>(n) && p.hist_off == static_cast<int>(hist_need) &&
         p.cap == maxSub(W->refs_[shape[p.i]].kind) * maxSub(W->refs_[shape[p.j]].kind);
    if (!ok) break;
    hist_need += p.cap;
  }
  ok = ok && hist_need == hist.size();
  // Each pair's occupancy mask, from its slots' keys: a key names a sub-pair the two grains have,
  // at most once per pair (the pair loop finds a contact's slot by key among the mask's slots).
  std::vector<std::uint16_t> masks(ok && hist.size() > pairs.size() ? pairs.size() : 0);
  for (size_t k = 0; ok && k < pairs.size(); ++k) {
    const Pair& p = pairs[k];
    const int nb = maxSub(W->refs_[shape[p.j]].kind);
    unsigned mask = 0, keys = 0;
    for (int e = 0; e < p.cap; ++e) {
      const int key = hist[p.hist_off + e].key;
      if (key < 0) continue;
      const bool valid = key < 9 && key / 3 < p.cap / nb && key % 3 < nb && !(keys >> key & 1u);
      ok = ok && valid;
      if (valid) keys |= 1u << key, mask |= 1u << e;
    }
    ok = ok && (mask != 0) == (contacts[k] > 0);
    if (!masks.empty()) masks[k] = static_cast<std::uint16_t>(mask);
  }
  if (!ok) r.fail("neighbour list or contact history is inconsistent (damaged file)");
  double rmax = 0;
  for (double b : W->s_.bound_r) rmax = std::max(rmax, b);
  I.skin = W->cfg_.skin_fraction * rmax;
  // Into the two regions, as a build leaves them.
  Impl::carveList(I.list_mem, pairs.size(), hist.size(), I.pairs, I.hist, I.pair_contacts, I.slot_mask);
  std::uninitialized_copy(pairs.begin(), pairs.end(), I.pairs.begin());
  std::uninitialized_copy(hist.begin(), hist.end(), I.hist.begin());
  std::uninitialized_copy(contacts.begin(), contacts.end(), I.pair_contacts.begin());
  std::uninitialized_copy(masks.begin(), masks.end(), I.slot_mask.begin());
  I.carveForces(static_cast<int>(n), W->cfg_.threads);
  std::copy(pair_out.begin(), pair_out.end(), I.pair_out.begin());
  for (size_t k = 0; k < pairs.size(); ++k)
    if (contacts[k] == 0) I.pair_out[k] = interaction::Wrench{};
  // The saved wrenches are whole (a world is saved between steps, after its force evaluation),
  // so held pairs are not computed again, as in the run that saved it.
  I.held_wrenches_zeroed = false;
  W->ready_ = true;
  return W;
}

}  // namespace interlock
