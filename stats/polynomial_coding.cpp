#include "stats/polynomial_coding.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ballast::stats {

namespace {

double binomial(int n, int k) {
  double value = 1.0;
  for (int i = 1; i <= k; ++i) value = value * (n - k + i) / i;
  return value;
}

}  // namespace

CodingMap coding_map(const std::vector<Term>& terms, const std::vector<Factor>& factors, Coding from) {
  // Each input term expands into the monomials x^k for k <= p (every power), weighted factor by factor.
  std::map<Term, Eigen::VectorXd> rows;
  const auto columns = static_cast<Eigen::Index>(terms.size());
  for (Eigen::Index j = 0; j < columns; ++j) {
    const Term& term = terms[static_cast<std::size_t>(j)];
    std::vector<std::pair<Term, double>> expansion{{Term{}, 1.0}};
    for (std::size_t i = 0; i < term.factors_used(); ++i) {
      const int p = term.powers[i];
      if (p == 0) continue;
      const double m = factors.at(i).centre(), h = factors.at(i).half_range();
      std::vector<std::pair<Term, double>> grown;
      for (const auto& [partial, weight] : expansion) {
        for (int k = 0; k <= p; ++k) {
          // coded -> actual: ((x - m) / h)^p = sum_k C(p, k) x^k (-m)^(p-k) / h^p;
          // actual -> coded: (m + h c)^p = sum_k C(p, k) c^k m^(p-k) h^k.
          const double w = from == Coding::Coded ? binomial(p, k) * std::pow(-m, p - k) / std::pow(h, p)
                                                 : binomial(p, k) * std::pow(m, p - k) * std::pow(h, k);
          if (w == 0.0) continue;
          Term next = partial;
          next.powers[i] = static_cast<std::uint8_t>(k);
          grown.emplace_back(next, weight * w);
        }
      }
      expansion = std::move(grown);
    }
    for (const auto& [monomial, weight] : expansion) {
      auto [it, inserted] = rows.try_emplace(monomial, Eigen::VectorXd::Zero(columns));
      it->second[j] += weight;
    }
  }
  CodingMap map;
  for (const auto& [monomial, row] : rows) {
    if (!row.isZero(0.0)) map.terms.push_back(monomial);
  }
  std::sort(map.terms.begin(), map.terms.end(), model_order);
  map.matrix.resize(static_cast<Eigen::Index>(map.terms.size()), columns);
  for (std::size_t r = 0; r < map.terms.size(); ++r) {
    map.matrix.row(static_cast<Eigen::Index>(r)) = rows.at(map.terms[r]).transpose();
  }
  return map;
}

}  // namespace ballast::stats
