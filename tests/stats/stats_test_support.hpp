#pragma once
// Shared by the statistics tests: the Montgomery data set and relative comparison.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "stats/csv_table.hpp"
#include "stats/response_surface.hpp"

namespace ballast::stats::test {

inline const std::string kData = BALLAST_TEST_DATA;

/// Montgomery Example 11.2 (tests/data/stats/montgomery_ccd.csv) with the limits that reproduce its coding:
/// time 80-90 min, temperature 170-180 deg F.
inline ResponseData montgomery_data() {
  std::ifstream in(kData + "/stats/montgomery_ccd.csv");
  const CsvTable table = CsvTable::read(in, "montgomery_ccd.csv");
  ResponseData data;
  data.response_name = "Yield";
  data.factors = make_factors({80.0, 170.0}, {90.0, 180.0}, {"time", "temperature"});
  const auto a = table.numbers("A"), b = table.numbers("B"), y = table.numbers("Yield");
  data.actual.resize(static_cast<Eigen::Index>(a.size()), 2);
  data.response.resize(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    data.actual(r, 0) = a[i];
    data.actual(r, 1) = b[i];
    data.response[r] = y[i];
  }
  return data;
}

/// Approx with a relative tolerance only (Catch's default also allows a tiny absolute margin).
inline Approx relative(double expected, double tolerance = 1e-6) {
  return Approx(expected).epsilon(tolerance).margin(0.0);
}

}  // namespace ballast::stats::test
