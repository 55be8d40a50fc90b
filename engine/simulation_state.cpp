// Saving and restoring a Simulation's state (checkpoints): everything a step reads that is not rebuilt from
// the scene, verbatim, so that a simulation restored from a checkpoint takes the very steps the saved one
// would have taken.
#include <cstring>

#include "engine/simulation_impl.hpp"
#include "engine/state_fields.hpp"
#include "engine/state_io.hpp"

namespace ballast::engine {

namespace detail {
template <class Io>
void state_fields(Io& io, WallHistory& h) {
  io(h.wall), io(h.triangle), io(h.tangential), io(h.rolling);
}
template <class Io>
void state_fields(Io& io, WallCandidate& c) {
  io(c.wall), io(c.triangle);
}
template <class Io>
void state_fields(Io& io, OverlapRecord& r) {
  io(r.ratio), io(r.sphere), io(r.partner);
}
template <class Io>
void state_fields(Io& io, ChunkTally& t) {
  io(t.worst), io(t.contacts);
}
}  // namespace detail

namespace {

constexpr char kMagic[] = "ballast simulation state";
constexpr std::uint32_t kFormat = 2;  // 2: rigid-body walls' accelerations, loads and turns

// What must match between the saving and the restoring simulation: the scene's settings that the state
// does not carry. A checkpoint of another scene is refused by name.
// (A template over the simulation's inside, whose name is private to Simulation.)
template <class Io, class Inside>
void scene_fingerprint(Io& io, Inside& s) {
  if constexpr (std::is_same_v<Io, StateReader>) {
    io.expect(s.dt, "the time step");
    io.expect(s.skin, "the Verlet skin");
    io.expect(static_cast<std::uint64_t>(s.material_count), "the number of materials");
    io.expect(static_cast<std::uint64_t>(s.walls.size()), "the number of walls");
    io.expect(static_cast<std::uint64_t>(s.templates.size()), "the number of clump templates");
    io.expect(s.gravity, "gravity");
  } else {
    io(s.dt), io(s.skin), io(static_cast<std::uint64_t>(s.material_count));
    io(static_cast<std::uint64_t>(s.walls.size())), io(static_cast<std::uint64_t>(s.templates.size()));
    io(s.gravity);
  }
}

template <class Io, class Inside>
void state(Io& io, Inside& s) {
  io(s.bodies), io(s.spheres), io(s.body_slot);
  io(s.smallest_inertia), io(s.inverse_mass), io(s.inverse_smallest_inertia), io(s.inverse_inertia);
  io(s.time), io(s.steps), io(s.rebuilds), io(s.initial_count), io(s.lost), io(s.rayleigh), io(s.warnings);
  io(s.pairs), io(s.pair_tangential), io(s.pair_rolling), io(s.pair_force), io(s.pair_torque_first);
  io(s.pair_torque_second), io(s.pair_touching), io(s.pair_effective_radius), io(s.pair_effective_mass);
  io(s.pair_chunk_start), io(s.position_at_build), io(s.wall_offset_at_build), io(s.wall_candidate_start);
  io(s.wall_candidates), io(s.wall_history);
  io(s.scratch.pair_tally), io(s.scratch.body_tally), io(s.scratch.wall_loads), io(s.scratch.wall_stride);
  io(s.rebuild_move), io(s.wall_offsets), io(s.wall_acceleration);
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    io(s.walls[w].velocity);
    if (!s.walls[w].body) continue;
    io(s.walls[w].body->load);
    if (!s.turns(w)) continue;
    auto& t = s.wall_turns[w];
    io(t.orientation), io(t.at_build), io(t.angular_momentum), io(t.angular_velocity), io(t.torque);
  }
}

}  // namespace

void Simulation::save_state(std::ostream& out) const {
  StateWriter io(out);
  io(std::string(kMagic)), io(kFormat), io(std::string(engine_version()));
  scene_fingerprint(io, *impl_);
  state(io, *impl_);
  if (!io.good()) throw SimulationError("checkpoint: the state could not be written");
}

void Simulation::load_state(std::istream& in, std::uint64_t bytes) {
  StateReader io(in, bytes);
  std::string magic;
  io(magic);
  if (magic != kMagic) throw SceneError("checkpoint: not a ballast simulation state");
  io.expect(kFormat, "the state's format");
  io.expect(std::string(engine_version()), "the engine version");
  scene_fingerprint(io, *impl_);
  Impl& s = *impl_;
  state(io, s);
  const std::size_t bodies = s.bodies.size(), spheres = s.spheres.size();
  if (s.body_slot.size() != bodies || s.inverse_mass.size() != bodies || s.wall_history.size() != spheres ||
      s.position_at_build.size() != spheres || s.wall_offsets.size() != s.walls.size() ||
      s.wall_acceleration.size() != s.walls.size()) {
    throw SceneError("checkpoint: damaged (its arrays disagree in length)");
  }
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    if (!s.turns(w)) continue;
    auto& t = s.wall_turns[w];
    t.turn = (t.orientation * t.principal_frame.conjugate()).toRotationMatrix();  // as turn_free_walls makes it
  }
  ++s.changes;  // the scene-order copies are stale
  s.wall_loads_summed = false;
}

}  // namespace ballast::engine
