// Named views frame the whole heap, walls show, and the scale bar has a round length and a label in metres.
#include <catch2/catch.hpp>

#include "render/scale_bar.hpp"
#include "render_test_support.hpp"

namespace ballast::test {

namespace {

/// Whether any pixel on the picture's border differs from `background`.
bool touches_border(const render::Image& image, render::Rgb background) {
  for (int x = 0; x < image.width; ++x) {
    if (!(image.at(x, 0) == background) || !(image.at(x, image.height - 1) == background)) return true;
  }
  for (int y = 0; y < image.height; ++y) {
    if (!(image.at(0, y) == background) || !(image.at(image.width - 1, y) == background)) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("Every named view, perspective and orthographic, keeps the heap inside the picture", "[render]") {
  const render::ParticleState heap = cone_of_spheres(0.2, 0.14, 0.01);
  render::Renderer renderer;
  render::PictureRequest request;
  request.width = 240;
  request.height = 160;
  request.scale_bar = false;
  for (const render::NamedView view :
       {render::NamedView::Front, render::NamedView::Top, render::NamedView::Iso}) {
    for (const bool ortho : {false, true}) {
      request.view = view;
      request.orthographic = ortho;
      const render::Image image = render::render_picture(renderer, heap, request);
      INFO("view " << static_cast<int>(view) << (ortho ? " orthographic" : " perspective"));
      CHECK(!touches_border(image, request.palette.background));
      // Framed on the heap's box with a 5% margin: a cone fills less than its box (most in the iso view,
      // where the box's corners reach out beyond the cone), yet spans well over a third of the width in every
      // view.
      int left = image.width, right = -1;
      for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
          if (!(image.at(x, y) == request.palette.background))
            left = std::min(left, x), right = std::max(right, x);
      CHECK(right - left > 0.4 * image.width);
    }
  }
}

TEST_CASE("The floor is drawn under the heap and a tube around it", "[render]") {
  render::ParticleState state;
  add_sphere(state, Vec3(0, 0, 0.05), 0.05);
  engine::WallSpec floor;
  floor.shape = engine::PlaneShape{};
  state.walls.push_back(floor);
  render::Renderer renderer;
  render::PictureRequest request;
  request.width = 200;
  request.height = 200;
  request.view = render::NamedView::Iso;
  request.scale_bar = false;
  request.palette.floor = {10, 200, 10};
  const render::Image with_floor = render::render_picture(renderer, state, request);
  std::size_t green = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const render::Rgb c = with_floor.at(x, y);
      green += c.g > 2 * c.r + 20 && c.g > 2 * c.b + 20;
    }
  CHECK(green > 200 * 200 / 10);

  engine::WallSpec tube;
  tube.shape = engine::CylinderShape{Vec3::Zero(), Vec3::UnitZ(), 0.08, 0.1};
  state.walls = {tube};
  const render::Image without_tube = [&] {
    render::ParticleState bare = state;
    bare.walls.clear();
    return render::render_picture(renderer, bare, request);
  }();
  const render::Image with_tube = render::render_picture(renderer, state, request);
  // The see-through tube tints pixels around the sphere but leaves the corners as background.
  std::size_t tinted = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) tinted += !(with_tube.at(x, y) == without_tube.at(x, y));
  CHECK(tinted > 1000);
  CHECK(with_tube.at(0, 0) == request.palette.background);
}

TEST_CASE("The scale bar is a round length of at most a quarter of the width, labelled in metres",
          "[render]") {
  CHECK(render::scale_bar_length(1000.0, 1000) == Approx(0.2));  // 0.25 m at most: 0.2
  CHECK(render::scale_bar_length(1000.0, 400) == Approx(0.1));   // 0.1 m at most
  CHECK(render::scale_bar_length(10.0, 1000) == Approx(20.0));   // 25 m at most
  CHECK(render::scale_bar_length(5000.0, 1024) == Approx(0.05));
  CHECK(render::scale_bar_label(0.05) == "0.05 m");
  CHECK(render::scale_bar_label(2.0) == "2 m");
  render::Image image{200, 100, std::vector<std::uint8_t>(200 * 100 * 4, 255)};
  render::draw_scale_bar(image, 400.0, {0, 0, 0});  // 0.1 m: 40 pixels
  int dark = 0;
  for (int x = 0; x < 200; ++x) dark += image.at(x, 100 - 8 - 1) == render::Rgb{0, 0, 0};
  CHECK(dark == 40);
}

}  // namespace ballast::test
