// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Bed files (.ilbed): a prepared bed with everything needed to resume it bit for bit — shapes,
/// materials, walls, positions, orientations, velocities, forces, neighbour list and contact
/// histories (World::save) — plus a metadata text (the preparing spec, seed and report as JSON).
///
/// Layout: 8-byte magic "ILBED\r\n\x1a" (catches text-mode mangling), uint32 format version,
/// uint64 payload length, uint64 FNV-1a checksum of the payload, then the payload: metadata
/// string and world state. Written to a temporary file and renamed, so a failed write never
/// leaves a half file where a good one was.
#include <memory>
#include <string>

#include "integrate/world.hpp"
#include "shapes/util/files.hpp"

namespace interlock::bed {

constexpr std::uint32_t kBedFileVersion = 1;

struct BedFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void writeBedFile(const std::string& path, const World& w, const std::string& meta);

struct LoadedBed {
  std::unique_ptr<World> world;
  std::string meta;
};
/// Throws BedFileError naming the file, what is wrong and what to do.
LoadedBed readBedFile(const std::string& path, int threads = 1);

/// The same container in memory (checkpoints of other runs reuse it).
std::string packBed(const World& w, const std::string& meta);
/// The container's header (magic, version, size, checksum) around a payload: what packBed writes
/// around a world; the fuzz tests use it to reach the payload parser past the checksum.
std::string sealBedPayload(const std::string& payload);
/// `fix` ends each error: what the user should do about a damaged file of this kind.
LoadedBed unpackBed(const std::string& bytes, const std::string& source, int threads,
                    const std::string& fix);

}  // namespace interlock::bed
