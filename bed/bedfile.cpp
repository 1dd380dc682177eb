// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/bedfile.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace interlock::bed {

namespace {
const char kMagic[8] = {'I', 'L', 'B', 'E', 'D', '\r', '\n', '\x1a'};
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw BedFileError(path + ": cannot open '" + tmp + "' for writing: check the folder exists and is writable");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw BedFileError(path + ": write failed (disk full?); the previous file, if any, is unchanged");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw BedFileError(path + ": cannot rename the temporary file into place");
  }
}

std::string packBed(const World& w, const std::string& meta) {
  binio::Writer payload;
  payload.str(meta);
  w.save(payload);
  binio::Writer out;
  out.bytes().append(kMagic, 8);
  out.pod(kBedFileVersion);
  out.pod<std::uint64_t>(payload.bytes().size());
  out.pod(binio::fnv1a(payload.bytes()));
  out.bytes().append(payload.bytes());
  return std::move(out.bytes());
}

void writeBedFile(const std::string& path, const World& w, const std::string& meta) {
  writeFileAtomic(path, packBed(w, meta));
}

LoadedBed unpackBed(const std::string& bytes, const std::string& src, int threads) {
  const size_t header = 8 + 4 + 8 + 8;
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw BedFileError(src + ": not an interlock bed file (bad magic); give a file written by 'interlock bed'");
  if (bytes.size() < header) throw BedFileError(src + ": truncated header; the file is incomplete, re-create it");
  std::uint32_t ver;
  std::uint64_t len, sum;
  std::memcpy(&ver, bytes.data() + 8, 4);
  std::memcpy(&len, bytes.data() + 12, 8);
  std::memcpy(&sum, bytes.data() + 20, 8);
  if (ver != kBedFileVersion)
    throw BedFileError(src + ": bed file format version " + std::to_string(ver) + ", this build reads version " +
                       std::to_string(kBedFileVersion) + "; re-create the bed with this build");
  if (bytes.size() - header != len)
    throw BedFileError(src + ": truncated or padded: header says " + std::to_string(len) + " payload bytes, file has " +
                       std::to_string(bytes.size() - header) + "; re-create the bed or copy it again");
  const std::string payload = bytes.substr(header);
  if (binio::fnv1a(payload) != sum)
    throw BedFileError(src + ": checksum mismatch: the file is corrupt; re-create the bed or copy it again");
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
  }
}

LoadedBed readBedFile(const std::string& path, int threads) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw BedFileError(path + ": cannot open the bed file: check the path");
  std::ostringstream ss;
  ss << f.rdbuf();
  return unpackBed(ss.str(), path, threads);
}

}  // namespace interlock::bed
