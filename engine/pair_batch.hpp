#pragma once
/// The sphere-sphere contact law for many contacts at once: Hertz-Mindlin with Coulomb friction and the
/// constant-torque rolling model (or none), the laws of contact_law.hpp evaluated lane by lane in batches
/// the compiler turns into vector instructions. Every lane does the same operations in the same order as
/// hertz_mindlin and rolling_resistance, and a branch of those becomes a select, so a contact's force is
/// bit-identical to theirs (test "the batched pair law matches the per-contact law bit for bit").
///
/// Why: the per-contact loop is latency- and branch-bound (whether a spring slides, whether the rolling
/// torque is capped), and 58% of a step on the repose test's lift (perf). The batch turns those branches
/// into masks and does 4 or 8 contacts per instruction. The elastic-plastic rolling model keeps the
/// per-contact path.
#include <cstddef>
#include <cstdint>

#include "engine/contact_law.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// What the batched law reads and writes: the engine's arrays, by plain pointers.
struct PairBatchArrays {
  // Per candidate pair.
  const std::uint32_t* first = nullptr;
  const std::uint32_t* second = nullptr;
  const double* effective_radius = nullptr;  ///< R*, Eq. (10)
  const double* effective_mass = nullptr;    ///< m*, Eq. (15)
  TangentialHistory* tangential = nullptr;
  RollingHistory* rolling = nullptr;
  Vec3* force = nullptr;          ///< on `first`
  Vec3* torque_first = nullptr;   ///< on `first`, about its sphere's centre
  Vec3* torque_second = nullptr;  ///< on `second`, about its sphere's centre
  // Per sphere.
  const Vec3* position = nullptr;
  const Vec3* velocity = nullptr;
  const Vec3* arm = nullptr;  ///< centre of mass to sphere centre, world frame
  const double* radius = nullptr;
  const std::uint32_t* body = nullptr;
  const std::uint32_t* material = nullptr;
  // Per body.
  const Vec3* angular_velocity = nullptr;
  const std::uint32_t* sphere_count = nullptr;
  const double* inverse_smallest_inertia = nullptr;
  const double* smallest_inertia = nullptr;  ///< kg m^2; the elastic-plastic model's rolling inertia
  const double* mass = nullptr;
  // Per material pair: table[material_i * materials + material_j].
  const PairParameters* table = nullptr;
  std::size_t materials = 0;
  double dt = 0.0;
  // A periodic box: per pair, the image of `second` that touches `first` (PairList::image); null otherwise.
  const std::int8_t* image = nullptr;
  int periodic_axis = 0;
  double period = 0.0;  ///< m
};

/// Pair p's separation: its first sphere's centre minus the nearest image of its second's. Only pairs
/// across the periodic faces have an image other than 0, so the shift is a branch almost never taken rather
/// than a multiply on every pair (docs/lateral.md, "What it costs").
[[gnu::always_inline]] inline Vec3 pair_separation(const PairBatchArrays& a, std::uint32_t p) {
  Vec3 d = a.position[a.first[p]] - a.position[a.second[p]];
  if (a.image && a.image[p] != 0) d[a.periodic_axis] += a.image[p] * a.period;
  return d;
}

/// The contact of one touching pair, p, by the per-contact laws (any rolling model): its force, both
/// torques and histories, as the batch computes them. Returns the overlap. The pair list holds active
/// spheres only, and p's spheres overlap.
[[gnu::always_inline]] inline double touching_pair_contact(const PairBatchArrays& a, std::uint32_t p) {
  const std::uint32_t i = a.first[p], j = a.second[p];
  const Vec3 d = pair_separation(a, p);
  const double radius_i = a.radius[i], radius_j = a.radius[j];
  const double distance = std::sqrt(d.squaredNorm());
  const std::uint32_t bi = a.body[i], bj = a.body[j];
  ContactGeometry g;
  g.normal = distance > 0.0 ? Vec3(d * (1.0 / distance)) : Vec3::UnitZ();
  g.overlap = radius_i + radius_j - distance;
  // The contact point sits midway through the overlap, at arm_i = -a_i n from i's centre and arm_j = a_j n
  // from j's. Both arms lie along n, so the surface velocities and the torques each take one cross product:
  // w_i x arm_i - w_j x arm_j = (a_i w_i + a_j w_j) x (-n), arm_i x F = -a_i (n x F), and
  // arm_j x (-F) = -a_j (n x F).
  const double half_overlap = 0.5 * g.overlap;
  const double reach_i = radius_i - half_overlap, reach_j = radius_j - half_overlap;  // a_i, a_j
  g.effective_radius = a.effective_radius[p];
  g.effective_mass = a.effective_mass[p];
  const Vec3& omega_i = a.angular_velocity[bi];
  const Vec3& omega_j = a.angular_velocity[bj];
  g.relative_velocity = a.velocity[i] - a.velocity[j] + g.normal.cross(omega_i * reach_i + omega_j * reach_j);
  const PairParameters& params = a.table[a.material[i] * a.materials + a.material[j]];
  const ContactForce cf = hertz_mindlin(params, g, a.tangential[p], a.dt);
  const Vec3 normal_cross_force = g.normal.cross(cf.force);
  Vec3 torque_first = normal_cross_force * -reach_i;
  Vec3 torque_second = normal_cross_force * -reach_j;
  if (params.rolling_model != RollingModel::None) {
    // Eq. (18): R is the distance from the contact point to the body's centre of mass; a lone sphere's
    // centre is its body's, so its lever is its radius less half the overlap.
    RollingGeometry r;
    r.normal = g.normal;
    r.relative_angular_velocity = omega_i - omega_j;
    r.lever_i = a.sphere_count[bi] == 1 ? reach_i : (a.arm[i] - g.normal * reach_i).norm();
    r.lever_j = a.sphere_count[bj] == 1 ? reach_j : (a.arm[j] + g.normal * reach_j).norm();
    r.inverse_inertia_i = a.inverse_smallest_inertia[bi];
    r.inverse_inertia_j = a.inverse_smallest_inertia[bj];
    r.effective_radius = g.effective_radius;
    r.normal_stiffness = cf.normal_stiffness;
    if (has_rolling_spring(params.rolling_model)) {
      r.rolling_inertia = 1.0 / (1.0 / (a.smallest_inertia[bi] + a.mass[bi] * r.lever_i * r.lever_i) +
                                 1.0 / (a.smallest_inertia[bj] + a.mass[bj] * r.lever_j * r.lever_j));
    }
    const RollingTorque rt = rolling_resistance(params, r, cf, a.rolling[p], a.dt);
    torque_first += rt.on_i;
    torque_second += rt.on_j;
  }
  a.force[p] = cf.force;
  a.torque_first[p] = torque_first;
  a.torque_second[p] = torque_second;
  return g.overlap;
}

/// Computes the contacts of `count` touching pairs (indices into the pair arrays, whose material pairs use
/// the constant-torque rolling model or none): the force and both torques of each, and its tangential
/// history, bit-identical to touching_pair_contact. overlap[k] receives pair k's overlap, for the caller's
/// tally. `lane_width` picks the build of the law: 0 the widest the processor runs (AVX-512: 8, AVX2: 4,
/// SSE2: 2); the tests name each one the processor has.
void touching_pairs_batch(const PairBatchArrays& arrays, const std::uint32_t* pairs, std::size_t count,
                          double* overlap, int lane_width = 0);

/// Whether this processor runs the law's build for `lane_width` lanes (2, 4 or 8).
bool pair_law_supported(int lane_width);

}  // namespace ballast::engine
