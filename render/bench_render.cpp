// ballast_bench_render: render times of generated heaps (clumps of the repose test's 10-sphere blocky stone,
// and lone spheres) at a given size, front view, through the same render_picture the `ballast render` command
// uses. Prints the mean of --repeat timed pictures after one untimed warm-up (which compiles llvmpipe's
// shaders).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "engine/ballast_shapes.hpp"
#include "render/picture.hpp"

namespace {

using ballast::engine::Vec3;
namespace render = ballast::render;

constexpr double kPi = 3.14159265358979323846;

/// `bodies` bodies scattered through a 35-degree cone (a heap) with a sieve size of 22-63 mm, seeded.
render::ParticleState cone_heap(int bodies, bool clumps) {
  render::ParticleState state;
  if (clumps) {
    ballast::engine::ShapeFillSettings settings;
    settings.spheres = 10;
    settings.min_radius_ratio = 0.7;
    state.templates.push_back(ballast::engine::builtin_shape("ballast_blocky", settings).clump);
  }
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // A cone of volume V = pi R^2 H / 3, H = R tan 35 deg, holding the bodies at 60% solids.
  const double size = 0.04, body_volume = std::pow(size, 3) * 0.5;
  const double radius = std::cbrt(3.0 * bodies * body_volume / 0.6 / (kPi * std::tan(35.0 * kPi / 180.0)));
  const double height = radius * std::tan(35.0 * kPi / 180.0);
  auto& p = state.particles;
  for (int b = 0; b < bodies; ++b) {
    Vec3 x;
    do {
      x = Vec3(radius * (2 * unit(random) - 1), radius * (2 * unit(random) - 1), height * unit(random));
    } while (std::hypot(x.x(), x.y()) > radius * (1.0 - x.z() / height));
    const double sieve = 0.0224 + (0.063 - 0.0224) * unit(random);
    p.id.push_back(static_cast<std::uint32_t>(b));
    p.clump_template.push_back(clumps ? 0 : ballast::engine::kLoneSphere);
    p.scale.push_back(clumps ? sieve : 1.0);
    p.radius.push_back(0.5 * sieve);
    p.position.push_back(x);
    p.orientation.push_back(
        Eigen::Quaterniond(Eigen::Vector4d(unit(random), unit(random), unit(random), 1.0).normalized()));
    p.principal_frame.push_back(Eigen::Quaterniond::Identity());
    p.velocity.push_back(Vec3(0.0, 0.0, -unit(random)));
    p.angular_velocity.push_back(Vec3::Zero());
    p.active.push_back(1);
  }
  ballast::engine::WallSpec floor;
  floor.shape = ballast::engine::PlaneShape{};
  state.walls.push_back(floor);
  return state;
}

double seconds_per_picture(render::Renderer& renderer, const render::ParticleState& state,
                           const render::PictureRequest& request, int repeat) {
  render::render_picture(renderer, state, request);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < repeat; ++i) render::render_picture(renderer, state, request);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / repeat;
}

}  // namespace

int main(int argc, char** argv) {
  int clumps = 20000, spheres = 10000, width = 1024, height = 768, repeat = 3;
  std::string png;  // --png FILE: also write the clump heap's picture, to look at
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(
          stderr,
          "usage: ballast_bench_render [--clumps N] [--spheres N] [--size WxH] [--repeat N] [--png FILE]\n");
      return 2;
    }
    const char* value = argv[++i];
    if (flag == "--clumps")
      clumps = std::atoi(value);
    else if (flag == "--spheres")
      spheres = std::atoi(value);
    else if (flag == "--png")
      png = value;
    else if (flag == "--repeat")
      repeat = std::max(1, std::atoi(value));
    else if (flag == "--size" && std::sscanf(value, "%dx%d", &width, &height) == 2) {
    } else {
      std::fprintf(stderr, "unknown or bad flag %s\n", flag.c_str());
      return 2;
    }
  }
  render::Renderer renderer;
  std::printf("OpenGL: %s\n", renderer.description().c_str());
  render::PictureRequest request;
  request.width = width;
  request.height = height;
  const render::ParticleState clump_heap = cone_heap(clumps, true);
  const auto expand_start = std::chrono::steady_clock::now();
  const auto n_spheres = render::expand_spheres(clump_heap).count();
  std::printf("expanding %d clumps into spheres (template mass properties included): %.3f s\n", clumps,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - expand_start).count());
  std::printf("%d clumps (%zu spheres), %dx%d, front: %.3f s per picture\n", clumps, n_spheres, width, height,
              seconds_per_picture(renderer, clump_heap, request, repeat));
  if (!png.empty()) render::write_png(png, render::render_picture(renderer, clump_heap, request));
  const render::ParticleState sphere_heap = cone_heap(spheres, false);
  std::printf("%d lone spheres, %dx%d, front: %.3f s per picture\n", spheres, width, height,
              seconds_per_picture(renderer, sphere_heap, request, repeat));
  return 0;
}
