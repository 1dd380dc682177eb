// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/stl.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>

namespace interlock {

std::vector<Vec3> parseStlCorners(const std::string& path, const std::string& data) {
  std::vector<Vec3> corners;
  const bool ascii = data.compare(0, 5, "solid") == 0 && data.find("facet") != std::string::npos &&
                     data.find("vertex") != std::string::npos;
  if (ascii) {
    std::istringstream ss(data);
    std::string line;
    int no = 0;
    while (std::getline(ss, line)) {
      ++no;
      std::istringstream ls(line);
      std::string w;
      ls >> w;
      if (w != "vertex") continue;
      double x, y, z;
      if (!(ls >> x >> y >> z))
        throw ShapeError(path + ":" + std::to_string(no) + ": 'vertex' needs three numbers x y z");
      corners.emplace_back(x, y, z);
    }
    if (corners.size() % 3)
      throw ShapeError(path + ": ASCII STL has " + std::to_string(corners.size()) +
                       " vertices, not a multiple of 3 (a facet is incomplete)");
    return corners;
  }
  if (data.size() < 84) throw ShapeError(path + ": binary STL shorter than its 84-byte header");
  std::uint32_t n;
  std::memcpy(&n, data.data() + 80, 4);
  if (data.size() < 84 + 50ull * n)
    throw ShapeError(path + ": binary STL truncated: header says " + std::to_string(n) +
                     " triangles, the file holds " + std::to_string((data.size() - 84) / 50));
  for (std::uint32_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      float f[3];
      std::memcpy(f, data.data() + 84 + 50ull * t + 12 + 12 * k, 12);
      corners.emplace_back(f[0], f[1], f[2]);
    }
  return corners;
}

}  // namespace interlock
