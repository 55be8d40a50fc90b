#pragma once
/// What a repose test observes, from the laboratory's readings or the model's heap alike: the angle of
/// Eq. (2), the height and the mean distance to the slope's foot.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace ballast::loop {

/// The observables of the loop, in a fixed order.
enum class Observable : std::size_t { Angle = 0, Height = 1, MeanRadius = 2 };
inline constexpr std::size_t kObservableCount = 3;
inline constexpr std::array<Observable, kObservableCount> kObservables = {
    Observable::Angle, Observable::Height, Observable::MeanRadius};

/// "angle_of_repose_deg", "height_m", "mean_radius_m": the names in reports (with their units).
const char* observable_name(Observable o);

/// One heap's observables, indexed by Observable.
struct HeapObservables {
  std::array<double, kObservableCount> value{};
  double operator[](Observable o) const { return value[static_cast<std::size_t>(o)]; }
};

/// A heap of height H (m) and distances L_1..L_n (m): alpha = arctan(n H / sum L_i) (Eq. 2), H, sum L_i / n.
/// Throws stats::InputError for no distance or a non-positive length.
HeapObservables observe_heap(double height_m, const std::vector<double>& radii_m);

}  // namespace ballast::loop
