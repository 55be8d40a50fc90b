// Clump templates: mass properties of unions of spheres against closed forms.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/clump_template.hpp"
#include "engine/errors.hpp"

using namespace ballast::engine;

namespace {

constexpr double kPi = std::numbers::pi;

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

/// A polynomial c0 + c1 z + ... + c4 z^4 (degree 4 is all the disc integrals below need).
using Poly = std::array<double, 5>;

Poly times(const Poly& a, const Poly& b) {
  Poly p{};
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; i + j < 5; ++j) p[i + j] += a[i] * b[j];
  }
  return p;
}

/// Exact integral of p from a to b (term by term: z^k -> z^(k+1) / (k+1)).
double integral(const Poly& p, double a, double b) {
  double s = 0.0;
  for (int k = 0; k < 5; ++k) s += p[k] * (std::pow(b, k + 1) - std::pow(a, k + 1)) / (k + 1);
  return s;
}

/// Mass properties (unit density) of the union of two overlapping spheres on one axis: radius r1 at z = 0 and
/// r2 at z = d, neither inside the other (|r1 - r2| < d < r1 + r2). Computed in closed form by stacking discs
/// along the axis: the union's cross-section at z is the larger of the two coaxial discs,
/// rho^2(z) = r1^2 - z^2 below the plane z* = (r1^2 - r2^2 + d^2) / (2 d) where the surfaces meet and
/// r2^2 - (z - d)^2 above it. With the disc integrals
///   V = int pi rho^2, V zc = int pi rho^2 z, axial moment = int pi rho^4 / 2,
///   transverse moment about the centre of mass = int (pi rho^4 / 4 + pi rho^2 z^2) - V zc^2,
/// every integrand is a polynomial in z, integrated exactly. This is independent of the code under test,
/// which integrates columns on a grid in the template's own axes.
struct AxialUnion {
  double volume, zc, axial, transverse;
};

AxialUnion two_sphere_union(double r1, double r2, double d) {
  const double zs = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
  const Poly s1{r1 * r1, 0.0, -1.0, 0.0, 0.0};              // r1^2 - z^2
  const Poly s2{r2 * r2 - d * d, 2.0 * d, -1.0, 0.0, 0.0};  // r2^2 - (z - d)^2
  auto over = [&](const Poly& f) {                          // int f rho^2 dz over the union
    return integral(times(f, s1), -r1, zs) + integral(times(f, s2), zs, d + r2);
  };
  const double volume = kPi * over({1.0});
  const double zc = kPi * over({0.0, 1.0}) / volume;
  const double z2 = kPi * over({0.0, 0.0, 1.0});
  const double rho4 = kPi * (integral(times(s1, s1), -r1, zs) + integral(times(s2, s2), zs, d + r2));
  return {volume, zc, rho4 / 2.0, rho4 / 4.0 + z2 - volume * zc * zc};
}

/// Volume of a spherical cap of height h on a sphere of radius r: V_cap = pi h^2 (3 r - h) / 3.
double cap_volume(double r, double h) { return kPi * h * h * (3.0 * r - h) / 3.0; }

/// A line of centres off every grid axis (a unit vector: 0.36^2 + 0.48^2 + 0.8^2 = 1).
const Vec3 kTilted(0.36, 0.48, 0.8);

double rel(double a, double b) { return std::abs(a / b - 1.0); }

/// A 30-sphere template like a ballast stone: radii 3 to 10 mm, centres inside an ellipsoid of semi-axes
/// 10.5 x 7 x 4.9 mm, spread by golden-ratio sequences (no random numbers, so the same on every platform).
std::vector<TemplateSphere> stone_template() {
  std::vector<TemplateSphere> s;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k = 0; k < 30; ++k) {
    const double t = (k + 0.5) / 30.0;
    const double polar = std::acos(1.0 - 2.0 * t), azimuth = 2.0 * kPi * g * k;
    const double depth = std::fmod(0.3 + k * g, 1.0) * 0.7;
    const Vec3 dir(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar));
    s.push_back({0.01 * depth * dir.cwiseProduct(Vec3(1.5, 1.0, 0.7)),
                 0.01 * (0.3 + 0.7 * std::fmod(k * g * g, 1.0))});
  }
  return s;
}

/// The principal frame is orthonormal, right-handed and diagonalises the inertia.
void check_frame(const MassProperties& p) {
  const Eigen::Matrix3d& a = p.principal_axes;
  CHECK((a.transpose() * a - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(a.determinant() == Approx(1.0).epsilon(1e-12));
  const Eigen::Matrix3d d = a.transpose() * p.inertia_per_density * a;
  const double scale = p.principal_moments.maxCoeff();
  for (int i = 0; i < 3; ++i) {
    CHECK(d(i, i) == Approx(p.principal_moments[i]).epsilon(1e-10));
    for (int j = 0; j < 3; ++j) {
      if (i != j) CHECK(std::abs(d(i, j)) < 1e-10 * scale);
    }
  }
  CHECK(p.principal_moments[0] <= p.principal_moments[1]);
  CHECK(p.principal_moments[1] <= p.principal_moments[2]);
}

}  // namespace

TEST_CASE("a single sphere's mass properties are exact", "[clump]") {
  // Expected: V = 4/3 pi R^3 and, about the centre, I = 2/5 m R^2 on every axis (solid sphere), to 1e-12.
  const double r = 0.0315;
  const Vec3 c(0.1, -0.2, 0.3);
  const MassProperties p = union_mass_properties({{c, r}});
  const double v = sphere_volume(r), moment = 0.4 * v * r * r;
  CHECK(p.volume == Approx(v).epsilon(1e-12));
  CHECK((p.centre_of_mass - c).norm() < 1e-12 * r);
  CHECK((p.inertia_per_density - moment * Eigen::Matrix3d::Identity()).norm() < 1e-12 * moment);
  for (int k = 0; k < 3; ++k) CHECK(p.principal_moments[k] == Approx(moment).epsilon(1e-12));
  CHECK(p.relative_accuracy == 0.0);
  check_frame(p);
}

TEST_CASE("two equal overlapping spheres match the analytic union", "[clump]") {
  // Expected: the disc-stacking closed form of two_sphere_union (see there) within 1%. Its volume is also
  // checked against two spheres minus the lens, V = 2 (4/3 pi R^3) - 2 V_cap(h) with h = R - d/2.
  // For R = 1: d = R gives V = 7.0686 (= 2 pi (2/3 + 1/2 - 1/24)), d = 1.5 R gives V = 7.9194.
  const double r = 0.02;
  const Vec3 base(0.003, -0.001, 0.002);
  for (const double d : {1.0 * r, 1.5 * r}) {
    const AxialUnion a = two_sphere_union(r, r, d);
    REQUIRE(a.volume == Approx(2.0 * sphere_volume(r) - 2.0 * cap_volume(r, r - d / 2.0)).epsilon(1e-12));
    REQUIRE(a.zc == Approx(d / 2.0).epsilon(1e-12));
    REQUIRE(a.axial < a.transverse);
    const MassProperties p = union_mass_properties({{base, r}, {base + d * kTilted, r}});
    INFO("d / R = " << d / r << ", stated accuracy " << p.relative_accuracy);
    CHECK(rel(p.volume, a.volume) < 0.01);
    CHECK(rel(p.principal_moments[0], a.axial) < 0.01);  // smallest: about the line of centres
    CHECK(rel(p.principal_moments[1], a.transverse) < 0.01);
    CHECK(rel(p.principal_moments[2], a.transverse) < 0.01);
    CHECK((p.centre_of_mass - (base + 0.5 * d * kTilted)).norm() < 0.01 * r);
    // The accuracy the function states holds here too (it is a worst-case bound, 10 / 64^2 = 0.24%).
    CHECK(p.relative_accuracy < 0.005);
    CHECK(rel(p.volume, a.volume) <= p.relative_accuracy);
    CHECK(rel(p.principal_moments[0], a.axial) <= p.relative_accuracy);
    CHECK(rel(p.principal_moments[1], a.transverse) <= p.relative_accuracy);
    CHECK(rel(p.principal_moments[2], a.transverse) <= p.relative_accuracy);
    check_frame(p);
  }
}

TEST_CASE("two disjoint spheres of different radii follow the parallel-axis theorem exactly", "[clump]") {
  // Expected (parallel axes, Steiner): I = sum 2/5 m_i R_i^2 1 + mu d^2 (1 - u u^T) about the centre of mass,
  // with mu = m1 m2 / (m1 + m2), d the distance and u the unit vector between the centres; to 1e-12.
  const double r1 = 0.02, r2 = 0.011;
  const Vec3 c1(0.01, 0.02, -0.03), c2 = c1 + Vec3(0.03, 0.04, 0.0);  // d = 0.05 > r1 + r2
  const MassProperties p = union_mass_properties({{c1, r1}, {c2, r2}});
  const double v1 = sphere_volume(r1), v2 = sphere_volume(r2), d = (c2 - c1).norm();
  const Vec3 u = (c2 - c1) / d;
  const double own = 0.4 * (v1 * r1 * r1 + v2 * r2 * r2), mu = v1 * v2 / (v1 + v2);
  const Eigen::Matrix3d expected =
      own * Eigen::Matrix3d::Identity() + mu * d * d * (Eigen::Matrix3d::Identity() - u * u.transpose());
  CHECK(p.volume == Approx(v1 + v2).epsilon(1e-12));
  CHECK((p.centre_of_mass - (v1 * c1 + v2 * c2) / (v1 + v2)).norm() < 1e-12 * d);
  CHECK((p.inertia_per_density - expected).norm() < 1e-12 * expected.norm());
  CHECK(p.principal_moments[0] == Approx(own).epsilon(1e-12));
  CHECK(p.principal_moments[1] == Approx(own + mu * d * d).epsilon(1e-12));
  CHECK(p.principal_moments[2] == Approx(own + mu * d * d).epsilon(1e-12));
  CHECK(std::abs(p.principal_axes.col(0).dot(u)) == Approx(1.0).epsilon(1e-12));
  CHECK(p.relative_accuracy == 0.0);
  check_frame(p);
}

TEST_CASE("the centre of mass of an unequal overlapping pair lies where the analytic union puts it",
          "[clump]") {
  // Expected: radii R and R/2 with centres R apart; the disc-stacking closed form (two_sphere_union) puts the
  // centre of mass 0.0795 R from the large sphere's centre towards the small one. Within 1% of R, on the
  // line.
  const double r = 0.025, d = r;
  const Vec3 base(-0.004, 0.007, 0.001);
  const AxialUnion a = two_sphere_union(r, 0.5 * r, d);
  const MassProperties p = union_mass_properties({{base, r}, {base + d * kTilted, 0.5 * r}});
  INFO("analytic zc / R = " << a.zc / r);
  CHECK(a.zc / r == Approx(0.0795).margin(5e-4));
  const Vec3 offset = p.centre_of_mass - base;
  CHECK(std::abs(offset.dot(kTilted) - a.zc) < 0.01 * r);
  CHECK((offset - offset.dot(kTilted) * kTilted).norm() < 0.01 * r);
  CHECK(rel(p.volume, a.volume) < 0.01);
  CHECK(rel(p.principal_moments[0], a.axial) < 0.01);
  CHECK(rel(p.principal_moments[1], a.transverse) < 0.01);
}

TEST_CASE("a tilted pair's smallest principal moment is about its line of centres", "[clump]") {
  // Expected: by symmetry the line of centres is a principal axis, and for a dumbbell it carries the smallest
  // moment. Checked to 0.01 rad for overlapping pairs (d = R, 1.5 R) along a direction off the grid axes.
  const double r = 0.02;
  for (const double d : {1.0 * r, 1.5 * r}) {
    const MassProperties p =
        union_mass_properties({{Vec3(0.1, 0.2, 0.3), r}, {Vec3(0.1, 0.2, 0.3) + d * kTilted, r}});
    INFO("d / R = " << d / r);
    CHECK(std::abs(p.principal_axes.col(0).dot(kTilted)) > std::cos(0.01));
    CHECK(p.principal_moments[0] < 0.9 * p.principal_moments[1]);
    check_frame(p);
  }
}

TEST_CASE("a sphere inside another adds nothing and keeps the result exact", "[clump]") {
  // Expected: the outer sphere's exact V = 4/3 pi R^3 and I = 2/5 m R^2 (a wholly contained sphere is
  // dropped).
  const double r = 0.02;
  const MassProperties p =
      union_mass_properties({{Vec3(0.005, 0, 0), 0.01}, {Vec3::Zero(), r}, {Vec3::Zero(), r}});
  CHECK(p.volume == Approx(sphere_volume(r)).epsilon(1e-12));
  CHECK(p.principal_moments[2] == Approx(0.4 * sphere_volume(r) * r * r).epsilon(1e-12));
  CHECK(p.relative_accuracy == 0.0);
}

TEST_CASE("a 30-sphere template is fast, deterministic and within its stated accuracy", "[clump]") {
  // Expected: against the same template at 4x the resolution (whose own error is 16x smaller), the default
  // result differs by no more than the stated relative_accuracy (< 0.5%); two calls agree bit for bit; one
  // call takes well under a second (measured about 3 ms in a Release build).
  const std::vector<TemplateSphere> s = stone_template();
  const auto t0 = std::chrono::steady_clock::now();
  const MassProperties p = union_mass_properties(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const MassProperties fine = union_mass_properties(s, 256);
  const MassProperties again = union_mass_properties(s);
  INFO("default: " << seconds * 1e3 << " ms, stated accuracy " << p.relative_accuracy);
  CHECK(seconds < 0.5);
  CHECK(p.relative_accuracy < 0.005);
  CHECK(rel(p.volume, fine.volume) <= p.relative_accuracy);
  for (int k = 0; k < 3; ++k)
    CHECK(rel(p.principal_moments[k], fine.principal_moments[k]) <= p.relative_accuracy);
  CHECK((p.centre_of_mass - fine.centre_of_mass).norm() < 1e-3 * 0.01);  // 0.1% of the largest radius
  CHECK(again.volume == p.volume);
  CHECK(again.inertia_per_density == p.inertia_per_density);
  CHECK(again.principal_axes == p.principal_axes);
  // Bounds of any union: at least its largest sphere, at most the sum of its spheres.
  double largest = 0.0, sum = 0.0;
  for (const TemplateSphere& t : s) {
    largest = std::max(largest, sphere_volume(t.radius));
    sum += sphere_volume(t.radius);
  }
  CHECK(p.volume > largest);
  CHECK(p.volume < sum);
  check_frame(p);
}

TEST_CASE("a template too fine for the grid cap is computed coarser within its stated accuracy", "[clump]") {
  // Expected: a 0.1 mm sphere on a 20 mm one asks for 64 cells per 0.2 mm, beyond the 2^21-column cap, so
  // the grid is coarsened (about 10 cells across the small sphere). The small sphere adds about 1e-7 of the
  // volume, so the result is the large sphere's V = 4/3 pi R^3 within the stated accuracy, which weighs each
  // sphere's error by its size and so stays small (about 5e-6) instead of reporting 10 / 10^2.
  const double r = 0.02;
  const MassProperties p = union_mass_properties({{Vec3::Zero(), r}, {Vec3(r, 0, 0), 1e-4}});
  INFO("stated accuracy " << p.relative_accuracy);
  CHECK(p.relative_accuracy > 0.0);
  CHECK(p.relative_accuracy < 1e-4);
  CHECK(rel(p.volume, sphere_volume(r)) <= p.relative_accuracy);
  CHECK(rel(p.principal_moments[0], 0.4 * sphere_volume(r) * r * r) <= p.relative_accuracy);
}

TEST_CASE("an empty template or a non-positive radius is refused", "[clump]") {
  CHECK_THROWS_AS(union_mass_properties({}), SceneError);
  CHECK_THROWS_AS(union_mass_properties({{Vec3::Zero(), -0.01}}), SceneError);
  CHECK_THROWS_AS(union_mass_properties({{Vec3::Zero(), 0.01}, {Vec3(0.01, 0, 0), 0.0}}), SceneError);
  CHECK_THROWS_AS(union_mass_properties({{Vec3(NAN, 0, 0), 0.01}}), SceneError);
  CHECK_THROWS_AS(union_mass_properties({{Vec3::Zero(), 0.01}}, -1), SceneError);
}
