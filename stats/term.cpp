#include "stats/term.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "stats/errors.hpp"

namespace ballast::stats {

int Term::degree() const {
  int sum = 0;
  for (std::uint8_t power : powers) sum += power;
  return sum;
}

int Term::highest_power() const { return *std::max_element(powers.begin(), powers.end()); }

std::size_t Term::factors_used() const {
  for (std::size_t i = kMaxFactors; i > 0; --i) {
    if (powers[i - 1] != 0) return i;
  }
  return 0;
}

bool Term::divides(const Term& other) const {
  for (std::size_t i = 0; i < kMaxFactors; ++i) {
    if (powers[i] > other.powers[i]) return false;
  }
  return true;
}

double Term::evaluate(const Eigen::Ref<const Eigen::VectorXd>& point) const {
  double value = 1.0;
  for (std::size_t i = 0; i < factors_used(); ++i) {
    for (int p = 0; p < powers[i]; ++p) value *= point[static_cast<Eigen::Index>(i)];
  }
  return value;
}

double Term::derivative(const Eigen::Ref<const Eigen::VectorXd>& point, std::size_t factor) const {
  if (factor >= powers.size() || powers[factor] == 0) return 0.0;
  Term rest = *this;
  --rest.powers[factor];
  return powers[factor] * rest.evaluate(point);
}

Term parse_term(const std::string& text) {
  Term term;
  if (text == "1") return term;
  if (text.empty()) throw InputError("term '': empty term");
  std::size_t i = 0;
  while (i < text.size()) {
    const char letter = text[i];
    if (letter < 'A' || letter > 'Z') {
      throw InputError("term '" + text + "': '" + std::string(1, letter) + "' is not a factor letter A-Z");
    }
    const std::size_t factor = static_cast<std::size_t>(letter - 'A');
    if (term.powers[factor] != 0) {
      throw InputError("term '" + text + "': letter " + std::string(1, letter) + " appears twice");
    }
    ++i;
    int power = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      power = 10 * power + (text[i] - '0');
      if (power > 20) throw InputError("term '" + text + "': powers above 20 are not supported");
      ++i;
    }
    if (power == 0 && i > 0 && text[i - 1] == '0') {
      throw InputError("term '" + text + "': power 0 of " + std::string(1, letter) +
                       " (leave the letter out)");
    }
    term.powers[factor] = static_cast<std::uint8_t>(power == 0 ? 1 : power);
  }
  return term;
}

std::vector<Term> parse_terms(const std::string& text) {
  std::vector<Term> terms;
  std::set<Term> seen;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string piece = text.substr(start, comma - start);
    piece.erase(std::remove_if(piece.begin(), piece.end(), [](unsigned char c) { return std::isspace(c); }),
                piece.end());
    const Term term = parse_term(piece);
    if (!seen.insert(term).second) throw InputError("terms: '" + piece + "' is listed twice");
    terms.push_back(term);
    start = comma + 1;
  }
  return terms;
}

std::string term_name(const Term& term) {
  if (term.is_intercept()) return "1";
  std::string name;
  for (std::size_t i = 0; i < kMaxFactors; ++i) {
    if (term.powers[i] == 0) continue;
    name += static_cast<char>('A' + i);
    if (term.powers[i] > 1) name += std::to_string(term.powers[i]);
  }
  return name;
}

bool model_order(const Term& a, const Term& b) {
  if (a.degree() != b.degree()) return a.degree() < b.degree();
  if (a.highest_power() != b.highest_power()) return a.highest_power() < b.highest_power();
  // Lexicographically larger power vectors first: A2B (2,1,0) before AB2 (1,2,0) before B2C (0,2,1).
  return a.powers > b.powers;
}

namespace {

void add_monomials(std::size_t factor_count, int degree_left, std::size_t from, Term& current,
                   std::vector<Term>& out) {
  out.push_back(current);
  if (degree_left == 0) return;
  for (std::size_t i = from; i < factor_count; ++i) {
    ++current.powers[i];
    add_monomials(factor_count, degree_left - 1, i, current, out);
    --current.powers[i];
  }
}

}  // namespace

std::vector<Term> polynomial_terms(std::size_t factor_count, int degree) {
  if (factor_count == 0 || factor_count > kMaxFactors) throw InputError("polynomial: 1 to 26 factors");
  if (degree < 0) throw InputError("polynomial: degree must not be negative");
  std::vector<Term> terms;
  Term current;
  add_monomials(factor_count, degree, 0, current, terms);
  std::sort(terms.begin(), terms.end(), model_order);
  return terms;
}

std::vector<std::pair<Term, Term>> hierarchy_gaps(const std::vector<Term>& terms) {
  const std::set<Term> present(terms.begin(), terms.end());
  std::vector<std::pair<Term, Term>> gaps;
  for (const Term& term : terms) {
    // Every proper divisor of the term: each power from 0 to its own.
    std::vector<Term> divisors{Term{}};
    for (std::size_t i = 0; i < term.factors_used(); ++i) {
      std::vector<Term> grown;
      for (const Term& divisor : divisors) {
        for (int p = 0; p <= term.powers[i]; ++p) {
          Term next = divisor;
          next.powers[i] = static_cast<std::uint8_t>(p);
          grown.push_back(next);
        }
      }
      divisors = std::move(grown);
    }
    std::sort(divisors.begin(), divisors.end(), model_order);
    for (const Term& divisor : divisors) {
      if (divisor != term && !present.count(divisor)) gaps.emplace_back(term, divisor);
    }
  }
  return gaps;
}

Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& points) {
  Eigen::MatrixXd x(points.rows(), static_cast<Eigen::Index>(terms.size()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::VectorXd point = points.row(i).transpose();
    for (std::size_t j = 0; j < terms.size(); ++j)
      x(i, static_cast<Eigen::Index>(j)) = terms[j].evaluate(point);
  }
  return x;
}

}  // namespace ballast::stats
