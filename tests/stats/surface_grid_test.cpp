// Prediction grids over two factors (the seed paper's Fig. 8).
#include "stats/surface_grid.hpp"

#include <catch2/catch.hpp>

#include "stats/errors.hpp"

using namespace ballast::stats;

TEST_CASE("a surface grid holds predictions at its axis values with the others held", "[stats][surface]") {
  // Eq. (20) of the seed paper in actual units (seed-paper.json eq20_actual_units).
  FittedModel model;
  model.response = "angle_of_repose_deg";
  model.factors = make_factors({0.5, 0.5, 0.0}, {1.0, 1.0, 0.3});
  model.coding = Coding::Actual;
  model.terms = parse_terms("1,B,C,AB,BC,B2,A2B,AB2,B2C,A2B2");
  model.coefficients.resize(10);
  model.coefficients << 27.73, -25.63, 216.87, 132.29, -566.07, 53.91, -80.03, -196.04, 352.53, 121.58;
  model.xtx_inverse = Eigen::MatrixXd::Identity(10, 10);
  model.residual_ms = 0.35;
  model.residual_df = 5;
  const SurfaceGrid grid = predicted_surface(model, 1, 2, 11, 7, {});
  CHECK(grid.x.size() == 11);
  CHECK(grid.y.size() == 7);
  CHECK(grid.z.rows() == 7);
  CHECK(grid.z.cols() == 11);
  CHECK(grid.x[0] == 0.5);
  CHECK(grid.x[10] == 1.0);
  CHECK(grid.y[6] == Approx(0.3));
  CHECK(grid.held_actual[0] == 0.75);  // A at its middle, as Fig. 8 holds it
  // At B = 0.5, C = 0, A = 0.75: 27.73 - 25.63 (0.5) + 132.29 (0.375) + 53.91 (0.25) - 80.03 (0.28125)
  // - 196.04 (0.1875) + 121.58 (0.140625) = 35.8325, Table 3 run 3.
  CHECK(grid.z(0, 0) == Approx(35.8325));
  CHECK(grid.z(3, 5) == Approx(model.predict(Eigen::Vector3d(0.75, grid.x[5], grid.y[3]))));
  CHECK_THROWS_AS(predicted_surface(model, 1, 1, 11, 11, {}), InputError);
  CHECK_THROWS_WITH(predicted_surface(model, 1, 2, 11, 11, {1.5, std::nullopt, std::nullopt}),
                    Catch::Contains("factor A = 1.5 is outside its limits"));
}
