#pragma once
/// What a checkpoint keeps of the engine's public structures, one description per structure for both
/// directions (state_io.hpp). A field added to one of these structures must be added here too.
#include "engine/contact_law.hpp"
#include "engine/fill_spec.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/particles.hpp"
#include "engine/simulation.hpp"

namespace ballast::engine {

template <class Io>
void state_fields(Io& io, TangentialHistory& h) {
  io(h.displacement);
}
template <class Io>
void state_fields(Io& io, RollingHistory& h) {
  io(h.spring_torque);
}
template <class Io>
void state_fields(Io& io, LostParticle& p) {
  io(p.id), io(p.time), io(p.position);
}
template <class Io>
void state_fields(Io& io, WallLoad& w) {
  io(w.force), io(w.torque);
}
template <class Io>
void state_fields(Io& io, PairList& p) {
  io(p.first), io(p.second), io(p.particle_start), io(p.particle_entries), io(p.image);
}
template <class Io>
void state_fields(Io& io, ParticleArrays& b) {
  io(b.id), io(b.material), io(b.clump_template), io(b.scale), io(b.radius), io(b.mass), io(b.inertia);
  io(b.position), io(b.orientation), io(b.principal_frame), io(b.velocity), io(b.angular_velocity);
  io(b.angular_momentum), io(b.force), io(b.torque), io(b.first_sphere), io(b.sphere_count), io(b.active);
}
template <class Io>
void state_fields(Io& io, SphereArrays& s) {
  io(s.body), io(s.material), io(s.radius), io(s.offset), io(s.arm), io(s.position), io(s.velocity);
  io(s.force), io(s.torque), io(s.active);
}

template <class Io>
void state_fields(Io& io, ParticleSnapshot& s) {
  io(s.label), io(s.time), io(s.particles), io(s.wall_displacements), io(s.wall_turns), io(s.wall_turn_centres);
}
template <class Io>
void state_fields(Io& io, FillResult& f) {
  io(f.particles), io(f.spilled), io(f.mass), io(f.fill_height), io(f.bulk_density), io(f.settled_at);
  io(f.kinetic_energy_per_mass), io(f.settle_kinetic_energy), io(f.sieve_sizes), io(f.target_passing_pct);
  io(f.realised_passing_pct);
}

}  // namespace ballast::engine
