#pragma once
/// The order bodies and spheres are kept in memory: along a space-filling curve, so that a block of
/// consecutive bodies is a compact region of space. The step splits its loops into blocks of consecutive
/// bodies, one per thread; when index order no longer follows space (a heap that has slumped and spread),
/// each thread's pairs reach into the other's bodies and the cache lines move between the cores every
/// step. Renumbering at each neighbour-list rebuild keeps the blocks compact.
///
/// The order depends on positions only (ties broken by position, then by id), never on the scene's
/// listing or the thread count, so a run stays reproducible and a scene listed in another order runs the
/// same bodies in the same memory order.
#include <cstdint>
#include <vector>

#include "engine/contact_law.hpp"
#include "engine/particles.hpp"

namespace ballast::engine {

/// The bodies' new order: order[k] is the index of the body that goes to place k. Active bodies follow a
/// Morton (Z-order) curve over cells of edge `cell` (m, > 0) from the lowest corner of their positions;
/// inactive bodies go last, by id.
std::vector<std::uint32_t> spatial_order(const ParticleArrays& bodies, double cell);

/// `values` rearranged: out[k] = values[order[k]]. Moves the elements (order is a permutation).
template <class T>
std::vector<T> gathered(std::vector<T>&& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::uint32_t from : order) out.push_back(std::move(values[from]));
  return out;
}
/// `values` rearranged as above, copied.
template <class T>
std::vector<T> gathered(const std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::uint32_t from : order) out.push_back(values[from]);
  return out;
}

/// Bodies and their spheres rearranged: body k of `bodies_out` is body body_order[k] of `bodies`, each
/// body's spheres follow it contiguously in their own order, and the spheres' body indices and the bodies'
/// first sphere are renumbered to match. Returns the sphere order (out sphere k is `spheres` sphere
/// result[k]), for the per-sphere data that lives outside these arrays.
std::vector<std::uint32_t> gather_bodies(const ParticleArrays& bodies, const SphereArrays& spheres,
                                         const std::vector<std::uint32_t>& body_order,
                                         ParticleArrays& bodies_out, SphereArrays& spheres_out);

/// The contact histories of a candidate pair list, carried over to a new one.
struct PairHistories {
  std::vector<std::uint32_t> first, second;  ///< sphere indices, first < second, sorted by (first, second)
  std::vector<TangentialHistory> tangential;
  std::vector<RollingHistory> rolling;
  std::vector<std::uint8_t> touching;
};

/// `histories` with its spheres renumbered: sphere s becomes new_index[s]. A pair whose spheres change
/// places keeps its history seen from its new first sphere: the tangential spring (the first sphere's
/// displacement relative to the second's) and the rolling spring torque (on the first) change sign. The
/// result is sorted by (first, second) again.
PairHistories renumbered(PairHistories histories, const std::vector<std::uint32_t>& new_index);

}  // namespace ballast::engine
