#pragma once
/// Time integration of a scene: the stepper and the run loop that samples its outputs.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/particles.hpp"
#include "engine/scene.hpp"

namespace ballast::engine {

/// The load one wall receives from all particles at one instant.
struct WallLoad {
  Vec3 force = Vec3::Zero();   ///< N, sum of the forces particles exert on the wall
  Vec3 torque = Vec3::Zero();  ///< N m, about the wall's (moving) torque point
};

/// One particle-wall contact of the last force pass.
struct WallContact {
  static constexpr std::uint32_t kNoFace = 0xffffffffu;
  std::uint32_t triangle = kNoFace;  ///< the mesh face it touches (kNoFace for planes and cylinders)
  std::uint32_t body = 0;            ///< the particle, by its index in particles()
  Vec3 force = Vec3::Zero();         ///< N, on the particle from the wall (the wall receives the opposite)
};

/// A particle removed because it left the domain box.
struct LostParticle {
  std::uint32_t id = 0;
  double time = 0.0;  ///< s
  Vec3 position = Vec3::Zero();
};

/// A steppable simulation built from a Scene. Its parts (particles, walls, neighbour list, contact
/// histories) are separate pieces that the step hands to free functions; this class only owns them.
class Simulation {
 public:
  /// Validates the scene's physics (interactions for every pair that can touch, time step) and sets it up.
  /// Throws SceneError with a message naming the offending item.
  explicit Simulation(const Scene& scene);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one time step. Throws SimulationError when a guard trips.
  void step();
  /// Adds particles between steps (rain filling). They should touch nothing (the overlap guard checks at
  /// the next step); the time step stays, so a sphere smaller than it allows adds a warning.
  void add_particles(const std::vector<ParticleSpec>& particles);
  /// A flag another thread may set to stop the run: the next step() throws RunCancelled. The flag must
  /// outlive the simulation or be unset with nullptr first.
  void set_stop_flag(const std::atomic<bool>* stop);
  /// Takes bodies (indices into particles()) out of the run between steps, as a lab strikes off the
  /// excess over a filled cylinder's rim; they stay in the arrays with active == 0 and are not counted as
  /// lost. Throws SceneError for an index out of range.
  void remove_bodies(const std::vector<std::uint32_t>& bodies);
  /// Steps until the simulated time reaches `end_time` (s). The same results as calling step(), faster
  /// on several threads: each step but the last starts the next one's drift in its force pass.
  void advance_to(double end_time);
  /// Takes `count` steps, as advance_to does.
  void advance_steps(std::uint64_t count);

  /// Writes the whole state (bodies, contact histories, neighbour lists, the walls' motion, time, warnings)
  /// between steps: a simulation built from the same scene and loaded from it takes exactly the steps this
  /// one would (the same bits). Throws SimulationError when the stream fails.
  void save_state(std::ostream& out) const;
  /// Replaces the state with one save_state wrote from a simulation of the same scene with the same engine
  /// version; `bytes` is the stream's length, a bound on what it may hold. Throws SceneError naming what does
  /// not match or that the stream is damaged; after a throw, build a new simulation rather than use this one.
  void load_state(std::istream& in, std::uint64_t bytes);

  double time() const;
  double time_step() const;
  std::uint64_t steps() const;
  /// The bodies (lone spheres and clumps), in scene order: body b is the scene's particle b (bodies added
  /// later follow in the order added). A copy of the engine's own arrays, which keep the bodies in
  /// spatial order, remade at the first call after a step (or any call that changes the bodies): a reference
  /// kept across a step shows the old state, and pointers into its vectors dangle, so a caller re-reads it
  /// after stepping. Filling the copy writes, so two threads must not call it on one simulation at once.
  const ParticleArrays& particles() const;
  /// The spheres of all bodies, contiguous per body, in the order of particles() (and its body indices).
  const SphereArrays& spheres() const;
  /// Loads on each wall after the last step, in scene order.
  const std::vector<WallLoad>& wall_loads() const;
  /// The contacts of one wall after the last step, each as the particle feels it: summed and negated they
  /// make the wall's force in wall_loads() (to rounding), and a mesh's split by its faces.
  std::vector<WallContact> wall_contacts(std::size_t wall) const;
  /// Current position offset of a wall from its scene position (its velocity integrated over time), m.
  Vec3 wall_displacement(std::size_t wall) const;
  /// The rotation of a wall that turns (WallBody::free_rotation) since t = 0, about its centre of mass at
  /// t = 0 (identity for the others).
  Eigen::Quaterniond wall_turn(std::size_t wall) const;
  /// The point wall_turn() is about: a turning wall's centre of mass at t = 0 (zero for the others), m. A
  /// vertex v of the scene's mesh is then at centre + wall_displacement() + turn (v - centre).
  Vec3 wall_turn_centre(std::size_t wall) const;
  /// A turning wall's angular velocity, rad/s, world frame (zero for the others).
  Vec3 wall_angular_velocity(std::size_t wall) const;
  /// A wall's current velocity, m/s.
  Vec3 wall_velocity(std::size_t wall) const;
  /// Changes a wall's velocity from the next step on (a test's motion schedule: lift the cylinder once it
  /// is filled). Throws SceneError for an unknown wall or a non-finite velocity.
  void set_wall_velocity(std::size_t wall, const Vec3& velocity);
  /// Changes the external load on a wall that is a rigid body (WallSpec::body) from the next step on: a push
  /// under force control, load steps held a while. Throws SceneError for a wall without a body or a
  /// non-finite load.
  void set_wall_load(std::size_t wall, const Vec3& load);
  /// Changes which world axes of a rigid-body wall move under its loads (the others keep the velocity they
  /// have then) from the next step on: a push under displacement control turned to force control. Not part
  /// of the saved state, as set_static_friction. Throws SceneError for a wall without a body.
  void set_free_axes(std::size_t wall, const std::array<bool, 3>& free_axes);
  /// Changes the static friction of a pair of materials from the next step on: a fill packed denser at a
  /// lowered friction, then the calibrated one restored. The saved state does not hold it (the scene does),
  /// so a caller that resumes from a checkpoint sets it again. Throws SceneError for an unknown material, a
  /// pair the scene does not define, or a friction that is negative or not finite.
  void set_static_friction(std::uint32_t material_a, std::uint32_t material_b, double static_friction);
  /// The static friction a pair of materials has now.
  double static_friction(std::uint32_t material_a, std::uint32_t material_b) const;
  const std::vector<LostParticle>& lost_particles() const;
  /// Translational plus rotational kinetic energy of active bodies, J.
  double kinetic_energy() const;
  /// Number of particle-particle and particle-wall contacts with positive overlap after the last step.
  std::size_t contact_count() const;
  /// How many times the neighbour lists have been built, the first included.
  std::uint64_t neighbor_rebuilds() const;
  /// Candidate pairs in the current neighbour list (touching or within the skin).
  std::size_t candidate_pairs() const;
  /// Warnings raised while setting up (for example a hand-set time step above 0.3 Rayleigh times).
  const std::vector<std::string>& warnings() const;
  /// The Rayleigh time of the smallest sphere, s.
  double rayleigh_time() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The state of a run at one instant, kept for pictures and for seeding other runs.
struct ParticleSnapshot {
  std::string label;  ///< "filled", "lift", "final", or "t=<seconds>" for a requested time
  double time = 0.0;  ///< s simulated
  ParticleArrays particles;
  std::vector<Vec3> wall_displacements;  ///< m, per wall, from its scene position
  std::vector<Eigen::Quaterniond> wall_turns;  ///< per wall, Simulation::wall_turn (identity: no turn)
  std::vector<Vec3> wall_turn_centres;         ///< m, per wall, Simulation::wall_turn_centre
};
/// The simulation's bodies and wall positions now.
ParticleSnapshot take_snapshot(const Simulation& sim, std::string label);

/// A time series of the load on one wall.
struct WallLoadSeries {
  std::vector<double> time;
  std::vector<Vec3> force, torque;
  std::vector<Vec3> displacement;  ///< m, from the scene position (a rigid-body wall's motion)
};

/// What a whole run produced.
struct RunResult {
  std::uint64_t steps = 0;
  double time_step = 0.0;       ///< s
  double simulated_time = 0.0;  ///< s
  double wall_time = 0.0;       ///< s of real time
  std::vector<LostParticle> lost_particles;
  ParticleArrays final_particles;
  std::vector<WallLoadSeries> wall_loads;
  std::vector<double> kinetic_energy_time, kinetic_energy;  ///< s, J
  std::vector<std::string> warnings;
  std::optional<FillResult> fill;  ///< what the scene's fill produced, if it had one
};

/// Called at every output sample with the simulated time and the duration; for progress reports.
using ProgressCallback = std::function<void(const Simulation&)>;

/// Runs a scene: first its rain fill if it has one, then `time.duration` more, sampling kinetic energy and
/// wall loads every output interval.
RunResult run_scene(const Scene& scene, const ProgressCallback& progress = {});

/// The engine's version and the commit of its source tree ("0.1.0+3e1b0904e2a1", "-dirty" for a tree with
/// uncommitted changes; cmake/engine_version.cmake), stored beside every result.
const char* engine_version();

}  // namespace ballast::engine
