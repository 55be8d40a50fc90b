#pragma once
/// Laboratory angle-of-repose statistics of the seed paper (Eqs. 2-7): each test's angle from its heap
/// height and the radii measured in n directions, then the mean, sample standard deviation, standard error of
/// the mean and relative error over the tests.
#include <optional>
#include <string>
#include <vector>

namespace ballast::stats {

/// One heap: its height and the distances from its centre to the foot of the slope in n directions.
struct ReposeHeap {
  double height_m = 0.0;                        ///< H
  std::vector<double> radii_m;                  ///< L_1 .. L_n
  std::optional<double> printed_mean_radius_m;  ///< a printed L-bar, checked against the mean of the radii
};

/// The summary over the tests.
struct ReposeSummary {
  std::vector<double> alpha_deg;      ///< per test: arctan(n H / sum L_i), Eq. (2)
  std::vector<double> mean_radius_m;  ///< per test: sum L_i / n
  double mean_deg = 0.0;              ///< Eq. (3)
  double sd_deg = 0.0;                ///< Eq. (4): sample standard deviation, n - 1
  double se_deg = 0.0;                ///< Eq. (5): sd / sqrt(n)
  double relative_error_pct = 0.0;    ///< Eq. (7): 100 se / mean
  std::size_t n = 0;                  ///< number of tests
  std::vector<std::string> warnings;
};

/// The unit lengths are quoted in, in warnings: its name and its size in metres.
struct LengthUnit {
  std::string name = "m";  ///< "m", "cm" or "mm"
  double metres = 1.0;     ///< its size in metres
};

/// One heap's angle, alpha = arctan(n H / sum L_i) (Eq. 2), in degrees, for positive H and L_i (unchecked).
double repose_angle_deg(double height_m, const std::vector<double>& radii_m);

/// The warning for a printed mean radius (L_bar) that differs from the mean of the radii by more than
/// `tolerance_m`, quoted in `unit` and naming the test by `label`; none when they agree.
std::optional<std::string> printed_mean_mismatch(int label, double printed_m, const std::vector<double>& radii_m,
                                                 double tolerance_m, const LengthUnit& unit);

/// The statistics of Eqs. (2)-(7). A printed mean radius that differs from the mean of the radii by more
/// than `printed_tolerance_m` is reported in `warnings`, quoted in `unit` (the angle always uses the radii).
/// Throws InputError, naming the test (1-based), for fewer than 2 tests, a test without radii, or a height or
/// radius that is not a positive finite number.
ReposeSummary summarise_repose_tests(const std::vector<ReposeHeap>& tests, double printed_tolerance_m,
                                     const LengthUnit& unit = {});

}  // namespace ballast::stats
