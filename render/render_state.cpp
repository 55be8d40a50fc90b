#include "render/render_state.hpp"

#include <variant>

namespace ballast::render {

std::vector<engine::WallSpec> moved_walls(std::vector<engine::WallSpec> walls,
                                          const std::vector<engine::Vec3>& displacements) {
  for (std::size_t w = 0; w < walls.size() && w < displacements.size(); ++w) {
    const engine::Vec3& d = displacements[w];
    if (auto* plane = std::get_if<engine::PlaneShape>(&walls[w].shape)) {
      plane->point += d;
    } else if (auto* tube = std::get_if<engine::CylinderShape>(&walls[w].shape)) {
      tube->base += d;
    } else {
      for (engine::Vec3& v : std::get<engine::MeshShape>(walls[w].shape).mesh.vertices) v += d;
    }
  }
  return walls;
}

}  // namespace ballast::render
