#include "loop/lateral_rounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ballast::loop {

using nlohmann::json;

namespace {

constexpr double kReadingAt = 0.002;  // m: the resistance at 2 mm

std::optional<double> round_force_at(const scene::MeasuredRound& round, double displacement) {
  const std::vector<double>& d = round.displacement_m;
  if (d.empty() || displacement < d.front() || displacement > d.back()) return std::nullopt;
  const auto upper = std::lower_bound(d.begin(), d.end(), displacement);
  const std::size_t k = static_cast<std::size_t>(upper - d.begin());
  if (k == 0) return round.force_n.front();
  const double t = (displacement - d[k - 1]) / (d[k] - d[k - 1]);
  return round.force_n[k - 1] + t * (round.force_n[k] - round.force_n[k - 1]);
}

// The round's declared values that the run's config does not share (a field it leaves out takes the schema's
// default, which this does not know, and is not counted).
std::vector<std::string> differing_fields(const json& round_config, const json& run_config) {
  std::vector<std::string> out;
  const json declared = round_config.flatten(), run = run_config.flatten();
  for (const auto& [pointer, value] : declared.items()) {
    if (run.contains(pointer) && run.at(pointer) != value) out.push_back(pointer);
  }
  return out;
}

}  // namespace

std::optional<double> curve_force_at(const std::vector<engine::LateralSample>& curve, double displacement) {
  if (curve.empty()) return std::nullopt;
  // Samples are means over stretches of the push, in time order; sorted by displacement for the look-up.
  std::vector<std::pair<double, double>> points;
  points.reserve(curve.size());
  for (const engine::LateralSample& s : curve) points.emplace_back(s.displacement, s.lateral_force);
  std::sort(points.begin(), points.end());
  if (displacement < points.front().first || displacement > points.back().first) return std::nullopt;
  const auto upper = std::lower_bound(points.begin(), points.end(), std::make_pair(displacement, -std::numeric_limits<double>::infinity()));
  if (upper == points.begin()) return points.front().second;
  const auto lower = upper - 1;
  if (upper == points.end() || upper->first == lower->first) return lower->second;
  const double t = (displacement - lower->first) / (upper->first - lower->first);
  return lower->second + t * (upper->second - lower->second);
}

std::vector<RoundComparison> compare_rounds(const engine::LateralResult& result, const scene::MeasuredRounds& rounds,
                                            const json& run_config) {
  std::optional<double> simulated_at_2mm;
  for (const engine::LateralReading& r : result.readings) {
    if (std::abs(r.displacement - kReadingAt) < 1e-12 && r.samples > 0) simulated_at_2mm = r.force;
  }
  if (!simulated_at_2mm) simulated_at_2mm = curve_force_at(result.curve, kReadingAt);

  std::vector<RoundComparison> out;
  for (const scene::MeasuredRound& round : rounds.rounds) {
    RoundComparison c;
    c.label = round.label;
    c.condition = round.condition;
    c.differing_fields = differing_fields(round.config, run_config);
    double sum = 0.0;
    for (std::size_t k = 0; k < round.displacement_m.size(); ++k) {
      const std::optional<double> simulated = curve_force_at(result.curve, round.displacement_m[k]);
      if (!simulated) continue;
      if (c.points == 0) c.from_m = round.displacement_m[k];
      c.to_m = round.displacement_m[k];
      sum += (*simulated - round.force_n[k]) * (*simulated - round.force_n[k]);
      ++c.points;
    }
    if (c.points > 0) c.rmse_n = std::sqrt(sum / static_cast<double>(c.points));
    c.measured_at_2mm_n = round_force_at(round, kReadingAt);
    c.simulated_at_2mm_n = simulated_at_2mm;
    out.push_back(std::move(c));
  }
  return out;
}

json rounds_json(const scene::MeasuredRounds& rounds, const std::vector<RoundComparison>& comparisons) {
  const auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(); };
  json list = json::array();
  for (std::size_t k = 0; k < comparisons.size(); ++k) {
    const RoundComparison& c = comparisons[k];
    const scene::MeasuredRound& round = rounds.rounds.at(k);
    json at_2mm = {{"measured", optional(c.measured_at_2mm_n)}, {"simulated", optional(c.simulated_at_2mm_n)}};
    if (c.measured_at_2mm_n && c.simulated_at_2mm_n) {
      at_2mm["difference"] = *c.simulated_at_2mm_n - *c.measured_at_2mm_n;
      at_2mm["ratio"] = *c.measured_at_2mm_n != 0.0 ? json(*c.simulated_at_2mm_n / *c.measured_at_2mm_n) : json();
    }
    list.push_back({{"test", c.label},
                    {"condition", c.condition},
                    {"notes", round.notes},
                    {"displacement", round.displacement_m},
                    {"force", round.force_n},
                    {"points_compared", c.points},
                    {"compared_from", c.points > 0 ? json(c.from_m) : json()},
                    {"compared_to", c.points > 0 ? json(c.to_m) : json()},
                    {"rmse", optional(c.rmse_n)},
                    {"resistance_at_2mm", at_2mm},
                    {"differing_fields", c.differing_fields}});
  }
  return {{"what", "measured rounds beside the simulated curve: per round, the root-mean-square difference of the "
                   "lateral force (N) over the round's readings within the curve's span (the curve interpolated "
                   "linearly), and the resistance at 2 mm (the round interpolated; the simulation's reading, a "
                   "straight-line fit). Displacements in m, forces in N per sleeper. differing_fields: what the "
                   "round declares that this run did otherwise."},
          {"source", rounds.source},
          {"units_in_file", {{"length", rounds.units}, {"force", rounds.force_units}}},
          {"rounds", std::move(list)}};
}

}  // namespace ballast::loop
