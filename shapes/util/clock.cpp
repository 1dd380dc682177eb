// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/util/clock.hpp"

#include <cstdio>

namespace interlock::util {

std::string timeText(double s) {
  char b[32];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

}  // namespace interlock::util
