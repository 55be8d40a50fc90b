// The batched sphere-sphere law (see pair_batch.hpp), written with the compiler's vector types so that each
// line below is one instruction for W lanes at once. On x86-64 this file is compiled three times, with
// -mavx512f, -mavx2 and the baseline (SSE2), each defining BALLAST_PAIR_LAW_NAME (elsewhere once, with
// generic two-lane vectors); so it defines nothing else with external linkage (an inline function compiled
// here for AVX-512 could otherwise be the copy the linker keeps for every caller).
//
// touching_pair_contact (hertz_mindlin, then rolling_resistance's constant-torque branch) is written out
// per component in the same order of operations: Eigen's sums of three terms are ((x + y) + z), its cross
// product is (a_y b_z - a_z b_y, a_z b_x - a_x b_z, a_x b_y - a_y b_x), and -ffp-contract=off keeps every
// product and sum rounded on its own in both. A lane does what the scalar code does, in IEEE arithmetic,
// so the results are the same bits. Each branch there is a select here with both sides computed; the side
// a lane does not take may hold an infinity or a NaN, which the select drops.
#include <cstring>

#include "engine/pair_lanes.hpp"

#if defined(__AVX512F__)
#define BALLAST_LAW_WIDTH 8
#elif defined(__AVX2__)
#define BALLAST_LAW_WIDTH 4
#else
#define BALLAST_LAW_WIDTH 2
#endif

namespace ballast::engine::pair_lanes {
namespace {

constexpr std::size_t kWidth = BALLAST_LAW_WIDTH;
typedef double V __attribute__((vector_size(8 * BALLAST_LAW_WIDTH)));
typedef long M __attribute__((vector_size(8 * BALLAST_LAW_WIDTH)));  // a comparison: all ones or zero

// The compiler turns this into one packed square root (checked in the disassembly: vsqrtpd on zmm, ymm,
// sqrtpd on xmm), which rounds each lane as std::sqrt does.
inline V root(V x) {
  for (std::size_t k = 0; k < kWidth; ++k) x[k] = __builtin_sqrt(x[k]);
  return x;
}

inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void store(double* p, V v) { std::memcpy(p, &v, sizeof v); }

}  // namespace

void BALLAST_PAIR_LAW_NAME(Lanes& in, double dt) {
  const V zero = {};
  const V one = zero + 1.0;
  for (std::size_t l = 0; l < kLanes; l += kWidth) {
    const V dx = load(in.dx + l), dy = load(in.dy + l), dz = load(in.dz + l);
    const V radius_i = load(in.radius_i + l), radius_j = load(in.radius_j + l);
    const V distance = root(dx * dx + dy * dy + dz * dz);
    const V inverse_distance = 1.0 / distance;
    const M apart_centres = distance > 0.0;
    const V nx = apart_centres ? dx * inverse_distance : zero;
    const V ny = apart_centres ? dy * inverse_distance : zero;
    const V nz = apart_centres ? dz * inverse_distance : one;
    const V overlap = radius_i + radius_j - distance;
    const V half_overlap = 0.5 * overlap;
    const V reach_i = radius_i - half_overlap, reach_j = radius_j - half_overlap;
    // Relative velocity of the surfaces: v_i - v_j + n x (a_i w_i + a_j w_j).
    const V wix = load(in.wix + l), wiy = load(in.wiy + l), wiz = load(in.wiz + l);
    const V wjx = load(in.wjx + l), wjy = load(in.wjy + l), wjz = load(in.wjz + l);
    const V sx = wix * reach_i + wjx * reach_j;
    const V sy = wiy * reach_i + wjy * reach_j;
    const V sz = wiz * reach_i + wjz * reach_j;
    const V rx = load(in.vx + l) + (ny * sz - nz * sy);
    const V ry = load(in.vy + l) + (nz * sx - nx * sz);
    const V rz = load(in.vz + l) + (nx * sy - ny * sx);

    // Hertz-Mindlin, Eqs. (8)-(17), as in hertz_mindlin.
    const V youngs = load(in.youngs + l);
    const V sqrt_r_delta = root(load(in.effective_radius + l) * overlap);
    const V elastic_normal = 4.0 / 3.0 * youngs * sqrt_r_delta * overlap;
    const V normal_stiffness = 2.0 * youngs * sqrt_r_delta;
    const V tangential_stiffness = 8.0 * load(in.shear + l) * sqrt_r_delta;
    const V normal_damping =
        load(in.damping_prefactor + l) * root(normal_stiffness * load(in.effective_mass + l));
    const V tangential_damping = normal_damping * load(in.damping_scale + l);
    const V normal_speed = nx * rx + ny * ry + nz * rz;
    const V tvx = rx - nx * normal_speed, tvy = ry - ny * normal_speed, tvz = rz - nz * normal_speed;
    const V normal_force = elastic_normal - normal_damping * normal_speed;

    // rotate_into_plane(h, n) (or the projection alone), then the step's elongation.
    const V hx = load(in.hx + l), hy = load(in.hy + l), hz = load(in.hz + l);
    const V along = nx * hx + ny * hy + nz * hz;
    const V px = hx - nx * along, py = hy - ny * along, pz = hz - nz * along;
    const V in_plane_sq = px * px + py * py + pz * pz;
    const V u = along * along / in_plane_sq;
    const M keeps_length = load(in.spring_keeps_length + l) != 0.0;
    const V scale = keeps_length ? (u < 1e-6 ? 1.0 + u * (0.5 - 0.125 * u) : root(1.0 + u)) : one;
    const M in_plane = along == 0.0, folded = in_plane_sq == 0.0;
    const V ex = (in_plane ? hx : folded ? zero : px * scale) + tvx * dt;
    const V ey = (in_plane ? hy : folded ? zero : py * scale) + tvy * dt;
    const V ez = (in_plane ? hz : folded ? zero : pz * scale) + tvz * dt;

    // Eq. (11) and the Coulomb cap.
    const V negative_stiffness = -tangential_stiffness;
    V tx = negative_stiffness * ex - tangential_damping * tvx;
    V ty = negative_stiffness * ey - tangential_damping * tvy;
    V tz = negative_stiffness * ez - tangential_damping * tvz;
    const V load_n = normal_force < 0.0 ? zero : normal_force;  // std::max(normal_force, 0.0)
    const V coulomb_limit = load(in.static_friction + l) * load_n;
    const V tangential_sq = tx * tx + ty * ty + tz * tz;
    const M sliding = tangential_sq > coulomb_limit * coulomb_limit;
    const V cap = coulomb_limit / root(tangential_sq);
    tx = sliding ? tx * cap : tx;
    ty = sliding ? ty * cap : ty;
    tz = sliding ? tz * cap : tz;
    const V per_stiffness = -1.0 / tangential_stiffness;
    const M stiff = tangential_stiffness > 0.0;
    store(in.hx + l, sliding ? (stiff ? tx * per_stiffness : zero) : ex);
    store(in.hy + l, sliding ? (stiff ? ty * per_stiffness : zero) : ey);
    store(in.hz + l, sliding ? (stiff ? tz * per_stiffness : zero) : ez);
    const V fx = nx * normal_force + tx, fy = ny * normal_force + ty, fz = nz * normal_force + tz;

    // Torques about the spheres' centres: -a (n x F).
    const V cx = ny * fz - nz * fy, cy = nz * fx - nx * fz, cz = nx * fy - ny * fx;
    const V minus_reach_i = -reach_i, minus_reach_j = -reach_j;
    V tix = cx * minus_reach_i, tiy = cy * minus_reach_i, tiz = cz * minus_reach_i;
    V tjx = cx * minus_reach_j, tjy = cy * minus_reach_j, tjz = cz * minus_reach_j;

    // Eq. (18), the constant-torque model, as in rolling_resistance; levers as in touching_pair_contact.
    const V ox = wix - wjx, oy = wiy - wjy, oz = wiz - wjz;
    const V lix = load(in.aix + l) - nx * reach_i, liy = load(in.aiy + l) - ny * reach_i,
            liz = load(in.aiz + l) - nz * reach_i;
    const V ljx = load(in.ajx + l) + nx * reach_j, ljy = load(in.ajy + l) + ny * reach_j,
            ljz = load(in.ajz + l) + nz * reach_j;
    const V lever_i = load(in.lone_i + l) != 0.0 ? reach_i : root(lix * lix + liy * liy + liz * liz);
    const V lever_j = load(in.lone_j + l) != 0.0 ? reach_j : root(ljx * ljx + ljy * ljy + ljz * ljz);
    const V spin_sq = ox * ox + oy * oy + oz * oz;
    const V spin = root(spin_sq);
    const M capped = load(in.rolling_cap + l) != 0.0;
    const V inverse_inertia_i = load(in.inverse_inertia_i + l),
            inverse_inertia_j = load(in.inverse_inertia_j + l);
    const V torque = load(in.rolling_friction + l) * load_n;
    const V spin_change_per_torque = dt * (lever_i * inverse_inertia_i + lever_j * inverse_inertia_j);
    const V magnitude =
        (capped & (torque * spin_change_per_torque > spin)) ? spin / spin_change_per_torque : torque;
    const V per_spin = magnitude / spin;
    const V on_i = -per_spin * lever_i, on_j = per_spin * lever_j;
    // The effective lever (constant_torque_effective): M = mu_r F_el R* w/|w| less its part along n, -M on i
    // and +M on j.
    const V torque_e = load(in.rolling_friction + l) * elastic_normal * load(in.effective_radius + l);
    const V spin_change_e = dt * (inverse_inertia_i + inverse_inertia_j);
    const V magnitude_e = (capped & (torque_e * spin_change_e > spin)) ? spin / spin_change_e : torque_e;
    const V per_spin_e = magnitude_e / spin;
    const V mx0 = ox * per_spin_e, my0 = oy * per_spin_e, mz0 = oz * per_spin_e;
    const V m_along = nx * mx0 + ny * my0 + nz * mz0;
    const V mx = mx0 - nx * m_along, my = my0 - ny * m_along, mz = mz0 - nz * m_along;
    const M effective = load(in.rolling_effective + l) != 0.0;
    const V ai_x = effective ? -mx : ox * on_i, ai_y = effective ? -my : oy * on_i,
            ai_z = effective ? -mz : oz * on_i;
    const V aj_x = effective ? mx : ox * on_j, aj_y = effective ? my : oy * on_j,
            aj_z = effective ? mz : oz * on_j;
    // No load or no spin: the model's torque is zero, and zero is added.
    const M turning = ((effective ? elastic_normal : load_n) != 0.0) & (spin_sq != 0.0);
    const M rolling = load(in.rolling + l) != 0.0;
    store(in.tix + l, rolling ? tix + (turning ? ai_x : zero) : tix);
    store(in.tiy + l, rolling ? tiy + (turning ? ai_y : zero) : tiy);
    store(in.tiz + l, rolling ? tiz + (turning ? ai_z : zero) : tiz);
    store(in.tjx + l, rolling ? tjx + (turning ? aj_x : zero) : tjx);
    store(in.tjy + l, rolling ? tjy + (turning ? aj_y : zero) : tjy);
    store(in.tjz + l, rolling ? tjz + (turning ? aj_z : zero) : tjz);
    store(in.fx + l, fx);
    store(in.fy + l, fy);
    store(in.fz + l, fz);
    store(in.overlap + l, overlap);
  }
}

}  // namespace ballast::engine::pair_lanes
