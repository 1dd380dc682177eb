// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/picture.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bed/bedfile.hpp"
#include "bed/measure.hpp"
#include "shapes/grain.hpp"
#include "shapes/util/files.hpp"

namespace interlock::bed {

namespace {
std::uint32_t crc32(const unsigned char* p, size_t n, std::uint32_t c = 0xffffffffu) {
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c;
}
void be32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}
void chunk(std::string& out, const char* type, const std::string& data) {
  be32(out, static_cast<std::uint32_t>(data.size()));
  std::string td(type, 4);
  td += data;
  out += td;
  be32(out, crc32(reinterpret_cast<const unsigned char*>(td.data()), td.size()) ^ 0xffffffffu);
}
}  // namespace

void writePng(const std::string& path, const Image& img) {
  std::string raw;  // filter byte 0 per row
  for (int y = 0; y < img.h; ++y) {
    raw.push_back(0);
    raw.append(reinterpret_cast<const char*>(img.rgb.data()) + static_cast<size_t>(y) * img.w * 3, img.w * 3);
  }
  // zlib stream of stored blocks (<= 65535 bytes each) and the Adler-32 of the raw data.
  std::string z = {'\x78', '\x01'};
  for (size_t off = 0; off < raw.size() || off == 0; off += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - off);
    z.push_back(off + n >= raw.size() ? 1 : 0);
    z.push_back(static_cast<char>(n & 0xff)), z.push_back(static_cast<char>(n >> 8));
    z.push_back(static_cast<char>(~n & 0xff)), z.push_back(static_cast<char>((~n >> 8) & 0xff));
    z.append(raw, off, n);
    if (raw.empty()) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  be32(z, (b << 16) | a);
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  be32(ihdr, img.w), be32(ihdr, img.h);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, no filter, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  util::writeFileAtomic(path, png);
}

std::array<unsigned char, 3> colourMap(double t) {
  // Viridis sampled at 6 points, linear in between.
  static const double c[6][3] = {{68, 1, 84}, {65, 68, 135}, {42, 120, 142}, {34, 168, 132}, {122, 209, 81}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 5;
  const int k = std::min(4, static_cast<int>(t));
  const double f = t - k;
  std::array<unsigned char, 3> o;
  for (int j = 0; j < 3; ++j) o[j] = static_cast<unsigned char>(std::lround(c[k][j] + f * (c[k + 1][j] - c[k][j])));
  return o;
}

namespace {
// 3x5 pixel digits for the colour-bar labels.
const char* kGlyph[12] = {"111101101101111", "010110010010111", "111001111100111", "111001111001111",
                          "101101111001001", "111100111001111", "111100111101111", "111001001001001",
                          "111101111101111", "111101111001111", "000000000000010", "000000111000000"};
void drawText(Image& img, int x, int y, const std::string& s, int scale = 2) {
  for (char ch : s) {
    int g = ch >= '0' && ch <= '9' ? ch - '0' : ch == '.' ? 10 : ch == '-' ? 11 : -1;
    if (g >= 0)
      for (int r = 0; r < 5; ++r)
        for (int q = 0; q < 3; ++q)
          if (kGlyph[g][r * 3 + q] == '1')
            for (int a = 0; a < scale; ++a)
              for (int b = 0; b < scale; ++b) img.set(x + q * scale + a, y + r * scale + b, {0, 0, 0});
    x += 4 * scale;
  }
}
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}
}  // namespace

std::pair<double, double> writeSection(const std::string& path, const World& w, double y0, double x0, double x1,
                                       double z0, double z1, SectionColour colour, int width_px,
                                       const std::vector<SectionCircle>& circles) {
  const auto& s = w.state();
  double dmean = 0;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) dmean += grainEquivalentDiameter(w, i);
  dmean = s.size() ? dmean / s.size() : 1e-3;
  const double px = (x1 - x0) / width_px;
  const int hpx = std::max(1, static_cast<int>((z1 - z0) / px));
  const int bar = 120;
  Image img(width_px + bar, hpx);
  const Box3 region{Vec3(x0, y0 - dmean, z0), Vec3(x1, y0 + dmean, z1)};
  const GrainLocator loc(w, region);
  // Value per grain (force) or per coarse cell (packing).
  std::vector<double> grain_val;
  const double cell = 2 * dmean;
  const int ncx = std::max(1, static_cast<int>((x1 - x0) / cell)), ncz = std::max(1, static_cast<int>((z1 - z0) / cell));
  std::vector<double> cell_val;
  double lo = 0, hi = 0;
  if (colour == SectionColour::ContactForce) {
    grain_val = w.contactForceMagnitudes();
    std::vector<double> v = grain_val;
    std::sort(v.begin(), v.end());
    hi = v.empty() ? 1 : v[static_cast<size_t>(0.98 * (v.size() - 1))];  // 98th percentile: outliers saturate
    if (!(hi > 0)) hi = 1;
  } else {
    cell_val.resize(static_cast<size_t>(ncx) * ncz);
    for (int kz = 0; kz < ncz; ++kz)
      for (int kx = 0; kx < ncx; ++kx) {
        const Box3 b{Vec3(x0 + kx * (x1 - x0) / ncx, y0 - dmean, z0 + kz * (z1 - z0) / ncz),
                     Vec3(x0 + (kx + 1) * (x1 - x0) / ncx, y0 + dmean, z0 + (kz + 1) * (z1 - z0) / ncz)};
        cell_val[kz * ncx + kx] = packingBySampling(w, b, dmean / 6);
      }
    lo = 0.4, hi = 0.7;
  }
  for (int py = 0; py < hpx; ++py)
    for (int qx = 0; qx < width_px; ++qx) {
      const Vec3 p(x0 + (qx + 0.5) * px, y0, z1 - (py + 0.5) * px);
      const int g = loc.find(p);
      if (g < 0) continue;
      double v;
      if (colour == SectionColour::ContactForce) v = grain_val[g];
      else {
        const int kx = std::clamp(static_cast<int>((p.x() - x0) / (x1 - x0) * ncx), 0, ncx - 1);
        const int kz = std::clamp(static_cast<int>((p.z() - z0) / (z1 - z0) * ncz), 0, ncz - 1);
        v = cell_val[kz * ncx + kx];
      }
      img.set(qx, py, colourMap((v - lo) / (hi - lo)));
    }
  for (const auto& c : circles) {
    const int nseg = 4000;
    for (int k = 0; k < nseg; ++k) {
      const double a = 2 * M_PI * k / nseg;
      const int qx = static_cast<int>((c.x_m + c.r_m * std::cos(a) - x0) / px);
      const int py = static_cast<int>((z1 - (c.z_m + c.r_m * std::sin(a))) / px);
      for (int dx = 0; dx < 2; ++dx)
        for (int dy = 0; dy < 2; ++dy)
          if (qx + dx < width_px) img.set(qx + dx, py + dy, {0, 0, 0});
    }
  }
  // Colour bar with its range (bottom: lo, top: hi).
  for (int py = 10; py < hpx - 10; ++py)
    for (int qx = width_px + 20; qx < width_px + 45; ++qx)
      img.set(qx, py, colourMap(1.0 - static_cast<double>(py - 10) / std::max(1, hpx - 21)));
  drawText(img, width_px + 50, 10, fmt(hi));
  drawText(img, width_px + 50, hpx - 22, fmt(lo));
  writePng(path, img);
  return {lo, hi};
}

std::vector<std::string> writeVtk(const std::string& prefix, const World& w) {
  const auto& s = w.state();
  const auto force = w.contactForceMagnitudes();
  std::ostringstream sp, ph, wl;
  sp.precision(9), ph.precision(9), wl.precision(9);
  // Spheres and tri-sphere sub-spheres as points with a radius; polyhedra and ellipsoids as polygons.
  Surface surf;
  for (int i = 0; i < static_cast<int>(s.size()); ++i)
    visitGrain(w.shape(s.shape[i]), 0, [&](const auto& g) {  // walls are drawn separately
      drawGrain(g, s.x[i], s.q[i], i, surf);
      return 0;
    });
  const auto& pts = surf.balls;
  const auto& verts = surf.vertices_m;
  const auto& polys = surf.faces;
  const auto& poly_id = surf.face_grain;
  std::vector<std::string> files;
  auto header = [](std::ostringstream& o, const char* title) {
    o << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET POLYDATA\n";
  };
  if (!pts.empty()) {
    header(sp, "interlock grains (spheres and tri-sphere sub-spheres)");
    sp << "POINTS " << pts.size() << " double\n";
    for (const auto& p : pts) sp << p.centre_m.x() << ' ' << p.centre_m.y() << ' ' << p.centre_m.z() << '\n';
    sp << "VERTICES " << pts.size() << ' ' << 2 * pts.size() << '\n';
    for (size_t k = 0; k < pts.size(); ++k) sp << "1 " << k << '\n';
    sp << "POINT_DATA " << pts.size() << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
    for (const auto& p : pts) sp << p.radius_m << '\n';
    sp << "SCALARS particle int 1\nLOOKUP_TABLE default\n";
    for (const auto& p : pts) sp << p.grain << '\n';
    sp << "SCALARS speed double 1\nLOOKUP_TABLE default\n";
    for (const auto& p : pts) sp << s.v[p.grain].norm() << '\n';
    sp << "SCALARS contact_force double 1\nLOOKUP_TABLE default\n";
    for (const auto& p : pts) sp << force[p.grain] << '\n';
    sp << "SCALARS orientation double 4\nLOOKUP_TABLE default\n";
    for (const auto& p : pts) {
      const Quat& q = s.q[p.grain];
      sp << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
    }
    files.push_back(prefix + "_spheres.vtk");
    util::writeFileAtomic(files.back(), sp.str());
  }
  if (!polys.empty()) {
    header(ph, "interlock grains (convex polyhedra)");
    ph << "POINTS " << verts.size() << " double\n";
    for (const auto& v : verts) ph << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    size_t total = 0;
    for (const auto& p : polys) total += p.size() + 1;
    ph << "POLYGONS " << polys.size() << ' ' << total << '\n';
    for (const auto& p : polys) {
      ph << p.size();
      for (int v : p) ph << ' ' << v;
      ph << '\n';
    }
    ph << "CELL_DATA " << polys.size() << "\nSCALARS particle int 1\nLOOKUP_TABLE default\n";
    for (int id : poly_id) ph << id << '\n';
    ph << "SCALARS speed double 1\nLOOKUP_TABLE default\n";
    for (int id : poly_id) ph << s.v[id].norm() << '\n';
    ph << "SCALARS contact_force double 1\nLOOKUP_TABLE default\n";
    for (int id : poly_id) ph << force[id] << '\n';
    files.push_back(prefix + "_polyhedra.vtk");
    util::writeFileAtomic(files.back(), ph.str());
  }
  if (w.numMeshes() > 0) {
    header(wl, "interlock mesh walls");
    std::vector<Vec3> mv;
    std::vector<std::array<int, 3>> mt;
    for (int m = 0; m < w.numMeshes(); ++m) {
      const MeshWall& M = w.mesh(m);
      const int base = static_cast<int>(mv.size());
      for (const auto& v : M.mesh->vertices()) mv.push_back(M.X.toWorld(v));
      for (const auto& t : M.mesh->triangles()) mt.push_back({base + t[0], base + t[1], base + t[2]});
    }
    wl << "POINTS " << mv.size() << " double\n";
    for (const auto& v : mv) wl << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    wl << "POLYGONS " << mt.size() << ' ' << 4 * mt.size() << '\n';
    for (const auto& t : mt) wl << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    files.push_back(prefix + "_walls.vtk");
    util::writeFileAtomic(files.back(), wl.str());
  }
  return files;
}

}  // namespace interlock::bed
