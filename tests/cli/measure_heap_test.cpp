// End-to-end: `ballast measure-heap` on a synthetic cone of spheres written as a CSV and as a LIGGGHTS dump
// gives the numbers engine::measure_heap gives for the same spheres, and bad files are refused by line.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "engine/heap_measurement.hpp"

using namespace ballast::test;
namespace engine = ballast::engine;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSlopeDeg = 30.0, kBaseRadius = 0.3, kSphereRadius = 0.01;

/// A cone of equal spheres on a square lattice, each sphere's top under the surface z = (L - rho) tan(slope),
/// on a floor at z = 0, and three strays far off along +x (they must be left out of the heap).
engine::HeapInput cone_of_spheres() {
  engine::HeapInput in;
  const double slope = std::tan(kSlopeDeg * kPi / 180.0), step = 2.0 * kSphereRadius;
  const int n = static_cast<int>(kBaseRadius / step) + 1;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = 0; k * step < kBaseRadius * slope; ++k) {
        const engine::Vec3 c(i * step, j * step, kSphereRadius + k * step);
        const double rho = std::hypot(c.x(), c.y());
        if (c.z() + kSphereRadius <= (kBaseRadius - rho) * slope) in.centres.push_back(c);
      }
  for (int s = 0; s < 3; ++s) in.centres.emplace_back(1.0 + 0.1 * s, 0.0, kSphereRadius);
  for (std::size_t s = 0; s < in.centres.size(); ++s) {
    in.radii.push_back(kSphereRadius);
    in.body.push_back(static_cast<std::uint32_t>(s));
    in.body_sizes.push_back(2.0 * kSphereRadius);
  }
  return in;
}

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

void write_csv(const fs::path& path, const engine::HeapInput& in) {
  std::ofstream out(path);
  out << "id,x,y,z,r\n";
  for (std::size_t s = 0; s < in.centres.size(); ++s) {
    const engine::Vec3& c = in.centres[s];
    out << s + 1 << "," << number(c.x()) << "," << number(c.y()) << "," << number(c.z()) << ","
        << number(in.radii[s]) << "\n";
  }
}

/// A dump of two timesteps: a first one that must be ignored (everything shifted), then the heap.
void write_dump(const fs::path& path, const engine::HeapInput& in) {
  std::ofstream out(path);
  for (int frame = 0; frame < 2; ++frame) {
    out << "ITEM: TIMESTEP\n"
        << 1000 * (frame + 1) << "\nITEM: NUMBER OF ATOMS\n"
        << in.centres.size() << "\n";
    out << "ITEM: BOX BOUNDS ff ff ff\n-2 2\n-2 2\n-0.1 1\nITEM: ATOMS id type x y z vx vy vz radius \n";
    const double shift = frame == 0 ? 0.5 : 0.0;
    for (std::size_t s = 0; s < in.centres.size(); ++s) {
      const engine::Vec3& c = in.centres[s];
      out << s + 1 << " 1 " << number(c.x() + shift) << " " << number(c.y()) << " " << number(c.z())
          << " 0 0 0 " << number(in.radii[s]) << "\n";
    }
  }
}

void check_same_as_engine(const json& printed, const engine::HeapMeasurement& expected) {
  REQUIRE(printed.at("heap").get<bool>());
  CHECK(printed.at("angle_of_repose_deg").get<double>() ==
        Approx(expected.angle_of_repose_deg).epsilon(1e-12));
  CHECK(printed.at("slope_fit_angle_deg").get<double>() ==
        Approx(expected.slope_fit_angle_deg).epsilon(1e-12));
  CHECK(printed.at("apex_height").get<double>() == Approx(expected.apex_height).epsilon(1e-12));
  const auto radii = printed.at("base_radii").get<std::vector<double>>();
  REQUIRE(radii.size() == expected.base_radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i)
    CHECK(radii[i] == Approx(expected.base_radii[i]).epsilon(1e-12));
  CHECK(printed.at("heap_particles").get<std::size_t>() == expected.heap_bodies);
  CHECK(printed.at("stray_particles").get<std::size_t>() == expected.stray_bodies);
}

}  // namespace

TEST_CASE("measure-heap gives engine::measure_heap's numbers from a CSV and from a LIGGGHTS dump",
          "[measure-heap]") {
  TempDir temp("measure-heap");
  const engine::HeapInput cone = cone_of_spheres();
  const engine::HeapMeasurement expected = engine::measure_heap(cone);
  // The cone itself: its flanks at the slope (the lattice's steps make the apex rule read a little steep),
  // and the three strays left out.
  REQUIRE(expected.heap);
  CHECK(expected.stray_bodies == 3);
  CHECK(expected.angle_of_repose_deg == Approx(kSlopeDeg).margin(3.0));
  CHECK(expected.slope_fit_angle_deg == Approx(kSlopeDeg).margin(3.0));

  write_csv(temp.path / "cone.csv", cone);
  write_dump(temp.path / "cone.dump", cone);
  for (const char* file : {"cone.csv", "cone.dump"}) {
    DYNAMIC_SECTION(file) {
      const Outcome run = run_ballast(temp, {"measure-heap", (temp.path / file).string(), "--json"});
      INFO(run.err);
      REQUIRE(run.exit_code == 0);
      check_same_as_engine(json::parse(run.out), expected);
    }
  }
  SECTION("text output names the angle, H and the counts") {
    const Outcome run = run_ballast(temp, {"measure-heap", (temp.path / "cone.dump").string()});
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("angle of repose") != std::string::npos);
    CHECK(run.out.find("timestep 2000") != std::string::npos);
    CHECK(run.out.find("strays 3") != std::string::npos);
  }
  SECTION("the directions and the cylinder are options") {
    const Outcome run =
        run_ballast(temp, {"measure-heap", (temp.path / "cone.csv").string(), "--json", "--directions", "8",
                           "--cylinder-radius", "0.1", "--axis", "0,0", "--floor", "0"});
    REQUIRE(run.exit_code == 0);
    engine::HeapInput wider = cone;
    wider.cylinder_radius = 0.1;
    engine::HeapRule eight;
    eight.directions = 8;
    const json printed = json::parse(run.out);
    CHECK(printed.at("base_radii").size() == 8);
    check_same_as_engine(printed, engine::measure_heap(wider, eight));
  }
}

TEST_CASE("measure-heap refuses bad files naming the line and the reason", "[measure-heap]") {
  TempDir temp("measure-heap-bad");
  auto refused = [&](const std::string& name, const std::string& text, const std::string& reason) {
    const fs::path path = temp.path / name;
    {
      std::ofstream out(path);
      out << text;
    }
    const Outcome run = run_ballast(temp, {"measure-heap", path.string()});
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.find(reason) != std::string::npos);
  };
  refused("empty.csv", "", "empty");
  refused("no_radius.dump",
          "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
          "ITEM: ATOMS id type x y z\n1 1 0 0 0.01\n",
          "line 9: ITEM: ATOMS has no column 'radius'");
  refused("word.csv", "x,y,z,r\n0,0,0.01,0.01\n0,0,abc,0.01\n", "line 3: field 'z': 'abc' is not a number");
  refused("short.dump",
          "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS x y z radius\n0 0 0.01 0.01\n",
          "cut short");
  refused("zero_radius.csv", "x,y,z,r\n0,0,0.01,0\n", "line 2: field 'r': the radius must be > 0");

  const Outcome missing = run_ballast(temp, {"measure-heap", (temp.path / "none.csv").string()});
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("cannot be opened") != std::string::npos);
  const Outcome option = run_ballast(temp, {"measure-heap", "x.csv", "--directions", "0"});
  CHECK(option.exit_code == 2);
  const Outcome help = run_ballast(temp, {"measure-heap", "--help"});
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("usage: ballast measure-heap") != std::string::npos);
}
