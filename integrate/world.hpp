// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The time-stepping core: particles, walls, contact laws, neighbour search, integration.
///
/// Step (velocity Verlet with a split rotation): half kick of v and L, drift of x and of q by
/// rotateFree, forces at the new configuration, second half kick. The force phase is parallel
/// (OpenMP) over neighbour pairs and over particles for walls, each writing its own slot; the
/// slots are then summed in a fixed order, so results are bit-identical at any thread count.
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "contact/interaction.hpp"
#include "contact/laws.hpp"
#include "contact/mesh.hpp"
#include "integrate/state.hpp"
#include "shapes/util/binio.hpp"

namespace interlock {

/// A run gone unstable. what() is the whole message (step, time, particle, cause, the likely
/// fix); the parts are kept so that a caller who knows more (the wheel rig: where the wheel is)
/// can name a better cause.
struct InstabilityError : std::runtime_error {
  InstabilityError(const std::string& message, long step_, double time_s_, int particle_, std::string symptom_)
      : std::runtime_error(message), step(step_), time_s(time_s_), particle(particle_), symptom(std::move(symptom_)) {}
  long step;
  double time_s;
  int particle;
  std::string symptom;  ///< e.g. "overlap 0.25 of the grain size (with plane wall 0) exceeds ..."
};

struct WorldConfig {
  Vec3 gravity = Vec3(0, 0, -9.81);
  double dt = 0;                 ///< 0: choose from the Rayleigh time (see suggestTimeStep)
  double dt_safety = 0.2;        ///< dt = safety * min Rayleigh time
  double skin_fraction = 0.2;    ///< Verlet skin as a fraction of the largest bounding radius
  int threads = 1;
  ContactModel model;
  NarrowphaseOptions narrowphase;
  double max_overlap_fraction = 0.25;  ///< guard: overlap beyond this fraction of grain size
  double max_speed_m_s = 1e3;          ///< guard: a grain faster than this is a blow-up
};

struct PlaneWall {
  std::string name;
  Pose X;                       ///< solid is z <= 0 in the wall frame
  Vec3 velocity = Vec3::Zero();
  int material = 0;
};

struct MeshWall {
  std::string name;
  std::shared_ptr<const TriangleMesh> mesh;
  Pose X;                       ///< mesh frame; rotation is about X.position_m
  Vec3 velocity = Vec3::Zero(), omega = Vec3::Zero();
  int material = 0;
  MeshContactOptions options;
};

/// One grain's contact on a wall this step: the force on the wall [N] at a world point [m].
struct WallContact {
  int particle;
  Vec3 point_m, force_N;
};

/// Net contact force and torque on a wall this step (about its reference point).
struct WallLoad {
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  int contacts = 0;
};

class World {
 public:
  explicit World(WorldConfig cfg = {});
  ~World();

  int addShape(AnyShape s);
  int addMaterial(const laws::Material& m);
  int addParticle(int shape, int material, const Pose& X, const Vec3& v = Vec3::Zero(),
                  const Vec3& omega = Vec3::Zero());
  /// Holds particle i in place (a rigid floor or fixture): zero inverse mass and inertia, so it
  /// neither moves nor turns; its mass still sets the damping of its contacts. A contact between
  /// two held grains is not evaluated: it keeps its history and its last force until one of
  /// them is released. Releasing a held grain (fixed = false) leaves it at rest.
  void setFixed(int i, bool fixed = true);
  int addPlane(PlaneWall w);
  int addMesh(MeshWall w);
  /// Replace material `idx` (e.g. lower one layer's friction while a bed settles). Takes effect
  /// at the next step; contacts and their histories are kept.
  void setMaterial(int idx, const laws::Material& m);
  const laws::Material& material(int idx) const { return materials_[idx]; }
  int numMaterials() const { return static_cast<int>(materials_.size()); }
  int numShapes() const { return static_cast<int>(shapes_.size()); }
  int numPlanes() const { return static_cast<int>(planes_.size()); }
  int numMeshes() const { return static_cast<int>(meshes_.size()); }

  /// Smallest Rayleigh time over the particles [s] and the step it implies.
  double minRayleighTime() const;
  double suggestTimeStep() const { return cfg_.dt_safety * minRayleighTime(); }
  double dt() const { return dt_; }
  void setTimeStep(double dt) { dt_ = dt; }
  /// Human-readable time-step report (start-up).
  std::string timeStepReport() const;

  void step(int n = 1);
  double time() const { return t_; }
  long stepCount() const { return steps_; }

  ParticleState& state() { return s_; }
  const ParticleState& state() const { return s_; }
  const AnyShape& shape(int i) const { return shapes_[i]; }
  PlaneWall& plane(int i) { return planes_[i]; }
  MeshWall& mesh(int i) { return meshes_[i]; }
  const PlaneWall& plane(int i) const { return planes_[i]; }
  const MeshWall& mesh(int i) const { return meshes_[i]; }
  const WallLoad& planeLoad(int i) const { return plane_load_[i]; }
  const WallLoad& meshLoad(int i) const { return mesh_load_[i]; }
  /// Every contact on mesh wall i this step, in particle order.
  std::vector<WallContact> meshContacts(int i) const;
  const WorldConfig& config() const { return cfg_; }
  void setThreads(int t);
  /// Narrowphase backend and options from the next step on (benchmarks compare backends on one
  /// state; contacts and their histories are kept).
  void setNarrowphase(const NarrowphaseOptions& o) { cfg_.narrowphase = o; }

  double kineticEnergy() const;
  double potentialEnergy() const;  ///< gravity, relative to z = 0
  Vec3 linearMomentum() const;
  Vec3 angularMomentum() const;    ///< about the origin
  double contactsPerParticle() const;
  /// Pairs in the neighbour list (bounding spheres within the skin), touching or not.
  std::size_t listedPairs() const;
  /// The listed pairs (i < j), in the list's order: sorted by i, then j.
  std::vector<std::pair<int, int>> neighbourPairs() const;
  /// Grain-grain contacts (sub-contacts counted once per touching pair) of each particle.
  std::vector<int> contactCounts() const;
  /// Sum of the contact force magnitudes on each particle [N] (grains and walls), last step.
  std::vector<double> contactForceMagnitudes() const;
  double maxOverlapFraction() const { return max_overlap_frac_; }
  int neighbourRebuilds() const { return rebuilds_; }
  /// Wall-clock seconds spent per phase since construction: integrate (kicks, drift, the guard's
  /// scan), neighbours, pairs, particles (pair sums and walls), serial (wall loads), guard.
  /// mesh_thread is inside particles: thread-seconds in grain-mesh queries (summed over the
  /// threads, so at T threads about T x its share of the particles phase's wall time), timed only
  /// for grains inside a mesh's bounding box. mesh_queries counts those grain-mesh queries.
  struct Profile {
    double integrate = 0, neighbours = 0, pairs = 0, particles = 0, serial = 0, guard = 0;
    double mesh_thread = 0;
    long mesh_queries = 0;
  };
  const Profile& profile() const { return prof_; }
  /// Bytes the world's arrays hold now (their capacity), by part: "particles" (the state arrays),
  /// "pair_loop_copy" (the packed per-grain record and tri-sphere centres), "pairs" (neighbour
  /// list, contact history, pair forces and flags, per-grain pair lists), "wall_contacts" and
  /// "other" (positions at the last list build, polyhedron travel). Transient buffers of a list
  /// rebuild are not included: the memory benchmark reads peak RSS for those.
  std::vector<std::pair<std::string, std::size_t>> memoryUse() const;
  /// Order-dependent hash of positions, orientations and velocities (bit-level determinism).
  std::uint64_t stateHash() const;

  /// Everything needed to continue the run bit for bit: configuration (not the thread count),
  /// shapes, materials, walls, particle state, forces, neighbour list and contact histories.
  void save(binio::Writer& w) const;
  /// Inverse of save; throws binio::FormatError naming `r`'s source on damaged data.
  static std::unique_ptr<World> load(binio::Reader& r, int threads = 1);

 private:
  struct Impl;
  void ensureReady();
  void prepareTables();
  void computeForces();
  void fillHot(int i);  ///< the pair loop's packed copy of particle i
  /// Whether a pair can reach the generic narrowphase, which keeps a warm-start direction per pair.
  bool needsWarm() const;
  void rebuildNeighbours();
  void guard(int first_bad);  ///< first_bad: first particle failing the speed/NaN scan, or N

  WorldConfig cfg_;
  std::vector<AnyShape> shapes_;
  std::vector<ShapeRef> refs_;
  std::vector<laws::Material> materials_;
  ParticleState s_;
  std::vector<PlaneWall> planes_;
  std::vector<MeshWall> meshes_;
  std::vector<WallLoad> plane_load_, mesh_load_;
  std::unique_ptr<Impl> impl_;
  double dt_ = 0, t_ = 0;
  long steps_ = 0;
  bool ready_ = false;
  int rebuilds_ = 0;
  double max_overlap_frac_ = 0;
  Profile prof_;
  int worst_particle_ = -1;
  std::string worst_with_;  ///< what worst_particle_ overlaps ("particle j", "mesh wall k"); not checkpointed
};

}  // namespace interlock
