#include "triangle_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace flotsam {

using Eigen::Vector3d;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(fmt::format("{}: cannot open the mesh file ({})", path, std::strerror(errno)));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// STL stores every triangle's corners again: merge bit-identical coordinates into shared vertices, which
// the closedness check and the winding number need.
class Welder {
 public:
  explicit Welder(TriangleMesh& m) : m_(m) {}
  std::uint32_t add(const Vector3d& x) {
    const auto [it, fresh] = index_.try_emplace({x.x(), x.y(), x.z()}, static_cast<std::uint32_t>(m_.vertices.size()));
    if (fresh) m_.vertices.push_back(x);
    return it->second;
  }

 private:
  TriangleMesh& m_;
  std::map<std::array<double, 3>, std::uint32_t> index_;
};

TriangleMesh read_binary_stl(const std::string& path, const std::string& data, std::uint32_t count, double scale) {
  TriangleMesh m;
  Welder weld(m);
  const char* p = data.data() + 84;
  for (std::uint32_t t = 0; t < count; ++t, p += 50) {
    std::array<std::uint32_t, 3> tri{};
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, p + 12 + 12 * v, sizeof xyz);  // after the facet normal, which is not trusted
      const Vector3d x(xyz[0], xyz[1], xyz[2]);
      if (!x.allFinite()) throw MeshError(fmt::format("{}: triangle {} has a non-finite vertex", path, t + 1));
      tri[v] = weld.add(scale * x);
    }
    m.triangles.push_back(tri);
  }
  return m;
}

TriangleMesh read_ascii_stl(const std::string& path, const std::string& data, double scale) {
  TriangleMesh m;
  Welder weld(m);
  std::istringstream in(data);
  std::string line;
  int number = 0, corners = 0;
  std::array<std::uint32_t, 3> tri{};
  bool in_facet = false;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
    const auto fail = [&](const std::string& why) { throw MeshError(fmt::format("{}:{}: {}", path, number, why)); };
    if (key == "facet") {
      if (in_facet) fail("'facet' before the last facet's 'endfacet'");
      in_facet = true, corners = 0;
    } else if (key == "vertex") {
      if (!in_facet) fail("'vertex' outside a facet");
      double x, y, z;
      if (!(words >> x >> y >> z)) fail("expected 'vertex x y z' with three numbers");
      if (!Vector3d(x, y, z).allFinite()) fail("non-finite vertex coordinate");
      if (corners == 3) fail("a facet with more than three vertices (STL facets are triangles)");
      tri[corners++] = weld.add(scale * Vector3d(x, y, z));
    } else if (key == "endfacet") {
      if (!in_facet || corners != 3) fail(fmt::format("a facet with {} vertices, expected 3", corners));
      m.triangles.push_back(tri);
      in_facet = false;
    } else if (key != "solid" && key != "outer" && key != "endloop" && key != "endsolid") {
      fail(fmt::format("unexpected '{}' in an ASCII STL file", key));
    }
  }
  if (in_facet) throw MeshError(fmt::format("{}:{}: the file ends inside a facet", path, number));
  return m;
}

}  // namespace

TriangleMesh TriangleMesh::read(const std::string& path, double scale) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return read_stl(path, scale);
  if (ext == ".obj") return read_obj(path, scale);
  throw MeshError(fmt::format("{}: unknown mesh format '{}': expected .stl or .obj", path, ext.empty() ? "(no extension)" : ext));
}

TriangleMesh TriangleMesh::read_stl(const std::string& path, double scale) {
  const std::string data = read_all(path);
  // Binary when the size matches the triangle count in the header; some binary files begin with "solid" too.
  if (data.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, data.data() + 80, sizeof count);
    if (data.size() == 84 + 50 * static_cast<std::size_t>(count)) return read_binary_stl(path, data, count, scale);
  }
  std::size_t first = data.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || data.compare(first, 5, "solid") != 0)
    throw MeshError(fmt::format("{}: neither a binary STL (84 + 50 x triangles bytes, this file has {}) nor an ASCII "
                                "STL (beginning with 'solid')", path, data.size()));
  return read_ascii_stl(path, data, scale);
}

TriangleMesh TriangleMesh::read_obj(const std::string& path, double scale) {
  const std::string data = read_all(path);
  TriangleMesh m;
  std::istringstream in(data);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    const auto fail = [&](const std::string& why) { throw MeshError(fmt::format("{}:{}: {}", path, number, why)); };
    if (key == "v") {
      double x, y, z;
      if (!(words >> x >> y >> z)) fail("expected 'v x y z' with three numbers");
      if (!Vector3d(x, y, z).allFinite()) fail("non-finite vertex coordinate");
      m.vertices.push_back(scale * Vector3d(x, y, z));
    } else if (key == "f") {
      // corners "i", "i/t", "i//n" or "i/t/n"; negative indices count back from the last vertex
      std::vector<std::uint32_t> face;
      std::string corner;
      while (words >> corner) {
        long index = 0;
        std::size_t used = 0;
        try {
          index = std::stol(corner, &used);
        } catch (const std::exception&) {
          fail(fmt::format("'{}' is not a vertex index", corner));
        }
        if (used < corner.size() && corner[used] != '/') fail(fmt::format("'{}' is not a vertex index", corner));
        const long count = static_cast<long>(m.vertices.size());
        const long k = index < 0 ? count + index : index - 1;
        if (index == 0 || k < 0 || k >= count)
          fail(fmt::format("vertex index {} out of range: {} vertices so far", index, count));
        face.push_back(static_cast<std::uint32_t>(k));
      }
      if (face.size() < 3) fail(fmt::format("a face with {} vertices, expected at least 3", face.size()));
      for (std::size_t k = 1; k + 1 < face.size(); ++k) m.triangles.push_back({face[0], face[k], face[k + 1]});  // fan
    }
    // normals, texture coordinates, groups, materials and smoothing carry no geometry: skipped
  }
  return m;
}

void TriangleMesh::check_closed(const std::string& what) {
  if (triangles.size() < 4) throw MeshError(fmt::format("{}: {} triangles cannot close a volume", what, triangles.size()));
  auto at = [&](std::uint32_t v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", vertices[v].x(), vertices[v].y(), vertices[v].z()); };
  // per undirected edge: how many triangles use it, and the balance of its two directions
  std::unordered_map<std::uint64_t, std::pair<int, int>> edges;
  edges.reserve(3 * triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw MeshError(fmt::format("{}: triangle {} is degenerate (a repeated vertex at {})", what, t + 1,
                                  at(tri[0] == tri[1] || tri[0] == tri[2] ? tri[0] : tri[1])));
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      auto& s = edges[(static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b)];
      ++s.first;
      s.second += a < b ? 1 : -1;
    }
  }
  std::size_t open = 0, crowded = 0, flipped = 0;
  std::uint64_t first_open = 0, first_crowded = 0, first_flipped = 0;
  for (const auto& [key, s] : edges) {
    if (s.first == 1 && open++ == 0) first_open = key;
    if (s.first > 2 && crowded++ == 0) first_crowded = key;
    if (s.first == 2 && s.second != 0 && flipped++ == 0) first_flipped = key;
  }
  auto edge = [&](std::uint64_t key) { return at(static_cast<std::uint32_t>(key >> 32)) + " - " + at(static_cast<std::uint32_t>(key & 0xffffffffu)); };
  if (open)
    throw MeshError(fmt::format("{}: the mesh is not closed: {} edges belong to one triangle only, the first {}; a body "
                                "needs a watertight surface", what, open, edge(first_open)));
  if (crowded)
    throw MeshError(fmt::format("{}: {} edges are shared by more than two triangles, the first {}; a body needs a "
                                "surface without such edges", what, crowded, edge(first_crowded)));
  if (flipped)
    throw MeshError(fmt::format("{}: the triangles are not consistently oriented: {} edges run the same way in both "
                                "their triangles, the first {}", what, flipped, edge(first_flipped)));
  Vector3d lo, hi;
  bounds(lo, hi);
  const double volume = mass_properties().volume, box = (hi - lo).prod();
  if (std::abs(volume) <= 1e-9 * box) throw MeshError(fmt::format("{}: the mesh encloses no volume", what));
  if (volume < 0)  // inside out: turn every triangle
    for (auto& tri : triangles) std::swap(tri[1], tri[2]);
}

MeshMassProperties TriangleMesh::mass_properties() const {
  // A signed tetrahedron (0, a, b, c) per triangle: volume det/6, first moment V (a + b + c)/4, second
  // moment V/20 (a a' + b b' + c c' + s s') with s = a + b + c. Sums over a closed surface are exact.
  MeshMassProperties m;
  Vector3d first = Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  // about a point of the mesh, to keep round-off small for a mesh far from its file's origin
  const Vector3d o = vertices.empty() ? Vector3d::Zero() : vertices[0];
  for (const auto& tri : triangles) {
    const Vector3d a = vertices[tri[0]] - o, b = vertices[tri[1]] - o, c = vertices[tri[2]] - o, s = a + b + c;
    const double v = a.dot(b.cross(c)) / 6;
    m.volume += v;
    first += v * s / 4;
    second += v / 20 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (m.volume == 0) return m;
  const Vector3d c = first / m.volume;
  m.centroid = o + c;
  const Eigen::Matrix3d central = second - m.volume * c * c.transpose();
  m.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
  return m;
}

void TriangleMesh::to_frame(const Vector3d& origin, const Eigen::Matrix3d& rotation) {
  for (auto& v : vertices) v = rotation.transpose() * (v - origin);
}

void TriangleMesh::bounds(Vector3d& lo, Vector3d& hi) const {
  lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const auto& v : vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
}

namespace {
// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3d closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}
}  // namespace

namespace {
// The solid angle of triangle ABC seen from q (Van Oosterom & Strackee 1983)
double solid_angle(const Vector3d& A, const Vector3d& B, const Vector3d& C, const Vector3d& q) {
  const Vector3d a = A - q, b = B - q, c = C - q;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  return 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
}
}  // namespace

double TriangleMesh::signed_distance(const Vector3d& q, Vector3d* outward) const {
  double best = std::numeric_limits<double>::infinity(), winding = 0;
  Vector3d nearest = q;
  std::size_t nearest_triangle = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Vector3d &A = vertices[triangles[t][0]], &B = vertices[triangles[t][1]], &C = vertices[triangles[t][2]];
    const Vector3d x = closest_on_triangle(q, A, B, C);
    const double d2 = (x - q).squaredNorm();
    if (d2 < best) best = d2, nearest = x, nearest_triangle = t;
    winding += solid_angle(A, B, C, q);
  }
  const bool inside = winding / (4 * std::numbers::pi) > 0.5;
  const double d = std::sqrt(best);
  if (outward) {
    const auto& tri = triangles[nearest_triangle];
    const Vector3d face = (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]).normalized();
    // on the surface the direction to the nearest point is undefined: take the face's normal
    *outward = d > 1e-12 ? Vector3d((inside ? nearest - q : q - nearest) / d) : face;
  }
  return inside ? -d : d;
}

double TriangleMesh::winding_number(const Vector3d& q) const {
  double solid = 0;
  for (const auto& t : triangles) solid += solid_angle(vertices[t[0]], vertices[t[1]], vertices[t[2]], q);
  return solid / (4 * std::numbers::pi);
}

bool TriangleMesh::overlapping_shells(Vector3d& where, std::size_t samples) const {
  Vector3d lo, hi;
  bounds(lo, hi);
  const double nudge = 1e-6 * (hi - lo).norm();
  const std::size_t stride = std::max<std::size_t>(1, triangles.size() / samples);
  for (std::size_t k = 0; k < triangles.size(); k += stride) {
    const auto& t = triangles[k];
    const Vector3d A = vertices[t[0]], B = vertices[t[1]], C = vertices[t[2]];
    const Vector3d n = (B - A).cross(C - A);
    if (n.norm() == 0) continue;
    const Vector3d q = (A + B + C) / 3 - nudge * n.normalized();  // just inside this face's shell
    if (winding_number(q) > 1.5) {
      where = q;
      return true;
    }
  }
  return false;
}

}  // namespace flotsam
