// The heap measurement rule on constructed heaps whose angle is known by construction.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/heap_measurement.hpp"

using namespace ballast::engine;

namespace {

constexpr double kPi = 3.14159265358979323846;

void add_sphere(HeapInput& in, const Vec3& centre, double radius) {
  in.centres.push_back(centre);
  in.radii.push_back(radius);
  in.body.push_back(static_cast<std::uint32_t>(in.body_sizes.size()));
  in.body_sizes.push_back(2.0 * radius);
}

// Spheres of radius r with centres on the surface of a right cone z = (L - rho) tan(angle) standing on
// the floor, apex over (cx, cy): rings every 2r in rho, spheres every 2r around each ring. Its sphere tops
// form a parallel cone surface, so the free-surface slope is exactly the cone's.
HeapInput cone(double angle_deg, double base_radius, double r, double cx = 0.0, double cy = 0.0) {
  HeapInput in;
  in.cylinder_radius = 0.1;
  const double t = std::tan(angle_deg * kPi / 180.0);
  for (double rho = 0.0; rho <= base_radius + 1e-12; rho += 2.0 * r) {
    const int around = rho == 0.0 ? 1 : static_cast<int>(std::ceil(2.0 * kPi * rho / (2.0 * r)));
    for (int k = 0; k < around; ++k) {
      const double phi = 2.0 * kPi * k / around;
      add_sphere(in, Vec3(cx + rho * std::cos(phi), cy + rho * std::sin(phi), (base_radius - rho) * t + r), r);
    }
  }
  return in;
}

}  // namespace

TEST_CASE("a perfect cone measures its own angle by Eq. 2 and by the slope fit", "[heap]") {
  // Expected: the cone's construction angle. Eq. (2) measures as the lab does, from the apex stone's top to
  // the toe stone's outer edge (H = L tan(a) + 2r, L_i = L_toe + r with L_toe the outermost ring), a chord
  // steeper than the flank by about 2 (r / L) cos^2(a) rad: 0.42 deg at 30 deg for r / L = 0.005, inside
  // the 0.5 deg asked for. The slope fit sees the flank itself.
  for (double angle : {30.0, 39.78, 45.0}) {
    const double r = 0.0025, t = std::tan(angle * kPi / 180.0);
    const double toe = std::floor(0.5 / (2.0 * r) + 1e-9) * 2.0 * r;
    const HeapMeasurement m = measure_heap(cone(angle, 0.5, r));
    CHECK(m.angle_of_repose_deg == Approx(std::atan((0.5 * t + 2.0 * r) / (toe + r)) * 180.0 / kPi).epsilon(1e-5));
    INFO("cone of " << angle << " deg");
    REQUIRE(m.heap);
    CHECK(m.stray_bodies == 0);
    CHECK(m.angle_of_repose_deg == Approx(angle).margin(0.5));
    CHECK(m.slope_fit_angle_deg == Approx(angle).margin(0.5));
    REQUIRE(m.direction_angles_deg.size() == 4);
    for (int i = 0; i < 4; ++i) {
      CHECK(m.direction_angles_deg[i] == Approx(angle).margin(0.5));
      CHECK(m.slope_fit_angles_deg[i] == Approx(angle).margin(0.5));
      CHECK(m.base_radii[i] == Approx(toe + r).margin(1e-5));  // rings placed by repeated addition
    }
  }
}

TEST_CASE("particles that rolled far away are left out and do not change the measurement", "[heap]") {
  const HeapInput clean = cone(40.0, 0.5, 0.004);
  HeapInput strays = clean;
  // Eight stones lying on the floor 0.2 m beyond the toe, one in every measuring direction and between.
  for (int k = 0; k < 8; ++k) {
    const double phi = 2.0 * kPi * k / 8.0;
    add_sphere(strays, Vec3(0.7 * std::cos(phi), 0.7 * std::sin(phi), 0.004), 0.004);
  }
  const HeapMeasurement a = measure_heap(clean), b = measure_heap(strays);
  CHECK(b.stray_bodies == 8);
  CHECK(b.heap_bodies == a.heap_bodies);
  // The mean size (the rule's unit) averages over the strays too: equal sizes here, equal to round-off.
  CHECK(b.angle_of_repose_deg == a.angle_of_repose_deg);
  CHECK(b.base_radii == a.base_radii);
  CHECK(b.slope_fit_angle_deg == Approx(a.slope_fit_angle_deg).epsilon(1e-12));

  // A stone 6 mm beyond the toe (a gap under the rule's one size, 8 mm) belongs to the heap and lengthens
  // its direction by the gap and its diameter; 10 mm beyond, it is a stray.
  HeapInput near = clean, far = clean;
  add_sphere(near, Vec3(a.base_radii[0] + 0.006 + 0.004, 0.0, 0.004), 0.004);
  add_sphere(far, Vec3(a.base_radii[0] + 0.010 + 0.004, 0.0, 0.004), 0.004);
  const HeapMeasurement c = measure_heap(near), d = measure_heap(far);
  CHECK(c.stray_bodies == 0);
  CHECK(c.base_radii[0] == Approx(a.base_radii[0] + 0.006 + 0.008));
  CHECK(d.stray_bodies == 1);
  CHECK(d.base_radii[0] == a.base_radii[0]);
}

TEST_CASE("an off-centre heap shows in its per-direction angles", "[heap]") {
  // A 40 deg cone whose apex is 0.08 m along +x from the cylinder's axis: along +x the base reaches
  // 0.5 + 0.08, along -x 0.5 - 0.08, so arctan(H / L) is lower toward +x and higher toward -x.
  const HeapMeasurement m = measure_heap(cone(40.0, 0.5, 0.004, 0.08, 0.0));
  REQUIRE(m.heap);
  const double h = m.apex_height;
  CHECK(m.base_radii[0] == Approx(0.58 + 0.004).margin(0.008));
  CHECK(m.base_radii[2] == Approx(0.42 + 0.004).margin(0.008));
  CHECK(m.direction_angles_deg[0] == Approx(std::atan(h / m.base_radii[0]) * 180.0 / kPi));
  CHECK(m.direction_angles_deg[0] < 37.0);
  CHECK(m.direction_angles_deg[2] > 43.0);
  // The slope of each flank is still the cone's.
  CHECK(m.slope_fit_angles_deg[0] == Approx(40.0).margin(0.5));
  CHECK(m.slope_fit_angles_deg[2] == Approx(40.0).margin(1.0));
}

TEST_CASE("a heap tilted toward one side shows in its per-direction angles", "[heap]") {
  // Two half cones joined at the apex: 30 deg toward +x (x >= 0), 50 deg toward -x.
  HeapInput in = cone(30.0, 0.5, 0.004);
  HeapInput steep = cone(50.0, 0.5 * std::tan(30.0 * kPi / 180.0) / std::tan(50.0 * kPi / 180.0), 0.004);
  HeapInput tilted;
  tilted.cylinder_radius = 0.1;
  for (std::size_t s = 0; s < in.centres.size(); ++s) {
    if (in.centres[s].x() >= 0.0) add_sphere(tilted, in.centres[s], in.radii[s]);
  }
  for (std::size_t s = 0; s < steep.centres.size(); ++s) {
    if (steep.centres[s].x() < 0.0) add_sphere(tilted, steep.centres[s], steep.radii[s]);
  }
  const HeapMeasurement m = measure_heap(tilted);
  REQUIRE(m.heap);
  CHECK(m.direction_angles_deg[0] == Approx(30.0).margin(1.0));
  CHECK(m.direction_angles_deg[2] == Approx(50.0).margin(1.5));
}

TEST_CASE("a scattered layer or a heap that mostly rolled away is no heap", "[heap]") {
  // One layer on the floor: H = one size, under the rule's two.
  HeapInput layer;
  layer.cylinder_radius = 0.1;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) add_sphere(layer, Vec3(0.012 * i, 0.012 * j, 0.006), 0.006);
  const HeapMeasurement flat = measure_heap(layer);
  CHECK_FALSE(flat.heap);
  CHECK(flat.reason.find("particle sizes high") != std::string::npos);

  // A small cone with twice its number of stones scattered far from it.
  HeapInput few = cone(40.0, 0.06, 0.006);
  const std::size_t heap_count = few.centres.size();
  for (std::size_t k = 0; k < 2 * heap_count; ++k) {
    add_sphere(few, Vec3(0.5 + 0.05 * static_cast<double>(k), 0.0, 0.006), 0.006);
  }
  const HeapMeasurement scattered = measure_heap(few);
  CHECK_FALSE(scattered.heap);
  CHECK(scattered.reason.find("rolled away") != std::string::npos);
}

TEST_CASE("a bad heap rule or inconsistent input is refused by name", "[heap]") {
  HeapInput in = cone(40.0, 0.1, 0.006);
  HeapRule rule;
  rule.directions = 0;
  CHECK_THROWS_WITH(measure_heap(in, rule), Catch::Contains("directions"));
  rule = {};
  rule.gap_diameters = -1.0;
  CHECK_THROWS_WITH(measure_heap(in, rule), Catch::Contains("gap_diameters"));
  in.radii.pop_back();
  CHECK_THROWS_WITH(measure_heap(in), Catch::Contains("one entry per sphere"));
  CHECK_THROWS_WITH(measure_heap(HeapInput{}), Catch::Contains("no spheres"));
}
