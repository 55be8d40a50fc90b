// Triangle-mesh walls: STL reading, the candidate grid, closest points and sphere-mesh contacts.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/triangle_mesh.hpp"

using namespace ballast::engine;
using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

/// A scratch folder, removed with its files when the test ends.
struct TempDir {
  fs::path dir;
  TempDir() : dir(fs::temp_directory_path() / ("ballast_mesh_test_" + std::to_string(::getpid()))) {
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
};

/// Corner (i, j, k) of the unit cube has index i + 2j + 4k. Each of the 6 faces is split into 2 triangles.
std::vector<std::array<std::uint32_t, 3>> cube_triangles() {
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      auto corner = [&](int i, int j) {
        return static_cast<std::uint32_t>((side << axis) | (i << u) | (j << v));
      };
      tris.push_back({corner(0, 0), corner(1, 0), corner(1, 1)});
      tris.push_back({corner(0, 0), corner(1, 1), corner(0, 1)});
    }
  }
  return tris;
}

Vec3 cube_corner(std::uint32_t id) { return Vec3(id & 1, (id >> 1) & 1, (id >> 2) & 1); }

TriangleMesh cube_mesh() {
  TriangleMesh m;
  for (std::uint32_t id = 0; id < 8; ++id) m.vertices.push_back(cube_corner(id));
  m.triangles = cube_triangles();
  return m;
}

void put_u32(std::string& s, std::uint32_t x) {
  for (int b = 0; b < 4; ++b) s.push_back(static_cast<char>((x >> (8 * b)) & 0xFF));
}

/// Binary STL of the unit cube; the header starts with "solid", as many exporters write it.
std::string binary_cube() {
  std::string s = "solid cube written as binary";
  s.resize(80, ' ');
  const auto tris = cube_triangles();
  put_u32(s, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int a = 0; a < 3; ++a) put_u32(s, std::bit_cast<std::uint32_t>(0.0f));  // normal left zero
    for (const auto id : t) {
      for (int a = 0; a < 3; ++a) {
        put_u32(s, std::bit_cast<std::uint32_t>(static_cast<float>(cube_corner(id)[a])));
      }
    }
    s.append(2, '\0');
  }
  return s;
}

/// ASCII STL of the unit cube; `jitter` is added to the x of each triangle's first corner.
std::string ascii_cube(double jitter) {
  std::string s = "solid my cube\n";
  for (const auto& t : cube_triangles()) {
    s += "  facet normal 0 0 0\n    outer loop\n";  // wrong normal on purpose: it must be ignored
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = cube_corner(t[k]) + Vec3(k == 0 ? jitter : 0.0, 0.0, 0.0);
      char line[128];
      std::snprintf(line, sizeof line, "      vertex %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
      s += line;
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid my cube\n";
}

void write(const std::string& path, const std::string& data) {
  std::ofstream(path, std::ios::binary) << data;
}

/// Checks a mesh is the cube of edge `side` at the origin: 8 corners, 12 triangles, area 6 side^2.
void check_cube(const TriangleMesh& m, double side) {
  REQUIRE(m.vertices.size() == 8);  // 8 cube corners, each shared by 4..6 facets
  REQUIRE(m.triangles.size() == 12);
  for (const auto& v : m.vertices) {
    for (int a = 0; a < 3; ++a) {
      const bool on_corner = std::abs(v[a]) < 1e-9 * side || std::abs(v[a] - side) < 1e-9 * side;
      CHECK(on_corner);
    }
  }
  double area = 0.0;
  for (const auto& t : m.triangles) {
    area += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  }
  CHECK(area == Approx(6.0 * side * side));
}

std::vector<MeshContact> contacts_all(const TriangleMesh& m, const Vec3& centre, double radius) {
  std::vector<std::uint32_t> cand(m.triangles.size());
  for (std::uint32_t i = 0; i < cand.size(); ++i) cand[i] = i;
  std::vector<MeshContact> out;
  sphere_mesh_contacts(m, centre, radius, cand, out);
  return out;
}

}  // namespace

TEST_CASE("read_stl reads a binary and an ASCII cube, welded and scaled", "[mesh]") {
  TempDir tmp;
  SECTION("binary, header starting with 'solid', scale 2") {
    const std::string p = tmp.file("cube_bin.stl");
    write(p, binary_cube());
    check_cube(read_stl(p, 2.0), 2.0);  // 36 corners weld to the 8 of a cube of edge 2 m
  }
  SECTION("ASCII in millimetres, scale 0.001") {
    const std::string p = tmp.file("cube_ascii.stl");
    write(p, ascii_cube(0.0));
    check_cube(read_stl(p, 0.001), 0.001);
  }
  SECTION("ASCII with corners 1e-12 apart still welds") {
    // 1e-12 is far below the weld tolerance 1e-9 x diagonal (sqrt 3) = 1.7e-9.
    const std::string p = tmp.file("cube_jitter.stl");
    write(p, ascii_cube(1e-12));
    check_cube(read_stl(p), 1.0);
  }
}

TEST_CASE("read_stl welds corners closer than the tolerance, whatever grid cell they fall in", "[mesh]") {
  // 3000 random base points in [0,1]^3 (pairwise far more than 1e-9 apart), 20000 facets of 3 distinct random
  // base points, each corner moved by up to 4e-10 per axis (under 7e-10 in all, so two copies of a point are
  // under 1.4e-9 apart, within the tolerance 1e-9 x diagonal >= 1.7e-9). Expected: one vertex per base point
  // used. With so many copies, some fall on either side of a welding-grid cell face.
  TempDir tmp;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> base(3000);
  for (auto& b : base) b = Vec3(unit(rng), unit(rng), unit(rng));
  std::uniform_int_distribution<std::size_t> pick(0, base.size() - 1);
  std::set<std::size_t> used;
  std::string s = "solid jitter\n";
  for (int f = 0; f < 20000; ++f) {
    s += "facet normal 0 0 1\nouter loop\n";
    std::size_t ids[3] = {pick(rng), pick(rng), pick(rng)};
    while (ids[1] == ids[0]) ids[1] = pick(rng);
    while (ids[2] == ids[0] || ids[2] == ids[1]) ids[2] = pick(rng);
    for (const std::size_t id : ids) {
      used.insert(id);
      const Vec3 p = base[id] + 4e-10 * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1);
      char line[128];
      std::snprintf(line, sizeof line, "vertex %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
      s += line;
    }
    s += "endloop\nendfacet\n";
  }
  s += "endsolid jitter\n";
  const std::string p = tmp.file("jitter.stl");
  write(p, s);
  const TriangleMesh m = read_stl(p);
  CHECK(m.vertices.size() == used.size());
  CHECK(m.triangles.size() == 20000);  // random triples of distinct far-apart points: none degenerate
}

TEST_CASE("read_stl reports unreadable files with their path", "[mesh]") {
  TempDir tmp;
  SECTION("missing file") {
    const std::string p = tmp.file("does_not_exist.stl");
    REQUIRE_THROWS_AS(read_stl(p), SceneError);
    REQUIRE_THROWS_WITH(read_stl(p), Contains(p) && Contains("cannot open"));
  }
  SECTION("truncated binary (its header starts with 'solid', so ASCII is tried first)") {
    const std::string p = tmp.file("truncated.stl");
    const std::string full = binary_cube();
    write(p, full.substr(0, full.size() - 10));
    REQUIRE_THROWS_AS(read_stl(p), SceneError);
    REQUIRE_THROWS_WITH(read_stl(p), Contains(p) && Contains("truncated"));
  }
  SECTION("binary shorter than its header") {
    const std::string p = tmp.file("short.stl");
    write(p, std::string(40, '\0'));
    REQUIRE_THROWS_WITH(read_stl(p), Contains(p) && Contains("truncated"));
  }
  SECTION("malformed ASCII names the line") {
    const std::string p = tmp.file("bad.stl");
    write(p, "solid bad\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zero\n");
    REQUIRE_THROWS_WITH(read_stl(p), Contains(p) && Contains("line 5"));
  }
  SECTION("no facets") {
    const std::string p = tmp.file("empty.stl");
    write(p, "solid empty\nendsolid empty\n");
    REQUIRE_THROWS_WITH(read_stl(p), Contains(p) && Contains("no facets"));
  }
  SECTION("only degenerate facets") {
    const std::string p = tmp.file("flat.stl");
    write(p,
          "solid line\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\n"
          "endfacet\nendsolid line\n");  // three collinear corners: zero area
    REQUIRE_THROWS_WITH(read_stl(p), Contains(p) && Contains("degenerate"));
  }
}

TEST_CASE("closest_point_on_triangle finds each Voronoi region", "[mesh]") {
  // Right triangle a=(0,0,0), b=(1,0,0), c=(0,1,0) in z=0; expected points follow from orthogonal projection.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  struct Case {
    Vec3 p, expected;
    MeshFeature feature;
    std::array<int, 2> ids;
  };
  const Case cases[] = {
      {{0.25, 0.25, 2.0}, {0.25, 0.25, 0}, MeshFeature::Face, {-1, -1}},  // straight above the interior
      {{-1, -1, 1}, {0, 0, 0}, MeshFeature::Vertex, {0, 0}},              // behind corner a
      {{2, -0.5, 0}, {1, 0, 0}, MeshFeature::Vertex, {1, 1}},             // beyond corner b
      {{-0.5, 2, 0.3}, {0, 1, 0}, MeshFeature::Vertex, {2, 2}},           // beyond corner c
      {{0.5, -1, 0.3}, {0.5, 0, 0}, MeshFeature::Edge, {0, 1}},           // below edge ab (y < 0)
      {{-1, 0.5, -0.2}, {0, 0.5, 0}, MeshFeature::Edge, {0, 2}},          // left of edge ac (x < 0)
      {{1, 1, 0.5}, {0.5, 0.5, 0}, MeshFeature::Edge, {1, 2}},            // beyond hypotenuse x + y = 1
  };
  for (const auto& k : cases) {
    MeshFeature f;
    std::array<int, 2> ids;
    const Vec3 q = closest_point_on_triangle(k.p, a, b, c, f, ids);
    INFO("p = " << k.p.transpose());
    CHECK((q - k.expected).norm() < 1e-12);
    CHECK(f == k.feature);
    if (f != MeshFeature::Face) CHECK(ids == k.ids);
  }
}

TEST_CASE("sphere on a flat square above the shared diagonal counts one contact", "[mesh]") {
  // Square [0,1]^2 at z = 0 split along the diagonal (0,0)-(1,1); the centre projects onto that diagonal,
  // which both triangles report as an edge contact: one physical contact at (0.5, 0.5, 0), 0.09 below.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto cs = contacts_all(m, {0.5, 0.5, 0.09}, 0.1);
  REQUIRE(cs.size() == 1);
  CHECK(cs[0].feature == MeshFeature::Edge);
  CHECK(cs[0].distance == Approx(0.09));
  CHECK((cs[0].point - Vec3(0.5, 0.5, 0)).norm() < 1e-12);
  CHECK((cs[0].normal - Vec3::UnitZ()).norm() < 1e-12);
}

TEST_CASE("sphere on a fan of 6 coplanar triangles counts one contact", "[mesh]") {
  // Hexagon of radius 1 at z = 0: centre vertex 0 and ring vertices 1..6 at 60-degree steps.
  TriangleMesh m;
  m.vertices.push_back(Vec3::Zero());
  for (int k = 0; k < 6; ++k) m.vertices.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0.0);
  for (std::uint32_t k = 0; k < 6; ++k) m.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
  SECTION("straight above the shared vertex: all 6 triangles report vertex 0, kept once") {
    const auto cs = contacts_all(m, {0, 0, 0.09}, 0.1);
    REQUIRE(cs.size() == 1);
    CHECK(cs[0].feature == MeshFeature::Vertex);
    CHECK(cs[0].point.norm() < 1e-12);
    CHECK(cs[0].distance == Approx(0.09));
  }
  SECTION("slightly off the vertex: one face contact, no spurious edge contact") {
    // The foot (0.01, 0.003) lies in triangle 0 (0..60 degrees). Triangle 4 (240..300 degrees) reports its
    // ray at 300 degrees, 0.0102 from the foot, so 0.0906 < 0.1 from the centre; that edge belongs to no
    // face-contact triangle, but triangle 5 holds it and is closer, so it is no separate contact.
    const auto cs = contacts_all(m, {0.01, 0.003, 0.09}, 0.1);
    REQUIRE(cs.size() == 1);
    CHECK(cs[0].triangle == 0);
    CHECK(cs[0].feature == MeshFeature::Face);
    CHECK(cs[0].distance == Approx(0.09));
  }
}

TEST_CASE("sphere in a 90-degree concave valley touches both faces", "[mesh]") {
  // Floor z = 0 and wall x = 0 (both unit squares, two triangles each) meeting along the y axis. Centre
  // (0.3, 0.5, 0.4), radius 0.5: 0.4 from the floor and 0.3 from the wall, two genuine contacts.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  const auto cs = contacts_all(m, {0.3, 0.5, 0.4}, 0.5);
  REQUIRE(cs.size() == 2);
  CHECK(cs[0].triangle == 1);  // floor half y >= x holds the foot (0.3, 0.5)
  CHECK(cs[0].feature == MeshFeature::Face);
  CHECK(cs[0].distance == Approx(0.4));
  CHECK((cs[0].normal - Vec3::UnitZ()).norm() < 1e-12);
  CHECK(cs[1].triangle == 2);  // wall half z <= y holds the foot (y, z) = (0.5, 0.4)
  CHECK(cs[1].feature == MeshFeature::Face);
  CHECK(cs[1].distance == Approx(0.3));
  CHECK((cs[1].normal - Vec3::UnitX()).norm() < 1e-12);
}

TEST_CASE("sphere near a convex cube edge gives one edge contact", "[mesh]") {
  // Unit cube; centre 0.1 from the edge y = z = 1 along its outward bisector, radius 0.12: only the edge is
  // within reach (the faces' other points are farther), seen from a top and a side triangle: one contact.
  const TriangleMesh m = cube_mesh();
  const double s = 0.1 / std::sqrt(2.0);
  const auto cs = contacts_all(m, {0.5, 1 + s, 1 + s}, 0.12);
  REQUIRE(cs.size() == 1);
  CHECK(cs[0].feature == MeshFeature::Edge);
  CHECK(cs[0].distance == Approx(0.1));
  CHECK((cs[0].point - Vec3(0.5, 1, 1)).norm() < 1e-12);
  CHECK((cs[0].normal - Vec3(0, 1, 1).normalized()).norm() < 1e-12);
}

TEST_CASE("sphere touching a finely tessellated convex box always counts one contact", "[mesh]") {
  // Unit cube, each face a 4 x 4 grid with alternating diagonals (fans of 4 and 8 coplanar triangles). A
  // convex body has one closest point to an outside centre, so every touching sphere has exactly one
  // contact, at the exact box distance |max(0, -p, p - 1)|. Random centres, fixed seed.
  constexpr int kN = 4;
  TriangleMesh m;
  std::map<std::array<int, 3>, std::uint32_t> ids;  // grid point (in quarters) -> vertex id
  auto vertex = [&](std::array<int, 3> g) {
    const auto [it, fresh] = ids.try_emplace(g, static_cast<std::uint32_t>(m.vertices.size()));
    if (fresh) m.vertices.push_back(Vec3(g[0], g[1], g[2]) / kN);
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < kN; ++i) {
        for (int j = 0; j < kN; ++j) {
          auto g = [&](int di, int dj) {
            std::array<int, 3> p{};
            p[axis] = side * kN;
            p[(axis + 1) % 3] = i + di;
            p[(axis + 2) % 3] = j + dj;
            return vertex(p);
          };
          if ((i + j) % 2 == 0) {
            m.triangles.push_back({g(0, 0), g(1, 0), g(1, 1)});
            m.triangles.push_back({g(0, 0), g(1, 1), g(0, 1)});
          } else {
            m.triangles.push_back({g(0, 0), g(1, 0), g(0, 1)});
            m.triangles.push_back({g(1, 0), g(1, 1), g(0, 1)});
          }
        }
      }
    }
  }
  REQUIRE(m.vertices.size() == 6 * kN * kN + 2);  // Euler: V - E + F = 2 with F = 12 kN^2, E = 18 kN^2
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int tested = 0;
  while (tested < 3000) {
    const Vec3 c = Vec3(unit(rng), unit(rng), unit(rng)) * 1.4 - Vec3::Constant(0.2);
    const double dist = (-c).cwiseMax(c - Vec3::Ones()).cwiseMax(Vec3::Zero()).norm();
    if (dist < 1e-3) continue;  // inside or on the surface
    const auto cs = contacts_all(m, c, dist + 0.05 * unit(rng) + 1e-6);
    INFO("centre " << c.transpose());
    REQUIRE(cs.size() == 1);
    CHECK(std::abs(cs[0].distance - dist) < 1e-12);
    ++tested;
  }
}

TEST_CASE("MeshIndex candidates agree with brute force", "[mesh]") {
  // 300 random triangles in [0,1]^3, queries in [-0.3,1.3]^3 (some outside the grid), fixed seed.
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TriangleMesh m;
  for (std::uint32_t t = 0; t < 300; ++t) {
    const Vec3 c(unit(rng), unit(rng), unit(rng));
    for (int k = 0; k < 3; ++k) {
      m.vertices.push_back(c + 0.2 * Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5));
    }
    m.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  // Fine, typical and single-cell grids, and one so fine that the cell cap must coarsen it.
  for (const double cell : {0.02, 0.1, 10.0, 1e-9}) {
    const MeshIndex index(m, cell);
    std::vector<std::uint32_t> got;
    for (int q = 0; q < 2000; ++q) {
      const Vec3 centre = Vec3(unit(rng), unit(rng), unit(rng)) * 1.6 - Vec3::Constant(0.3);
      const double reach = 0.25 * unit(rng);
      std::vector<std::uint32_t> expected{7777777};  // candidates() appends: the old entry must stay
      for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
        Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
        for (const auto v : m.triangles[t]) {
          lo = lo.cwiseMin(m.vertices[v]);
          hi = hi.cwiseMax(m.vertices[v]);
        }
        if (((lo.array() - reach) <= centre.array()).all() &&
            (centre.array() <= (hi.array() + reach)).all()) {
          expected.push_back(t);
        }
      }
      got.assign(1, 7777777);
      index.candidates(centre, reach, got);
      INFO("cell " << cell << " query " << q);
      REQUIRE(got == expected);
    }
  }
  std::vector<std::uint32_t> none;
  MeshIndex().candidates(Vec3::Zero(), 1.0, none);  // an empty index finds nothing
  CHECK(none.empty());
}
