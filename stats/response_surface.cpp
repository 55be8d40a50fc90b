#include "stats/response_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stats/errors.hpp"
#include "stats/estimability.hpp"
#include "stats/polynomial_coding.hpp"

namespace ballast::stats {

namespace {

std::string number_text(double value, const char* format = "%.4g") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

/// The terms' coefficients and standard errors in the coding they were fitted in, and carried to the other.
void fill_forms(ResponseSurfaceFit& fit) {
  const FittedModel& model = fit.model;
  const Eigen::MatrixXd covariance = model.residual_ms * model.xtx_inverse;
  PolynomialForm own{model.terms, model.coefficients, covariance.diagonal().cwiseSqrt()};
  const CodingMap map = coding_map(model.terms, model.factors, model.coding);
  PolynomialForm other{map.terms, map.matrix * model.coefficients,
                       (map.matrix * covariance * map.matrix.transpose()).diagonal().cwiseSqrt()};
  if (model.coding == Coding::Coded) {
    fit.coded = std::move(own);
    fit.actual = std::move(other);
  } else {
    fit.actual = std::move(own);
    fit.coded = std::move(other);
  }
}

/// Refit in the other coding, to say how much a non-hierarchical term set depends on the coding.
CodingComparison compare_other_coding(const ResponseData& data, const std::vector<Term>& terms,
                                      const ResponseSurfaceFit& fit) {
  CodingComparison comparison;
  comparison.coding = fit.model.coding == Coding::Coded ? Coding::Actual : Coding::Coded;
  const Eigen::MatrixXd points = points_in(comparison.coding, data.factors, data.actual);
  if (!split_estimable(terms, points).aliased.empty()) return comparison;
  const LeastSquaresFit other = fit_least_squares(model_matrix(terms, points), data.response);
  comparison.estimable = true;
  const double total_ss = (data.response.array() - data.response.mean()).square().sum();
  comparison.r2 = 1.0 - other.residual_ss / total_ss;
  comparison.largest_fitted_difference = (other.fitted - fit.least_squares.fitted).cwiseAbs().maxCoeff();
  return comparison;
}

void add_warnings(ResponseSurfaceFit& fit) {
  const char* own = coding_name(fit.model.coding);
  if (!fit.hierarchy_gaps.empty()) {
    // "A (contained in AB, A2B); A2 (contained in A2B)": each missing term once, with the terms containing
    // it.
    std::vector<std::pair<Term, std::string>> by_missing;
    for (const auto& [term, gap] : fit.hierarchy_gaps) {
      const Term missing_term = gap;
      auto it = std::find_if(by_missing.begin(), by_missing.end(),
                             [&](const auto& entry) { return entry.first == missing_term; });
      if (it == by_missing.end()) {
        by_missing.emplace_back(gap, term_name(term));
      } else {
        it->second.append(", ").append(term_name(term));
      }
    }
    std::string missing;
    for (const auto& [gap, containing] : by_missing) {
      missing.append(missing.empty() ? "" : "; ").append(term_name(gap)).append(" (contained in ");
      missing.append(containing).append(")");
    }
    std::string text =
        "the term set is not hierarchical: it lacks " + missing +
        "; a least-squares fit of it in coded units is a different model from one in actual units. "
        "This fit and its ANOVA are in " +
        std::string(own) + " units";
    if (fit.other_coding && fit.other_coding->estimable) {
      text += "; the same terms fitted in " + std::string(coding_name(fit.other_coding->coding)) +
              " units give R^2 = " + number_text(fit.other_coding->r2, "%.6f") +
              " and fitted values that differ by up to " +
              number_text(fit.other_coding->largest_fitted_difference) + " at the runs";
    } else if (fit.other_coding) {
      text +=
          "; in " + std::string(coding_name(fit.other_coding->coding)) + " units the terms are not estimable";
    }
    fit.warnings.push_back(text + ". The equation in the other coding needs the extra terms listed there.");
  }
  if (!fit.anova.pure_error) {
    fit.warnings.push_back(
        "no setting is replicated: there is no pure error and lack of fit cannot be tested");
  } else if (!fit.anova.lack_of_fit) {
    fit.warnings.push_back("the residual is all pure error: lack of fit has no degrees of freedom");
  }
  for (std::size_t i = 0; i < fit.runs.size(); ++i) {
    if (std::isnan(fit.runs[i].studentised_residual)) {
      fit.warnings.push_back(
          "run " + std::to_string(i + 1) +
          " has leverage 1 (the model passes through it): PRESS and predicted R^2 are undefined");
    }
  }
  if (fit.statistics.mean == 0.0) fit.warnings.push_back("the mean response is 0: CV is undefined");
}

}  // namespace

void validate_data(const ResponseData& data) {
  validate_factors(data.factors);
  if (data.actual.cols() != static_cast<Eigen::Index>(data.factors.size())) {
    throw InputError("data: one column per factor is needed");
  }
  if (data.actual.rows() != data.response.size()) throw InputError("data: one response per run is needed");
  for (Eigen::Index i = 0; i < data.actual.rows(); ++i) {
    for (Eigen::Index j = 0; j < data.actual.cols(); ++j) {
      if (!std::isfinite(data.actual(i, j))) {
        throw InputError("run " + std::to_string(i + 1) + ", factor " +
                         data.factors[static_cast<std::size_t>(j)].letter + ": not a finite number");
      }
    }
    if (!std::isfinite(data.response[i])) {
      throw InputError("run " + std::to_string(i + 1) + ", " + data.response_name + ": not a finite number");
    }
  }
}

std::vector<Term> with_intercept(const std::vector<Term>& terms) {
  std::vector<Term> out{Term{}};
  for (const Term& term : terms) {
    if (!term.is_intercept()) out.push_back(term);
  }
  return out;
}

ResponseSurfaceFit fit_response_surface(const ResponseData& data, const std::vector<Term>& given_terms,
                                        const AnalysisOptions& options) {
  validate_data(data);
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw InputError("confidence: must be between 0 and 1");
  }
  const std::vector<Term> terms = with_intercept(given_terms);
  for (const Term& term : terms) {
    if (term.factors_used() > data.factors.size()) {
      throw InputError("term " + term_name(term) + ": the data has factors A to " +
                       data.factors.back().letter + " only");
    }
  }
  const auto n = static_cast<std::size_t>(data.response.size());
  if (terms.size() >= n) {
    throw InputError("model: " + std::to_string(terms.size()) +
                     " terms (with the intercept) need more than " + std::to_string(terms.size()) +
                     " runs to leave an error estimate; the data has " + std::to_string(n) + " runs");
  }
  const Eigen::MatrixXd points = points_in(options.coding, data.factors, data.actual);
  const EstimableSplit split = split_estimable(terms, points);
  if (!split.aliased.empty()) {
    std::string list;
    for (const Alias& alias : split.aliased) list += (list.empty() ? "" : "; ") + describe(alias);
    throw InputError("model: the terms cannot all be estimated on these runs (in " +
                     std::string(coding_name(options.coding)) + " units): " + list +
                     ". Remove the aliased terms");
  }

  ResponseSurfaceFit fit;
  fit.least_squares = fit_least_squares(model_matrix(terms, points), data.response);
  const LeastSquaresFit& ls = fit.least_squares;
  fit.model = FittedModel{data.response_name,
                          data.factors,
                          options.coding,
                          terms,
                          ls.coefficients,
                          ls.xtx_inverse,
                          ls.residual_ss / ls.residual_df,
                          ls.residual_df};
  fit.anova = analysis_of_variance(ls, data.response, replicate_groups(data.actual), options.sums);
  fit.statistics = fit_statistics(ls, data.response);
  fit.tests = coefficient_tests(ls, options.confidence);
  fit.runs = run_diagnostics(ls);
  fill_forms(fit);
  fit.hierarchy_gaps = hierarchy_gaps(terms);
  if (!fit.hierarchy_gaps.empty()) fit.other_coding = compare_other_coding(data, terms, fit);
  add_warnings(fit);
  return fit;
}

}  // namespace ballast::stats
