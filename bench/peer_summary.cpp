#include "bench/peer_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "stats/distributions.hpp"
#include "stats/hypothesis_tests.hpp"

namespace ballast::bench {
namespace {

std::vector<double> values_of(const std::vector<PeerRow>& rows, const std::string& code,
                              double PeerRow::*field) {
  std::vector<double> v;
  for (const PeerRow& r : rows) {
    if (r.code == code && r.measured && std::isfinite(r.*field)) v.push_back(r.*field);
  }
  return v;
}

std::string mean_and_sd(const std::vector<double>& x, const char* unit) {
  if (x.empty()) return "-";
  char text[96];
  if (x.size() == 1) {
    std::snprintf(text, sizeof text, "%.4g %s (one run)", x[0], unit);
  } else {
    std::snprintf(text, sizeof text, "%.4g sd %.3g %s (%zu runs)", stats::mean_of(x), stats::sample_sd(x),
                  unit, x.size());
  }
  return text;
}

void print_comparison(const char* what, const char* unit, const std::vector<double>& b,
                      const std::vector<double>& l, double margin) {
  std::printf("%-10s ballast %s, liggghts %s\n", what, mean_and_sd(b, unit).c_str(),
              mean_and_sd(l, unit).c_str());
  if (b.size() < 2 || l.size() < 2) {
    std::printf("%-10s (Welch's test needs two runs of each code)\n", "");
    return;
  }
  const stats::TTestResult t = stats::welch_t_test(b, l);
  std::printf("%-10s ballast - liggghts %.3g %s, Welch t %.3f, df %.2f, p %.3g, 95%% CI [%.3g, %.3g]\n", "",
              t.difference, unit, t.t, t.df, t.p, t.ci_low, t.ci_high);
  const stats::EquivalenceResult e = stats::equivalence_test(t, margin);
  std::printf("%-10s TOST margin %.3g %s: p %.3g, 90%% CI [%.3g, %.3g], %s\n", "", margin, unit, e.p,
              e.ci_low, e.ci_high, e.equivalent ? "equivalent" : "equivalence not shown");
}

// Per seed, ballast's sphere-steps/s over LIGGGHTS's: the per-core ratio when each ran on one core.
void print_speed_ratio(const std::vector<PeerRow>& rows) {
  std::vector<double> ratios;
  for (const PeerRow& b : rows) {
    if (b.code != "ballast" || !(b.sphere_steps_per_s > 0.0)) continue;
    for (const PeerRow& l : rows) {
      if (l.code == "liggghts" && l.seed == b.seed && l.sphere_steps_per_s > 0.0) {
        ratios.push_back(b.sphere_steps_per_s / l.sphere_steps_per_s);
      }
    }
  }
  if (ratios.empty()) return;
  std::printf("speed      per-core ratio (ballast 1 thread / LIGGGHTS 1 rank, sphere-steps/s), per seed:");
  for (double r : ratios) std::printf(" %.2f", r);
  std::printf("; mean %.2f\n", stats::mean_of(ratios));
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// A cell as a number; empty (not measured) is NaN.
double number_cell(const std::string& text, std::size_t line, const std::string& column) {
  if (text.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0') {
    throw std::runtime_error("line " + std::to_string(line) + ": " + column + " '" + text +
                             "' is not a number");
  }
  return v;
}

}  // namespace

void print_peer_comparison(const std::vector<PeerRow>& rows, double size_margin) {
  const std::string b = "ballast", l = "liggghts";
  print_comparison("angle", "deg", values_of(rows, b, &PeerRow::angle_deg),
                   values_of(rows, l, &PeerRow::angle_deg), kAngleMarginDeg);
  print_comparison("slope fit", "deg", values_of(rows, b, &PeerRow::slope_fit_deg),
                   values_of(rows, l, &PeerRow::slope_fit_deg), kAngleMarginDeg);
  print_comparison("H", "m", values_of(rows, b, &PeerRow::apex_height),
                   values_of(rows, l, &PeerRow::apex_height), size_margin);
  print_speed_ratio(rows);
}

std::vector<PeerRow> read_peer_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
  const std::vector<std::string> header = cells_of(line);
  std::map<std::string, std::size_t> at;
  for (std::size_t k = 0; k < header.size(); ++k) at[header[k]] = k;
  for (const char* needed :
       {"code", "seed", "lift_speed", "restitution", "static_friction", "rolling_friction",
        "angle_of_repose_deg", "slope_fit_angle_deg", "apex_height", "sphere_steps_per_s"}) {
    if (!at.count(needed)) throw std::runtime_error(path + ": the header has no column '" + needed + "'");
  }
  std::vector<PeerRow> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> c = cells_of(line);
    if (c.size() != header.size()) {
      throw std::runtime_error(path + ": line " + std::to_string(number) + " has " +
                               std::to_string(c.size()) + " cells for " + std::to_string(header.size()) +
                               " columns");
    }
    auto value = [&](const char* column) { return number_cell(c[at[column]], number, column); };
    PeerRow r;
    r.condition = at.count("condition")
                      ? c[at["condition"]]
                      : std::string("lift ") + c[at["lift_speed"]] + " m/s, e " + c[at["restitution"]] +
                            ", mu_s " + c[at["static_friction"]] + ", mu_r " + c[at["rolling_friction"]];
    r.code = c[at["code"]];
    r.seed = static_cast<long>(value("seed"));
    r.angle_deg = value("angle_of_repose_deg");
    r.slope_fit_deg = value("slope_fit_angle_deg");
    r.apex_height = value("apex_height");
    r.sphere_steps_per_s = value("sphere_steps_per_s");
    r.measured = std::isfinite(r.angle_deg);
    rows.push_back(r);
  }
  return rows;
}

namespace {

// The conditions' differences taken together: their inverse-variance weighted mean (w = 1 / se^2 of each
// condition's Welch difference), its standard error 1 / sqrt(sum w), and t with the sum of the conditions'
// Welch degrees of freedom; the TOST at `margin` on the same. A difference common to every condition shows
// here before it shows in any one of them.
void print_pooled(const char* what, const char* unit, const std::vector<stats::TTestResult>& per_condition,
                  double margin) {
  double weights = 0.0, weighted = 0.0, df = 0.0;
  for (const stats::TTestResult& t : per_condition) {
    if (!(t.std_error > 0.0)) return;
    const double w = 1.0 / (t.std_error * t.std_error);
    weights += w;
    weighted += w * t.difference;
    df += t.df;
  }
  if (per_condition.size() < 2) return;
  stats::TTestResult pooled;
  pooled.difference = weighted / weights;
  pooled.std_error = 1.0 / std::sqrt(weights);
  pooled.t = pooled.difference / pooled.std_error;
  pooled.df = df;
  pooled.p = stats::t_two_sided_p(pooled.t, df);
  const double half = stats::t_quantile(0.975, df) * pooled.std_error;
  pooled.ci_low = pooled.difference - half;
  pooled.ci_high = pooled.difference + half;
  std::printf("%-10s ballast - liggghts %.3g %s over %zu conditions (inverse-variance weights), se %.3g, t %.3f, "
              "df %.1f, p %.3g, 95%% CI [%.3g, %.3g]\n",
              what, pooled.difference, unit, per_condition.size(), pooled.std_error, pooled.t, df, pooled.p,
              pooled.ci_low, pooled.ci_high);
  const stats::EquivalenceResult e = stats::equivalence_test(pooled, margin);
  std::printf("%-10s TOST margin %.3g %s: p %.3g, 90%% CI [%.3g, %.3g], %s\n", "", margin, unit, e.p, e.ci_low,
              e.ci_high, e.equivalent ? "equivalent" : "equivalence not shown");
}

}  // namespace

void print_study_summary(const std::vector<PeerRow>& rows, double size_margin) {
  std::vector<std::string> conditions;
  for (const PeerRow& r : rows) {
    if (std::find(conditions.begin(), conditions.end(), r.condition) == conditions.end())
      conditions.push_back(r.condition);
  }
  std::vector<stats::TTestResult> angles, heights;
  for (const std::string& condition : conditions) {
    std::vector<PeerRow> of;
    std::copy_if(rows.begin(), rows.end(), std::back_inserter(of),
                 [&](const PeerRow& r) { return r.condition == condition; });
    std::printf("\n%s\n", condition.c_str());
    print_peer_comparison(of, size_margin);
    const auto b_angle = values_of(of, "ballast", &PeerRow::angle_deg), l_angle = values_of(of, "liggghts", &PeerRow::angle_deg);
    const auto b_h = values_of(of, "ballast", &PeerRow::apex_height), l_h = values_of(of, "liggghts", &PeerRow::apex_height);
    if (b_angle.size() >= 2 && l_angle.size() >= 2) angles.push_back(stats::welch_t_test(b_angle, l_angle));
    if (b_h.size() >= 2 && l_h.size() >= 2) heights.push_back(stats::welch_t_test(b_h, l_h));
  }
  if (conditions.size() < 2) return;
  std::printf("\nall conditions\n");
  print_pooled("angle", "deg", angles, kAngleMarginDeg);
  print_pooled("H", "m", heights, size_margin);
}

}  // namespace ballast::bench
