// One sphere straight in front of the camera: the picture's size, background corners, the centre pixel in
// the sphere's colour, and the disc's radius against the pinhole camera's projection of a sphere.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "render_test_support.hpp"

namespace ballast::test {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The colour's fit to a * base + h * (1, 1, 1) (a lit, highlighted base colour) and its residual, per
/// channel, in 8-bit levels.
double lit_residual(render::Rgb seen, render::Rgb base, double& a) {
  // Least squares over the three channels for the two unknowns a and h.
  const double b[3] = {double(base.r), double(base.g), double(base.b)},
               s[3] = {double(seen.r), double(seen.g), double(seen.b)};
  double sb = 0, sbb = 0, ss = 0, ssb = 0;
  for (int k = 0; k < 3; ++k) sb += b[k], sbb += b[k] * b[k], ss += s[k], ssb += s[k] * b[k];
  a = (3 * ssb - sb * ss) / (3 * sbb - sb * sb);
  const double h = (ss - a * sb) / 3;
  double worst = 0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(s[k] - (a * b[k] + h)));
  return worst;
}

}  // namespace

TEST_CASE("One sphere in front of the camera: size, corners, centre colour and projected radius",
          "[render]") {
  const double r = 0.3, d = 1.0, fov_deg = 60.0;
  const int width = 640, height = 480;
  render::ParticleState state;
  add_sphere(state, Vec3::Zero(), r);
  render::Camera camera;
  camera.eye = Vec3(0.0, -d, 0.0);
  camera.target = Vec3::Zero();
  camera.vertical_fov_deg = fov_deg;
  camera.near_distance = 0.1;
  camera.far_distance = 10.0;
  const render::SphereSet spheres = render::expand_spheres(state);
  const render::Rgb base{200, 60, 30}, background{255, 255, 255};
  render::Renderer renderer;
  const render::Image image = renderer.draw(spheres, {base}, {}, camera, width, height);

  // Through the PNG file, as a user gets it.
  const std::filesystem::path png = std::filesystem::temp_directory_path() / "ballast-render-one-sphere.png";
  render::write_png(png.string(), image);
  const render::Image read = render::read_png(png.string());
  std::filesystem::remove(png);
  REQUIRE(read.width == width);
  REQUIRE(read.height == height);
  CHECK(read.rgba == image.rgba);

  for (const auto& [x, y] : {std::pair{0, 0}, {width - 1, 0}, {0, height - 1}, {width - 1, height - 1}}) {
    CHECK(read.at(x, y) == background);
  }
  const render::Rgb centre = read.at(width / 2, height / 2);
  double brightness = 0.0;
  CHECK(lit_residual(centre, base, brightness) < 3.0);
  CHECK(brightness > 0.5);
  CHECK(brightness < 1.5);

  // The silhouette of a sphere of radius r seen from distance d on the axis is the cone of half-angle
  // asin(r / d), so on the image plane at focal length f = (H / 2) / tan(fovy / 2) pixels (gluPerspective's
  // cot(fovy / 2) over half the viewport height) its radius is f tan(asin(r / d)) = f r / sqrt(d^2 - r^2).
  // Here 415.7 px x 0.3145 = 130.7 px; the naive f r / d would be 124.7 px, so the test tells them apart.
  const double f = 0.5 * height / std::tan(0.5 * fov_deg * kPi / 180.0);
  const double expected = f * r / std::sqrt(d * d - r * r);
  const double from_area = std::sqrt(count_not(read, background) / kPi);
  int left = width / 2, right = width / 2;
  while (left > 0 && !(read.at(left - 1, height / 2) == background)) --left;
  while (right < width - 1 && !(read.at(right + 1, height / 2) == background)) ++right;
  const double from_row = 0.5 * (right - left + 1);
  INFO("expected " << expected << " px, from area " << from_area << " px, from the centre row " << from_row
                   << " px");
  CHECK(std::abs(from_area - expected) < 2.0);
  CHECK(std::abs(from_row - expected) < 2.0);
}

TEST_CASE("A sphere nearer the camera hides one behind it", "[render]") {
  render::ParticleState state;
  add_sphere(state, Vec3(0.0, 0.0, 0.0), 0.2);   // far
  add_sphere(state, Vec3(0.1, -0.5, 0.0), 0.1);  // near, to the right
  render::Camera camera;
  camera.eye = Vec3(0.0, -2.0, 0.0);
  camera.near_distance = 0.1;
  const render::Rgb far{0, 0, 255}, near{255, 0, 0};
  render::Renderer renderer;
  const render::Image image = renderer.draw(render::expand_spheres(state), {far, near}, {}, camera, 400, 300);
  // The near sphere's centre projects right of the middle: f * 0.1 / 1.5 px with f = 150 / tan(15 deg).
  const int x = 200 + static_cast<int>(std::lround(150.0 / std::tan(15.0 * kPi / 180.0) * 0.1 / 1.5));
  const render::Rgb seen = image.at(x, 150);
  CHECK(seen.r > 100);
  CHECK(seen.b < 20);
  CHECK(image.at(200 - 20, 150).b > 100);  // the far sphere left of the near one
}

}  // namespace ballast::test
