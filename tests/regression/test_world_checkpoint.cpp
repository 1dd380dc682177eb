// SPDX-License-Identifier: GPL-3.0-or-later
// The world's wall contacts across a change of storage: the dense table of version 1 (a few slots
// per grain, nearly all empty) became a sparse list (version 2) on 2026-12-21. The golden data
// were written by the last dense build (fixtures/make_world_v1_pile.cpp): a run of the same scene
// must reproduce its states bit for bit, and its checkpoint must still load and resume as it
// would have there. Regenerate only on purpose, with that program and an older build.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>

#include "tests/regression/wall_pile_scene.hpp"

using namespace interlock;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

std::string golden(const std::string& key) {
  static const std::string text = slurp(INTERLOCK_GOLDEN_DIR "/wall_pile_v1.json");
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("\"" + key + "\": \"?([0-9a-f]+)\"?"))) throw std::runtime_error("golden: no " + key);
  return m[1];
}

std::string hex(std::uint64_t h) {
  std::ostringstream os;
  os << std::hex;
  os.width(16), os.fill('0');
  os << h;
  return os.str();
}

int planeContacts(const World& w) {
  int c = 0;
  for (int p = 0; p < w.numPlanes(); ++p) c += w.planeLoad(p).contacts;
  return c;
}

// Steps n times and returns a hash (FNV-1a) of every wall load's bits at every step: the loads
// are sums over the wall contacts in slot order, so this sees their order as well as their values.
std::string stepHashingLoads(World& w, int n) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const Vec3& v) {
    const auto* b = reinterpret_cast<const unsigned char*>(v.data());
    for (int k = 0; k < 24; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  for (int s = 0; s < n; ++s) {
    w.step();
    for (int p = 0; p < w.numPlanes(); ++p) mix(w.planeLoad(p).force), mix(w.planeLoad(p).torque);
    mix(w.meshLoad(0).force), mix(w.meshLoad(0).torque);
  }
  return hex(h);
}

std::unique_ptr<World> loadBytes(const std::string& bytes, const std::string& name, int threads) {
  binio::Reader r(bytes.data(), bytes.size(), name);
  return World::load(r, threads);
}

}  // namespace

TEST(WallContactStore, SparseStoreReproducesTheDenseTableRunBitForBit) {
  // Same contacts, same slot order, same sums: the states of the dense build at 30,000 and 35,000
  // steps, with the pile resting on every wall and on the ramp, and its wall loads at every step
  // in between.
  auto w = testscenes::wallPile(1);
  w->step(30000);
  EXPECT_EQ(hex(w->stateHash()), golden("hash_at_save"));
  EXPECT_EQ(planeContacts(*w), std::stoi(golden("plane_contacts_at_save")));
  EXPECT_EQ(w->meshLoad(0).contacts, std::stoi(golden("mesh_contacts_at_save")));
  EXPECT_EQ(stepHashingLoads(*w, 5000), golden("load_hash_5000"));
  EXPECT_EQ(hex(w->stateHash()), golden("hash_after_5000"));
}

TEST(WallContactStore, VersionOneCheckpointResumesAsTheBuildThatWroteIt) {
  const std::string v1 = slurp(INTERLOCK_FIXTURE_DIR "/wall_pile_v1.ilck");
  ASSERT_EQ(v1.size(), std::stoul(golden("bytes")));
  for (int threads : {1, 2}) {
    auto w = loadBytes(v1, "wall_pile_v1.ilck", threads);
    EXPECT_EQ(hex(w->stateHash()), golden("hash_at_save"));
    // The loaded contacts themselves (read before any step recomputes them).
    EXPECT_EQ(static_cast<int>(w->meshContacts(0).size()), std::stoi(golden("mesh_contacts_at_save")));
    EXPECT_EQ(stepHashingLoads(*w, 5000), golden("load_hash_5000")) << threads << " thread(s)";
    EXPECT_EQ(hex(w->stateHash()), golden("hash_after_5000")) << threads << " thread(s)";
  }
}

TEST(WallContactStore, VersionTwoCheckpointKeepsEveryWallContactAndItsHistory) {
  const std::string v1 = slurp(INTERLOCK_FIXTURE_DIR "/wall_pile_v1.ilck");
  auto a = loadBytes(v1, "wall_pile_v1.ilck", 1);
  binio::Writer wr;
  a->save(wr);
  EXPECT_LT(wr.bytes().size(), v1.size()) << "the sparse store writes only the contacts";
  auto b = loadBytes(wr.bytes(), "v2 checkpoint", 1);
  const auto ca = a->meshContacts(0), cb = b->meshContacts(0);
  ASSERT_EQ(ca.size(), cb.size());
  for (size_t k = 0; k < ca.size(); ++k) {
    EXPECT_EQ(ca[k].particle, cb[k].particle);
    EXPECT_EQ(ca[k].force_N, cb[k].force_N);
  }
  EXPECT_EQ(a->contactForceMagnitudes(), b->contactForceMagnitudes());
  // The tangential springs travel too: only then do both continue to the dense build's state.
  EXPECT_EQ(stepHashingLoads(*b, 5000), golden("load_hash_5000"));
  EXPECT_EQ(hex(b->stateHash()), golden("hash_after_5000"));
}

TEST(WallContactStore, DamagedWallContactIsRejectedNamingTheFileAndTheCause) {
  // A version-2 record is owner (int), slot number (uint16), wall (int), sub-body (uint8),
  // touched (bool), normal, force, point (3 doubles each), history (6 doubles). Find the first
  // mesh contact's record by its point, then make it name a mesh that does not exist, or a grain
  // that does not exist: the loader must refuse, naming the file and what is wrong.
  auto a = loadBytes(slurp(INTERLOCK_FIXTURE_DIR "/wall_pile_v1.ilck"), "wall_pile_v1.ilck", 1);
  binio::Writer wr;
  a->save(wr);
  const std::string bytes = wr.bytes();
  const auto c = a->meshContacts(0);
  ASSERT_FALSE(c.empty());
  const std::string point(reinterpret_cast<const char*>(c[0].point_m.data()), 24);
  const size_t at = bytes.find(point);
  ASSERT_NE(at, std::string::npos);
  const size_t record = at - 60;
  int owner = -1;
  std::memcpy(&owner, &bytes[record], 4);
  ASSERT_EQ(owner, c[0].particle) << "the record layout is not the one this test assumes";
  auto expectRejected = [&](size_t field, int value) {
    std::string bad = bytes;
    std::memcpy(&bad[record + field], &value, 4);
    try {
      loadBytes(bad, "damaged.ilck", 1);
      ADD_FAILURE() << "loaded a wall contact with field " << field << " = " << value;
    } catch (const binio::FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("damaged.ilck"), std::string::npos) << what;
      EXPECT_NE(what.find("wall contacts are inconsistent"), std::string::npos) << what;
    }
  };
  expectRejected(6, (1 << 20) + 1);  // mesh 1: the scene has one mesh
  expectRejected(6, 5);              // plane 5: it has five (0..4)
  expectRejected(0, 48);             // grain 48: it has 48 (0..47)
}
