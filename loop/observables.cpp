#include "loop/observables.hpp"

#include <cmath>

#include "stats/errors.hpp"
#include "stats/lab_repose.hpp"

namespace ballast::loop {

const char* observable_name(Observable o) {
  switch (o) {
    case Observable::Angle:
      return "angle_of_repose_deg";
    case Observable::Height:
      return "height_m";
    case Observable::MeanRadius:
      return "mean_radius_m";
  }
  return "?";
}

HeapObservables observe_heap(double height_m, const std::vector<double>& radii_m) {
  if (radii_m.empty()) throw stats::InputError("a heap needs at least one distance L");
  if (!(height_m > 0.0) || !std::isfinite(height_m)) throw stats::InputError("a heap's H must be > 0");
  double sum = 0.0;
  for (double l : radii_m) {
    if (!(l > 0.0) || !std::isfinite(l)) throw stats::InputError("a heap's L must be > 0");
    sum += l;
  }
  const double n = static_cast<double>(radii_m.size());
  HeapObservables h;
  h.value[static_cast<std::size_t>(Observable::Angle)] = stats::repose_angle_deg(height_m, radii_m);
  h.value[static_cast<std::size_t>(Observable::Height)] = height_m;
  h.value[static_cast<std::size_t>(Observable::MeanRadius)] = sum / n;
  return h;
}

}  // namespace ballast::loop
