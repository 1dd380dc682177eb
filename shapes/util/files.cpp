// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/util/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <mutex>

namespace interlock::util {

namespace {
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
    throw FileError(path + ": cannot open '" + tmp + "' for writing (" + std::strerror(errno) +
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
    throw FileError(path + ": write failed (" + std::strerror(err) +
                    (err == ENOSPC ? "; the disk is full: free space or choose another output folder" : "") +
                    "); the previous file, if any, is unchanged");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    throw FileError(path + ": cannot rename the temporary file into place (" + std::strerror(err) + ")");
  }
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // the rename itself reaches the disk
    ::close(dfd);
  }
}

void writeFileAtomicMakingFolders(const std::string& path, const std::string& bytes) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  writeFileAtomic(path, bytes);
}

std::string readFileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace interlock::util
