/// Ballast clump templates: closed meshes filled with spheres, convex hulls and the built-in stones.
///
/// The fill (fill_with_spheres), in four steps, all deterministic:
///  1. Grid. Cubic voxels of edge h = (longest bounding-box side) / grid_cells, the grid centred on the box.
///  2. Inside. For each vertical column of voxel centres, the crossings of its upward ray with the triangles
///     are found in the x-y projection and summed with the sign of each triangle's projected orientation: a
///     voxel is inside where that winding number is non-zero. A ray through an edge or a vertex is decided
///     by a symbolic perturbation of the column's (x, y) by (d, d^2), d -> 0+, evaluated with each edge's
///     endpoints in a canonical order, so two triangles sharing an edge always agree and every ray crosses
///     the surface a consistent number of times (the faces of a cube, split along diagonals, are hit exactly
///     on edges by half the columns).
///  3. Depth. Each inside voxel's exact distance to the surface (point-triangle distances, the nearest
///     triangle found in a bounding-volume hierarchy). A sphere centred at the voxel with that radius touches
///     the surface and lies wholly inside the mesh, so no sphere pokes out (up to rounding).
///  4. Greedy cover. Every voxel at least min_radius_cells deep is a candidate sphere; the next sphere is
///     the candidate whose ball covers the most inside voxels not yet covered (ties to the lowest voxel
///     index), until `spheres` are placed or nothing new can be covered. That is the greedy algorithm for
///     maximum coverage (within 1 - 1/e of the best choice of the same number of candidate balls, Nemhauser
///     et al. 1978); it is run lazily, since a candidate's gain only shrinks as spheres are added, so a stale
///     gain is an upper bound and only the front of a priority queue needs re-counting.
/// Why coverage and not the simpler "deepest uncovered voxel": the deepest uncovered voxel sits just outside
/// the previous ball and its sphere mostly overlaps it; counting new voxels spreads the spheres into the
/// corners and ends of the stone. A greedy prefix is the fill with fewer spheres, so more spheres never cover
/// less. Coverage measured with the defaults (20 spheres, 40 cells): a cube 0.80 (volume error -20%), a
/// 1 x 0.75 x 0.5 box 0.78 (-23%), the built-in stones 0.76 to 0.85 (-25% to -15%; `ballast shapes`), a
/// torus 0.78; with 40 spheres the cube reaches 0.87. Sharp corners and edges stay uncovered by
/// construction, so the clump is always smaller than the stone: a fill never overshoots the volume.
/// Cost: the cube (64000 inside voxels) takes about 0.05 s, a 26400-triangle mesh about as long.
#include "engine/ballast_shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <queue>
#include <sstream>
#include <utility>

#include "engine/clump_template.hpp"
#include "engine/errors.hpp"

namespace ballast::engine {
namespace {

constexpr double kPi = std::numbers::pi;

/// The voxel grid: nx x ny x nz cubes of edge h from `origin`; voxel (i, j, k) has index i + nx (j + ny k).
struct Grid {
  Vec3 origin = Vec3::Zero();
  double h = 1.0;
  int nx = 1, ny = 1, nz = 1;
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny * nz; }
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * ny + j) * nx + i; }
  Vec3 centre(int i, int j, int k) const { return origin + h * Vec3(i + 0.5, j + 0.5, k + 0.5); }
};

/// Every undirected edge must be traversed as often in one direction as in the other: then the surface has
/// no boundary, the divergence theorem gives its volume, and every ray crosses it consistently.
void require_closed(const TriangleMesh& mesh, const std::string& name) {
  if (mesh.triangles.empty()) throw SceneError("shape " + name + ": the mesh has no triangles");
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> balance;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      if (a >= mesh.vertices.size() || b >= mesh.vertices.size()) {
        throw SceneError("shape " + name + ": a triangle refers to a missing vertex");
      }
      if (a < b) {
        ++balance[{a, b}];
      } else {
        --balance[{b, a}];
      }
    }
  }
  std::size_t open = 0;
  for (const auto& [edge, count] : balance) open += count != 0 ? 1 : 0;
  if (open > 0) {
    throw SceneError("shape " + name + ": the mesh is not closed (" + std::to_string(open) +
                     " edges are not shared by a pair of opposite triangles)");
  }
}

/// The sign (+1 or -1, never 0) of the edge function of the 2-D edge a -> b at p, and its value (the
/// z-component of (b - a) x (p - a)). Computed with the endpoints in lexicographic order and negated for the
/// other direction, so both triangles of a shared edge get bitwise opposite values; an exact zero is
/// decided by moving p by (d, d^2), d -> 0+, which adds (b - a).x d^2 - (b - a).y d.
int edge_sign(double ax, double ay, double bx, double by, double px, double py, double& value) {
  const bool canonical = ax < bx || (ax == bx && ay < by);
  const double ux = canonical ? ax : bx, uy = canonical ? ay : by;
  const double vx = canonical ? bx : ax, vy = canonical ? by : ay;
  const double dx = vx - ux, dy = vy - uy;
  double e = dx * (py - uy) - dy * (px - ux);
  int s = 0;
  if (e > 0.0) {
    s = 1;
  } else if (e < 0.0) {
    s = -1;
  } else {
    s = dy != 0.0 ? (dy > 0.0 ? -1 : 1) : (dx > 0.0 ? 1 : -1);
  }
  if (!canonical) {
    e = -e;
    s = -s;
  }
  value = e;
  return s;
}

/// Step 2: 1 for the voxels whose centre is inside the mesh. `orientation` is +1 for outward-facing
/// triangles and -1 for inward-facing ones.
std::vector<std::uint8_t> inside_voxels(const TriangleMesh& mesh, const Grid& g, int orientation) {
  // Per column, the heights of the crossings above it and their signs.
  std::vector<std::vector<std::pair<double, int>>> crossings(static_cast<std::size_t>(g.nx) * g.ny);
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area2 == 0.0) continue;  // seen edge-on: a perturbed ray never passes through it
    const int side = area2 > 0.0 ? 1 : -1;
    // Column centres x = origin + (i + 0.5) h within the triangle's x range, likewise for y.
    const auto range = [&](double lo, double hi, double origin, int n) {
      const int first = std::max(0, static_cast<int>(std::ceil((lo - origin) / g.h - 0.5)) - 1);
      const int last = std::min(n - 1, static_cast<int>(std::floor((hi - origin) / g.h - 0.5)) + 1);
      return std::pair<int, int>(first, last);
    };
    const auto [i0, i1] =
        range(std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}), g.origin.x(), g.nx);
    const auto [j0, j1] =
        range(std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()}), g.origin.y(), g.ny);
    for (int j = j0; j <= j1; ++j) {
      const double py = g.origin.y() + (j + 0.5) * g.h;
      for (int i = i0; i <= i1; ++i) {
        const double px = g.origin.x() + (i + 0.5) * g.h;
        double wa = 0.0, wb = 0.0, wc = 0.0;  // edge functions opposite a, b and c: barycentric weights
        if (edge_sign(b.x(), b.y(), c.x(), c.y(), px, py, wa) != side) continue;
        if (edge_sign(c.x(), c.y(), a.x(), a.y(), px, py, wb) != side) continue;
        if (edge_sign(a.x(), a.y(), b.x(), b.y(), px, py, wc) != side) continue;
        const double sum = wa + wb + wc;
        const double z =
            sum != 0.0 ? (wa * a.z() + wb * b.z() + wc * c.z()) / sum : (a.z() + b.z() + c.z()) / 3.0;
        crossings[static_cast<std::size_t>(j) * g.nx + i].emplace_back(z, side * orientation);
      }
    }
  }
  std::vector<std::uint8_t> inside(g.size(), 0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      auto& column = crossings[static_cast<std::size_t>(j) * g.nx + i];
      if (column.empty()) continue;
      std::sort(column.begin(), column.end(), [](const auto& p, const auto& q) { return p.first > q.first; });
      // Sweep down: the winding number of a point is the sum of the signs of the crossings above it.
      std::size_t next = 0;
      int winding = 0;
      for (int k = g.nz - 1; k >= 0; --k) {
        const double z = g.origin.z() + (k + 0.5) * g.h;
        while (next < column.size() && column[next].first > z) winding += column[next++].second;
        inside[g.index(i, j, k)] = winding != 0 ? 1 : 0;
      }
    }
  }
  return inside;
}

/// A bounding-volume hierarchy over the triangles for nearest-triangle queries: boxes split at the median
/// triangle centre along their longest side, down to kLeafTriangles triangles.
class TriangleTree {
 public:
  explicit TriangleTree(const TriangleMesh& mesh) : mesh_(mesh) {
    const std::size_t n = mesh.triangles.size();
    order_.resize(n);
    boxes_.resize(n);
    centres_.resize(n);
    for (std::uint32_t t = 0; t < n; ++t) {
      auto tri = mesh.triangles[t];
      std::sort(tri.begin(), tri.end());  // the same tree for either orientation
      const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      boxes_[t] = {a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c)};
      centres_[t] = (a + b + c) / 3.0;
      order_[t] = t;
    }
    nodes_.emplace_back();
    build(0, 0, static_cast<std::uint32_t>(n));
  }

  /// Distance from p to the nearest triangle; `hint` (the nearest triangle of a nearby point) is measured
  /// first, so that most boxes are cut off at once, and returns the nearest triangle.
  double nearest(const Vec3& p, std::uint32_t& hint) const {
    double best = distance(hint, p);
    std::array<std::uint32_t, 64> stack{};
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (box_distance2(node.lo, node.hi, p) >= best * best) continue;
      if (node.count > 0) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
          const std::uint32_t t = order_[k];
          if (box_distance2(boxes_[t][0], boxes_[t][1], p) >= best * best) continue;
          const double d = distance(t, p);
          if (d < best) {
            best = d;
            hint = t;
          }
        }
        continue;
      }
      // Nearer child last, so it is popped first.
      const Node &l = nodes_[node.first], &r = nodes_[node.first + 1];
      const bool left_nearer = box_distance2(l.lo, l.hi, p) <= box_distance2(r.lo, r.hi, p);
      stack[top++] = left_nearer ? node.first + 1 : node.first;
      stack[top++] = left_nearer ? node.first : node.first + 1;
    }
    return best;
  }

 private:
  static constexpr std::uint32_t kLeafTriangles = 4;

  /// A box; a leaf (count > 0) holds order_[first, first + count), an inner node its children at first
  /// and first + 1.
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0, count = 0;
  };

  static double box_distance2(const Vec3& lo, const Vec3& hi, const Vec3& p) {
    return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
  }

  /// Corners taken in index order, so a triangle gives bitwise the same distance whichever way it faces.
  double distance(std::uint32_t t, const Vec3& p) const {
    auto tri = mesh_.triangles[t];
    std::sort(tri.begin(), tri.end());
    MeshFeature feature{};
    std::array<int, 2> ids{};
    const Vec3 q = closest_point_on_triangle(p, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]],
                                             mesh_.vertices[tri[2]], feature, ids);
    return (q - p).norm();
  }

  /// Fills node `node` for order_[begin, end), appending its subtree. Median splits keep the depth below 33
  /// for up to 2^32 triangles, so the query's stack of 64 suffices.
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) {
    Vec3 lo = boxes_[order_[begin]][0], hi = boxes_[order_[begin]][1];
    Vec3 clo = centres_[order_[begin]], chi = clo;
    for (std::uint32_t k = begin; k < end; ++k) {
      lo = lo.cwiseMin(boxes_[order_[k]][0]);
      hi = hi.cwiseMax(boxes_[order_[k]][1]);
      clo = clo.cwiseMin(centres_[order_[k]]);
      chi = chi.cwiseMax(centres_[order_[k]]);
    }
    nodes_[node].lo = lo;
    nodes_[node].hi = hi;
    if (end - begin <= kLeafTriangles) {
      nodes_[node].first = begin;
      nodes_[node].count = end - begin;
      return;
    }
    Eigen::Index axis = 0;
    (chi - clo).maxCoeff(&axis);
    const std::uint32_t mid = begin + (end - begin) / 2;
    // Ties by triangle index, so the tree (and so the hints) do not depend on the library's nth_element.
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return centres_[a][axis] != centres_[b][axis] ? centres_[a][axis] < centres_[b][axis]
                                                                     : a < b;
                     });
    // The two children side by side, so one index finds both.
    const auto children = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[node].first = children;
    build(children, begin, mid);
    build(children + 1, mid, end);
  }

  const TriangleMesh& mesh_;
  std::vector<std::uint32_t> order_;
  std::vector<std::array<Vec3, 2>> boxes_;
  std::vector<Vec3> centres_;
  std::vector<Node> nodes_;
};

/// Step 3: the exact distance from each inside voxel's centre to the surface (0 for the others).
std::vector<double> surface_distances(const TriangleMesh& mesh, const Grid& g,
                                      const std::vector<std::uint8_t>& inside) {
  const TriangleTree tree(mesh);
  std::vector<double> depth(g.size(), 0.0);
  std::uint32_t hint = 0;  // neighbouring voxels mostly share their nearest triangle
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t v = g.index(i, j, k);
        if (inside[v]) depth[v] = tree.nearest(g.centre(i, j, k), hint);
      }
    }
  }
  return depth;
}

/// A candidate sphere in the lazy greedy queue: an upper bound of the voxels it would newly cover.
struct Candidate {
  std::int64_t gain;
  std::uint32_t voxel;
};

/// Queue order: most gain first, then the lowest voxel index.
struct CandidateOrder {
  bool operator()(const Candidate& a, const Candidate& b) const {
    return a.gain != b.gain ? a.gain < b.gain : a.voxel > b.voxel;
  }
};

/// Extents of the spheres along the three (unit) axes, descending.
Vec3 principal_extents(const std::vector<TemplateSphere>& spheres, const Eigen::Matrix3d& axes) {
  std::array<double, 3> extent{};
  for (int a = 0; a < 3; ++a) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const TemplateSphere& s : spheres) {
      const double x = s.centre.dot(axes.col(a));
      lo = std::min(lo, x - s.radius);
      hi = std::max(hi, x + s.radius);
    }
    extent[a] = hi - lo;
  }
  std::sort(extent.begin(), extent.end(), std::greater<>());
  return {extent[0], extent[1], extent[2]};
}

/// Fills the fields of `shape` that follow from its spheres and its mesh volume.
void measure(FilledShape& shape) {
  const MassProperties mass = union_mass_properties(shape.clump.spheres);
  shape.clump_volume = mass.volume;
  shape.volume_error_pct = 100.0 * (shape.clump_volume - shape.mesh_volume) / shape.mesh_volume;
  shape.principal_dimensions = principal_extents(shape.clump.spheres, mass.principal_axes);
  const Vec3& d = shape.principal_dimensions;
  shape.elongation = d[1] / d[0];
  shape.flatness = d[2] / d[1];
  shape.sieve_size = d[1];
}

/// A built-in stone: a name and the corners of its convex hull, x along L, y along I (extent exactly 1),
/// z along S.
struct BuiltinStone {
  const char* name;
  std::vector<Vec3> corners;
};

/// Crushed granite: flat fracture faces meeting at sharp edges, no two faces alike. The corners were placed
/// by hand around the target proportions L : I : S, y from -0.5 to 0.5, and every one is a hull corner
/// (tested). The two sides across I are broad fracture faces, not single corners: spheres touching them reach
/// out to y = +-0.5, so the clump's sieve size stays within a few percent of the mesh's 1 (a stone that met
/// the sieve only with sharp corners would come out some 10% small as a clump).
const std::vector<BuiltinStone>& builtin_stones() {
  static const std::vector<BuiltinStone> stones = {
      // Box 1.35 x 1 x 0.82 (Zingg equant, I/L 0.74, S/I 0.82); 20-sphere clump 1.22 x 0.99 x 0.76.
      {"ballast_blocky",
       {{0.40, 0.50, 0.20},
        {-0.35, 0.49, 0.28},
        {-0.20, 0.48, -0.30},
        {0.30, 0.50, -0.25},
        {0.45, -0.50, -0.15},
        {-0.40, -0.48, -0.25},
        {-0.10, -0.49, 0.30},
        {0.68, 0.08, 0.02},
        {0.60, -0.20, 0.30},
        {-0.67, -0.06, 0.12},
        {-0.60, 0.15, -0.25},
        {0.10, 0.05, 0.42},
        {-0.30, -0.20, 0.40},
        {0.06, 0.03, -0.40},
        {0.45, 0.10, -0.35}}},
      // Box 1.80 x 1 x 0.70 (Zingg prolate, I/L 0.56); 20-sphere clump 1.53 x 0.98 x 0.65.
      {"ballast_elongated",
       {{0.45, 0.50, 0.10},
        {-0.40, 0.49, 0.15},
        {-0.05, 0.48, -0.22},
        {0.35, -0.50, -0.12},
        {-0.50, -0.48, 0.05},
        {0.05, -0.49, 0.22},
        {0.92, 0.05, 0.04},
        {0.75, -0.15, 0.22},
        {-0.88, -0.04, 0.02},
        {-0.80, 0.12, -0.18},
        {0.20, 0.05, 0.35},
        {-0.30, -0.10, 0.33},
        {0.10, 0.10, -0.35},
        {-0.35, -0.05, -0.33},
        {0.50, -0.20, -0.28}}},
      // Box 1.55 x 1 x 0.50 (Zingg flat, S/I 0.50): a slab; 20-sphere clump 1.35 x 0.98 x 0.48.
      {"ballast_flaky",
       {{0.38, 0.50, 0.22},
        {-0.35, 0.49, 0.20},
        {-0.32, 0.48, -0.22},
        {0.30, 0.50, -0.20},
        {0.34, -0.50, -0.21},
        {-0.38, -0.48, -0.20},
        {-0.28, -0.49, 0.22},
        {0.36, -0.50, 0.19},
        {0.78, 0.05, 0.06},
        {0.72, -0.18, -0.10},
        {-0.77, -0.03, 0.05},
        {-0.72, 0.17, -0.09},
        {0.05, 0.05, 0.25},
        {-0.05, -0.10, -0.25}}},
      // Box 1.42 x 1 x 0.68, a flat base and a sharp ridge on top; 20-sphere clump 1.33 x 1.02 x 0.61
      // (about the 1 : 0.75 : 0.5 of the textbook stone).
      {"ballast_wedge",
       {{0.66, 0.46, -0.32},
        {0.62, -0.48, -0.33},
        {-0.67, 0.48, -0.31},
        {-0.60, -0.46, -0.34},
        {0.30, 0.50, 0.02},
        {-0.35, 0.49, -0.02},
        {0.25, -0.50, -0.03},
        {-0.30, -0.49, 0.03},
        {0.48, 0.08, 0.33},
        {-0.46, -0.06, 0.34},
        {0.72, -0.02, -0.05},
        {-0.70, 0.05, -0.08}}},
  };
  return stones;
}

constexpr const char* kSphereName = "sphere";

/// An icosahedron's faces split twice into four, projected onto the sphere of radius `radius`.
TriangleMesh icosphere(double radius) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> corners;
  for (const double s : {-1.0, 1.0}) {
    for (const double t : {-phi, phi}) {
      corners.emplace_back(0.0, s, t);
      corners.emplace_back(s, t, 0.0);
      corners.emplace_back(t, 0.0, s);
    }
  }
  TriangleMesh mesh = convex_hull(corners);
  for (int level = 0; level < 2; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, added] = midpoints.emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
      if (added) mesh.vertices.push_back(0.5 * (mesh.vertices[a] + mesh.vertices[b]));
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    for (const auto& t : mesh.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  for (Vec3& v : mesh.vertices) v *= radius / v.norm();
  return mesh;
}

std::string known_names() {
  std::string list;
  for (const std::string& name : builtin_shape_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

}  // namespace

double mesh_volume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return six_v / 6.0;
}

TriangleMesh convex_hull(const std::vector<Vec3>& points) {
  const std::size_t n = points.size();
  if (n < 4 || n > 100) {
    throw SceneError("convex hull: needs 4 to 100 points, got " + std::to_string(n));
  }
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw SceneError("convex hull: a point is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double scale = (hi - lo).norm();
  // Points this close to a plane count as on it: far below any real feature, far above rounding.
  const double eps = 1e-9 * scale;

  // A face is a supporting plane through three points with no point beyond it; it is identified by the set
  // of points lying on it, so the several triples of a face with four or more corners give one face.
  std::vector<std::pair<Vec3, std::vector<std::uint32_t>>> faces;  // outward normal, points on the face
  std::vector<std::vector<std::uint32_t>> seen;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Vec3 normal = (points[j] - points[i]).cross(points[k] - points[i]);
        const double length = normal.norm();
        if (length <= 1e-12 * scale * scale) continue;  // collinear
        normal /= length;
        int above = 0, below = 0;
        std::vector<std::uint32_t> on;
        for (std::size_t m = 0; m < n; ++m) {
          const double s = normal.dot(points[m] - points[i]);
          if (s > eps) {
            ++above;
          } else if (s < -eps) {
            ++below;
          } else {
            on.push_back(static_cast<std::uint32_t>(m));
          }
        }
        if (above > 0 && below > 0) continue;
        if (above == 0 && below == 0) throw SceneError("convex hull: all points lie in one plane");
        if (std::find(seen.begin(), seen.end(), on) != seen.end()) continue;
        seen.push_back(on);
        faces.emplace_back(above > 0 ? Vec3(-normal) : normal, std::move(on));
      }
    }
  }

  // Each face's corners in counter-clockwise order about its outward normal (Andrew's monotone chain in
  // the face's plane, dropping points on the polygon's edges), fanned into triangles.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (const auto& [normal, on] : faces) {
    const Vec3 u = (points[on[1]] - points[on[0]]).normalized();
    const Vec3 v = normal.cross(u);  // (u, v, normal) right-handed: counter-clockwise in (u, v) is outward
    std::vector<std::pair<std::pair<double, double>, std::uint32_t>> flat;
    for (const std::uint32_t m : on) {
      const Vec3 d = points[m] - points[on[0]];
      flat.push_back({{d.dot(u), d.dot(v)}, m});
    }
    std::sort(flat.begin(), flat.end());
    const auto turn = [&](const auto& o, const auto& a, const auto& b) {
      return (a.first.first - o.first.first) * (b.first.second - o.first.second) -
             (a.first.second - o.first.second) * (b.first.first - o.first.first);
    };
    std::vector<std::pair<std::pair<double, double>, std::uint32_t>> ring;
    for (int pass = 0; pass < 2; ++pass) {
      const std::size_t start = ring.size();
      for (std::size_t q = 0; q < flat.size(); ++q) {
        const auto& p = pass == 0 ? flat[q] : flat[flat.size() - 1 - q];
        while (ring.size() >= start + 2 && turn(ring[ring.size() - 2], ring.back(), p) <= eps * scale) {
          ring.pop_back();
        }
        ring.push_back(p);
      }
      ring.pop_back();  // the last point of each chain starts the other
    }
    for (std::size_t q = 1; q + 1 < ring.size(); ++q) {
      triangles.push_back({ring[0].second, ring[q].second, ring[q + 1].second});
    }
  }

  // Keep only the points that are corners, in their input order.
  std::vector<std::uint32_t> remap(n, std::numeric_limits<std::uint32_t>::max());
  for (const auto& t : triangles) {
    for (const std::uint32_t m : t) remap[m] = 0;
  }
  TriangleMesh mesh;
  for (std::size_t m = 0; m < n; ++m) {
    if (remap[m] == 0) {
      remap[m] = static_cast<std::uint32_t>(mesh.vertices.size());
      mesh.vertices.push_back(points[m]);
    }
  }
  for (auto& t : triangles) {
    for (std::uint32_t& m : t) m = remap[m];
  }
  mesh.triangles = std::move(triangles);
  return mesh;
}

FilledShape fill_with_spheres(const TriangleMesh& closed_mesh, const std::string& name,
                              const ShapeFillSettings& settings) {
  if (settings.spheres < 1) {
    throw SceneError("shape " + name + ": spheres " + std::to_string(settings.spheres) + " must be >= 1");
  }
  if (settings.grid_cells < 4 || settings.grid_cells > 256) {
    throw SceneError("shape " + name + ": grid_cells " + std::to_string(settings.grid_cells) +
                     " must be within 4..256");
  }
  if (!(settings.min_radius_cells > 0.0) || !std::isfinite(settings.min_radius_cells)) {
    throw SceneError("shape " + name + ": min_radius_cells must be > 0");
  }
  if (!(settings.min_radius_ratio >= 0.0 && settings.min_radius_ratio <= 1.0)) {
    throw SceneError("shape " + name + ": min_radius_ratio must be within 0..1");
  }
  require_closed(closed_mesh, name);
  for (const Vec3& v : closed_mesh.vertices) {
    if (!v.allFinite()) throw SceneError("shape " + name + ": a vertex is not finite");
  }
  const double volume = mesh_volume(closed_mesh);
  Vec3 lo = closed_mesh.vertices[closed_mesh.triangles[0][0]], hi = lo;
  for (const auto& t : closed_mesh.triangles) {
    for (const std::uint32_t m : t) {
      lo = lo.cwiseMin(closed_mesh.vertices[m]);
      hi = hi.cwiseMax(closed_mesh.vertices[m]);
    }
  }
  const Vec3 extent = hi - lo;
  if (!(std::abs(volume) > 1e-12 * extent.prod()) || !(extent.minCoeff() > 0.0)) {
    throw SceneError("shape " + name + ": the mesh encloses no volume");
  }

  // Step 1.
  Grid g;
  g.h = extent.maxCoeff() / settings.grid_cells;
  g.nx = std::max(1, static_cast<int>(std::ceil(extent.x() / g.h - 1e-9)));
  g.ny = std::max(1, static_cast<int>(std::ceil(extent.y() / g.h - 1e-9)));
  g.nz = std::max(1, static_cast<int>(std::ceil(extent.z() / g.h - 1e-9)));
  g.origin = 0.5 * (lo + hi) - 0.5 * g.h * Vec3(g.nx, g.ny, g.nz);

  // Steps 2 and 3.
  const std::vector<std::uint8_t> inside = inside_voxels(closed_mesh, g, volume > 0.0 ? 1 : -1);
  const std::vector<double> depth = surface_distances(closed_mesh, g, inside);
  const std::int64_t inside_count = std::count(inside.begin(), inside.end(), std::uint8_t{1});

  // Step 4. A ball of radius r about voxel (i, j, k) holds the voxels (i + dx, j + dy, k + dz) with
  // dx^2 + dy^2 + dz^2 <= (r / h)^2: per column (dx, dy) a run of heights, so with per-column counts of the
  // uncovered inside voxels below each height a ball's gain costs O(r^2), not O(r^3).
  const double deepest = *std::max_element(depth.begin(), depth.end());
  const double min_radius = std::max(settings.min_radius_cells * g.h, settings.min_radius_ratio * deepest);
  if (!(deepest >= min_radius)) {
    throw SceneError("shape " + name + ": no voxel lies " + std::to_string(settings.min_radius_cells) +
                     " voxel edges deep; raise grid_cells");
  }
  const std::size_t columns = static_cast<std::size_t>(g.nx) * g.ny;
  const std::size_t stride = static_cast<std::size_t>(g.nz) + 1;
  std::vector<std::uint8_t> uncovered(inside);  // inside and not yet covered
  std::vector<std::int32_t> below(columns * stride, 0);
  const auto recount = [&](std::size_t column) {
    std::int32_t* b = &below[column * stride];
    for (int k = 0; k < g.nz; ++k)
      b[k + 1] = b[k] + uncovered[column + columns * static_cast<std::size_t>(k)];
  };
  for (std::size_t column = 0; column < columns; ++column) recount(column);
  // The largest m >= 0 with m^2 <= q (q >= 0), exactly despite the rounding of sqrt.
  const auto half_height = [](double q) {
    int m = static_cast<int>(std::sqrt(q));
    while (static_cast<double>(m + 1) * (m + 1) <= q) ++m;
    while (m > 0 && static_cast<double>(m) * m > q) --m;
    return m;
  };
  // The uncovered inside voxels in the ball of voxel v (radius depth[v]); covers them if `mark`.
  const auto sweep = [&](std::uint32_t v, bool mark) {
    const int i = static_cast<int>(v % g.nx), j = static_cast<int>((v / g.nx) % g.ny);
    const int k = static_cast<int>(v / columns);
    const double q = (depth[v] / g.h) * (depth[v] / g.h);
    const int reach = half_height(q);
    std::int64_t fresh = 0;
    for (int dy = -reach; dy <= reach; ++dy) {
      const int y = j + dy;
      if (y < 0 || y >= g.ny) continue;
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = i + dx;
        const double rest = q - static_cast<double>(dx * dx + dy * dy);
        if (x < 0 || x >= g.nx || rest < 0.0) continue;
        const int m = half_height(rest);
        const int z0 = std::max(0, k - m), z1 = std::min(g.nz - 1, k + m);
        const std::size_t column = static_cast<std::size_t>(y) * g.nx + x;
        const std::int32_t* b = &below[column * stride];
        const std::int32_t run = b[z1 + 1] - b[z0];
        fresh += run;
        if (mark && run > 0) {
          for (int z = z0; z <= z1; ++z) uncovered[column + columns * static_cast<std::size_t>(z)] = 0;
          recount(column);
        }
      }
    }
    return fresh;
  };

  // A ball inside a neighbour's ball (depth[w] >= depth[v] + |v - w|) can never cover more than that one,
  // so only the voxels near the medial axis stay candidates (for the 40-cell cube 19427 of 64000).
  const auto contained = [&](int i, int j, int k, double r) {
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = i + dx, y = j + dy, z = k + dz;
          if ((dx | dy | dz) == 0 || x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz) continue;
          const double step = g.h * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          if (depth[g.index(x, y, z)] - step >= r) return true;
        }
      }
    }
    return false;
  };
  std::priority_queue<Candidate, std::vector<Candidate>, CandidateOrder> queue;
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const auto v = static_cast<std::uint32_t>(g.index(i, j, k));
        if (inside[v] && depth[v] >= min_radius && !contained(i, j, k, depth[v])) {
          queue.push({sweep(v, false), v});
        }
      }
    }
  }
  FilledShape shape;
  shape.clump.name = name;
  std::int64_t covered_count = 0;
  const CandidateOrder before;
  while (!queue.empty() && static_cast<int>(shape.clump.spheres.size()) < settings.spheres) {
    Candidate top = queue.top();
    queue.pop();
    top.gain = sweep(top.voxel, false);
    // Fresh gain at least every other (stale, hence upper) bound, ties to the lower index: the best one.
    if (!queue.empty() && before(top, queue.top())) {
      queue.push(top);
      continue;
    }
    if (top.gain == 0) break;  // nothing left that any candidate could cover
    covered_count += sweep(top.voxel, true);
    const int i = static_cast<int>(top.voxel % g.nx), j = static_cast<int>((top.voxel / g.nx) % g.ny);
    const int k = static_cast<int>(top.voxel / (static_cast<std::size_t>(g.nx) * g.ny));
    shape.clump.spheres.push_back({g.centre(i, j, k), depth[top.voxel]});
  }

  shape.mesh_volume = std::abs(volume);
  shape.coverage = static_cast<double>(covered_count) / static_cast<double>(inside_count);
  measure(shape);
  return shape;
}

std::vector<std::string> builtin_shape_names() {
  std::vector<std::string> names;
  for (const BuiltinStone& stone : builtin_stones()) names.emplace_back(stone.name);
  names.emplace_back(kSphereName);
  return names;
}

TriangleMesh builtin_shape_mesh(const std::string& name) {
  for (const BuiltinStone& stone : builtin_stones()) {
    if (name == stone.name) return convex_hull(stone.corners);
  }
  if (name == kSphereName) return icosphere(0.5);
  throw SceneError("unknown ballast shape '" + name + "' (known: " + known_names() + ")");
}

namespace {

// Built-in stones filled so far, by name and settings. A fill takes some 40 ms (seconds under the sanitizers)
// and every repose config naming a stone makes one: a loop data set of many conditions, each parsed on its
// own, made the same fill again for each (a fuzzed request of ten conditions took over 10 s to validate).
// The fill is deterministic, so a copy of the first is the same bits. Bounded: fuzzed settings differ without end.
class FillCache {
 public:
  std::optional<FilledShape> find(const std::string& key) {
    std::lock_guard lock(mutex_);
    const auto it = fills_.find(key);
    if (it == fills_.end()) return std::nullopt;
    return it->second;
  }
  void keep(const std::string& key, const FilledShape& shape) {
    std::lock_guard lock(mutex_);
    if (fills_.size() >= kMaxFills) fills_.clear();
    fills_.emplace(key, shape);
  }

 private:
  static constexpr std::size_t kMaxFills = 32;
  std::mutex mutex_;
  std::map<std::string, FilledShape> fills_;
};

std::string fill_key(const std::string& name, const ShapeFillSettings& s) {
  std::ostringstream key;
  key << std::setprecision(17) << name << '|' << s.spheres << '|' << s.grid_cells << '|' << s.min_radius_cells
      << '|' << s.min_radius_ratio;
  return key.str();
}

}  // namespace

FilledShape builtin_shape(const std::string& name, const ShapeFillSettings& settings) {
  if (name != kSphereName) {
    static FillCache cache;
    const std::string key = fill_key(name, settings);
    if (std::optional<FilledShape> kept = cache.find(key)) return *kept;
    FilledShape shape = fill_with_spheres(builtin_shape_mesh(name), name, settings);
    cache.keep(key, shape);
    return shape;
  }
  FilledShape shape;
  shape.clump = {kSphereName, {{Vec3::Zero(), 0.5}}};
  shape.mesh_volume = kPi / 6.0;  // the sphere itself, not its icosphere picture
  shape.coverage = 1.0;
  measure(shape);
  return shape;
}

}  // namespace ballast::engine
