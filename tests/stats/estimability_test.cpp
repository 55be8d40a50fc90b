// Aliasing on a Box-Behnken design: the three cases the issue names, and the refusal of an inestimable model.
#include "stats/estimability.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "stats/design.hpp"
#include "stats/errors.hpp"
#include "stats/response_surface.hpp"
#include "stats/term.hpp"

using namespace ballast::stats;

namespace {

Design bbd3() { return box_behnken(make_factors({-1, -1, -1}, {1, 1, 1}), 3); }

}  // namespace

TEST_CASE("on a Box-Behnken design ABC is zero, A3 is A and A2B2 is a combination of the squares",
          "[stats][estimability]") {
  std::vector<Term> terms = polynomial_terms(3, 2);
  for (const char* extra : {"ABC", "A3", "A2B2"}) terms.push_back(parse_term(extra));
  const EstimableSplit split = split_estimable(terms, bbd3().coded);
  CHECK(split.estimable.size() == 10);
  REQUIRE(split.aliased.size() == 3);
  // Every run has some factor at 0, so ABC = 0; levels are -1, 0, 1, so A^3 = A; A2B2 is 1 only on the AB
  // edges, which is where A2 + B2 - C2 = 2 (it is 0 on the AC and BC edges and at the centre).
  CHECK(describe(split.aliased[0]) == "ABC is zero at every run");
  CHECK(describe(split.aliased[1]) == "A3 = A");
  CHECK(describe(split.aliased[2]) == "A2B2 = 0.5 A2 + 0.5 B2 - 0.5 C2");
}

TEST_CASE("a model that cannot be estimated, or has more terms than runs, is refused naming the terms",
          "[stats][estimability]") {
  const Design design = bbd3();
  ResponseData data;
  data.response_name = "y";
  data.factors = design.factors;
  data.actual = design.actual();
  data.response = Eigen::VectorXd::LinSpaced(15, 1.0, 15.0);
  CHECK_THROWS_WITH(
      fit_response_surface(data, parse_terms("A,B,C,ABC"), {}),
      Catch::Contains("ABC is zero at every run") && Catch::Contains("cannot all be estimated"));
  CHECK_THROWS_WITH(fit_response_surface(data, parse_terms("A,B,C,A3"), {}), Catch::Contains("A3 = A"));
  CHECK_THROWS_WITH(fit_response_surface(data, polynomial_terms(3, 3), {}),
                    Catch::Contains("20 terms") && Catch::Contains("15 runs"));
  CHECK_THROWS_WITH(fit_response_surface(data, parse_terms("A,D"), {}), Catch::Contains("term D"));
}

TEST_CASE("terms parse and print in letters-and-powers form", "[stats][estimability]") {
  CHECK(term_name(parse_term("A2B2")) == "A2B2");
  CHECK(term_name(parse_term("BA")) == "AB");
  CHECK(term_name(parse_term("1")) == "1");
  CHECK(parse_term("A2B").degree() == 3);
  CHECK_THROWS_WITH(parse_term("AA"), Catch::Contains("appears twice"));
  CHECK_THROWS_WITH(parse_term("Ab"), Catch::Contains("'b' is not a factor letter"));
  CHECK_THROWS_WITH(parse_term("A0"), Catch::Contains("power 0"));
  CHECK_THROWS_WITH(parse_terms("A,B,A"), Catch::Contains("listed twice"));
  // Design-Expert's order.
  std::string names;
  for (const Term& term : polynomial_terms(3, 2)) names += term_name(term) + " ";
  CHECK(names == "1 A B C AB AC BC A2 B2 C2 ");
  CHECK(polynomial_terms(3, 3).size() == 20);
  CHECK(polynomial_terms(3, 4).size() == 35);
}

TEST_CASE("hierarchy: the seed paper's term set lacks A and A2", "[stats][estimability]") {
  const auto gaps = hierarchy_gaps(with_intercept(parse_terms("B,C,AB,BC,B2,A2B,AB2,B2C,A2B2")));
  std::set<std::string> missing;
  for (const auto& [term, gap] : gaps) missing.insert(term_name(gap));
  CHECK(missing == std::set<std::string>{"A", "A2"});
  CHECK(hierarchy_gaps(polynomial_terms(3, 2)).empty());
}
