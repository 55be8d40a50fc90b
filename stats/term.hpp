#pragma once
/// Model terms: products of factor powers, written as letters with powers ("A", "AB", "A2", "A2B2"; the
/// intercept is "1"), their canonical order, candidate sets and the hierarchy rule.
#include <Eigen/Dense>
#include <array>
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

namespace ballast::stats {

/// Factors A to Z.
inline constexpr std::size_t kMaxFactors = 26;

/// A monomial in the factors: powers[i] is the power of factor i (A is 0). All zero is the intercept.
struct Term {
  std::array<std::uint8_t, kMaxFactors> powers{};

  /// Total degree (A2B is 3).
  int degree() const;
  /// The largest single power (A2B is 2).
  int highest_power() const;
  /// Whether this is the intercept "1".
  bool is_intercept() const { return degree() == 0; }
  /// How many factors the term needs: one past the last letter used.
  std::size_t factors_used() const;
  /// Whether every power of this term is at most that of `other` (this term is "contained" in `other`: A and
  /// B are contained in AB, A2 in A2B).
  bool divides(const Term& other) const;
  /// The term's value at one point (one value per factor, in whatever coding the point is).
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& point) const;
  /// The term's partial derivative with respect to factor `factor` at `point` (A2B by A at (a, b): 2 a b).
  double derivative(const Eigen::Ref<const Eigen::VectorXd>& point, std::size_t factor) const;

  /// Equality and an arbitrary total order (for maps); the order models are printed in is model_order.
  friend auto operator<=>(const Term&, const Term&) = default;
};

/// The term `text` names: letters A-Z each followed by an optional power ("A2B2", "AB"; "1" is the
/// intercept). A letter may appear once. Throws InputError naming the text and the reason.
Term parse_term(const std::string& text);

/// Comma-separated terms ("B,C,AB,A2B2"); spaces and an optional leading "1" are allowed. Throws InputError.
std::vector<Term> parse_terms(const std::string& text);

/// The name of a term: "1", "A", "AB", "A2B2".
std::string term_name(const Term& term);

/// The order in which Design-Expert lists terms: by degree, then interactions before pure powers (highest
/// single power ascending), then by letters (A before B, higher power of the earlier letter first), so a
/// quadratic reads 1, A, B, C, AB, AC, BC, A2, B2, C2.
bool model_order(const Term& a, const Term& b);

/// The intercept and every monomial in `factor_count` factors of degree up to `degree` (2: quadratic,
/// 3: cubic, 4: quartic), in model order.
std::vector<Term> polynomial_terms(std::size_t factor_count, int degree);

/// For a term set, the pairs (term, missing) where `missing` is contained in `term` but not in the set: empty
/// when the set is hierarchical (Peixoto 1987, "well formulated"), which makes its fit the same in any
/// coding.
std::vector<std::pair<Term, Term>> hierarchy_gaps(const std::vector<Term>& terms);

/// The design matrix: one row per point, one column per term (points: rows runs, columns factors).
Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& points);

}  // namespace ballast::stats
