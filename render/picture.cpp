#include "render/picture.hpp"

#include <cstdio>
#include <stdexcept>

#include "render/scale_bar.hpp"

namespace ballast::render {

Camera request_camera(const PictureRequest& request, const SphereSet& spheres) {
  const Bounds bounds = sphere_bounds(spheres);
  const double aspect = static_cast<double>(request.width) / request.height;
  if (request.eye && request.target) {
    return look_at_camera(*request.eye, *request.target, bounds, aspect, request.orthographic);
  }
  return framed_camera(request.view, bounds, aspect, request.orthographic);
}

std::optional<std::pair<int, int>> parse_picture_size(const std::string& text) {
  int width = 0, height = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &width, &height, &tail) != 2) return std::nullopt;
  if (width < 1 || height < 1 || width > kMaxPictureSide || height > kMaxPictureSide) return std::nullopt;
  return std::pair{width, height};
}

Image render_picture(Renderer& renderer, const ParticleState& state, const PictureRequest& request) {
  SphereSet spheres = expand_spheres(state);
  if (spheres.count() == 0) throw std::invalid_argument("the state has no active particles to draw");
  if (request.width < 1 || request.height < 1) throw std::invalid_argument("picture size must be positive");
  const std::vector<engine::WallSpec> walls = request.cut ? walls_in_cut(state.walls, *request.cut) : state.walls;
  if (request.cut) {
    const Bounds all = sphere_bounds(spheres);
    spheres = spheres_in_cut(spheres, *request.cut);
    if (spheres.count() == 0) {
      const int a = request.cut->axis;
      throw EmptyCut("no particle's centre lies in the cut " + cut_text(*request.cut) + "; the particles span " +
                     std::to_string(all.min[a]) + " to " + std::to_string(all.max[a]) + " m along it");
    }
  }
  const Camera camera = request_camera(request, spheres);
  Image image = renderer.draw(spheres, sphere_colors(spheres, request.color),
                              wall_triangles(walls, sphere_bounds(spheres)), camera, request.width,
                              request.height, request.palette);
  if (request.scale_bar) {
    const Rgb bg = request.palette.background;
    const bool dark = bg.r + bg.g + bg.b < 384;
    draw_scale_bar(image, pixels_per_metre_at_target(camera, request.height),
                   dark ? Rgb{240, 240, 240} : Rgb{20, 20, 20});
  }
  return image;
}

}  // namespace ballast::render
