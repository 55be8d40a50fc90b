/// Triangle-mesh walls: the candidate grid, closest points on triangles and sphere-mesh contacts.
#include "engine/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ballast::engine {
namespace {

constexpr double kMaxCells = 4194304.0;  // 2^22 cells: 16 MB of offsets at most

/// Barycentric or edge parameters this close to a boundary are snapped onto it, so that a point on a shared
/// edge or vertex is classified alike from every triangle holding it; otherwise rounding could report it as
/// a face contact of two triangles at once, which no de-duplication by feature could catch.
constexpr double kSnap = 1e-9;

Vec3 on_edge(const Vec3& p0, const Vec3& p1, double t, int i0, int i1, MeshFeature& feature,
             std::array<int, 2>& ids) {
  if (t <= kSnap) {
    feature = MeshFeature::Vertex;
    ids = {i0, i0};
    return p0;
  }
  if (t >= 1.0 - kSnap) {
    feature = MeshFeature::Vertex;
    ids = {i1, i1};
    return p1;
  }
  feature = MeshFeature::Edge;
  ids = {i0, i1};
  return p0 + t * (p1 - p0);
}

Vec3 on_segment(const Vec3& p, const Vec3& a, const Vec3& b, int i0, int i1, MeshFeature& feature,
                std::array<int, 2>& ids) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return on_edge(a, b, t, i0, i1, feature, ids);
}

// sphere_mesh_contacts keeps its scratch in the contacts it appends: the feature byte (an enum with a fixed
// underlying type may hold any value of it) carries the corner pair in bits 2..5 and a drop mark in bit 7.
constexpr std::uint8_t kFeatureBits = 0x03;
constexpr std::uint8_t kDropped = 0x80;

std::uint8_t bits(const MeshContact& c) { return static_cast<std::uint8_t>(c.feature); }
MeshFeature kind(const MeshContact& c) { return static_cast<MeshFeature>(bits(c) & kFeatureBits); }
bool dropped(const MeshContact& c) { return (bits(c) & kDropped) != 0; }

/// Welded vertex ids of the edge (or the vertex, twice) a contact lies on.
std::array<std::uint32_t, 2> ends(const TriangleMesh& mesh, const MeshContact& c) {
  const auto& t = mesh.triangles[c.triangle];
  return {t[(bits(c) >> 2) & 3], t[(bits(c) >> 4) & 3]};
}

/// Grid cell along one axis, clamped to [0, dim). Building and querying both use it, so they agree exactly.
int cell_coord(double x, double origin, double cell, int dim) {
  const double t = std::floor((x - origin) / cell);
  // Written so that NaN maps to 0 instead of an undefined conversion.
  return t >= 0.0 ? (t < dim ? static_cast<int>(t) : dim - 1) : 0;
}

bool holds(const std::array<std::uint32_t, 3>& t, std::uint32_t v) {
  return t[0] == v || t[1] == v || t[2] == v;
}

}  // namespace

MeshIndex::MeshIndex(const TriangleMesh& mesh, double cell_size) {
  const std::size_t n = mesh.triangles.size();
  if (n == 0) return;
  boxes_.resize(n);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  double mean_size = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    boxes_[i] = {a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)};
    lo = lo.cwiseMin(boxes_[i][0]);
    hi = hi.cwiseMax(boxes_[i][1]);
    mean_size += (boxes_[i][1] - boxes_[i][0]).maxCoeff() / static_cast<double>(n);
  }
  const Vec3 extent = hi - lo;
  // An unusable cell size falls back to the typical triangle size, which keeps a few triangles per cell.
  double cell = cell_size > 0.0 && std::isfinite(cell_size) ? cell_size : (mean_size > 0.0 ? mean_size : 1.0);
  // No axis may need more than kMaxCells cells, so the products below stay finite.
  cell = std::max(cell, extent.maxCoeff() / kMaxCells);
  origin_ = lo;
  const auto coord = [this](double x, int a) { return cell_coord(x, origin_[a], cell_size_, dims_[a]); };

  // Coarsen until both the cell count and the number of (cell, triangle) entries are bounded: one huge
  // triangle over fine cells would otherwise fill memory.
  const double max_items = 16777216.0 + 8.0 * static_cast<double>(n);
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= std::floor(extent[a] / cell) + 1.0;
    if (cells > kMaxCells) {
      cell *= std::max(std::cbrt(cells / kMaxCells), 1.0 + 1e-6);
      continue;
    }
    for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor(extent[a] / cell)) + 1;
    cell_size_ = cell;
    double items = 0.0;
    for (const auto& box : boxes_) {
      double k = 1.0;
      for (int a = 0; a < 3; ++a) k *= coord(box[1][a], a) - coord(box[0][a], a) + 1;
      items += k;
    }
    if (items <= max_items) break;
    cell *= 1.2599210498948732;  // 2^(1/3): halves the cell count
  }

  // CSR in two passes: count per cell, prefix sum, then fill.
  const std::size_t ncells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_start_.assign(ncells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto& box = boxes_[i];
      std::array<int, 3> l{}, h{};
      for (int a = 0; a < 3; ++a) {
        l[a] = coord(box[0][a], a);
        h[a] = coord(box[1][a], a);
      }
      for (int z = l[2]; z <= h[2]; ++z) {
        for (int y = l[1]; y <= h[1]; ++y) {
          for (int x = l[0]; x <= h[0]; ++x) {
            const std::size_t cidx = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
            if (pass == 0) {
              ++cell_start_[cidx + 1];
            } else {
              cell_items_[cell_start_[cidx]++] = i;  // cell_start_ temporarily holds the fill cursor
            }
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_items_.resize(cell_start_[ncells]);
    } else {
      // The cursors ended at the next cell's start; shift back to restore the offsets.
      for (std::size_t c = ncells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
      cell_start_[0] = 0;
    }
  }
}

void MeshIndex::candidates(const Vec3& centre, double reach, std::vector<std::uint32_t>& out) const {
  if (boxes_.empty()) return;
  const auto coord = [this](double x, int a) { return cell_coord(x, origin_[a], cell_size_, dims_[a]); };
  std::array<int, 3> l{}, h{};
  for (int a = 0; a < 3; ++a) {
    // Queries wholly outside the grid find nothing (and NaN fails these tests too, so it returns here).
    if (!(centre[a] + reach >= origin_[a]) || !(centre[a] - reach <= origin_[a] + dims_[a] * cell_size_)) {
      return;
    }
    l[a] = coord(centre[a] - reach, a);
    h[a] = coord(centre[a] + reach, a);
  }
  const std::size_t first = out.size();
  for (int z = l[2]; z <= h[2]; ++z) {
    for (int y = l[1]; y <= h[1]; ++y) {
      for (int x = l[0]; x <= h[0]; ++x) {
        const std::size_t cidx = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
        for (std::uint32_t k = cell_start_[cidx]; k < cell_start_[cidx + 1]; ++k) {
          const std::uint32_t id = cell_items_[k];
          const auto& box = boxes_[id];
          bool inside = true;
          for (int a = 0; a < 3 && inside; ++a) {
            inside = box[0][a] - reach <= centre[a] && centre[a] <= box[1][a] + reach;
          }
          if (!inside) continue;
          // A triangle spanning several visited cells is reported only from the first of them (the lowest
          // corner of the overlap of its cell range with the query's), so no repeats need removing.
          const int cell[3] = {x, y, z};
          bool lowest = true;
          for (int a = 0; a < 3 && lowest; ++a) lowest = std::max(coord(box[0][a], a), l[a]) == cell[a];
          if (lowest) out.push_back(id);
        }
      }
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                               MeshFeature& feature, std::array<int, 2>& edge_or_vertex) {
  // Ericson, Real-Time Collision Detection, 5.1.5: test the Voronoi regions of A, B, AB, C, AC, BC, face.
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const double longest2 = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
  if (ab.cross(ac).squaredNorm() <= 1e-20 * longest2 * longest2) {
    // (Nearly) collinear corners: the region tests would divide by ~0, but the triangle is its edges.
    MeshFeature f[3];
    std::array<int, 2> ids[3];
    const Vec3 q[3] = {on_segment(p, a, b, 0, 1, f[0], ids[0]), on_segment(p, a, c, 0, 2, f[1], ids[1]),
                       on_segment(p, b, c, 1, 2, f[2], ids[2])};
    int best = 0;
    for (int k = 1; k < 3; ++k) {
      if ((p - q[k]).squaredNorm() < (p - q[best]).squaredNorm()) best = k;
    }
    feature = f[best];
    edge_or_vertex = ids[best];
    return q[best];
  }
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return on_edge(a, b, 0.0, 0, 1, feature, edge_or_vertex);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return on_edge(a, b, 1.0, 0, 1, feature, edge_or_vertex);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    return on_edge(a, b, d1 / (d1 - d3), 0, 1, feature, edge_or_vertex);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return on_edge(a, c, 1.0, 0, 2, feature, edge_or_vertex);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    return on_edge(a, c, d2 / (d2 - d6), 0, 2, feature, edge_or_vertex);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return on_edge(b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6)), 1, 2, feature, edge_or_vertex);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom, u = 1.0 - v - w;
  // Snap to the boundary (see kSnap); on_edge snaps further to a corner when two weights are tiny.
  if (u <= kSnap) return on_edge(b, c, w / (v + w), 1, 2, feature, edge_or_vertex);
  if (v <= kSnap) return on_edge(a, c, w / (u + w), 0, 2, feature, edge_or_vertex);
  if (w <= kSnap) return on_edge(a, b, v / (u + v), 0, 1, feature, edge_or_vertex);
  feature = MeshFeature::Face;
  edge_or_vertex = {-1, -1};
  return a + v * ab + w * ac;
}

void sphere_mesh_contacts(const TriangleMesh& mesh, const Vec3& centre, double radius,
                          const std::vector<std::uint32_t>& candidates, std::vector<MeshContact>& out) {
  const std::size_t start = out.size();
  const double r2 = radius * radius;
  for (const std::uint32_t id : candidates) {
    if (id >= mesh.triangles.size()) continue;
    const auto& t = mesh.triangles[id];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    MeshFeature feature;
    std::array<int, 2> corners;
    const Vec3 q = closest_point_on_triangle(centre, a, b, c, feature, corners);
    const Vec3 d = centre - q;
    const double dist2 = d.squaredNorm();
    if (!(dist2 < r2)) continue;
    MeshContact m;
    m.triangle = id;
    const int c0 = feature == MeshFeature::Face ? 0 : corners[0],
              c1 = feature == MeshFeature::Face ? 0 : corners[1];
    m.feature = static_cast<MeshFeature>(static_cast<std::uint8_t>(feature) | c0 << 2 | c1 << 4);
    m.point = q;
    m.distance = std::sqrt(dist2);
    if (m.distance > 1e-12 * radius) {
      m.normal = d / m.distance;
    } else {
      // Centre on the surface: the direction to it is undefined, the face's own normal is the best guess.
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      m.normal = len > 0.0 ? Vec3(n / len) : Vec3::UnitZ();
    }
    out.push_back(m);
  }
  const auto first = out.begin() + static_cast<std::ptrdiff_t>(start);
  const auto by_triangle = [](const MeshContact& x, const MeshContact& y) { return x.triangle < y.triangle; };
  if (!std::is_sorted(first, out.end(), by_triangle)) std::sort(first, out.end(), by_triangle);
  out.erase(std::unique(first, out.end(),
                        [](const MeshContact& x, const MeshContact& y) { return x.triangle == y.triangle; }),
            out.end());

  // De-duplication. Face contacts always stay. An edge or vertex contact goes when a triangle holding it
  // reports a face contact, or a strictly closer point (then it is no local minimum of the distance to the
  // mesh: e.g. the spurious edge contacts a fan of coplanar triangles yields near its centre vertex), or when
  // the same edge or vertex is already kept; a vertex also goes when a kept edge contact ends at it. The
  // globally closest contact can only go in favour of one that stays, so a touching sphere keeps a contact.
  MeshContact* cs = out.data() + start;
  const std::size_t n = out.size() - start;
  for (const MeshFeature pass : {MeshFeature::Edge, MeshFeature::Vertex}) {
    for (std::size_t j = 0; j < n; ++j) {
      if (kind(cs[j]) != pass) continue;
      const auto [va, vb] = ends(mesh, cs[j]);
      bool drop = false;
      for (std::size_t i = 0; i < n && !drop; ++i) {
        const auto& ti = mesh.triangles[cs[i].triangle];
        if (i == j || !holds(ti, va) || !holds(ti, vb)) continue;
        const MeshFeature ki = kind(cs[i]);
        if (ki == MeshFeature::Face || cs[i].distance < cs[j].distance) {
          drop = true;
        } else if (!dropped(cs[i]) && (ki == pass ? i < j : ki == MeshFeature::Edge)) {
          const auto [ia, ib] = ends(mesh, cs[i]);
          // Same edge (either direction) or same vertex kept before; for a vertex, a kept edge ending at it.
          drop = pass == MeshFeature::Edge ? (ia == va && ib == vb) || (ia == vb && ib == va)
                                           : ia == va || ib == va;
        }
      }
      if (drop) cs[j].feature = static_cast<MeshFeature>(bits(cs[j]) | kDropped);
    }
  }
  std::size_t kept = start;
  for (std::size_t j = 0; j < n; ++j) {
    if (dropped(cs[j])) continue;
    MeshContact m = cs[j];
    m.feature = kind(m);
    out[kept++] = m;
  }
  out.resize(kept);
}

MeshMassProperties mesh_mass_properties(const TriangleMesh& mesh, double mass) {
  // Each face and the origin span a tetrahedron of signed volume det[a b c] / 6; its integrals of x_i x_j
  // over the volume are det/120 (2 sum_k a_i a_j ... ) with the corner sums below (Tonon 2004).
  double volume = 0.0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T over the solid
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    const double det = a.dot(b.cross(c));
    volume += det / 6.0;
    first += det / 24.0 * (a + b + c);
    const Vec3 s = a + b + c;
    // integral over the tetrahedron (0, a, b, c) of x x^T = det/120 (a a^T + b b^T + c c^T + s s^T)
    second += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  MeshMassProperties out;
  out.volume = volume;
  if (volume == 0.0) return out;
  const double density = mass / volume;
  out.centre_of_mass = first / volume;
  // About the centre of mass: the second moment less the parallel-axis part, then I = tr(S) 1 - S.
  const Eigen::Matrix3d central = density * second - mass * out.centre_of_mass * out.centre_of_mass.transpose();
  out.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
  return out;
}

}  // namespace ballast::engine
