#pragma once
/// What a test observes, from the laboratory's readings or the model's runs alike. A repose heap gives the
/// angle of Eq. (2), the height and the mean distance to the slope's foot; a lateral push gives the
/// resistance at 2 mm and the plateau. Each kind of test has its set of observables, in a fixed order.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "engine/lateral_test.hpp"

namespace ballast::loop {

/// An observable: its index in its test's ObservableSet.
using Observable = std::size_t;
/// The repose test's observables.
inline constexpr Observable kAngle = 0, kHeight = 1, kMeanRadius = 2;
/// The lateral resistance test's observables.
inline constexpr Observable kResistanceAt2mm = 0, kPlateau = 1;

/// A kind of test's observables: their names in reports (with their units), and the two that a test
/// measures independently (the others follow from them), which the model comparison's likelihood uses.
struct ObservableSet {
  std::string test;  ///< "repose" or "lateral"
  std::vector<std::string> names;
  std::array<Observable, 2> independent{};
  std::string independent_name;  ///< the pair in words, for reports: "H and mean L"
  /// Tests that would tell apart effects that move these observables alike, for reports.
  std::string separating_tests;

  std::size_t size() const { return names.size(); }
};

/// "angle_of_repose_deg", "height_m", "mean_radius_m"; H and mean L independent (the angle follows).
const ObservableSet& repose_observables();
/// "resistance_at_2mm_n", "plateau_n": both measured.
const ObservableSet& lateral_observables();

/// One test's observables, indexed by Observable in its set's order.
struct Observations {
  std::vector<double> value;
  double operator[](Observable o) const { return value[o]; }
};

/// A heap of height H (m) and distances L_1..L_n (m): alpha = arctan(n H / sum L_i) (Eq. 2), H, sum L_i / n.
/// Throws stats::InputError for no distance or a non-positive length.
Observations observe_heap(double height_m, const std::vector<double>& radii_m);

/// A push's resistance at 2 mm and its plateau (N). Throws stats::InputError for a value that is not finite.
Observations observe_push(double resistance_at_2mm_n, double plateau_n);

/// A curve of displacements (m) and forces (N) as the lateral test's samples, for reading it as the test does.
std::vector<engine::LateralSample> push_curve(const std::vector<double>& displacement_m, const std::vector<double>& force_n);

/// A push read from its curve (displacements rising, m; forces per sleeper, N), a measured round and a
/// simulated curve alike: the resistance at 2 mm as the lateral test reads it (a straight line over
/// push.reading_window) and the plateau, the mean force from (1 - plateau_fraction) of push.distance to
/// push.distance. Throws stats::InputError when no reading falls in either stretch.
Observations observe_push_curve(const std::vector<double>& displacement_m, const std::vector<double>& force_n,
                                const engine::PushSpec& push);

}  // namespace ballast::loop
