#pragma once
// Pieces shared by the benchmarks: the box, the materials, and command-line flags.
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <vector>

#include "engine/scene.hpp"

namespace ballast::bench {

using namespace ballast::engine;

// A box floor or side as a triangulated square (divisions x divisions cells), facing `normal`.
inline TriangleMesh square_mesh(const Vec3& centre, const Vec3& u, const Vec3& v, int divisions) {
  TriangleMesh m;
  for (int a = 0; a <= divisions; ++a)
    for (int b = 0; b <= divisions; ++b)
      m.vertices.push_back(centre + u * (2.0 * a / divisions - 1.0) + v * (2.0 * b / divisions - 1.0));
  auto id = [&](int a, int b) { return static_cast<std::uint32_t>(a * (divisions + 1) + b); };
  for (int a = 0; a < divisions; ++a)
    for (int b = 0; b < divisions; ++b) {
      m.triangles.push_back({id(a, b), id(a + 1, b), id(a + 1, b + 1)});
      m.triangles.push_back({id(a, b), id(a + 1, b + 1), id(a, b + 1)});
    }
  return m;
}

// The bench box: a floor and four sides of half-width `half_width`, planes or 16 x 16-cell meshes.
inline void add_box(Scene& s, double half_width, double height, bool mesh_walls) {
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY(), ez = Vec3::UnitZ();
  struct Face {
    Vec3 point, normal, u, v;
  };
  const double h = 0.5 * height;
  const std::vector<Face> faces = {
      {Vec3(0, 0, 0), ez, ex * half_width, ey * half_width},
      {Vec3(-half_width, 0, h), ex, ey * half_width, ez * h},
      {Vec3(half_width, 0, h), -ex, ey * half_width, ez * h},
      {Vec3(0, -half_width, h), ey, ex * half_width, ez * h},
      {Vec3(0, half_width, h), -ey, ex * half_width, ez * h},
  };
  for (const Face& f : faces) {
    WallSpec w;
    w.material = 1;
    if (mesh_walls) {
      w.shape = MeshShape{square_mesh(f.point, f.u, f.v, 16), "bench"};
    } else {
      w.shape = PlaneShape{f.point, f.normal};
    }
    s.walls.push_back(w);
  }
}

// Paper materials at the reduced modulus of the repose test (5.45e8 Pa) and the paper's optimum contact
// parameters (e 0.72, mu_s 0.56, mu_r 0.27, CDT rolling friction).
inline Scene base_scene() {
  Scene s;
  s.seed = 2024;
  s.materials = {{"ballast", 2600.0, 5.45e8, 0.24}, {"steel", 7800.0, 5.45e8, 0.3}};
  s.interactions = {{0, 0, 0.72, 0.56, 0.27, RollingModel::ConstantTorque, {}, 0.3},
                    {0, 1, 0.72, 0.52, 0.27, RollingModel::ConstantTorque, {}, 0.3}};
  s.domain.min = Vec3(-2, -2, -0.5);
  s.domain.max = Vec3(2, 2, 4);
  s.time.duration = 1.0;
  return s;
}

/// One "--name value" flag: a positive whole number, or (when `text` is set) any text.
struct Flag {
  const char* name;
  long* number = nullptr;
  std::string* text = nullptr;
};

/// Reads "--name value" pairs into the flags' slots. Prints why and returns false for an unknown flag, a
/// missing value, or a number that is not a positive whole number.
inline bool parse_flags(int argc, char** argv, std::initializer_list<Flag> flags) {
  for (int a = 1; a < argc; a += 2) {
    const std::string name = argv[a];
    const Flag* flag = nullptr;
    for (const Flag& f : flags) {
      if (name == f.name) flag = &f;
    }
    if (!flag) {
      std::fprintf(stderr, "unknown option %s; options:", name.c_str());
      for (const Flag& f : flags) std::fprintf(stderr, " %s", f.name);
      std::fprintf(stderr, "\n");
      return false;
    }
    if (a + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", name.c_str());
      return false;
    }
    if (flag->text) {
      *flag->text = argv[a + 1];
      continue;
    }
    char* end = nullptr;
    const long value = std::strtol(argv[a + 1], &end, 10);
    if (value <= 0 || *end != '\0') {
      std::fprintf(stderr, "%s needs a positive whole number, not '%s'\n", name.c_str(), argv[a + 1]);
      return false;
    }
    *flag->number = value;
  }
  return true;
}

}  // namespace ballast::bench
