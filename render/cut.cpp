#include "render/cut.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <variant>

namespace ballast::render {

std::optional<Cut> parse_cut(const std::string& text) {
  char axis = 0, tail = 0;
  double position = 0.0, thickness = 0.0;
  if (std::sscanf(text.c_str(), "%c:%lf:%lf%c", &axis, &position, &thickness, &tail) != 3) return std::nullopt;
  if (axis != 'x' && axis != 'y' && axis != 'z') return std::nullopt;
  if (!std::isfinite(position) || !std::isfinite(thickness) || !(thickness > 0.0)) return std::nullopt;
  return Cut{axis - 'x', position, thickness};
}

std::string cut_text(const Cut& cut) {
  std::ostringstream out;
  out << static_cast<char>('x' + cut.axis) << ':' << cut.position << ':' << cut.thickness;
  return out.str();
}

namespace {

bool in_slab(const engine::Vec3& point, const Cut& cut) {
  return std::abs(point[cut.axis] - cut.position) <= 0.5 * cut.thickness;
}

}  // namespace

SphereSet spheres_in_cut(const SphereSet& spheres, const Cut& cut) {
  SphereSet out;
  for (std::size_t i = 0; i < spheres.count(); ++i) {
    if (!in_slab(spheres.centre[i], cut)) continue;
    out.centre.push_back(spheres.centre[i]);
    out.radius.push_back(spheres.radius[i]);
    out.body_id.push_back(spheres.body_id[i]);
    if (i < spheres.velocity.size()) out.velocity.push_back(spheres.velocity[i]);
    if (i < spheres.size.size()) out.size.push_back(spheres.size[i]);
  }
  return out;
}

std::vector<engine::WallSpec> walls_in_cut(const std::vector<engine::WallSpec>& walls, const Cut& cut) {
  std::vector<engine::WallSpec> out;
  for (const engine::WallSpec& wall : walls) {
    bool keep = true;
    if (const auto* plane = std::get_if<engine::PlaneShape>(&wall.shape)) {
      keep = std::abs(plane->normal.normalized()[cut.axis]) < 0.7;
    } else if (const auto* mesh = std::get_if<engine::MeshShape>(&wall.shape)) {
      // A mesh's vertices on both sides of the slab also cut it: a long sleeper seen end on.
      bool below = false, above = false, inside = false;
      for (const engine::Vec3& v : mesh->mesh.vertices) {
        const double s = v[cut.axis] - cut.position;
        inside = inside || std::abs(s) <= 0.5 * cut.thickness;
        below = below || s < 0.0;
        above = above || s > 0.0;
      }
      keep = inside || (below && above);
    }
    if (keep) out.push_back(wall);
  }
  return out;
}

}  // namespace ballast::render
