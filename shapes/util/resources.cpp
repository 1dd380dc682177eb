// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/util/resources.hpp"

#include <sys/resource.h>

namespace interlock::util {

double peakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // Linux reports kB
}

}  // namespace interlock::util
