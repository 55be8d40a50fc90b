#include "stats/lab_repose.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "stats/errors.hpp"
#include "stats/hypothesis_tests.hpp"

namespace ballast::stats {

namespace {

void check_length(double value, const std::string& what) {
  if (!(value > 0.0) || !std::isfinite(value)) throw InputError(what + ": must be a positive finite length");
}

}  // namespace

double repose_angle_deg(double height_m, const std::vector<double>& radii_m) {
  double sum = 0.0;
  for (double l : radii_m) sum += l;
  return std::atan(static_cast<double>(radii_m.size()) * height_m / sum) * 180.0 / std::numbers::pi;  // Eq. (2)
}

std::optional<std::string> printed_mean_mismatch(int label, double printed_m, const std::vector<double>& radii_m,
                                                 double tolerance_m, const LengthUnit& unit) {
  double sum = 0.0;
  for (double l : radii_m) sum += l;
  const double mean = sum / static_cast<double>(radii_m.size());
  if (!(std::fabs(printed_m - mean) > tolerance_m)) return std::nullopt;
  char text[300];
  std::snprintf(text, sizeof text,
                "test %d: the printed L_bar %.6g %s is not the mean of its L values (%.6g %s); the angle uses the "
                "L values (Eq. 2)",
                label, printed_m / unit.metres, unit.name.c_str(), mean / unit.metres, unit.name.c_str());
  return std::string(text);
}

ReposeSummary summarise_repose_tests(const std::vector<ReposeHeap>& tests, double printed_tolerance_m,
                                     const LengthUnit& unit) {
  if (tests.size() < 2) throw InputError("tests: at least 2 tests are needed for a standard deviation");
  ReposeSummary summary;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const ReposeHeap& heap = tests[t];
    const std::string name = "tests/" + std::to_string(t) + " (test " + std::to_string(t + 1) + ")";
    check_length(heap.height_m, name + "/H");
    if (heap.radii_m.empty()) throw InputError(name + "/L: at least one radius is needed");
    double sum = 0.0;
    for (std::size_t i = 0; i < heap.radii_m.size(); ++i) {
      check_length(heap.radii_m[i], name + "/L/" + std::to_string(i));
      sum += heap.radii_m[i];
    }
    const double n = static_cast<double>(heap.radii_m.size());
    summary.alpha_deg.push_back(repose_angle_deg(heap.height_m, heap.radii_m));
    summary.mean_radius_m.push_back(sum / n);
    if (heap.printed_mean_radius_m) {
      check_length(*heap.printed_mean_radius_m, name + "/L_bar");
      if (auto warning = printed_mean_mismatch(static_cast<int>(t + 1), *heap.printed_mean_radius_m, heap.radii_m,
                                               printed_tolerance_m, unit))
        summary.warnings.push_back(std::move(*warning));
    }
  }
  summary.n = tests.size();
  summary.mean_deg = mean_of(summary.alpha_deg);                                // Eq. (3)
  summary.sd_deg = sample_sd(summary.alpha_deg);                                // Eq. (4)
  summary.se_deg = summary.sd_deg / std::sqrt(static_cast<double>(summary.n));  // Eq. (5)
  summary.relative_error_pct = 100.0 * summary.se_deg / summary.mean_deg;       // Eq. (7)
  return summary;
}

}  // namespace ballast::stats
