// Grading curves: generated sizes follow the target curve by mass.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/grading.hpp"

using namespace ballast::engine;
using Catch::Matchers::Contains;

namespace {
const double kSphere = 2600.0 * M_PI / 6.0;  // mass per cubed diameter of a granite sphere, kg/m^3
}

TEST_CASE("2000 particles follow the special-grade ballast curve by mass", "[grading]") {
  // Target: shared/reference/seed-paper.json grading.default_curve_passing_pct = 0, 11.7, 46.7, 84.3, 100 %
  // at 22.4, 31.5, 40, 50, 63 mm; the issue asks for every sieve within 3 points.
  const Grading g = special_grade_ballast();
  const std::vector<double> target = {0.0, 11.7, 46.7, 84.3, 100.0};
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto sizes = sample_sizes(g, 2000, kSphere, seed);
    REQUIRE(sizes.size() == 2000);
    const auto realised = passing_percent(g, sizes, kSphere);
    for (std::size_t k = 0; k < target.size(); ++k) {
      INFO("seed " << seed << ", sieve " << g.sieve_sizes[k] * 1000 << " mm: target " << target[k] << " %, realised "
                   << realised[k] << " %");
      CHECK(std::abs(realised[k] - target[k]) < 3.0);
    }
    CHECK(*std::min_element(sizes.begin(), sizes.end()) >= 0.0224);
    CHECK(*std::max_element(sizes.begin(), sizes.end()) <= 0.063);
  }
}

TEST_CASE("within a band, mass is spread evenly over sizes", "[grading]") {
  // One band 20-40 mm, passing linear in size: the mass below 30 mm is half the mass.
  const Grading g = grading_from_sieve_curve({0.02, 0.03, 0.04}, {0.0, 50.0, 100.0});
  const Grading one_band = grading_from_sieve_curve({0.02, 0.04}, {0.0, 100.0});
  const auto sizes = sample_sizes(one_band, 20000, kSphere, 5);
  CHECK(passing_percent(g, sizes, kSphere)[1] == Approx(50.0).margin(1.5));
}

TEST_CASE("discrete size classes get their mass fractions", "[grading]") {
  const Grading g = grading_from_size_classes({0.03, 0.04, 0.05}, {0.2, 0.5, 0.3});
  const auto sizes = sample_sizes(g, 3000, kSphere, 9);
  for (double s : sizes) CHECK((s == 0.03 || s == 0.04 || s == 0.05));
  const auto passing = passing_percent(g, sizes, kSphere);
  CHECK(passing[0] == Approx(20.0).margin(0.5));
  CHECK(passing[1] == Approx(70.0).margin(0.5));
  CHECK(passing[2] == Approx(100.0));
}

TEST_CASE("the same seed gives the same sample", "[grading]") {
  const Grading g = special_grade_ballast();
  CHECK(sample_sizes(g, 500, kSphere, 42) == sample_sizes(g, 500, kSphere, 42));
  CHECK(sample_sizes(g, 500, kSphere, 42) != sample_sizes(g, 500, kSphere, 43));
}

TEST_CASE("a bad grading is refused naming the entry", "[grading]") {
  CHECK_THROWS_WITH(grading_from_sieve_curve({0.02, 0.01}, {0.0, 100.0}), Contains("sieve_sizes[1]"));
  CHECK_THROWS_WITH(grading_from_sieve_curve({0.01, 0.02, 0.03}, {0.0, 60.0, 50.0}), Contains("passing_pct[2]"));
  CHECK_THROWS_WITH(grading_from_sieve_curve({0.01, 0.02}, {0.0, 90.0}), Contains("100"));
  CHECK_THROWS_WITH(grading_from_sieve_curve({0.01, 0.02}, {0.0}), Contains("entries"));
  CHECK_THROWS_WITH(grading_from_size_classes({0.01, 0.02}, {0.5, 0.6}), Contains("sum to 1"));
}

TEST_CASE("the target curve at the sieves is the curve the grading was built from", "[grading]") {
  // shared/reference/seed-paper.json grading.default_curve_passing_pct; and a band split at its middle
  // holds half its mass below the middle (mass spread evenly over sizes).
  const auto target = target_passing_percent(special_grade_ballast());
  const std::vector<double> expected = {0.0, 11.7, 46.7, 84.3, 100.0};
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(target[k] == Approx(expected[k]));
  Grading one_band = grading_from_sieve_curve({0.02, 0.04}, {0.0, 100.0});
  one_band.sieve_sizes = {0.02, 0.03, 0.04};
  CHECK(target_passing_percent(one_band)[1] == Approx(50.0));
}
