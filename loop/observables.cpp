#include "loop/observables.hpp"

#include <cmath>
#include <sstream>

#include "stats/errors.hpp"
#include "stats/lab_repose.hpp"

namespace ballast::loop {

const ObservableSet& repose_observables() {
  static const ObservableSet set{"repose",
                                 {"angle_of_repose_deg", "height_m", "mean_radius_m"},
                                 {kHeight, kMeanRadius},
                                 "H and mean L",
                                 "another lift speed, H and L apart"};
  return set;
}

const ObservableSet& lateral_observables() {
  static const ObservableSet set{"lateral",
                                 {"resistance_at_2mm_n", "plateau_n"},
                                 {kResistanceAt2mm, kPlateau},
                                 "the resistance at 2 mm and the plateau",
                                 "another push speed, the base, crib and shoulder shares apart"};
  return set;
}

Observations observe_heap(double height_m, const std::vector<double>& radii_m) {
  if (radii_m.empty()) throw stats::InputError("a heap needs at least one distance L");
  if (!(height_m > 0.0) || !std::isfinite(height_m)) throw stats::InputError("a heap's H must be > 0");
  double sum = 0.0;
  for (double l : radii_m) {
    if (!(l > 0.0) || !std::isfinite(l)) throw stats::InputError("a heap's L must be > 0");
    sum += l;
  }
  const double n = static_cast<double>(radii_m.size());
  Observations h;
  h.value.resize(repose_observables().size());
  h.value[kAngle] = stats::repose_angle_deg(height_m, radii_m);
  h.value[kHeight] = height_m;
  h.value[kMeanRadius] = sum / n;
  return h;
}

Observations observe_push(double resistance_at_2mm_n, double plateau_n) {
  if (!std::isfinite(resistance_at_2mm_n) || !std::isfinite(plateau_n)) {
    throw stats::InputError("a push's resistance at 2 mm and plateau must be finite");
  }
  Observations o;
  o.value.resize(lateral_observables().size());
  o.value[kResistanceAt2mm] = resistance_at_2mm_n;
  o.value[kPlateau] = plateau_n;
  return o;
}

namespace {

std::string mm(double metres) {
  std::ostringstream out;
  out << metres * 1000.0;
  return out.str();
}

}  // namespace

std::vector<engine::LateralSample> push_curve(const std::vector<double>& displacement_m, const std::vector<double>& force_n) {
  std::vector<engine::LateralSample> curve(displacement_m.size());
  for (std::size_t k = 0; k < curve.size(); ++k) {
    curve[k].displacement = displacement_m[k];
    curve[k].lateral_force = force_n.at(k);
  }
  return curve;
}

Observations observe_push_curve(const std::vector<double>& displacement_m, const std::vector<double>& force_n,
                                const engine::PushSpec& push) {
  const std::vector<engine::LateralSample> curve = push_curve(displacement_m, force_n);
  engine::PushSpec at_2mm = push;
  at_2mm.readings = {0.002};
  const engine::LateralReading reading = engine::lateral_readings(curve, at_2mm).at(0);
  if (reading.samples == 0) {
    throw stats::InputError("no reading within " + mm(reading.window_low) + "-" + mm(reading.window_high) +
                            " mm, where the resistance at 2 mm is read");
  }
  // The plateau's stretch is the push's, whatever length a round covers, so that a measured round and the
  // model's curve are averaged over the same displacements.
  const double from = push.distance * (1.0 - push.plateau_fraction);
  const double to = push.distance * (1.0 + 1e-9);  // a reading of exactly the distance, in the file's unit
  double sum = 0.0;
  std::size_t n = 0;
  for (const engine::LateralSample& s : curve) {
    if (s.displacement < from * (1.0 - 1e-9) || s.displacement > to) continue;
    sum += s.lateral_force;
    ++n;
  }
  if (n == 0) {
    std::ostringstream fraction;
    fraction << push.plateau_fraction;
    throw stats::InputError("no reading within the plateau's stretch, " + mm(from) + "-" + mm(push.distance) +
                            " mm (the last " + fraction.str() +
                            " of the push's distance: set push.distance to what the rounds cover)");
  }
  return observe_push(reading.force, sum / static_cast<double>(n));
}

}  // namespace ballast::loop
