#pragma once
/// Designed experiments in coded units: Box-Behnken (3 to 7 factors), central composite (circumscribed,
/// inscribed, face-centred) and full factorial (2 or 3 levels), with centre points and an optional seeded
/// random run order.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stats/factor.hpp"

namespace ballast::stats {

/// Runs of an experiment.
struct Design {
  std::string kind;                         ///< "box-behnken", "central-composite ...", "full-factorial ..."
  std::vector<Factor> factors;              ///< names and limits
  Eigen::MatrixXd coded;                    ///< rows: runs in run order, columns: factors
  std::vector<std::size_t> standard_order;  ///< 1-based standard-order number of each run
  std::vector<std::string> point_type;  ///< per run: "factorial", "axial", "edge" (Box-Behnken) or "centre"

  /// The runs in actual units.
  Eigen::MatrixXd actual() const { return to_actual(factors, coded); }
};

/// Box & Behnken (1960) designs: each block of the standard incomplete block arrangement runs the 2^k
/// factorial of its factors at +-1 with the others at 0. For 3, 4 and 5 factors the blocks are all pairs
/// (12, 24, 40 runs); for 6 factors the six triples {ABD, BCE, CDF, ADE, BEF, ACF} (48 runs); for 7 the seven
/// triples of the balanced incomplete block design {DEF, AFG, BEG, ABD, CDG, ACE, BCF} (56 runs), as in Box &
/// Behnken's Table 1 and Design-Expert. Then `centre_points` runs at 0. Throws InputError for other factor
/// counts.
Design box_behnken(const std::vector<Factor>& factors, int centre_points);

/// Where a central composite design puts its points relative to the limits.
enum class CompositeKind {
  Circumscribed,  ///< factorial points at the limits (+-1), axial points at +-alpha, outside them
  Inscribed,      ///< axial points at the limits, factorial points at +-1/alpha
  FaceCentred,    ///< axial points on the faces (alpha = 1)
};

/// A central composite design (Box & Wilson 1951; Montgomery section 11.4.2): the full 2^k factorial, 2k
/// axial points at +-alpha on each axis, and `centre_points` centre runs. `alpha` defaults to the rotatable
/// (2^k)^(1/4) (Montgomery Eq. 11.22); it is 1 for the face-centred kind and must be > 0. In the inscribed
/// design the whole design is divided by alpha so that the axial points sit at +-1.
Design central_composite(const std::vector<Factor>& factors, CompositeKind kind, int centre_points,
                         std::optional<double> alpha = std::nullopt);

/// The full factorial at 2 levels (-1, +1) or 3 levels (-1, 0, +1), first factor changing fastest (Yates
/// order), then `centre_points` centre runs.
Design full_factorial(const std::vector<Factor>& factors, int levels, int centre_points);

/// The same runs in a random order drawn from `seed` (Fisher-Yates over a portable stream, so a seed gives
/// the same order everywhere); standard_order keeps each run's number in the standard order.
Design randomized(Design design, std::uint64_t seed);

}  // namespace ballast::stats
