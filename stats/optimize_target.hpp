#pragma once
/// Factor settings inside the limits that bring a fitted response to a target or into a band around it. One
/// target and several free factors leave a whole contour of solutions, so the result is the solution nearest
/// a reference point (the design centre unless another is given), a sample of the contour, and a prediction
/// interval at each. A target no setting reaches is a result: the closest settings and how far they miss.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "stats/fitted_model.hpp"

namespace ballast::stats {

/// The goal: predicted response = target, accepted within +-tolerance.
struct TargetGoal {
  double target = 0.0;     ///< the wanted prediction
  double tolerance = 0.0;  ///< half-width of the band, >= 0 (the seed paper: 39.78 +- 1.27 deg)
};

/// How to search and what to report.
struct TargetOptions {
  std::vector<std::optional<double>> fixed_actual;  ///< per factor (empty: none fixed), actual units
  std::optional<Eigen::VectorXd> reference_actual;  ///< "nearest" is measured from here; default the centre
  std::size_t contour_samples = 24;                 ///< how many contour points to report at most
  double confidence = 0.95;                         ///< of the prediction intervals
  std::uint64_t seed = 1;  ///< for start points when there are more than 4 free factors
};

/// One setting and what the model predicts there.
struct TargetSetting {
  Eigen::VectorXd actual;       ///< factor values, actual units
  Eigen::VectorXd coded;        ///< the same, coded
  Prediction prediction;        ///< value, confidence and prediction intervals
  double miss = 0.0;            ///< prediction - target
  bool in_band = false;         ///< |miss| <= tolerance
  double distance_coded = 0.0;  ///< Euclidean distance from the reference point in coded units
};

/// The answer.
struct TargetResult {
  TargetGoal goal;              ///< the goal searched for
  bool target_reached = false;  ///< some setting in the limits predicts the target
  bool band_reached = false;    ///< some setting predicts a value in the band
  TargetSetting best;           ///< on the target contour nearest the reference; else the closest to target
  TargetSetting lowest;         ///< where the prediction is lowest within the limits
  TargetSetting highest;        ///< where it is highest
  std::vector<TargetSetting> contour;  ///< spread-out settings on the target contour, nearest first
  std::string rule;                    ///< how `best` was chosen, in words
  Eigen::VectorXd reference_coded;  ///< the point "nearest" refers to (fixed factors at their values), coded
};

/// The setting `actual` judged against the goal (actual must lie within the limits: throws InputError).
TargetSetting evaluate_setting(const FittedModel& model, const TargetGoal& goal,
                               const Eigen::VectorXd& actual, const Eigen::VectorXd& reference_coded,
                               double confidence);

/// Searches the box of factor limits, with the fixed factors held, for settings that meet the goal. Throws
/// InputError for a fixed value or reference outside the limits or a negative tolerance.
TargetResult optimise_to_target(const FittedModel& model, const TargetGoal& goal,
                                const TargetOptions& options);

}  // namespace ballast::stats
