#pragma once
/// Particle-size distributions by mass (grading curves) and the sampling of particle sizes that follow them.
#include <cstdint>
#include <string>
#include <vector>

namespace ballast::engine {

/// A grading: bands of particle size, each with the fraction of the total mass it holds. Built from a sieve
/// curve (sizes spread within each band) or from discrete size classes (every particle of a class has its
/// size), as sphere codes use. Size means the sieve aperture a particle passes (a sphere's diameter), m.
struct Grading {
  struct Band {
    double smallest = 0.0;  ///< m
    double largest = 0.0;   ///< m; equal to `smallest` for a discrete class
    double mass_fraction = 0.0;
  };
  std::vector<Band> bands;
  std::vector<double> sieve_sizes;  ///< m, ascending: where the realised curve is reported
  std::string source;               ///< where the curve comes from
};

/// A grading from a sieve curve: ascending sieve sizes (m) and the percent of mass passing each
/// (non-decreasing, 0 at the first sieve, 100 at the last). Within a band the passing curve is taken as
/// linear in size, i.e. mass spread evenly over the band. Throws SceneError naming the bad entry.
Grading grading_from_sieve_curve(const std::vector<double>& sieve_sizes, const std::vector<double>& passing_pct,
                                 std::string source = {});

/// A grading from discrete size classes (m) with their mass fractions (summing to 1 within 1e-6).
Grading grading_from_size_classes(const std::vector<double>& sizes, const std::vector<double>& mass_fractions,
                                  std::string source = {});

/// The default special-grade ballast curve for high-speed lines (TB/T 2140-2008, shown only as a figure in
/// the seed paper, Fig. 2; numbers from shared/reference/seed-paper.json "grading"): square-hole sieves
/// 22.4, 31.5, 40, 50, 63 mm with 0, 11.7, 46.7, 84.3, 100 % passing, near the middle of the envelope.
Grading special_grade_ballast();

/// Draws `count` particle sizes whose masses follow the grading, for particles of mass
/// `mass_per_cubed_size` x size^3 (a sphere: density pi / 6). Each next particle goes to the band whose mass
/// is furthest below its share of the mass so far, so the realised curve tracks the target to within about
/// one particle's mass; within a band the size is drawn so that mass is spread evenly over sizes (number
/// density proportional to size^-3). Deterministic for a seed on every platform.
std::vector<double> sample_sizes(const Grading& grading, std::size_t count, double mass_per_cubed_size,
                                 std::uint64_t seed);

/// The smallest and the largest size any band holds (m).
double smallest_size(const Grading& grading);
double largest_size(const Grading& grading);

/// Spheres of the grading's sizes per unit of their solid volume (1/m^3), by mass as sample_sizes draws
/// them: sum over bands of f_k E_k[1 / v(d)], v(d) = pi d^3 / 6, with d spread evenly by mass over [a, b]
/// (E[1/d^3] = (1/a^2 - 1/b^2) / (2 (b - a))) or d = a for a discrete class. For limits on a test's size.
double particles_per_solid_volume(const Grading& grading);

/// The target curve: percent of mass passing each of the grading's sieves, from its bands.
std::vector<double> target_passing_percent(const Grading& grading);

/// The realised curve: percent of the sample's mass passing each of the grading's sieves.
std::vector<double> passing_percent(const Grading& grading, const std::vector<double>& sizes,
                                    double mass_per_cubed_size);

}  // namespace ballast::engine
