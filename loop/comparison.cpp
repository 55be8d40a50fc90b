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

// The two observables a test measures independently (a heap's H and mean L, whose angle follows; a push's
// resistance at 2 mm and plateau): the likelihood's pair.
using Pair = std::array<Observable, 2>;

Eigen::Vector2d measured_pair(const Observations& t, const Pair& pick) { return {t[pick[0]], t[pick[1]]}; }

Eigen::Vector2d mean_pair(const std::vector<Observations>& tests, const Pair& pick) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const Observations& t : tests) m += measured_pair(t, pick);
  return m / static_cast<double>(tests.size());
}

// The pooled within-condition covariance of the pair, over conditions with two tests or more, and its
// degrees of freedom.
Eigen::Matrix2d pooled_covariance(const std::vector<const std::vector<Observations>*>& groups, const Pair& pick,
                                  double& df) {
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  df = 0.0;
  for (const auto* tests : groups) {
    if (tests->size() < 2) continue;
    const Eigen::Vector2d m = mean_pair(*tests, pick);
    for (const Observations& t : *tests) {
      const Eigen::Vector2d d = measured_pair(t, pick) - m;
      sum += d * d.transpose();
    }
    df += static_cast<double>(tests->size() - 1);
  }
  if (!(df > 0.0)) throw stats::InputError("no condition has two tests: the scatter of the observables is unknown");
  return sum / df;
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

// A knob's curve: the model's mean (H, mean L) in each condition at its three levels, and their noise. The
// curve between levels is Lagrange's quadratic; its noise at a value is that combination's (the levels
// taken as independent, which common seeds make conservative).
//
// A discrete knob's three "levels" are the declared protocol with fresh seeds (0), the predictions (1) and
// the alternative with the same fresh seeds (2). Its curve is the predictions plus a weight theta of the
// alternative's effect, the paired difference of levels 2 and 0: theta = 1 is the alternative.
struct Curve {
  std::array<double, 3> levels{};
  std::size_t declared_level = 1;
  bool discrete = false;
  std::vector<std::array<Eigen::Vector2d, 3>> model;
  std::vector<std::array<Eigen::Matrix2d, 3>> model_noise;

  std::array<double, 3> weights(double theta) const {
    if (discrete) return {-theta, 1.0, theta};
    return lagrange_weights(levels, theta);
  }
  Eigen::Vector2d at(std::size_t c, double theta) const {
    const std::array<double, 3> w = weights(theta);
    return w[0] * model[c][0] + w[1] * model[c][1] + w[2] * model[c][2];
  }
  Eigen::Matrix2d noise(std::size_t c, double theta) const {
    const std::array<double, 3> w = weights(theta);
    return w[0] * w[0] * model_noise[c][0] + w[1] * w[1] * model_noise[c][1] +
           w[2] * w[2] * model_noise[c][2];
  }
  // The sensitivity per unit of the knob: the secant through the two levels other than the declared one, so
  // that its noise is independent of the declared level's runs.
  Eigen::Vector2d secant(std::size_t c) const {
    const std::size_t lo = declared_level == 0 ? 1 : 0, hi = declared_level == 2 ? 1 : 2;
    return (model[c][hi] - model[c][lo]) / (levels[hi] - levels[lo]);
  }
};

// Everything one comparison shares: the measured means and their noise, and the free parameters'
// sensitivities (the model's own parameters allowed to move with a candidate), stacked over the conditions as
// (H, mean L) pairs.
struct Problem {
  std::vector<Eigen::Vector2d> measured;
  std::vector<Eigen::Matrix2d> lab_noise;
  Eigen::MatrixXd free;  // 2C x F: each free parameter's secant sensitivity

  std::size_t conditions() const { return measured.size(); }

  // -2 log likelihood, up to a constant, of the curve at theta over the conditions in `use`, with the free
  // parameters at their best (a weighted least-squares shift along their sensitivities), and that shift.
  double deviance(const Curve& curve, double theta, const std::vector<bool>& use,
                  Eigen::VectorXd* shift = nullptr) const {
    std::vector<std::size_t> rows;
    for (std::size_t c = 0; c < conditions(); ++c) {
      if (use[c]) rows.push_back(c);
    }
    const Eigen::Index n = static_cast<Eigen::Index>(2 * rows.size());
    Eigen::VectorXd e(n);
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n), f(n, free.cols());
    double log_det = 0.0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const std::size_t c = rows[k];
      const Eigen::Index r = static_cast<Eigen::Index>(2 * k);
      const Eigen::Matrix2d v = lab_noise[c] + curve.noise(c, theta);
      e.segment<2>(r) = measured[c] - curve.at(c, theta);
      w.block<2, 2>(r, r) = v.inverse();
      f.middleRows(r, 2) = free.middleRows(static_cast<Eigen::Index>(2 * c), 2);
      log_det += std::log(v.determinant());
    }
    double chi2 = e.dot(w * e);
    if (free.cols() > 0) {
      const Eigen::MatrixXd normal = f.transpose() * w * f;
      const Eigen::VectorXd best = normal.ldlt().solve(f.transpose() * w * e);
      chi2 -= best.dot(normal * best);
      if (shift) *shift = best;
    }
    return chi2 + log_det;
  }

  // The minimum over the range: a grid, then golden-section search in the best grid cell's neighbours.
  double best(const Curve& curve, const std::vector<bool>& use) const {
    const double low = curve.levels[0], high = curve.levels[2], step = (high - low) / kGrid;
    int argmin = 0;
    double least = std::numeric_limits<double>::max();
    for (int k = 0; k <= kGrid; ++k) {
      const double v = deviance(curve, low + k * step, use);
      if (v < least) {
        least = v;
        argmin = k;
      }
    }
    double a = low + std::max(0, argmin - 1) * step, b = low + std::min(kGrid, argmin + 1) * step;
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 60; ++it) {
      const double c = b - golden * (b - a), d = a + golden * (b - a);
      if (deviance(curve, c, use) < deviance(curve, d, use)) {
        b = d;
      } else {
        a = c;
      }
    }
    const double refined = 0.5 * (a + b);
    return deviance(curve, refined, use) < least ? refined : low + argmin * step;
  }

  // The score of the residuals at the declared values along a curve's sensitivity, with the free
  // parameters' directions projected out (the efficient score), and its information.
  void score(const Curve& curve, double& score, double& information) const {
    const Eigen::Index n = static_cast<Eigen::Index>(2 * conditions());
    Eigen::VectorXd e(n), g(n);
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t c = 0; c < conditions(); ++c) {
      const Eigen::Index r = static_cast<Eigen::Index>(2 * c);
      e.segment<2>(r) = measured[c] - curve.model[c][curve.declared_level];
      g.segment<2>(r) = curve.secant(c);
      w.block<2, 2>(r, r) = (lab_noise[c] + curve.model_noise[c][curve.declared_level]).inverse();
    }
    Eigen::MatrixXd projected = w;
    if (free.cols() > 0) {
      const Eigen::MatrixXd wf = w * free;
      projected -= wf * (free.transpose() * wf).ldlt().solve(wf.transpose());
    }
    score = g.dot(projected * e);
    information = g.dot(projected * g);
  }
};

}  // namespace

std::array<double, 3> knob_levels(const Knob& knob, double declared) {
  if (knob.discrete()) return {0.0, 0.0, 1.0};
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
        knob.discrete() ? 1
                        : static_cast<std::size_t>(std::find(levels.begin(), levels.end(), declared.front()) -
                                                   levels.begin());
    const std::size_t k = plan.knobs.size();
    plan.knobs.push_back(knob);
    plan.levels.push_back(levels);
    plan.declared_level.push_back(declared_level);
    for (std::size_t level = 0; level < 3; ++level) {
      if (level == declared_level) continue;
      for (const PredictionRun& run : predictions) {
        SensitivityRun s{k, level, run.condition, run.seed, with_knob(run.config, knob, levels[level])};
        // A discrete knob's two runs share fresh seeds, so that their difference is independent of the
        // predictions' noise, as a numeric knob's secant is.
        if (knob.discrete()) {
          s.seed += kAlternativeSeedOffset;
          s.config["seed"] = s.seed;
        }
        plan.runs.push_back(std::move(s));
      }
    }
  }
  return plan;
}

namespace {

// The directions the free parameters may move in, as columns over them (F x D). Where a calibration's fitted
// surface gives free parameters' gradients at the optimum, only along its solution set: locally the
// directions orthogonal to the gradient (D = F - 1; a free knob the surface does not hold counts as 0 in it),
// so that no shift undoes the angle the calibration fitted. Otherwise every direction (the identity).
Eigen::MatrixXd free_directions(const SensitivityPlan& plan, const std::vector<std::size_t>& free_knobs) {
  const Eigen::Index f = static_cast<Eigen::Index>(free_knobs.size());
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(f);
  for (Eigen::Index j = 0; j < f; ++j) {
    const std::optional<double>& g = plan.knobs[free_knobs[static_cast<std::size_t>(j)]].surface_gradient;
    if (g) gradient[j] = *g;
  }
  if (f == 0 || !(gradient.norm() > 0.0)) return Eigen::MatrixXd::Identity(f, f);
  // The last F - 1 columns of Q in gradient = Q R are an orthonormal basis of its orthogonal complement.
  const Eigen::MatrixXd column = gradient;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(column);
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(f, f);
  return q.rightCols(f - 1);
}

}  // namespace

Comparison compare_candidates(
    const std::vector<ConditionData>& conditions, const SensitivityPlan& plan,
    const std::vector<std::vector<std::array<std::vector<Observations>, 3>>>& predicted, double alpha,
    double power, const ObservableSet& observables) {
  Comparison out;
  out.notes = plan.notes;
  out.observables = observables;
  const Pair& pick = observables.independent;
  std::vector<const std::vector<Observations>*> lab, model;
  for (const ConditionData& c : conditions) {
    lab.push_back(&c.measured);
    model.push_back(&c.predicted);
  }
  double lab_df = 0.0, model_df = 0.0;
  const Eigen::Matrix2d lab_covariance = pooled_covariance(lab, pick, lab_df);
  const Eigen::Matrix2d model_covariance = pooled_covariance(model, pick, model_df);
  if (predicted.size() != plan.knobs.size())
    throw stats::InputError("the sensitivities do not match the plan");

  // Every knob's curve; the free ones (the model's own parameters) become the problem's free directions.
  std::vector<Curve> curves;
  for (std::size_t k = 0; k < plan.knobs.size(); ++k) {
    Curve curve;
    curve.levels = plan.levels[k];
    curve.declared_level = plan.declared_level[k];
    curve.discrete = plan.knobs[k].discrete();
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      std::array<Eigen::Vector2d, 3> means;
      std::array<Eigen::Matrix2d, 3> noise;
      for (std::size_t l = 0; l < 3; ++l) {
        const std::vector<Observations>& tests =
            l == plan.declared_level[k] ? conditions[c].predicted : predicted[k].at(c)[l];
        if (tests.empty()) {
          throw stats::InputError("condition '" + conditions[c].name + "': no run made its test with " +
                                  plan.knobs[k].name + " = " + std::to_string(curve.levels[l]));
        }
        means[l] = mean_pair(tests, pick);
        noise[l] = model_covariance / static_cast<double>(tests.size());
      }
      curve.model.push_back(means);
      curve.model_noise.push_back(noise);
    }
    curves.push_back(std::move(curve));
  }
  Problem problem;
  std::vector<std::size_t> free_knobs, candidate_knobs;
  for (std::size_t k = 0; k < plan.knobs.size(); ++k)
    (plan.knobs[k].free ? free_knobs : candidate_knobs).push_back(k);
  problem.free.resize(static_cast<Eigen::Index>(2 * conditions.size()),
                      static_cast<Eigen::Index>(free_knobs.size()));
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    problem.measured.push_back(mean_pair(conditions[c].measured, pick));
    problem.lab_noise.push_back(lab_covariance / static_cast<double>(conditions[c].measured.size()));
    for (std::size_t j = 0; j < free_knobs.size(); ++j) {
      problem.free.block<2, 1>(static_cast<Eigen::Index>(2 * c), static_cast<Eigen::Index>(j)) =
          curves[free_knobs[j]].secant(c);
    }
  }
  const Eigen::MatrixXd along = free_directions(plan, free_knobs);
  out.free_on_surface = along.cols() < static_cast<Eigen::Index>(free_knobs.size());
  problem.free = problem.free * along;
  // The score's noise is estimated from both scatters: Student's t with the smaller of their degrees of
  // freedom, less one per free direction (conservative), stands in for the normal reference.
  const double score_df = std::max(1.0, std::min(lab_df, model_df) - static_cast<double>(along.cols()));
  const double z_alpha =
      stats::t_quantile(1.0 - 0.5 * alpha / std::max<std::size_t>(1, candidate_knobs.size()), kNormalDf);
  const double z_power = stats::t_quantile(power, kNormalDf);
  const std::vector<bool> all(conditions.size(), true);

  for (std::size_t k : candidate_knobs) {
    const Curve& curve = curves[k];
    CandidateResult r;
    r.knob = plan.knobs[k];
    r.levels = curve.levels;
    r.declared = curve.levels[curve.declared_level];
    // A discrete alternative is one-sided too: its weight runs from 0 (declared) to 1.
    r.at_boundary = curve.declared_level != 1 || curve.discrete;
    r.best = problem.best(curve, all);
    r.chi2_declared = problem.deviance(curve, r.declared, all);
    Eigen::VectorXd shift;
    r.chi2_best = std::min(problem.deviance(curve, r.best, all, &shift), r.chi2_declared);
    if (shift.size() > 0) {
      const Eigen::VectorXd moved = along * shift;  // back from the free directions to the parameters
      for (Eigen::Index j = 0; j < moved.size(); ++j) r.free_shift.push_back(moved[j]);
    }
    r.interval_low = r.interval_high = r.best;
    const double step = (curve.levels[2] - curve.levels[0]) / kGrid;
    for (int g = 0; g <= kGrid; ++g) {
      const double theta = curve.levels[0] + g * step;
      if (problem.deviance(curve, theta, all) - r.chi2_best <= 3.841) {
        r.interval_low = std::min(r.interval_low, theta);
        r.interval_high = std::max(r.interval_high, theta);
      }
    }
    // The evidence is a score test: the residuals at the declared values projected on the knob's
    // sensitivity (the free parameters' directions taken out first). The secant is independent of the
    // declared level's runs, so under the null the score is standard normal whatever the sensitivity's noise
    // (a curve fitted through three noisy means would find a value that fits their noise). At an end of the
    // range the knob moves one way only and the test is one-sided (the 50:50 mixture of Self & Liang 1987).
    double score = 0.0, information = 0.0;
    problem.score(curve, score, information);
    const double z = information > 0.0 ? score / std::sqrt(information) : 0.0;
    r.evidence = z * z;
    const double upper = stats::t_upper_tail(z, score_df);  // P(T > z)
    const std::size_t d = curve.declared_level;
    r.p = d == 0 || curve.discrete ? upper : d == 2 ? 1.0 - upper : stats::t_two_sided_p(z, score_df);
    r.detectable_change = information > 0.0 ? (z_alpha + z_power) / std::sqrt(information)
                                            : std::numeric_limits<double>::infinity();
    // Leave one condition out: the knob (and the free parameters) fitted to the others predict it.
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      std::vector<bool> one(conditions.size(), false), others(conditions.size(), true);
      one[c] = true;
      others[c] = false;
      r.held_out_before += problem.deviance(curve, r.declared, one);
      r.held_out_after +=
          problem.deviance(curve, conditions.size() > 1 ? problem.best(curve, others) : r.best, one);
    }
    out.candidates.push_back(r);
  }
  for (std::size_t j : free_knobs) out.free.push_back(plan.knobs[j]);

  const std::size_t candidates = out.candidates.size();
  std::vector<double> p;
  for (const CandidateResult& r : out.candidates) p.push_back(r.p);
  const std::vector<double> adjusted = stats::holm_adjusted(p);
  for (std::size_t k = 0; k < candidates; ++k) {
    CandidateResult& r = out.candidates[k];
    r.p_holm = adjusted[k];
    // Among the candidates that show an effect, the one whose fit within its range explains most: a knob
    // whose noisy sensitivity happens to point along the residual cannot reach it within its range.
    r.significant = r.p_holm < alpha && r.chi2_best < r.chi2_declared;
    // A discrete alternative is added whole, so it counts only where the data hold it whole: a weight whose
    // interval stops short of 1 points the right way but overshoots (a part of it, or another effect).
    if (r.significant && r.knob.discrete() && r.interval_high < 1.0) {
      r.significant = false;
      std::ostringstream note;
      note << r.knob.name << ": its effect points along the residual (p " << r.p_holm
           << " Holm), but its weight " << r.best << " [" << r.interval_low << ", " << r.interval_high
           << "] stops short of the alternative whole, so it is not named";
      out.notes.push_back(note.str());
    }
    if (r.significant && (!out.named || r.chi2_best < out.candidates[*out.named].chi2_best)) out.named = k;
  }
  std::ostringstream verdict;
  if (out.named) {
    const CandidateResult& n = out.candidates[*out.named];
    for (std::size_t k = 0; k < candidates; ++k) {
      if (k != *out.named && out.candidates[k].significant && out.candidates[k].chi2_best - n.chi2_best < 2.0)
        out.indistinguishable.push_back(k);
    }
    if (n.knob.discrete()) {
      out.notes.push_back(n.knob.name + " is taken as its patch gives it; its own settings are not fitted here: a "
                          "loop with the patch in the model and a setting as a knob fits one");
      verdict << "missing effect: " << n.knob.name << " (an alternative to what is declared), its effect's weight "
              << n.best << " [" << n.interval_low << ", " << n.interval_high << "] (1: the alternative whole)";
    } else {
      verdict << "missing effect: " << n.knob.name << " (" << n.knob.pointer << (n.knob.scale ? ", a factor" : "")
              << ") " << n.best << " [" << n.interval_low << ", " << n.interval_high << "], declared "
              << n.declared;
    }
    verdict << "; evidence " << n.evidence << " (p " << n.p_holm << " Holm)";
    if (!out.indistinguishable.empty()) {
      verdict << "; these data cannot tell it from";
      for (std::size_t k : out.indistinguishable) verdict << " " << out.candidates[k].knob.name;
      verdict << " (a condition that moves them differently would: " << out.observables.separating_tests << ")";
    }
  } else {
    verdict << "no missing effect detectable with these data; the smallest changes they could show:";
    for (const CandidateResult& r : out.candidates) {
      verdict << " " << r.knob.name << " +-" << r.detectable_change
              << (r.knob.scale ? " (on the factor 1)" : r.knob.discrete() ? " (of its effect's weight)" : "") << ";";
    }
  }
  out.verdict = verdict.str();
  return out;
}

double effect_value(const CandidateResult& r) { return r.knob.discrete() ? 1.0 : r.best; }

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
         {"free_shift", r.free_shift},
         {"moves", r.knob.moves}});
    if (r.knob.discrete()) {
      candidates.back()["alternative"] = r.knob.alternative;
      candidates.back()["added"] = effect_value(r);
    }
  }
  json named = comparison.named ? json(comparison.candidates[*comparison.named].knob.name) : json(nullptr);
  json tied = json::array();
  for (std::size_t k : comparison.indistinguishable) tied.push_back(comparison.candidates[k].knob.name);
  json free = json::array();
  for (const Knob& k : comparison.free) {
    free.push_back({{"name", k.name}, {"pointer", k.pointer}, {"range", {k.low, k.high}}});
    if (k.surface_gradient) free.back()["surface_gradient"] = *k.surface_gradient;
  }
  json out = {{"candidates", candidates},
              {"free", free},
              {"named", named},
              {"indistinguishable", tied},
              {"verdict", comparison.verdict},
              {"notes", comparison.notes},
              {"method",
               "each knob at three values (declared and two more), the same seeds; a discrete alternative "
               "and the declared protocol once more, both with fresh seeds, its curve the weight of their "
               "difference; " +
                   comparison.observables.independent_name +
                   " of every condition at once, their covariance from both scatters; a score test of the residuals along the "
               "knob's sensitivity with the free parameters' directions projected out (one-sided at an end of "
               "the range), Holm over the candidates; the value and its interval from the likelihood of the "
               "curve through the three levels, the free parameters at their best"}};
  if (!comparison.free.empty()) {
    out["free_moves"] = comparison.free_on_surface
                            ? "jointly along the calibration's solution set: orthogonal to its fitted surface's "
                              "gradient at the optimum, so the calibrated angle stays"
                            : "jointly, by their local sensitivities, within their ranges";
  }
  return out;
}

}  // namespace ballast::loop
