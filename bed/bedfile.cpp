// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/bedfile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace interlock::bed {

namespace {
const char kMagic[8] = {'I', 'L', 'B', 'E', 'D', '\r', '\n', '\x1a'};
}

namespace {
// Fault injection for the kill and full-disk tests (tests/kill_resume.sh), off unless set:
//   INTERLOCK_TEST_KILL_WRITE=NAME#N  the N-th write of a file named NAME (any folder) writes half
//                                     its bytes to the temporary file, then the process SIGKILLs
//                                     itself: a kill in the middle of a checkpoint or result write;
//   INTERLOCK_TEST_FAIL_WRITE=NAME#N  that write fails as a full disk would (ENOSPC after half).
// Counted per process; NAME '*' matches every file.
enum class Fault { None, Kill, Fail };
Fault injectedFault(const std::string& path) {
  static std::mutex mu;
  static std::map<std::string, int> seen;
  const char* kill_spec = std::getenv("INTERLOCK_TEST_KILL_WRITE");
  const char* fail_spec = std::getenv("INTERLOCK_TEST_FAIL_WRITE");
  if (!kill_spec && !fail_spec) return Fault::None;
  const std::string name = path.substr(path.find_last_of('/') + 1);
  std::lock_guard<std::mutex> lock(mu);
  const int n = ++seen[name];
  const int any = ++seen["\n*"];
  auto hit = [&](const char* spec) {
    if (!spec) return false;
    const std::string sp(spec);
    const auto h = sp.rfind('#');
    if (h == std::string::npos) return false;
    const std::string want = sp.substr(0, h);
    const int at = std::atoi(sp.c_str() + h + 1);
    return (want == "*" ? any : want == name ? n : -1) == at;
  };
  if (hit(kill_spec)) return Fault::Kill;
  if (hit(fail_spec)) return Fault::Fail;
  return Fault::None;
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  // write(2) to a temporary file, fsync it, rename over the target, fsync the folder: after a
  // crash or power loss the target is the old file or the new one, never a mix.
  const std::string tmp = path + ".tmp";
  const Fault fault = injectedFault(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw BedFileError(path + ": cannot open '" + tmp + "' for writing (" + std::strerror(errno) +
                       "): check the folder exists and is writable");
  size_t done = 0;
  const size_t total = fault == Fault::None ? bytes.size() : bytes.size() / 2;
  int err = 0;
  while (done < total) {
    const ssize_t k = ::write(fd, bytes.data() + done, total - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      err = k < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<size_t>(k);
  }
  if (fault == Fault::Kill) {
    ::fsync(fd);
    std::raise(SIGKILL);
  }
  if (fault == Fault::Fail) err = ENOSPC;
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    throw BedFileError(path + ": write failed (" + std::strerror(err) +
                       (err == ENOSPC ? "; the disk is full: free space or choose another output folder" : "") +
                       "); the previous file, if any, is unchanged");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw BedFileError(path + ": cannot rename the temporary file into place (" + std::strerror(err) + ")");
  }
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // the rename itself reaches the disk
    ::close(dfd);
  }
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
  writeFileAtomic(path, packBed(w, meta));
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
