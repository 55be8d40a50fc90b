// A cone heap of spheres: front and top pictures differ, and the front orthographic silhouette is as tall in
// pixels as the heap's apex height at the camera's scale.
#include <algorithm>
#include <catch2/catch.hpp>

#include "render_test_support.hpp"

namespace ballast::test {

TEST_CASE("A heap looks different from the front and from the top", "[render]") {
  const render::ParticleState heap = cone_of_spheres(0.2, 0.14, 0.01);
  REQUIRE(heap.particles.size() > 200);
  render::Renderer renderer;
  render::PictureRequest request;
  request.width = 320;
  request.height = 240;
  request.color = render::ColorField::Height;
  request.view = render::NamedView::Front;
  const render::Image front = render::render_picture(renderer, heap, request);
  request.view = render::NamedView::Top;
  const render::Image top = render::render_picture(renderer, heap, request);
  std::size_t differing = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) differing += !(front.at(x, y) == top.at(x, y));
  CHECK(differing > 320 * 240 / 10);
  // From the top the heap is a disc, from the front a triangle: the top view covers more of the picture.
  const render::Rgb white{255, 255, 255};
  CHECK(count_not(top, white) > count_not(front, white));
}

TEST_CASE("Front orthographic silhouette height matches the apex height within 3%", "[render]") {
  const render::ParticleState heap = cone_of_spheres(0.2, 0.14, 0.01);
  double apex = 0.0;
  for (std::size_t i = 0; i < heap.particles.size(); ++i) {
    apex = std::max(apex, heap.particles.position[i].z() + heap.particles.radius[i]);
  }
  render::PictureRequest request;
  request.width = 400;
  request.height = 300;
  request.orthographic = true;
  request.scale_bar = false;
  render::Renderer renderer;
  const render::Image image = render::render_picture(renderer, heap, request);
  int top = image.height, bottom = -1;
  const render::Rgb white{255, 255, 255};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!(image.at(x, y) == white)) top = std::min(top, y), bottom = std::max(bottom, y);
  REQUIRE(bottom >= top);
  const double ppm = render::pixels_per_metre_at_target(
      render::request_camera(request, render::expand_spheres(heap)), request.height);
  const double expected = apex * ppm;  // the heap stands on z = 0
  const double seen = bottom - top + 1;
  INFO("apex " << apex << " m, " << ppm << " px/m: expected " << expected << " px, silhouette " << seen
               << " px");
  CHECK(std::abs(seen - expected) < 0.03 * expected);
}

}  // namespace ballast::test
