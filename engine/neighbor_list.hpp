#pragma once
/// Verlet pair lists built from a cell list, with a skin so they last several steps.
#include <cstdint>
#include <vector>

#include "engine/particles.hpp"
#include "engine/thread_pool.hpp"

namespace ballast::engine {

/// Candidate sphere pairs (i < j, sorted by i then j) whose gap was below the skin at build time, and for
/// each sphere the pairs it belongs to (CSR), so forces can be gathered per sphere in a fixed order. Spheres
/// of one body never pair.
struct PairList {
  std::vector<std::uint32_t> first, second;
  std::vector<std::uint32_t> particle_start;  ///< size N+1
  std::vector<std::uint32_t> particle_entries;  ///< 2 * pair + (0 if the particle is `first`, 1 if `second`)
  /// Periodic boxes only (else empty): per pair, which image of `second` touches `first`. The pair's
  /// separation is x_first - x_second + image * period along the periodic axis, fixed until the next build
  /// (positions are wrapped into the box only then).
  std::vector<std::int8_t> image;

  std::size_t size() const { return first.size(); }
};

/// A box periodic along one axis: positions along `axis` repeat every `length` from `low`.
struct PeriodicAxis {
  int axis = 0;
  double low = 0.0;
  double length = 0.0;  ///< m; more than twice the reach of any pair (2 r_max + skin), so one image at most touches
};

/// Rebuilds `out` for the active spheres: pairs of different bodies whose surfaces are closer than `skin` (m). Uses cells of
/// edge 2 r_max + skin over the particles' bounding box (across the whole period along a periodic axis, where
/// the cells wrap round and each pair takes its nearest image). The result does not depend on the pool's size.
void build_pair_list(const SphereArrays& spheres, double skin, ThreadPool& pool, PairList& out,
                     const PeriodicAxis* periodic = nullptr);

}  // namespace ballast::engine
