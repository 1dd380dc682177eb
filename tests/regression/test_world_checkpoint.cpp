// SPDX-License-Identifier: GPL-3.0-or-later
// The world's wall contacts across a change of storage: the dense table of version 1 (a few slots
// per grain, nearly all empty) became a sparse list (version 2) on 2026-12-21. The golden data
// were written by the last dense build (fixtures/make_world_v1_pile.cpp): a run of the same scene
// must reproduce its states bit for bit, and its checkpoint must still load and resume as it
// would have there. Regenerate only on purpose, with that program and an older build.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

namespace {

// The pair histories in a saved world: where its slots lie in the bytes, and each pair's. The
// list is written as (i, j, hist_off, cap) records after their count, then the slot count and the
// slots, each key (int), touched (bool), history (6 doubles). The records are rebuilt here from
// the world's own pair list and the wall pile's shapes (grain k is shape k % 4; shape 1, the
// tri-sphere, has 3 sub-spheres), so a change of layout fails the search, not the test's claim.
struct SavedPairs {
  size_t slots_at = 0;  // the first slot's first byte
  std::vector<std::array<int, 4>> pairs;
  static constexpr size_t kSlotBytes = 4 + 1 + 48;
  size_t slot(int pair, int e) const { return slots_at + (pairs[pair][2] + e) * kSlotBytes; }
};

SavedPairs findPairs(const World& w, const std::string& bytes) {
  SavedPairs s;
  int off = 0;
  for (const auto& [i, j] : w.neighbourPairs()) {
    const int cap = (i % 4 == 1 ? 3 : 1) * (j % 4 == 1 ? 3 : 1);
    s.pairs.push_back({i, j, off, cap});
    off += cap;
  }
  std::string rec(8, '\0');
  const std::uint64_t np = s.pairs.size(), ns = off;
  std::memcpy(rec.data(), &np, 8);
  rec.append(reinterpret_cast<const char*>(s.pairs.data()), 16 * np);
  rec.append(reinterpret_cast<const char*>(&ns), 8);
  const size_t at = bytes.find(rec);
  if (at == std::string::npos) throw std::runtime_error("the pair list is not where this test assumes");
  s.slots_at = at + rec.size();
  return s;
}

int keyAt(const std::string& bytes, size_t at) {
  int k;
  std::memcpy(&k, &bytes[at], 4);
  return k;
}

// The wall pile's version-1 checkpoint as this build saves it, with its pair histories located.
struct SavedPile {
  std::string bytes;
  SavedPairs sp;
};

SavedPile savedPile() {
  auto a = loadBytes(slurp(INTERLOCK_FIXTURE_DIR "/wall_pile_v1.ilck"), "wall_pile_v1.ilck", 1);
  binio::Writer wr;
  a->save(wr);
  SavedPile s{wr.bytes(), {}};
  s.sp = findPairs(*a, s.bytes);
  return s;
}

}  // namespace

TEST(PairContactStore, SlotsAreFoundByTheirSubPairWhereverTheyLie) {
  // The pair loop finds a contact's history by its sub-pair key among the slots its pair holds.
  // A checkpoint whose tri-sphere pair holds its two contacts in the other order (or in slots
  // other than the first) must resume exactly as the one that wrote them: the wall pile at
  // 30,000 steps, 2,000 steps on, its state and wall loads compared bit for bit.
  const SavedPile pile = savedPile();
  const std::string& bytes = pile.bytes;
  const SavedPairs& sp = pile.sp;
  // A pair of two tri-spheres with contacts in two slots, and one with a contact and a free slot.
  int two = -1, one = -1;
  for (int k = 0; k < static_cast<int>(sp.pairs.size()); ++k) {
    if (sp.pairs[k][3] != 9) continue;
    int held = 0;
    for (int e = 0; e < 9; ++e) held += keyAt(bytes, sp.slot(k, e)) >= 0;
    if (held >= 2 && two < 0) two = k;
    if (held == 1 && one < 0) one = k;
  }
  ASSERT_GE(two, 0) << "the pile has no tri-sphere pair touching at two sub-pairs";
  ASSERT_GE(one, 0) << "the pile has no tri-sphere pair touching at one sub-pair";
  std::string moved = bytes;
  auto swapSlots = [&](int k, int e, int f) {
    for (size_t b = 0; b < SavedPairs::kSlotBytes; ++b) std::swap(moved[sp.slot(k, e) + b], moved[sp.slot(k, f) + b]);
  };
  std::vector<int> held_two;
  for (int e = 0; e < 9; ++e)
    if (keyAt(bytes, sp.slot(two, e)) >= 0) held_two.push_back(e);
  swapSlots(two, held_two[0], held_two[1]);
  for (int e = 0; e < 9; ++e)
    if (keyAt(bytes, sp.slot(one, e)) >= 0) swapSlots(one, e, 8);
  ASSERT_NE(moved, bytes);
  auto ref = loadBytes(bytes, "as saved", 1);
  auto alt = loadBytes(moved, "slots moved", 2);
  const std::string hr = stepHashingLoads(*ref, 2000), ha = stepHashingLoads(*alt, 2000);
  EXPECT_EQ(ha, hr);
  EXPECT_EQ(hex(alt->stateHash()), hex(ref->stateHash()));
}

TEST(PairContactStore, DamagedPairHistoryIsRejectedNamingTheFileAndTheCause) {
  // A slot's key names the sub-pair its contact joins; the pair loop trusts the keys of the slots
  // a pair holds. The loader must refuse a key the two grains cannot have, one held twice in a
  // pair, or a history in a pair that has no contact.
  const SavedPile pile = savedPile();
  const std::string& bytes = pile.bytes;
  const SavedPairs& sp = pile.sp;
  int tri = -1, mixed = -1, idle = -1;  // touching tri-sphere pair; tri-sphere (i) with a sphere (j); no contact
  for (int k = 0; k < static_cast<int>(sp.pairs.size()); ++k) {
    const auto& p = sp.pairs[k];
    const bool touching = keyAt(bytes, sp.slot(k, 0)) >= 0;
    if (p[3] == 9 && touching && tri < 0) tri = k;
    if (p[0] % 4 == 1 && p[1] % 4 == 0 && mixed < 0) mixed = k;
    if (p[3] == 1 && !touching && idle < 0) idle = k;
  }
  ASSERT_GE(tri, 0);
  ASSERT_GE(mixed, 0);
  ASSERT_GE(idle, 0);
  auto expectRejected = [&](size_t at, int key, const char* what_case) {
    std::string bad = bytes;
    std::memcpy(&bad[at], &key, 4);
    try {
      loadBytes(bad, "damaged.ilck", 1);
      ADD_FAILURE() << "loaded " << what_case;
    } catch (const binio::FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("damaged.ilck"), std::string::npos) << what;
      EXPECT_NE(what.find("contact history is inconsistent"), std::string::npos) << what;
    }
  };
  const int key0 = keyAt(bytes, sp.slot(tri, 0));
  ASSERT_EQ(keyAt(bytes, sp.slot(tri, 8)), -1) << "the pair's last slot is expected free";
  expectRejected(sp.slot(tri, 8), key0, "a sub-pair held twice in one pair");
  expectRejected(sp.slot(tri, 0), 9, "key 9 (sub-spheres 3 and 0)");
  expectRejected(sp.slot(mixed, 0), 1, "sub-sphere 1 of a sphere");
  expectRejected(sp.slot(idle, 0), 0, "a history in a pair without contact");
  // And the bytes as saved load: the cases above fail for their own fault.
  EXPECT_NO_THROW(loadBytes(bytes, "as saved", 1));
}
