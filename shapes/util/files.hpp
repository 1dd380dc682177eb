// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Whole-file writes that a crash cannot tear: every result, checkpoint and bed file goes through
/// writeFileAtomic, so a killed run leaves the old file or the new one, never half of one.
#include <stdexcept>
#include <string>

namespace interlock::util {

/// A file could not be written; the message names the path, the cause and what to do.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `bytes` to `path` through `path.tmp`: write(2), fsync, rename over the target, fsync the
/// folder. On failure the temporary file is removed, the previous file (if any) is unchanged and
/// FileError is thrown. The folder must exist.
///
/// Fault injection for the kill and full-disk tests (tests/kill_resume.sh), off unless set:
///   INTERLOCK_TEST_KILL_WRITE=NAME#N  the N-th write of a file named NAME (any folder) writes half
///                                     its bytes to the temporary file, then the process SIGKILLs
///                                     itself: a kill in the middle of a checkpoint or result write;
///   INTERLOCK_TEST_FAIL_WRITE=NAME#N  that write fails as a full disk would (ENOSPC after half).
/// Counted per process; NAME '*' matches every file.
void writeFileAtomic(const std::string& path, const std::string& bytes);
/// The whole file as bytes; empty if it cannot be read (the reader of the bytes names the file
/// when they do not parse).
std::string readFileBytes(const std::string& path);

/// writeFileAtomic after creating the folders above `path`.
void writeFileAtomicMakingFolders(const std::string& path, const std::string& bytes);

}  // namespace interlock::util
