#include "engine/pair_batch.hpp"

#include <algorithm>
#include <cmath>

#include "engine/pair_lanes.hpp"

namespace ballast::engine {
namespace {

using pair_lanes::kLanes;
using pair_lanes::Lanes;
using ContactLaw = void (*)(Lanes&, double);

// The build of the law for `lane_width` (0: the widest this processor runs, chosen once).
ContactLaw law_for(int lane_width) {
#if defined(__x86_64__)
  static const int widest = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return 8;
    if (__builtin_cpu_supports("avx2")) return 4;
    return 2;
  }();
  switch (lane_width == 0 ? widest : lane_width) {
    case 8:
      return pair_lanes::contact_law_avx512;
    case 4:
      return pair_lanes::contact_law_avx2;
    default:
      return pair_lanes::contact_law_sse2;
  }
#else
  (void)lane_width;
  return pair_lanes::contact_law_generic;
#endif
}

// Lanes [begin, end) take the parameters of one material pair.
void set_parameters(Lanes& in, const PairParameters& params, std::size_t begin, std::size_t end) {
  const double damping_prefactor = -contact_detail::kDampingFactor * params.damping_ratio;
  const double rolling = params.rolling_model == RollingModel::ConstantTorque ? 1.0 : 0.0;
  const double effective = params.rolling_lever == RollingLever::Effective ? 1.0 : 0.0;
  const double cap = params.rolling_torque_cap ? 1.0 : 0.0;
  const double keeps_length = params.tangential_spring == TangentialSpring::Rotate ? 1.0 : 0.0;
  for (std::size_t l = begin; l < end; ++l) {
    in.youngs[l] = params.effective_youngs_modulus;
    in.shear[l] = params.effective_shear_modulus;
    in.damping_prefactor[l] = damping_prefactor;
    in.damping_scale[l] = params.tangential_damping_scale;
    in.static_friction[l] = params.static_friction;
    in.rolling_friction[l] = params.rolling_friction;
    in.rolling[l] = rolling;
    in.rolling_effective[l] = effective;
    in.rolling_cap[l] = cap;
    in.spring_keeps_length[l] = keeps_length;
  }
}

}  // namespace

void touching_pairs_batch(const PairBatchArrays& a, const std::uint32_t* pairs, std::size_t count,
                          double* overlap, int lane_width) {
  const ContactLaw contact_law = law_for(lane_width);
  Lanes in;
  std::size_t interaction[kLanes];  // index of each lane's pair in the parameter table
  for (std::size_t start = 0; start < count; start += kLanes) {
    const std::size_t filled = std::min(kLanes, count - start);
    // A short last batch repeats its last pair in the spare lanes, and only the filled lanes are stored.
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::uint32_t p = pairs[start + std::min(l, filled - 1)];
      const std::uint32_t i = a.first[p], j = a.second[p];
      const std::uint32_t bi = a.body[i], bj = a.body[j];
      const Vec3 d = pair_separation(a, p);
      in.dx[l] = d.x();
      in.dy[l] = d.y();
      in.dz[l] = d.z();
      in.radius_i[l] = a.radius[i];
      in.radius_j[l] = a.radius[j];
      in.effective_radius[l] = a.effective_radius[p];
      in.effective_mass[l] = a.effective_mass[p];
      const Vec3& vi = a.velocity[i];
      const Vec3& vj = a.velocity[j];
      in.vx[l] = vi.x() - vj.x();
      in.vy[l] = vi.y() - vj.y();
      in.vz[l] = vi.z() - vj.z();
      const Vec3& wi = a.angular_velocity[bi];
      const Vec3& wj = a.angular_velocity[bj];
      in.wix[l] = wi.x();
      in.wiy[l] = wi.y();
      in.wiz[l] = wi.z();
      in.wjx[l] = wj.x();
      in.wjy[l] = wj.y();
      in.wjz[l] = wj.z();
      const Vec3& arm_i = a.arm[i];
      const Vec3& arm_j = a.arm[j];
      in.aix[l] = arm_i.x();
      in.aiy[l] = arm_i.y();
      in.aiz[l] = arm_i.z();
      in.ajx[l] = arm_j.x();
      in.ajy[l] = arm_j.y();
      in.ajz[l] = arm_j.z();
      in.lone_i[l] = a.sphere_count[bi] == 1 ? 1.0 : 0.0;
      in.lone_j[l] = a.sphere_count[bj] == 1 ? 1.0 : 0.0;
      in.inverse_inertia_i[l] = a.inverse_smallest_inertia[bi];
      in.inverse_inertia_j[l] = a.inverse_smallest_inertia[bj];
      interaction[l] = a.material[i] * a.materials + a.material[j];
      const Vec3& h = a.tangential[p].displacement;
      in.hx[l] = h.x();
      in.hy[l] = h.y();
      in.hz[l] = h.z();
    }
    // Most batches are of one material pair (ballast on ballast): fill its lanes with one constant each.
    bool uniform = true;
    for (std::size_t l = 1; l < kLanes; ++l) uniform = uniform && interaction[l] == interaction[0];
    if (uniform) {
      set_parameters(in, a.table[interaction[0]], 0, kLanes);
    } else {
      for (std::size_t l = 0; l < kLanes; ++l) set_parameters(in, a.table[interaction[l]], l, l + 1);
    }
    contact_law(in, a.dt);
    for (std::size_t l = 0; l < filled; ++l) {
      const std::uint32_t p = pairs[start + l];
      a.tangential[p].displacement = Vec3(in.hx[l], in.hy[l], in.hz[l]);
      a.force[p] = Vec3(in.fx[l], in.fy[l], in.fz[l]);
      a.torque_first[p] = Vec3(in.tix[l], in.tiy[l], in.tiz[l]);
      a.torque_second[p] = Vec3(in.tjx[l], in.tjy[l], in.tjz[l]);
      overlap[start + l] = in.overlap[l];
    }
  }
}

bool pair_law_supported(int lane_width) {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (lane_width == 8) return __builtin_cpu_supports("avx512f");
  if (lane_width == 4) return __builtin_cpu_supports("avx2");
  return lane_width == 2;
#else
  return lane_width == 2;
#endif
}

}  // namespace ballast::engine
