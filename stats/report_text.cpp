#include "stats/report_text.hpp"

#include <cmath>
#include <cstdio>

#include "stats/estimability.hpp"

namespace ballast::stats {

namespace {

std::string format(const char* pattern, double value) {
  if (std::isnan(value)) return "";
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string p_text(double p) {
  if (std::isnan(p)) return "";
  return p < 1e-4 ? "< 0.0001" : format("%.4f", p);
}

std::string padded(const std::string& text, std::size_t width, bool left = false) {
  if (text.size() >= width) return text;
  const std::string pad(width - text.size(), ' ');
  return left ? text + pad : pad + text;
}

void anova_line(std::string& out, const std::string& source, const AnovaRow& row, bool tested) {
  out += padded(source, 14, true) + padded(format("%.6g", row.ss), 14) + padded(std::to_string(row.df), 5) +
         padded(format("%.6g", row.ms), 14) + padded(tested ? format("%.4g", row.f) : "", 11) +
         padded(tested ? p_text(row.p) : "", 10) + "\n";
}

std::string equation(const std::string& response, const PolynomialForm& form) {
  std::string text = response + " =";
  for (std::size_t j = 0; j < form.terms.size(); ++j) {
    const double b = form.coefficients[static_cast<Eigen::Index>(j)];
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "literal" + std::string temporaries.
    text.append(j == 0 ? (b < 0 ? " -" : " ") : (b < 0 ? " - " : " + ")).append(format("%.6g", std::fabs(b)));
    if (!form.terms[j].is_intercept()) text.append(" ").append(term_name(form.terms[j]));
  }
  return text;
}

}  // namespace

std::string format_report(const ResponseSurfaceFit& fit, const std::optional<SelectionResult>& selection,
                          double confidence) {
  const FittedModel& model = fit.model;
  std::string out = "Response " + model.response + ": fitted in " + coding_name(model.coding) +
                    " units; sums of squares " + sum_of_squares_name(fit.anova.sums) + "\n";
  for (const Factor& factor : model.factors) {
    out.append("  ").append(factor.letter);
    if (factor.name != factor.letter) out.append(" ").append(factor.name);
    if (!factor.unit.empty()) out.append(" (").append(factor.unit).append(")");
    out.append(": coded -1 = ")
        .append(format("%g", factor.low))
        .append(", +1 = ")
        .append(format("%g", factor.high));
    out.append("\n");
  }
  out += "\nANOVA\n" + padded("Source", 14, true) + padded("Sum of sq.", 14) + padded("df", 5) +
         padded("Mean sq.", 14) + padded("F", 11) + padded("p", 10) + "\n";
  anova_line(out, "Model", fit.anova.model, true);
  for (std::size_t j = 0; j < fit.anova.terms.size(); ++j) {
    anova_line(out, "  " + term_name(model.terms[j + 1]), fit.anova.terms[j], true);
  }
  anova_line(out, "Residual", fit.anova.residual, false);
  if (fit.anova.lack_of_fit) anova_line(out, "  Lack of fit", *fit.anova.lack_of_fit, true);
  if (fit.anova.pure_error) anova_line(out, "  Pure error", *fit.anova.pure_error, false);
  AnovaRow total = fit.anova.total;
  total.ms = std::nan("");
  anova_line(out, "Cor total", total, false);

  const FitStatistics& s = fit.statistics;
  out += "\nStd. dev. " + format("%.4g", s.sd) + "   Mean " + format("%.4g", s.mean) + "   C.V. % " +
         format("%.4g", s.cv_pct) + "   PRESS " + format("%.4g", s.press) + "\nR2 " + format("%.4f", s.r2) +
         "   Adjusted R2 " + format("%.4f", s.adj_r2) + "   Predicted R2 " + format("%.4f", s.pred_r2) +
         "   Adeq precision " + format("%.4g", s.adequate_precision) + "\n";

  out += "\nCoefficients (" + std::string(coding_name(model.coding)) + ")\n" + padded("Term", 8, true) +
         padded("Estimate", 14) + padded("Std. error", 14) +
         padded(format("%.0f%% CI low", 100 * confidence), 14) + padded("high", 14) + padded("p", 10) + "\n";
  for (std::size_t j = 0; j < model.terms.size(); ++j) {
    const CoefficientTest& t = fit.tests[j];
    out += padded(term_name(model.terms[j]), 8, true) + padded(format("%.6g", t.estimate), 14) +
           padded(format("%.4g", t.std_error), 14) + padded(format("%.6g", t.ci_low), 14) +
           padded(format("%.6g", t.ci_high), 14) + padded(p_text(t.p), 10) + "\n";
  }
  out += "\nCoded:  " + equation(model.response, fit.coded) +
         "\nActual: " + equation(model.response, fit.actual) + "\n";

  if (selection) {
    out += "\nBackward elimination, alpha " + format("%g", selection->options.alpha) + ", hierarchy " +
           (selection->options.hierarchy ? "on" : "off") + "\n";
    for (const Alias& alias : selection->alias_drops) out += "  not estimable: " + describe(alias) + "\n";
    for (const EliminationStep& step : selection->steps) {
      out += "  removed " + term_name(step.removed) + " (F " + format("%.4g", step.f) + ", p " +
             format("%.4f", step.p) + ")\n";
    }
    for (const Term& term : selection->kept_for_hierarchy)
      out += "  kept for hierarchy: " + term_name(term) + "\n";
  }
  for (const std::string& warning : fit.warnings) out += "\nwarning: " + warning + "\n";
  return out;
}

}  // namespace ballast::stats
