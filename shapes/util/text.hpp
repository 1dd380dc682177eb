// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Numbers into report text.
#include <cstdio>
#include <string>

namespace interlock::util {

/// One number through a printf format ("%.2f", "%+.1f"; at most 63 characters out).
inline std::string fmt(const char* printf_format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, printf_format, v);
  return b;
}

}  // namespace interlock::util
