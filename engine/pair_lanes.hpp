#pragma once
/// One batch of sphere-sphere contacts laid out lane by lane (a structure of arrays), as the batched
/// contact law (pair_batch.hpp) reads and writes them. Plain data only: pair_law.cpp, which includes this,
/// is compiled once per instruction set and must define nothing another file could also define.
#include <cstddef>

namespace ballast::engine::pair_lanes {

inline constexpr std::size_t kLanes = 8;

struct Lanes {
  // In.
  alignas(64) double dx[kLanes], dy[kLanes], dz[kLanes];  // centre of i minus centre of j
  double radius_i[kLanes], radius_j[kLanes], effective_radius[kLanes], effective_mass[kLanes];
  double vx[kLanes], vy[kLanes], vz[kLanes];  // velocity of i's centre minus j's
  double wix[kLanes], wiy[kLanes], wiz[kLanes], wjx[kLanes], wjy[kLanes], wjz[kLanes];  // body spins
  double aix[kLanes], aiy[kLanes], aiz[kLanes], ajx[kLanes], ajy[kLanes], ajz[kLanes];  // arms
  double lone_i[kLanes], lone_j[kLanes];  // 1 for a lone sphere (its lever is its reach), else 0
  double inverse_inertia_i[kLanes], inverse_inertia_j[kLanes];
  double youngs[kLanes], shear[kLanes];  // E*, G*
  // -2 sqrt(5/6) beta, the factor of sqrt(S_n m*) in Eq. (13), and sqrt(S_t / S_n) (PairParameters).
  double damping_prefactor[kLanes], damping_scale[kLanes];
  double static_friction[kLanes], rolling_friction[kLanes], rolling[kLanes];  // rolling: 1 for CDT, 0 none
  // 1 or 0: the CDT's lever is R* (RollingLever::Effective), and its torque is capped (rolling_torque_cap).
  double rolling_effective[kLanes], rolling_cap[kLanes];
  double spring_keeps_length[kLanes];  // 1: TangentialSpring::Rotate, 0: Project
  // In and out: the tangential spring.
  double hx[kLanes], hy[kLanes], hz[kLanes];
  // Out.
  double fx[kLanes], fy[kLanes], fz[kLanes];
  double tix[kLanes], tiy[kLanes], tiz[kLanes], tjx[kLanes], tjy[kLanes], tjz[kLanes];
  double overlap[kLanes];
};

/// The law for one batch, compiled for AVX-512, AVX2 and SSE2 on x86-64, and with the compiler's generic
/// two-lane vectors elsewhere (pair_law.cpp); pair_batch.cpp picks one.
void contact_law_avx512(Lanes& lanes, double dt);
void contact_law_avx2(Lanes& lanes, double dt);
void contact_law_sse2(Lanes& lanes, double dt);
void contact_law_generic(Lanes& lanes, double dt);

}  // namespace ballast::engine::pair_lanes
