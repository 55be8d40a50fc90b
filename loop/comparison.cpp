#include "loop/comparison.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "stats/distributions.hpp"
#include "stats/errors.hpp"
#include "stats/hypothesis_tests.hpp"

namespace ballast::loop {

using nlohmann::json;

namespace {

constexpr double kNormalDf = 1e7;  // Student's t with these degrees of freedom is the normal distribution
constexpr int kGrid = 400;

// The measured quantities a heap gives independently: H and the mean L (the angle follows from them).
Eigen::Vector2d measured_pair(const HeapObservables& h) {
  return {h[Observable::Height], h[Observable::MeanRadius]};
}

Eigen::Vector2d mean_pair(const std::vector<HeapObservables>& heaps) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const HeapObservables& h : heaps) m += measured_pair(h);
  return m / static_cast<double>(heaps.size());
}

// The pooled within-condition covariance of (H, mean L), over conditions with two heaps or more, and its
// degrees of freedom.
Eigen::Matrix2d pooled_covariance(const std::vector<const std::vector<HeapObservables>*>& groups,
                                  double& df) {
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  df = 0.0;
  for (const auto* heaps : groups) {
    if (heaps->size() < 2) continue;
    const Eigen::Vector2d m = mean_pair(*heaps);
    for (const HeapObservables& h : *heaps) {
      const Eigen::Vector2d d = measured_pair(h) - m;
      sum += d * d.transpose();
    }
    df += static_cast<double>(heaps->size() - 1);
  }
  if (!(df > 0.0)) throw stats::InputError("no condition has two heaps: the scatter of H and L is unknown");
  return sum / df;
}

// Lagrange's quadratic through three points, evaluated at x.
Eigen::Vector2d quadratic(const std::array<double, 3>& x, const std::array<Eigen::Vector2d, 3>& y,
                          double at) {
  Eigen::Vector2d value = Eigen::Vector2d::Zero();
  for (int i = 0; i < 3; ++i) {
    double weight = 1.0;
    for (int j = 0; j < 3; ++j) {
      if (j != i) weight *= (at - x[j]) / (x[i] - x[j]);
    }
    value += weight * y[i];
  }
  return value;
}

// Lagrange's weights of the three levels at x.
std::array<double, 3> lagrange_weights(const std::array<double, 3>& x, double at) {
  std::array<double, 3> w{};
  for (int i = 0; i < 3; ++i) {
    w[i] = 1.0;
    for (int j = 0; j < 3; ++j) {
      if (j != i) w[i] *= (at - x[j]) / (x[i] - x[j]);
    }
  }
  return w;
}

// One knob's fitting problem: each condition's measured mean and its noise, the model's means at the three
// levels and theirs. The model's curve is a combination of three noisy means, so its noise at a value of the
// knob is that combination's (the levels taken as independent, which common seeds make conservative); the
// deviance carries the log-determinant so that a value is not preferred for its wider noise.
struct KnobFit {
  std::array<double, 3> levels{};
  std::vector<Eigen::Vector2d> measured;
  std::vector<Eigen::Matrix2d> lab_noise;                   // covariance of the measured mean
  std::vector<std::array<Eigen::Matrix2d, 3>> model_noise;  // covariance of each level's mean
  std::vector<std::array<Eigen::Vector2d, 3>> model;

  Eigen::Matrix2d noise(std::size_t c, double theta) const {
    const std::array<double, 3> w = lagrange_weights(levels, theta);
    Eigen::Matrix2d v = lab_noise[c];
    for (int l = 0; l < 3; ++l) v += w[l] * w[l] * model_noise[c][l];
    return v;
  }
  // The residual's chi-square in condition c.
  double term(double theta, std::size_t c) const {
    const Eigen::Vector2d r = measured[c] - quadratic(levels, model[c], theta);
    return r.dot(noise(c, theta).inverse() * r);
  }
  // -2 log likelihood up to a constant, over the conditions but `skip`.
  double chi2(double theta, std::size_t skip = std::numeric_limits<std::size_t>::max()) const {
    double sum = 0.0;
    for (std::size_t c = 0; c < measured.size(); ++c) {
      if (c != skip) sum += term(theta, c) + std::log(noise(c, theta).determinant());
    }
    return sum;
  }
  // The minimum over the range: a grid, then golden-section search in the best grid cell's neighbours.
  double best(std::size_t skip = std::numeric_limits<std::size_t>::max()) const {
    const double low = levels[0], high = levels[2], step = (high - low) / kGrid;
    int argmin = 0;
    double least = std::numeric_limits<double>::max();
    for (int k = 0; k <= kGrid; ++k) {
      const double v = chi2(low + k * step, skip);
      if (v < least) {
        least = v;
        argmin = k;
      }
    }
    double a = low + std::max(0, argmin - 1) * step, b = low + std::min(kGrid, argmin + 1) * step;
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 60; ++it) {
      const double c = b - golden * (b - a), d = a + golden * (b - a);
      if (chi2(c, skip) < chi2(d, skip)) {
        b = d;
      } else {
        a = c;
      }
    }
    const double refined = 0.5 * (a + b);
    return chi2(refined, skip) < least ? refined : low + argmin * step;
  }
};

}  // namespace

std::array<double, 3> knob_levels(const Knob& knob, double declared) {
  const double span = knob.high - knob.low, tolerance = 1e-9 * span;
  if (declared < knob.low - tolerance || declared > knob.high + tolerance) {
    std::ostringstream m;
    m << "knob " << knob.pointer << ": the declared value " << declared << " is outside its range ["
      << knob.low << ", " << knob.high << "]";
    throw stats::InputError(m.str());
  }
  const double middle = 0.5 * (knob.low + knob.high);
  if (std::abs(declared - knob.low) <= tolerance) return {declared, middle, knob.high};
  if (std::abs(declared - knob.high) <= tolerance) return {knob.low, middle, declared};
  return {knob.low, declared, knob.high};
}

SensitivityPlan plan_sensitivities(const std::vector<PredictionRun>& predictions,
                                   const std::vector<Knob>& knobs) {
  SensitivityPlan plan;
  for (const Knob& knob : knobs) {
    std::vector<double> declared;
    for (const PredictionRun& run : predictions) declared.push_back(declared_value(knob, run.config));
    if (declared.empty()) continue;
    if (std::any_of(declared.begin(), declared.end(), [&](double d) { return d != declared.front(); })) {
      plan.notes.push_back(knob.name + " (" + knob.pointer +
                           ") is declared differently in different conditions: " +
                           "a covariate of these data, not a candidate");
      continue;
    }
    const std::array<double, 3> levels = knob_levels(knob, declared.front());
    const std::size_t declared_level =
        static_cast<std::size_t>(std::find(levels.begin(), levels.end(), declared.front()) - levels.begin());
    const std::size_t k = plan.knobs.size();
    plan.knobs.push_back(knob);
    plan.levels.push_back(levels);
    plan.declared_level.push_back(declared_level);
    for (std::size_t level = 0; level < 3; ++level) {
      if (level == declared_level) continue;
      for (const PredictionRun& run : predictions) {
        plan.runs.push_back({k, level, run.condition, run.seed, with_knob(run.config, knob, levels[level])});
      }
    }
  }
  return plan;
}

Comparison compare_candidates(
    const std::vector<ConditionData>& conditions, const SensitivityPlan& plan,
    const std::vector<std::vector<std::array<std::vector<HeapObservables>, 3>>>& predicted, double alpha,
    double power) {
  Comparison out;
  out.notes = plan.notes;
  std::vector<const std::vector<HeapObservables>*> lab, model;
  for (const ConditionData& c : conditions) {
    lab.push_back(&c.measured);
    model.push_back(&c.predicted);
  }
  double lab_df = 0.0, model_df = 0.0;
  const Eigen::Matrix2d lab_covariance = pooled_covariance(lab, lab_df);
  const Eigen::Matrix2d model_covariance = pooled_covariance(model, model_df);
  // The score's noise is estimated from both scatters: Student's t with the smaller of their degrees of
  // freedom (conservative) stands in for the normal reference.
  const double score_df = std::min(lab_df, model_df);
  const std::size_t candidates = plan.knobs.size();
  if (predicted.size() != candidates) throw stats::InputError("the sensitivities do not match the plan");
  const double z_alpha =
      stats::t_quantile(1.0 - 0.5 * alpha / std::max<std::size_t>(1, candidates), kNormalDf);
  const double z_power = stats::t_quantile(power, kNormalDf);

  for (std::size_t k = 0; k < candidates; ++k) {
    KnobFit fit;
    fit.levels = plan.levels[k];
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      const double n_lab = static_cast<double>(conditions[c].measured.size());
      fit.measured.push_back(mean_pair(conditions[c].measured));
      fit.lab_noise.push_back(lab_covariance / n_lab);
      std::array<Eigen::Vector2d, 3> means;
      std::array<Eigen::Matrix2d, 3> noise;
      for (std::size_t l = 0; l < 3; ++l) {
        const std::vector<HeapObservables>& heaps =
            l == plan.declared_level[k] ? conditions[c].predicted : predicted[k].at(c)[l];
        if (heaps.empty()) {
          throw stats::InputError("condition '" + conditions[c].name + "': no heap with " +
                                  plan.knobs[k].name + " = " + std::to_string(fit.levels[l]));
        }
        means[l] = mean_pair(heaps);
        noise[l] = model_covariance / static_cast<double>(heaps.size());
      }
      fit.model.push_back(means);
      fit.model_noise.push_back(noise);
    }
    CandidateResult r;
    r.knob = plan.knobs[k];
    r.levels = fit.levels;
    r.declared = fit.levels[plan.declared_level[k]];
    r.at_boundary = plan.declared_level[k] != 1;
    r.best = fit.best();
    r.chi2_declared = fit.chi2(r.declared);
    r.chi2_best = std::min(fit.chi2(r.best), r.chi2_declared);
    r.interval_low = r.interval_high = r.best;
    const double step = (fit.levels[2] - fit.levels[0]) / kGrid;
    for (int g = 0; g <= kGrid; ++g) {
      const double theta = fit.levels[0] + g * step;
      if (fit.chi2(theta) - r.chi2_best <= 3.841) {
        r.interval_low = std::min(r.interval_low, theta);
        r.interval_high = std::max(r.interval_high, theta);
      }
    }
    // The evidence is a score test: the residuals at the declared value projected on the knob's sensitivity,
    // the secant through the two other levels. The secant is independent of the declared level's runs, so
    // under the null the score is standard normal whatever the noise of the sensitivity (a fitted curve
    // through three noisy means would find a value that fits their noise). At an end of the range the knob
    // moves one way only and the test is one-sided (the 50:50 mixture of Self & Liang 1987).
    const std::size_t d = plan.declared_level[k];
    const std::size_t lo = d == 0 ? 1 : 0, hi = d == 2 ? 1 : 2;
    double score = 0.0, information = 0.0;
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      const Eigen::Vector2d g = (fit.model[c][hi] - fit.model[c][lo]) / (fit.levels[hi] - fit.levels[lo]);
      const Eigen::Matrix2d inverse = (fit.lab_noise[c] + fit.model_noise[c][d]).inverse();
      score += g.dot(inverse * (fit.measured[c] - fit.model[c][d]));
      information += g.dot(inverse * g);
    }
    const double z = information > 0.0 ? score / std::sqrt(information) : 0.0;
    r.evidence = z * z;
    const double upper = stats::t_upper_tail(z, score_df);  // P(T > z)
    r.p = d == 0 ? upper : d == 2 ? 1.0 - upper : stats::t_two_sided_p(z, score_df);
    r.detectable_change = information > 0.0 ? (z_alpha + z_power) / std::sqrt(information)
                                            : std::numeric_limits<double>::infinity();
    // Leave one condition out: the knob fitted to the others predicts it.
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      r.held_out_before += fit.term(r.declared, c);
      r.held_out_after += fit.term(conditions.size() > 1 ? fit.best(c) : r.best, c);
    }
    out.candidates.push_back(r);
  }

  std::vector<double> p;
  for (const CandidateResult& r : out.candidates) p.push_back(r.p);
  const std::vector<double> adjusted = stats::holm_adjusted(p);
  for (std::size_t k = 0; k < candidates; ++k) {
    CandidateResult& r = out.candidates[k];
    r.p_holm = adjusted[k];
    r.significant = r.p_holm < alpha;
    // Among the candidates that show an effect, the one whose fit within its range explains most: a knob
    // whose noisy sensitivity happens to point along the residual cannot reach it within its range.
    r.significant = r.significant && r.chi2_best < r.chi2_declared;
    if (r.significant && (!out.named || r.chi2_best < out.candidates[*out.named].chi2_best)) out.named = k;
  }
  std::ostringstream verdict;
  if (out.named) {
    const CandidateResult& n = out.candidates[*out.named];
    for (std::size_t k = 0; k < candidates; ++k) {
      if (k != *out.named && out.candidates[k].significant && out.candidates[k].chi2_best - n.chi2_best < 2.0)
        out.indistinguishable.push_back(k);
    }
    verdict << "missing effect: " << n.knob.name << " (" << n.knob.pointer
            << (n.knob.scale ? ", a factor" : "") << ") " << n.best << " [" << n.interval_low << ", "
            << n.interval_high << "], declared " << n.declared << "; evidence " << n.evidence << " (p "
            << n.p_holm << " Holm)";
    if (!out.indistinguishable.empty()) {
      verdict << "; these data cannot tell it from";
      for (std::size_t k : out.indistinguishable) verdict << " " << out.candidates[k].knob.name;
      verdict << " (a condition that moves them differently would: another lift speed, H and L apart)";
    }
  } else {
    verdict << "no missing effect detectable with these data; the smallest changes they could show:";
    for (const CandidateResult& r : out.candidates) {
      verdict << " " << r.knob.name << " " << (r.knob.scale ? "x" : "+-") << r.detectable_change << ";";
    }
  }
  out.verdict = verdict.str();
  return out;
}

json comparison_json(const Comparison& comparison) {
  json candidates = json::array();
  for (const CandidateResult& r : comparison.candidates) {
    candidates.push_back(
        {{"name", r.knob.name},
         {"pointer", r.knob.pointer},
         {"scale", r.knob.scale},
         {"range", {r.knob.low, r.knob.high}},
         {"levels", r.levels},
         {"declared", r.declared},
         {"best", r.best},
         {"interval", {r.interval_low, r.interval_high}},
         {"chi2_declared", r.chi2_declared},
         {"chi2_best", r.chi2_best},
         {"evidence", r.evidence},
         {"at_boundary", r.at_boundary},
         {"p", r.p},
         {"p_holm", r.p_holm},
         {"significant", r.significant},
         {"detectable_change", std::isfinite(r.detectable_change) ? json(r.detectable_change) : json()},
         {"held_out_chi2_before", r.held_out_before},
         {"held_out_chi2_after", r.held_out_after},
         {"moves", r.knob.moves}});
  }
  json named = comparison.named ? json(comparison.candidates[*comparison.named].knob.name) : json(nullptr);
  json tied = json::array();
  for (std::size_t k : comparison.indistinguishable) tied.push_back(comparison.candidates[k].knob.name);
  return {{"candidates", candidates},
          {"named", named},
          {"indistinguishable", tied},
          {"verdict", comparison.verdict},
          {"notes", comparison.notes},
          {"method",
           "each knob at three values (declared and two more), the same seeds; H and mean L of every "
           "condition at once, their covariance from both scatters; a score test of the residuals "
           "along the knob's sensitivity (one-sided at an end of the range), Holm over the "
           "candidates; the value and its interval from the likelihood of the curve through the "
           "three levels"}};
}

}  // namespace ballast::loop
