// Designs: run counts and structure of the standard designs, the seed paper's Table 3, coding, random order.
#include "stats/design.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <vector>

#include "stats/errors.hpp"
#include "stats/estimability.hpp"
#include "stats/term.hpp"

using namespace ballast::stats;

namespace {

std::vector<Factor> unit_factors(std::size_t k) {
  return make_factors(std::vector<double>(k, -1.0), std::vector<double>(k, 1.0));
}

std::multiset<std::vector<double>> rows_of(const Eigen::MatrixXd& m) {
  std::multiset<std::vector<double>> rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> row;
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(std::round(m(i, j) * 1e6) / 1e6);
    rows.insert(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("Box-Behnken for 3 factors and 3 centre points is the seed paper's Table 3", "[stats][design]") {
  // Seed paper Table 1 limits: A restitution 0.5-1.0, B static friction 0.5-1.0, C rolling friction 0-0.3.
  const auto factors =
      make_factors({0.5, 0.5, 0.0}, {1.0, 1.0, 0.3}, {"restitution", "static friction", "rolling friction"});
  const Design design = box_behnken(factors, 3);
  // Table 3 of the seed paper (shared/reference/seed-paper.json, table3_bbd.runs), in the paper's run order.
  const Eigen::MatrixXd table3 =
      (Eigen::MatrixXd(15, 3) << 0.75, 1.00, 0.30, 0.50, 0.75, 0.30, 0.75, 0.50, 0.00, 0.75, 0.75, 0.15, 0.75,
       0.75, 0.15, 0.50, 0.75, 0.00, 0.75, 1.00, 0.00, 1.00, 0.50, 0.15, 0.75, 0.50, 0.30, 0.50, 0.50, 0.15,
       0.50, 1.00, 0.15, 1.00, 0.75, 0.30, 1.00, 1.00, 0.15, 0.75, 0.75, 0.15, 1.00, 0.75, 0.00)
          .finished();
  REQUIRE(design.coded.rows() == 15);
  CHECK(rows_of(design.actual()) == rows_of(table3));
  CHECK(std::count(design.point_type.begin(), design.point_type.end(), "centre") == 3);
}

TEST_CASE("Box-Behnken designs for 3 to 7 factors have the standard run counts and estimate a full quadratic",
          "[stats][design]") {
  // Runs without centre points: Box & Behnken (1960) Table 1; Design-Expert lists 15, 27, 46, 54, 62 runs
  // with 3, 3, 6, 6, 6 centre points.
  const std::size_t edge_runs[] = {12, 24, 40, 48, 56};
  for (std::size_t k = 3; k <= 7; ++k) {
    INFO(k << " factors");
    const Design design = box_behnken(unit_factors(k), 1);
    CHECK(static_cast<std::size_t>(design.coded.rows()) == edge_runs[k - 3] + 1);
    // Every run is at the 3 levels; no run has all factors away from the centre.
    CHECK((design.coded.array().abs() == 0.0 || design.coded.array().abs() == 1.0).all());
    for (Eigen::Index i = 0; i < design.coded.rows(); ++i) CHECK((design.coded.row(i).array() == 0.0).any());
    // Each factor appears at +-1 equally often, so every column sums to zero.
    CHECK(design.coded.colwise().sum().isZero(0.0));
    CHECK(split_estimable(polynomial_terms(k, 2), design.coded).aliased.empty());
  }
  CHECK_THROWS_AS(box_behnken(unit_factors(2), 3), InputError);
  CHECK_THROWS_AS(box_behnken(unit_factors(8), 3), InputError);
}

TEST_CASE("central composite designs: rotatable alpha, the three kinds, Montgomery 11.2's runs",
          "[stats][design]") {
  // Montgomery Example 11.2 (Table 11.6): 2 factors, 4 factorial, 4 axial at +-1.414 and 5 centre runs.
  const auto factors = make_factors({80.0, 170.0}, {90.0, 180.0});
  const Design ccc = central_composite(factors, CompositeKind::Circumscribed, 5);
  REQUIRE(ccc.coded.rows() == 13);
  CHECK(ccc.coded.cwiseAbs().maxCoeff() == Approx(std::sqrt(2.0)));  // (2^2)^(1/4), Montgomery Eq. 11.22
  const Eigen::MatrixXd actual = ccc.actual();
  CHECK(actual.col(0).maxCoeff() == Approx(92.07).margin(0.005));  // Table 11.6 prints 92.07 and 77.93
  CHECK(actual.col(0).minCoeff() == Approx(77.93).margin(0.005));
  // Rotatable alpha for 3 factors is 8^(1/4) = 1.682 (Montgomery section 11.4.2).
  const Design three = central_composite(unit_factors(3), CompositeKind::Circumscribed, 6);
  CHECK(three.coded.rows() == 8 + 6 + 6);
  CHECK(three.coded.cwiseAbs().maxCoeff() == Approx(1.68179).margin(1e-5));
  // Inscribed: axial points at the limits, factorial ones inside.
  const Design cci = central_composite(unit_factors(3), CompositeKind::Inscribed, 1);
  CHECK(cci.coded.cwiseAbs().maxCoeff() == Approx(1.0));
  CHECK(cci.coded(0, 0) == Approx(-1.0 / 1.68179).margin(1e-5));
  // Face-centred: alpha 1.
  const Design ccf = central_composite(unit_factors(3), CompositeKind::FaceCentred, 1);
  CHECK(ccf.coded.cwiseAbs().maxCoeff() == 1.0);
  CHECK(std::count(ccf.point_type.begin(), ccf.point_type.end(), "axial") == 6);
  CHECK(central_composite(unit_factors(2), CompositeKind::Circumscribed, 0, 2.0).coded.maxCoeff() == 2.0);
  CHECK_THROWS_AS(central_composite(unit_factors(2), CompositeKind::FaceCentred, 0, 2.0), InputError);
  CHECK_THROWS_AS(central_composite(unit_factors(2), CompositeKind::Circumscribed, 0, -1.0), InputError);
}

TEST_CASE("full factorials at 2 and 3 levels", "[stats][design]") {
  const Design two = full_factorial(unit_factors(3), 2, 2);
  CHECK(two.coded.rows() == 8 + 2);
  // Yates order: A changes fastest.
  CHECK(two.coded.row(0) == Eigen::RowVector3d(-1, -1, -1));
  CHECK(two.coded.row(1) == Eigen::RowVector3d(1, -1, -1));
  CHECK(two.coded.row(2) == Eigen::RowVector3d(-1, 1, -1));
  const Design three = full_factorial(unit_factors(2), 3, 0);
  CHECK(three.coded.rows() == 9);
  CHECK(rows_of(three.coded).size() == 9);
  CHECK_THROWS_AS(full_factorial(unit_factors(2), 4, 0), InputError);
}

TEST_CASE("a random run order is a permutation fixed by its seed", "[stats][design]") {
  const Design standard = box_behnken(unit_factors(3), 3);
  const Design a = randomized(standard, 42), b = randomized(standard, 42), c = randomized(standard, 43);
  CHECK(a.coded == b.coded);
  CHECK(a.standard_order == b.standard_order);
  CHECK(a.standard_order != c.standard_order);
  CHECK(a.standard_order != standard.standard_order);
  CHECK(rows_of(a.coded) == rows_of(standard.coded));
  for (Eigen::Index i = 0; i < a.coded.rows(); ++i) {
    CHECK(a.coded.row(i) == standard.coded.row(static_cast<Eigen::Index>(a.standard_order[i] - 1)));
  }
}

TEST_CASE("coded and actual units convert both ways, and bad limits are refused", "[stats][design]") {
  const auto factors = make_factors({0.0}, {0.3});
  CHECK(factors[0].to_coded(0.0) == -1.0);
  CHECK(factors[0].to_coded(0.15) == Approx(0.0).margin(1e-15));
  CHECK(factors[0].to_actual(1.0) == Approx(0.3));
  CHECK(factors[0].to_actual(factors[0].to_coded(0.27)) == Approx(0.27));
  CHECK_THROWS_WITH(make_factors({1.0}, {0.5}), Catch::Contains("factor A") && Catch::Contains("below"));
  CHECK_THROWS_WITH(check_within_limits(factors, Eigen::VectorXd::Constant(1, 0.4), "fix"),
                    Catch::Contains("factor A = 0.4 is outside its limits [0, 0.3]"));
  CHECK_NOTHROW(check_within_limits(factors, Eigen::VectorXd::Constant(1, 0.3), "fix"));
}
