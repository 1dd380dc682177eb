// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/bedfile.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace interlock::bed {

namespace {
const char kMagic[8] = {'I', 'L', 'B', 'E', 'D', '\r', '\n', '\x1a'};
}

std::string sealBedPayload(const std::string& payload) {
  binio::Writer out;
  out.bytes().append(kMagic, 8);
  out.pod(kBedFileVersion);
  out.pod<std::uint64_t>(payload.size());
  out.pod(binio::fnv1a(payload));
  out.bytes().append(payload);
  return std::move(out.bytes());
}

std::string packBed(const World& w, const std::string& meta) {
  binio::Writer payload;
  payload.str(meta);
  w.save(payload);
  return sealBedPayload(payload.bytes());
}

void writeBedFile(const std::string& path, const World& w, const std::string& meta) {
  try {
    util::writeFileAtomic(path, packBed(w, meta));
  } catch (const util::FileError& e) {
    throw BedFileError(e.what());  // callers of the bed layer catch its own error type
  }
}

LoadedBed unpackBed(const std::string& bytes, const std::string& src, int threads, const std::string& fix) {
  const size_t header = 8 + 4 + 8 + 8;
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw BedFileError(src + ": not an interlock bed file or checkpoint (bad magic); " + fix);
  if (bytes.size() < header) throw BedFileError(src + ": truncated header; the file is incomplete; " + fix);
  std::uint32_t ver;
  std::uint64_t len, sum;
  std::memcpy(&ver, bytes.data() + 8, 4);
  std::memcpy(&len, bytes.data() + 12, 8);
  std::memcpy(&sum, bytes.data() + 20, 8);
  if (ver != kBedFileVersion)
    throw BedFileError(src + ": bed file format version " + std::to_string(ver) + ", this build reads version " +
                       std::to_string(kBedFileVersion) + "; " + fix + " with this build");
  if (bytes.size() - header != len)
    throw BedFileError(src + ": truncated or padded: header says " + std::to_string(len) + " payload bytes, file has " +
                       std::to_string(bytes.size() - header) + "; " + fix);
  const std::string payload = bytes.substr(header);
  if (binio::fnv1a(payload) != sum)
    throw BedFileError(src + ": checksum mismatch: the file is corrupt; " + fix);
  try {
    binio::Reader r(payload.data(), payload.size(), src);
    r.section("metadata");
    LoadedBed b;
    b.meta = r.str();
    b.world = World::load(r, threads);
    if (!r.atEnd()) r.fail("trailing bytes after the world state");
    return b;
  } catch (const binio::FormatError& e) {
    throw BedFileError(e.what());
  } catch (const std::exception& e) {
    // The checksum matched, yet the world cannot be rebuilt from it (a shape or mesh the loader
    // refuses): a file written by another build, or damaged before it was sealed.
    throw BedFileError(src + ": the stored world cannot be rebuilt (" + e.what() + "); " + fix);
  }
}

LoadedBed readBedFile(const std::string& path, int threads) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw BedFileError(path + ": is a folder, not a bed file: give the path of bed.ilbed");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw BedFileError(path + ": cannot open the bed file: check the path");
  std::ostringstream ss;
  ss << f.rdbuf();
  return unpackBed(ss.str(), path, threads, "re-create the bed ('interlock bed') or copy it again");
}

}  // namespace interlock::bed
