#include "engine/grading.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "engine/errors.hpp"

namespace ballast::engine {
namespace {

// A uniform double in [0, 1) from the generator's bits: std::uniform_real_distribution differs between
// standard libraries, and a seed must give the same sample everywhere.
double unit_uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string at(const char* what, std::size_t index) {
  std::ostringstream s;
  s << what << "[" << index << "]";
  return s.str();
}

}  // namespace

Grading grading_from_sieve_curve(const std::vector<double>& sieve_sizes, const std::vector<double>& passing_pct,
                                 std::string source) {
  if (sieve_sizes.size() < 2) throw SceneError("grading: sieve_sizes needs at least two sieves");
  if (passing_pct.size() != sieve_sizes.size()) {
    throw SceneError("grading: passing_pct has " + std::to_string(passing_pct.size()) + " entries for " +
                     std::to_string(sieve_sizes.size()) + " sieves");
  }
  for (std::size_t k = 0; k < sieve_sizes.size(); ++k) {
    if (!(sieve_sizes[k] > 0.0)) throw SceneError("grading: " + at("sieve_sizes", k) + " must be > 0");
    if (k > 0 && !(sieve_sizes[k] > sieve_sizes[k - 1]))
      throw SceneError("grading: " + at("sieve_sizes", k) + " must be larger than the sieve before it");
    if (!(passing_pct[k] >= 0.0 && passing_pct[k] <= 100.0))
      throw SceneError("grading: " + at("passing_pct", k) + " must be within 0..100");
    if (k > 0 && passing_pct[k] < passing_pct[k - 1])
      throw SceneError("grading: " + at("passing_pct", k) + " is below the sieve before it (passing never falls)");
  }
  if (passing_pct.front() != 0.0)
    throw SceneError("grading: passing_pct[0] must be 0 (the smallest sieve bounds the sample)");
  if (passing_pct.back() != 100.0) throw SceneError("grading: the last passing_pct must be 100");
  Grading g;
  g.sieve_sizes = sieve_sizes;
  g.source = std::move(source);
  for (std::size_t k = 1; k < sieve_sizes.size(); ++k) {
    const double fraction = (passing_pct[k] - passing_pct[k - 1]) / 100.0;
    if (fraction > 0.0) g.bands.push_back({sieve_sizes[k - 1], sieve_sizes[k], fraction});
  }
  return g;
}

Grading grading_from_size_classes(const std::vector<double>& sizes, const std::vector<double>& mass_fractions,
                                  std::string source) {
  if (sizes.empty()) throw SceneError("grading: size classes need at least one size");
  if (mass_fractions.size() != sizes.size()) throw SceneError("grading: one mass fraction per size class");
  double total = 0.0;
  Grading g;
  g.source = std::move(source);
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (!(sizes[k] > 0.0)) throw SceneError("grading: " + at("sizes", k) + " must be > 0");
    if (k > 0 && !(sizes[k] > sizes[k - 1])) throw SceneError("grading: " + at("sizes", k) + " must be ascending");
    if (!(mass_fractions[k] >= 0.0)) throw SceneError("grading: " + at("mass_fractions", k) + " must be >= 0");
    total += mass_fractions[k];
    if (mass_fractions[k] > 0.0) g.bands.push_back({sizes[k], sizes[k], mass_fractions[k]});
  }
  if (std::abs(total - 1.0) > 1e-6) throw SceneError("grading: mass fractions must sum to 1");
  g.sieve_sizes = sizes;
  return g;
}

Grading special_grade_ballast() {
  return grading_from_sieve_curve({0.0224, 0.0315, 0.040, 0.050, 0.063}, {0.0, 11.7, 46.7, 84.3, 100.0},
                                  "special-grade ballast, TB/T 2140-2008 via the seed paper's Fig. 2 "
                                  "(shared/reference/seed-paper.json, grading.default_curve_passing_pct)");
}

std::vector<double> sample_sizes(const Grading& grading, std::size_t count, double mass_per_cubed_size,
                                 std::uint64_t seed) {
  if (grading.bands.empty()) throw SceneError("grading: no band holds any mass");
  std::mt19937_64 rng(seed);
  std::vector<double> band_mass(grading.bands.size(), 0.0);
  std::vector<double> sizes;
  sizes.reserve(count);
  double total = 0.0;
  for (std::size_t n = 0; n < count; ++n) {
    // The band most short of its share; ties go to the lower index, so the choice is deterministic.
    std::size_t pick = 0;
    double worst = -1e300;
    for (std::size_t b = 0; b < grading.bands.size(); ++b) {
      const double deficit = grading.bands[b].mass_fraction * total - band_mass[b];
      if (deficit > worst) {
        worst = deficit;
        pick = b;
      }
    }
    const Grading::Band& band = grading.bands[pick];
    double size = band.smallest;
    if (band.largest > band.smallest) {
      // Inverse of the cumulative number distribution for number density ~ size^-3 (mass even in size).
      const double a = 1.0 / (band.smallest * band.smallest), b = 1.0 / (band.largest * band.largest);
      size = 1.0 / std::sqrt(a - unit_uniform(rng) * (a - b));
    }
    const double mass = mass_per_cubed_size * size * size * size;
    band_mass[pick] += mass;
    total += mass;
    sizes.push_back(size);
  }
  return sizes;
}

std::vector<double> target_passing_percent(const Grading& grading) {
  std::vector<double> passing;
  for (double sieve : grading.sieve_sizes) {
    double fraction = 0.0;
    for (const Grading::Band& band : grading.bands) {
      if (band.largest <= sieve * (1.0 + 1e-12)) {
        fraction += band.mass_fraction;
      } else if (band.smallest < sieve) {  // mass spread evenly over the band's sizes
        fraction += band.mass_fraction * (sieve - band.smallest) / (band.largest - band.smallest);
      }
    }
    passing.push_back(100.0 * fraction);
  }
  return passing;
}

std::vector<double> passing_percent(const Grading& grading, const std::vector<double>& sizes,
                                    double mass_per_cubed_size) {
  std::vector<double> passing(grading.sieve_sizes.size(), 0.0);
  double total = 0.0;
  for (double size : sizes) {
    const double mass = mass_per_cubed_size * size * size * size;
    total += mass;
    for (std::size_t k = 0; k < grading.sieve_sizes.size(); ++k) {
      // A particle as large as the aperture is taken to pass it (sizes drawn at a band's upper edge).
      if (size <= grading.sieve_sizes[k] * (1.0 + 1e-12)) passing[k] += mass;
    }
  }
  if (total > 0.0) {
    for (double& p : passing) p *= 100.0 / total;
  }
  return passing;
}

double smallest_size(const Grading& g) {
  double s = std::numeric_limits<double>::max();
  for (const auto& band : g.bands) s = std::min(s, band.smallest);
  return s;
}

double largest_size(const Grading& g) {
  double s = 0.0;
  for (const auto& band : g.bands) s = std::max(s, band.largest);
  return s;
}

double particles_per_solid_volume(const Grading& g) {
  double per_volume = 0.0;
  for (const Grading::Band& band : g.bands) {
    const double a = band.smallest, b = band.largest;
    const double inverse_cube = b > a ? (1.0 / (a * a) - 1.0 / (b * b)) / (2.0 * (b - a)) : 1.0 / (a * a * a);
    per_volume += band.mass_fraction * 6.0 / M_PI * inverse_cube;
  }
  return per_volume;
}

}  // namespace ballast::engine
