#include "stats/design.hpp"

#include <cmath>
#include <utility>

#include "stats/errors.hpp"
#include "stats/random.hpp"

namespace ballast::stats {

namespace {

void check_centre_points(int centre_points) {
  if (centre_points < 0 || centre_points > 1000)
    throw InputError("center: must be from 0 to 1000 centre points");
}

/// Accumulates runs, then builds the Design.
struct RunList {
  std::vector<Eigen::VectorXd> runs;
  std::vector<std::string> types;

  void add(Eigen::VectorXd run, const std::string& type) {
    runs.push_back(std::move(run));
    types.push_back(type);
  }

  /// Every sign combination of +-level on `active` (first factor changing fastest), others at 0.
  void add_factorial(std::size_t factor_count, const std::vector<std::size_t>& active, double level,
                     const std::string& type) {
    const std::size_t corners = std::size_t{1} << active.size();
    for (std::size_t corner = 0; corner < corners; ++corner) {
      Eigen::VectorXd run = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(factor_count));
      for (std::size_t a = 0; a < active.size(); ++a) {
        run[static_cast<Eigen::Index>(active[a])] = (corner >> a) & 1U ? level : -level;
      }
      add(run, type);
    }
  }

  void add_centre(std::size_t factor_count, int count) {
    for (int c = 0; c < count; ++c)
      add(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(factor_count)), "centre");
  }

  Design build(std::string kind, const std::vector<Factor>& factors) && {
    Design design;
    design.kind = std::move(kind);
    design.factors = factors;
    design.coded.resize(static_cast<Eigen::Index>(runs.size()), static_cast<Eigen::Index>(factors.size()));
    for (std::size_t i = 0; i < runs.size(); ++i) {
      design.coded.row(static_cast<Eigen::Index>(i)) = runs[i].transpose();
      design.standard_order.push_back(i + 1);
    }
    design.point_type = std::move(types);
    return design;
  }
};

/// The blocks of Box & Behnken (1960), 0-based factor indices.
std::vector<std::vector<std::size_t>> box_behnken_blocks(std::size_t k) {
  std::vector<std::vector<std::size_t>> blocks;
  if (k >= 3 && k <= 5) {
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j) blocks.push_back({i, j});
    }
  } else if (k == 6) {
    blocks = {{0, 1, 3}, {1, 2, 4}, {2, 3, 5}, {0, 3, 4}, {1, 4, 5}, {0, 2, 5}};
  } else if (k == 7) {
    blocks = {{3, 4, 5}, {0, 5, 6}, {1, 4, 6}, {0, 1, 3}, {2, 3, 6}, {0, 2, 4}, {1, 2, 5}};
  } else {
    throw InputError("box-behnken: designs exist for 3 to 7 factors, not " + std::to_string(k));
  }
  return blocks;
}

}  // namespace

Design box_behnken(const std::vector<Factor>& factors, int centre_points) {
  validate_factors(factors);
  check_centre_points(centre_points);
  const std::size_t k = factors.size();
  RunList list;
  for (const auto& block : box_behnken_blocks(k)) list.add_factorial(k, block, 1.0, "edge");
  list.add_centre(k, centre_points);
  return std::move(list).build("box-behnken", factors);
}

Design central_composite(const std::vector<Factor>& factors, CompositeKind kind, int centre_points,
                         std::optional<double> alpha) {
  validate_factors(factors);
  check_centre_points(centre_points);
  const std::size_t k = factors.size();
  if (k < 2 || k > 10) throw InputError("central-composite: 2 to 10 factors, not " + std::to_string(k));
  double a = std::pow(std::pow(2.0, static_cast<double>(k)), 0.25);  // rotatable, Montgomery Eq. 11.22
  if (kind == CompositeKind::FaceCentred) {
    if (alpha && *alpha != 1.0) throw InputError("alpha: a face-centred design has alpha = 1");
    a = 1.0;
  } else if (alpha) {
    if (!(*alpha > 0.0) || !std::isfinite(*alpha)) throw InputError("alpha: must be a number > 0");
    a = *alpha;
  }
  const double factorial_level = kind == CompositeKind::Inscribed ? 1.0 / a : 1.0;
  const double axial_level = kind == CompositeKind::Inscribed ? 1.0 : a;
  RunList list;
  std::vector<std::size_t> all(k);
  for (std::size_t i = 0; i < k; ++i) all[i] = i;
  list.add_factorial(k, all, factorial_level, "factorial");
  for (std::size_t i = 0; i < k; ++i) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::VectorXd run = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k));
      run[static_cast<Eigen::Index>(i)] = sign * axial_level;
      list.add(run, "axial");
    }
  }
  list.add_centre(k, centre_points);
  const char* name = kind == CompositeKind::Circumscribed ? "central-composite circumscribed"
                     : kind == CompositeKind::Inscribed   ? "central-composite inscribed"
                                                          : "central-composite face-centred";
  return std::move(list).build(name, factors);
}

Design full_factorial(const std::vector<Factor>& factors, int levels, int centre_points) {
  validate_factors(factors);
  check_centre_points(centre_points);
  if (levels != 2 && levels != 3) throw InputError("levels: a full factorial has 2 or 3 levels");
  const std::size_t k = factors.size();
  if (std::pow(levels, static_cast<double>(k)) > 100000) throw InputError("full-factorial: too many runs");
  std::size_t count = 1;
  for (std::size_t i = 0; i < k; ++i) count *= static_cast<std::size_t>(levels);
  RunList list;
  for (std::size_t index = 0; index < count; ++index) {
    Eigen::VectorXd run(static_cast<Eigen::Index>(k));
    std::size_t rest = index;
    bool corner = true;
    for (std::size_t i = 0; i < k; ++i) {
      const int level = static_cast<int>(rest % static_cast<std::size_t>(levels));
      rest /= static_cast<std::size_t>(levels);
      run[static_cast<Eigen::Index>(i)] = levels == 2 ? (level == 0 ? -1.0 : 1.0) : level - 1.0;
      if (levels == 3 && level == 1) corner = false;
    }
    list.add(run, run.isZero() ? "centre" : corner ? "factorial" : "edge");
  }
  list.add_centre(k, centre_points);
  return std::move(list).build(levels == 2 ? "full-factorial 2-level" : "full-factorial 3-level", factors);
}

Design randomized(Design design, std::uint64_t seed) {
  RandomStream random(seed);
  const Eigen::Index n = design.coded.rows();
  for (Eigen::Index i = n - 1; i > 0; --i) {
    const auto j = static_cast<Eigen::Index>(random.below(static_cast<std::uint64_t>(i) + 1));
    design.coded.row(i).swap(design.coded.row(j));
    std::swap(design.standard_order[static_cast<std::size_t>(i)],
              design.standard_order[static_cast<std::size_t>(j)]);
    std::swap(design.point_type[static_cast<std::size_t>(i)], design.point_type[static_cast<std::size_t>(j)]);
  }
  return design;
}

}  // namespace ballast::stats
