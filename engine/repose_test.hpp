#pragma once
/// The angle-of-repose test by the injection method (seed paper, sections 3.2 and 4.2): a cylinder standing
/// on a floor is rain-filled to its rim, the excess over the rim is struck off, the cylinder is lifted at a
/// constant speed until every particle is out, the heap is left until it is static, and it is measured as
/// the laboratory measures it (heap_measurement.hpp).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/fill_spec.hpp"
#include "engine/heap_measurement.hpp"
#include "engine/material.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"

namespace ballast::engine {

/// Material indices of a repose test's materials.
inline constexpr std::uint32_t kReposeBallast = 0, kReposeFloor = 1, kReposeCylinder = 2;
/// Wall indices of a repose scene: the floor plane and the cylinder.
inline constexpr std::size_t kReposeFloorWall = 0, kReposeCylinderWall = 1;

/// Everything a repose test needs, in SI units (the config file's defaults live in its schema).
struct ReposeTest {
  double cylinder_diameter = 0.25;  ///< m
  double cylinder_height = 0.9;     ///< m; filled to this rim
  double lift_speed = 0.01;         ///< m/s
  /// Ballast, floor and cylinder, at kReposeBallast, kReposeFloor and kReposeCylinder.
  std::vector<Material> materials;
  /// Pairs among the three materials: at least ballast-ballast, ballast-floor and ballast-cylinder.
  std::vector<Interaction> interactions;
  std::vector<ClumpTemplate> templates;
  std::int32_t clump_template = kLoneSphere;  ///< the particles' shape: a template index, or lone spheres
  Grading grading = special_grade_ballast();
  HeapRule heap_rule;
  double rayleigh_fraction = 0.2;  ///< time step as a fraction of the smallest sphere's Rayleigh time
  std::uint64_t seed = 1;          ///< the fill's positions, orientations and sizes
  int threads = 2;
  double fill_settle_kinetic_energy = 1e-4;  ///< J/kg: the fill counts as settled below this
  double static_kinetic_energy = 1e-5;       ///< J/kg: the heap counts as static below this
  double max_fill_time = 60.0;               ///< s simulated for the fill before it gives up
  double max_settle_time = 30.0;             ///< s simulated after the cylinder clears before giving up
  /// The most particles the fill may need (expected_fill_particles): a cylinder or a grading that would
  /// need more is refused before anything runs, not left to exhaust the memory or the night.
  double max_particles = 200000.0;
  /// Simulated times (s) at which to keep a snapshot of the particles besides the three the test always
  /// keeps ("filled" after the strike-off, "lift" near the middle of the lift, "final").
  std::vector<double> snapshot_times;
  /// Checkpoints. With a file named, the run writes its whole state there every checkpoint_interval s of
  /// wall time (0: at every look at the run), between two stretches of the protocol, replacing the file
  /// whole; a run started with the file present resumes from it and takes the same steps as the run that
  /// wrote it, to the bit. A file of another engine version or another checkpoint_key (the caller's name
  /// for the config, its hash say), or one that does not read, is renamed FILE.refused and the run starts
  /// from the beginning with a warning. The file is removed when the run completes.
  std::string checkpoint_file;
  double checkpoint_interval = 300.0;  ///< s of wall time between checkpoints
  std::string checkpoint_key;
  /// Set from another thread to cancel the run: run_repose_test then throws RunCancelled within a step.
  const std::atomic<bool>* stop = nullptr;
};

/// The phases of a repose test, for progress reports.
enum class ReposePhase : std::uint8_t { Fill, Lift, Settle };
const char* phase_name(ReposePhase phase);

/// Called now and then with the phase and the simulation.
using ReposeProgress = std::function<void(ReposePhase, const Simulation&)>;

/// What a repose test produced.
struct ReposeResult {
  FillResult fill;
  /// Particles removed after the fill: above the rim or outside the cylinder (and any lost during the fill).
  std::size_t struck_off = 0;
  HeapMeasurement heap;
  ParticleArrays final_particles;
  std::vector<LostParticle> lost_particles;  ///< left the domain (rolled far away)
  std::size_t sphere_count = 0, body_count = 0;  ///< in the test after the strike-off
  double mass = 0.0;                             ///< kg, after the strike-off
  double time_step = 0.0;                        ///< s
  std::uint64_t steps = 0;
  double sphere_steps = 0.0;  ///< sum over steps of the active spheres, for speed figures
  double fill_end_time = 0.0, lift_start_time = 0.0, cylinder_clear_time = 0.0, simulated_time = 0.0;  ///< s
  bool static_reached = false;  ///< kinetic energy fell below static_kinetic_energy within max_settle_time
  double final_kinetic_energy_per_mass = 0.0;  ///< J/kg
  double wall_time = 0.0;  ///< s, over every attempt that led here (resumed runs add their predecessors')
  std::uint32_t checkpoint_resumes = 0;  ///< times the run was resumed from a checkpoint
  /// s of wall time in each phase (the strike-off counts to the fill, the measurement to none), over every
  /// attempt: where a run's time goes.
  double fill_wall_time = 0.0, lift_wall_time = 0.0, settle_wall_time = 0.0;
  std::vector<std::string> warnings;
  /// "filled", "lift", the requested times in order, and "final".
  std::vector<ParticleSnapshot> snapshots;
};

/// The scene of the test before its fill: floor plane (wall 0), the cylinder (wall 1, an open tube standing
/// on the floor, axis through the origin), the fill of the cylinder to its rim, domain and time step.
/// Throws SceneError naming the bad setting.
Scene repose_scene(const ReposeTest& test);

/// About how many particles fill the cylinder to its rim: a packing fraction of 0.6 of its volume in spheres
/// of the grading's sizes (by mass as the fill draws them: evenly over sizes within a band). Clumps hold less
/// than their sieve size's sphere, so a clump fill needs somewhat more; the figure is for a limit, not a
/// prediction.
double expected_fill_particles(const ReposeTest& test);

/// Runs the whole test. Throws SceneError for bad settings, SimulationError when a guard trips or the
/// fill does not settle, and RunCancelled when `test.stop` is set.
ReposeResult run_repose_test(const ReposeTest& test, const ReposeProgress& progress = {});

/// Bodies moving faster than `speed` (m/s), for progress reports.
std::size_t moving_bodies(const Simulation& sim, double speed = 0.01);

/// The active bodies the strike-off after the fill removes: centres above the rim or outside the cylinder.
std::vector<std::uint32_t> struck_off_bodies(const ParticleArrays& bodies, const ReposeTest& test);

}  // namespace ballast::engine
