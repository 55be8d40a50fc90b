#include "loop/lateral_rounds.hpp"

#include <algorithm>
#include <cmath>

namespace ballast::loop {

using nlohmann::json;

namespace {

constexpr double kReadingAt = 0.002;  // m: the resistance at 2 mm

// y at x by linear interpolation between the points (xs rising; equal neighbours take the first's y), or
// none outside them.
std::optional<double> linear_at(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty() || x < xs.front() || x > xs.back()) return std::nullopt;
  const std::size_t k = static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), x) - xs.begin());
  if (k == 0) return ys.front();
  if (xs[k] == xs[k - 1]) return ys[k - 1];
  const double t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + t * (ys[k] - ys[k - 1]);
}

// The curve's samples by rising displacement: they are means over stretches of the push, in time order.
struct SortedCurve {
  std::vector<double> displacement, force;
  explicit SortedCurve(const std::vector<engine::LateralSample>& curve) {
    std::vector<std::pair<double, double>> points;
    points.reserve(curve.size());
    for (const engine::LateralSample& s : curve) points.emplace_back(s.displacement, s.lateral_force);
    std::sort(points.begin(), points.end());
    for (const auto& [d, f] : points) {
      displacement.push_back(d);
      force.push_back(f);
    }
  }
  std::optional<double> at(double x) const { return linear_at(displacement, force, x); }
};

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
  return SortedCurve(curve).at(displacement);
}

std::vector<RoundComparison> compare_rounds(const engine::LateralResult& result, const scene::MeasuredRounds& rounds,
                                            const json& run_config) {
  std::optional<double> simulated_at_2mm;
  for (const engine::LateralReading& r : result.readings) {
    if (std::abs(r.displacement - kReadingAt) < 1e-12 && r.samples > 0) simulated_at_2mm = r.force;
  }
  const SortedCurve curve(result.curve);
  if (!simulated_at_2mm) simulated_at_2mm = curve.at(kReadingAt);

  std::vector<RoundComparison> out;
  for (const scene::MeasuredRound& round : rounds.rounds) {
    RoundComparison c;
    c.label = round.label;
    c.condition = round.condition;
    c.differing_fields = differing_fields(round.config, run_config);
    double sum = 0.0;
    for (std::size_t k = 0; k < round.displacement_m.size(); ++k) {
      const std::optional<double> simulated = curve.at(round.displacement_m[k]);
      if (!simulated) continue;
      if (c.points == 0) c.from_m = round.displacement_m[k];
      c.to_m = round.displacement_m[k];
      sum += (*simulated - round.force_n[k]) * (*simulated - round.force_n[k]);
      ++c.points;
    }
    if (c.points > 0) c.rmse_n = std::sqrt(sum / static_cast<double>(c.points));
    c.measured_at_2mm_n = linear_at(round.displacement_m, round.force_n, kReadingAt);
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
