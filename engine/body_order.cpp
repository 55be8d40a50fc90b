#include "engine/body_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace ballast::engine {
namespace {

constexpr int kBitsPerAxis = 21;  // three axes in one 64-bit key
constexpr std::uint64_t kLastCell = (std::uint64_t{1} << kBitsPerAxis) - 1;

/// Spreads the low 21 bits of v so that bit i lands on bit 3i (the standard Morton bit interleave).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= kLastCell;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const ParticleArrays& bodies, double cell) {
  if (!(cell > 0.0)) throw std::invalid_argument("spatial_order: the cell edge must be > 0");
  const std::size_t n = bodies.size();
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::max());
  for (std::size_t b = 0; b < n; ++b) {
    if (bodies.active[b]) low = low.cwiseMin(bodies.position[b]);
  }
  const double per_cell = 1.0 / cell;
  std::vector<std::uint64_t> key(n, std::numeric_limits<std::uint64_t>::max());
  for (std::size_t b = 0; b < n; ++b) {
    if (!bodies.active[b]) continue;
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double c = std::floor((bodies.position[b][axis] - low[axis]) * per_cell);
      code |= spread_bits(static_cast<std::uint64_t>(std::min(c, static_cast<double>(kLastCell)))) << axis;
    }
    key[b] = code;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Bodies in one cell, by position; inactive bodies (all with the largest key), by id.
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (key[a] != key[b]) return key[a] < key[b];
    if (bodies.active[a]) {
      const Vec3 &x = bodies.position[a], &y = bodies.position[b];
      if (x != y) return std::tie(x.z(), x.y(), x.x()) < std::tie(y.z(), y.y(), y.x());
    }
    return bodies.id[a] < bodies.id[b];
  });
  return order;
}

std::vector<std::uint32_t> gather_bodies(const ParticleArrays& in, const SphereArrays& spheres,
                                         const std::vector<std::uint32_t>& order, ParticleArrays& out,
                                         SphereArrays& spheres_out) {
  out.id = gathered(in.id, order);
  out.material = gathered(in.material, order);
  out.clump_template = gathered(in.clump_template, order);
  out.scale = gathered(in.scale, order);
  out.radius = gathered(in.radius, order);
  out.mass = gathered(in.mass, order);
  out.inertia = gathered(in.inertia, order);
  out.position = gathered(in.position, order);
  out.orientation = gathered(in.orientation, order);
  out.principal_frame = gathered(in.principal_frame, order);
  out.velocity = gathered(in.velocity, order);
  out.angular_velocity = gathered(in.angular_velocity, order);
  out.angular_momentum = gathered(in.angular_momentum, order);
  out.force = gathered(in.force, order);
  out.torque = gathered(in.torque, order);
  out.sphere_count = gathered(in.sphere_count, order);
  out.active = gathered(in.active, order);

  std::vector<std::uint32_t> sphere_order;
  sphere_order.reserve(spheres.size());
  out.first_sphere.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    out.first_sphere[k] = static_cast<std::uint32_t>(sphere_order.size());
    const std::uint32_t first = in.first_sphere[order[k]];
    for (std::uint32_t s = first; s < first + in.sphere_count[order[k]]; ++s) sphere_order.push_back(s);
  }
  spheres_out.body.resize(sphere_order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t first = out.first_sphere[k];
    std::fill_n(spheres_out.body.begin() + first, out.sphere_count[k], static_cast<std::uint32_t>(k));
  }
  spheres_out.material = gathered(spheres.material, sphere_order);
  spheres_out.radius = gathered(spheres.radius, sphere_order);
  spheres_out.offset = gathered(spheres.offset, sphere_order);
  spheres_out.arm = gathered(spheres.arm, sphere_order);
  spheres_out.position = gathered(spheres.position, sphere_order);
  spheres_out.velocity = gathered(spheres.velocity, sphere_order);
  spheres_out.force = gathered(spheres.force, sphere_order);
  spheres_out.torque = gathered(spheres.torque, sphere_order);
  spheres_out.active = gathered(spheres.active, sphere_order);
  return sphere_order;
}

PairHistories renumbered(PairHistories h, const std::vector<std::uint32_t>& new_index) {
  const std::size_t count = h.first.size();
  for (std::size_t p = 0; p < count; ++p) {
    std::uint32_t a = new_index[h.first[p]], b = new_index[h.second[p]];
    if (a > b) {
      std::swap(a, b);
      h.tangential[p].displacement = -h.tangential[p].displacement;
      h.rolling[p].spring_torque = -h.rolling[p].spring_torque;
    }
    h.first[p] = a;
    h.second[p] = b;
  }
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t p, std::uint32_t q) {
    return std::tie(h.first[p], h.second[p]) < std::tie(h.first[q], h.second[q]);
  });
  return {gathered(std::move(h.first), order), gathered(std::move(h.second), order),
          gathered(std::move(h.tangential), order), gathered(std::move(h.rolling), order),
          gathered(std::move(h.touching), order)};
}

}  // namespace ballast::engine
