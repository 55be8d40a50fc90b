#include "loop/residuals.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "stats/distributions.hpp"
#include "stats/errors.hpp"
#include "stats/hypothesis_tests.hpp"

namespace ballast::loop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Degrees of freedom that stand for the normal distribution.
constexpr double kNormalDf = 1e7;

std::vector<double> values(const std::vector<Observations>& heaps, Observable o) {
  std::vector<double> v;
  for (const Observations& h : heaps) v.push_back(h[o]);
  return v;
}

// The pooled within-condition variance of one kind of heap (measured or predicted) for one observable, and
// its degrees of freedom, over the conditions with at least two heaps.
std::pair<double, double> pooled_variance(const std::vector<ConditionData>& conditions, Observable o,
                                          bool measured) {
  double sum_squares = 0.0, df = 0.0;
  for (const ConditionData& c : conditions) {
    const std::vector<double> v = values(measured ? c.measured : c.predicted, o);
    if (v.size() < 2) continue;
    const double sd = stats::sample_sd(v);
    sum_squares += sd * sd * static_cast<double>(v.size() - 1);
    df += static_cast<double>(v.size() - 1);
  }
  return {df > 0.0 ? sum_squares / df : kNaN, df};
}

MeanVariance mean_variance(const std::vector<double>& v, const std::pair<double, double>& pooled) {
  MeanVariance m;
  const double n = static_cast<double>(v.size());
  if (v.size() >= 2) {
    const double sd = stats::sample_sd(v);
    m.variance = sd * sd / n;
    m.df = n - 1.0;
  } else {
    m.variance = pooled.first / n;
    m.df = pooled.second;
    m.pooled = true;
  }
  return m;
}

// A linear combination sum a_c r_c of independent residuals: its variance and Satterthwaite's degrees of
// freedom from the parts (each variance of a mean with its own df).
struct Contrast {
  double estimate = 0.0, variance = 0.0, df = 0.0;
};

Contrast contrast(const std::vector<const Residual*>& r, const std::vector<double>& a) {
  Contrast c;
  double denominator = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    c.estimate += a[k] * r[k]->residual;
    for (const MeanVariance* part : {&r[k]->measured_noise, &r[k]->predicted_noise}) {
      const double v = a[k] * a[k] * part->variance;
      c.variance += v;
      denominator += v * v / part->df;
    }
  }
  c.df = denominator > 0.0 ? c.variance * c.variance / denominator : kNormalDf;
  return c;
}

double two_sided_p(double estimate, double variance, double df) {
  if (!(variance > 0.0)) return estimate == 0.0 ? 1.0 : 0.0;
  return stats::t_two_sided_p(estimate / std::sqrt(variance), df);
}

ResidualTest contrast_test(const std::string& kind, const std::string& covariate, Observable o,
                           const Contrast& c) {
  ResidualTest t;
  t.kind = kind;
  t.covariate = covariate;
  t.observable = o;
  t.estimate = c.estimate;
  t.standard_error = std::sqrt(c.variance);
  t.df = c.df;
  t.p = two_sided_p(c.estimate, c.variance, c.df);
  return t;
}

}  // namespace

ResidualReport analyse_residuals(const std::vector<ConditionData>& conditions, double alpha, double power,
                                 const ObservableSet& observables) {
  if (!(alpha > 0.0 && alpha < 0.5)) throw stats::InputError("alpha must be in (0, 0.5)");
  if (!(power > 0.0 && power < 1.0)) throw stats::InputError("power must be in (0, 1)");
  if (conditions.empty()) throw stats::InputError("no condition to compare");
  for (const ConditionData& c : conditions) {
    if (c.measured.empty()) throw stats::InputError("condition '" + c.name + "': no measured test");
    if (c.predicted.empty()) throw stats::InputError("condition '" + c.name + "': no predicted test (every run of it stopped)");
    for (const auto* tests : {&c.measured, &c.predicted}) {
      for (const Observations& o : *tests) {
        if (o.value.size() != observables.size()) {
          throw stats::InputError("condition '" + c.name + "': observations of another kind of test than " +
                                  observables.test);
        }
      }
    }
  }
  ResidualReport report;
  report.observables = observables;
  report.alpha = alpha;
  report.power = power;

  for (Observable o = 0; o < observables.size(); ++o) {
    const auto pooled_measured = pooled_variance(conditions, o, true);
    const auto pooled_predicted = pooled_variance(conditions, o, false);
    if (!(pooled_measured.second > 0.0))
      throw stats::InputError("no condition has two measured tests: the laboratory's scatter is unknown");
    if (!(pooled_predicted.second > 0.0))
      throw stats::InputError("no condition has two predicted tests (seeds): the model's scatter is unknown");
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      Residual r;
      r.condition = c;
      r.observable = o;
      const std::vector<double> m = values(conditions[c].measured, o), p = values(conditions[c].predicted, o);
      r.measured_mean = stats::mean_of(m);
      r.predicted_mean = stats::mean_of(p);
      r.measured_sd = m.size() >= 2 ? stats::sample_sd(m) : std::sqrt(pooled_measured.first);
      r.predicted_sd = p.size() >= 2 ? stats::sample_sd(p) : std::sqrt(pooled_predicted.first);
      r.measured_n = m.size();
      r.predicted_n = p.size();
      r.measured_noise = mean_variance(m, pooled_measured);
      r.predicted_noise = mean_variance(p, pooled_predicted);
      r.residual = r.measured_mean - r.predicted_mean;
      const Contrast alone = contrast({&r}, {1.0});
      r.standard_error = std::sqrt(alone.variance);
      r.df = alone.df;
      r.p = two_sided_p(r.residual, alone.variance, alone.df);
      report.residuals.push_back(r);
    }
  }

  // The family, observable by observable.
  std::set<std::string> covariate_names;
  for (const auto& [name, value] : conditions.front().covariates) covariate_names.insert(name);
  for (Observable o = 0; o < observables.size(); ++o) {
    std::vector<const Residual*> r;
    for (const Residual& x : report.residuals) {
      if (x.observable == o) r.push_back(&x);
    }
    std::vector<double> w(r.size());
    double total = 0.0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      w[k] = r[k]->standard_error > 0.0 ? 1.0 / (r[k]->standard_error * r[k]->standard_error) : 1.0;
      total += w[k];
    }
    // Bias: the inverse-variance weighted mean residual.
    std::vector<double> a(r.size());
    for (std::size_t k = 0; k < r.size(); ++k) a[k] = w[k] / total;
    report.tests.push_back(contrast_test("bias", "", o, contrast(r, a)));

    // Trend: the weighted least-squares slope of the residuals against each covariate.
    for (const std::string& name : covariate_names) {
      std::vector<double> x(r.size());
      double mean_x = 0.0;
      for (std::size_t k = 0; k < r.size(); ++k) {
        for (const auto& [n, value] : conditions[r[k]->condition].covariates) {
          if (n == name) x[k] = value;
        }
        mean_x += a[k] * x[k];
      }
      double spread = 0.0;
      for (std::size_t k = 0; k < r.size(); ++k) spread += w[k] * (x[k] - mean_x) * (x[k] - mean_x);
      if (!(spread > 0.0)) continue;
      std::vector<double> b(r.size());
      for (std::size_t k = 0; k < r.size(); ++k) b[k] = w[k] * (x[k] - mean_x) / spread;
      report.tests.push_back(contrast_test("trend", name, o, contrast(r, b)));
    }

    // Scatter: each residual's t turned into the normal score of the same two-sided tail, squared and
    // summed; chi-square with one degree of freedom per condition when the model misses nothing.
    ResidualTest scatter;
    scatter.kind = "scatter";
    scatter.observable = o;
    for (const Residual* x : r) {
      const double p = std::max(x->p, 1e-300);
      const double z = p < 1.0 ? stats::t_quantile(1.0 - 0.5 * p, kNormalDf) : 0.0;
      scatter.estimate += z * z;
    }
    scatter.df = static_cast<double>(r.size());
    scatter.p = stats::chi_square_upper_tail(scatter.estimate, scatter.df);
    scatter.detectable = kNaN;
    report.tests.push_back(scatter);
  }

  std::vector<double> p;
  for (const ResidualTest& t : report.tests) p.push_back(t.p);
  const std::vector<double> adjusted = stats::holm_adjusted(p);
  const double first_step = alpha / static_cast<double>(report.tests.size());
  for (std::size_t k = 0; k < report.tests.size(); ++k) {
    ResidualTest& t = report.tests[k];
    t.p_holm = adjusted[k];
    t.beyond_noise = t.p_holm < alpha;
    report.beyond_noise = report.beyond_noise || t.beyond_noise;
    if (t.kind != "scatter") {
      t.detectable = (stats::t_quantile(1.0 - 0.5 * first_step, t.df) + stats::t_quantile(power, t.df)) *
                     t.standard_error;
    }
  }
  if (conditions.size() == 1) {
    report.notes.push_back(
        "one condition: a bias can be seen, but no trend, and a bias cannot be told from a "
        "calibration that absorbed it");
  }
  return report;
}

}  // namespace ballast::loop
