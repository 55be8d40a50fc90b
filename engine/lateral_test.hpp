#pragma once
/// The lateral resistance test of a ballasted bed (seed paper, section 6.2): sleepers on a bed of ballast
/// between a rigid subgrade and temporary moulds, the middle sleeper pushed sideways at a constant speed
/// while free to lift and tilt, and the force the bed opposes to it against its displacement.
///
/// Axes: x along the sleepers (the push), y along the track, z up; the subgrade is the plane z = 0 and the
/// cell spans y in [-length/2, length/2], between two frictionless end planes (mirror boundaries) or
/// periodic along y (CellEnds).
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/fill_spec.hpp"
#include "engine/material.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "engine/triangle_mesh.hpp"

namespace ballast::engine {

/// Material indices of a lateral test's materials.
inline constexpr std::uint32_t kLateralBallast = 0, kLateralSubgrade = 1, kLateralSleeper = 2, kLateralMould = 3;
/// Wall indices: the subgrade, the two side moulds (x < 0, x > 0), the two end planes (y < 0, y > 0) of a
/// mirrored cell, then the sleepers in y order (lateral_sleeper_wall).
inline constexpr std::size_t kLateralSubgradeWall = 0;

/// A sleeper: a prism of trapezoidal cross-section along x, or a closed mesh in the same frame (long axis x,
/// base at z = 0, centred on x = y = 0).
struct SleeperSpec {
  double length = 2.6;       ///< m
  double base_width = 0.32;  ///< m, along y at the base
  double top_width = 0.22;   ///< m, along y at the top
  double height = 0.23;      ///< m
  double mass = 340.0;       ///< kg
  std::optional<TriangleMesh> mesh;  ///< replaces the prism when given
};

/// What bounds the cell along the track. Mirror: two frictionless end planes, so the cell's sleepers and
/// their mirror images make the track (with three in the cell, the pushed one is every third of a track
/// whose two others are held). Periodic: the cell repeats along y, the ballast continuous through its ends
/// (with three in the cell, every third sleeper of an endless track is pushed). With one sleeper in the
/// cell either way every sleeper moves with it: a track-panel test, its result per sleeper.
enum class CellEnds : std::uint8_t { Mirror, Periodic };
const char* cell_ends_name(CellEnds ends);

/// The bed's cross-section and the cell's length along the track.
struct BedSpec {
  CellEnds ends = CellEnds::Mirror;
  int sleepers = 3;               ///< in the cell; the middle one is pushed (1 or an odd number)
  double sleeper_spacing = 0.6;   ///< m, centre to centre along y; the cell is sleepers x spacing long
  double depth_under_sleeper = 0.35;  ///< m of ballast between the subgrade and the sleeper's base
  double shoulder_width = 0.5;    ///< m beyond the sleeper's ends
  double shoulder_height = 0.15;  ///< m above the sleeper's top
  double side_slope = 1.75;       ///< horizontal run per unit of height of the side slopes (1:1.75)
};

/// How the push is driven: the sleeper moved at a constant speed, or loaded as a jack loads it.
enum class PushControl : std::uint8_t { Displacement, Force };

/// How the sleeper is pushed and how the curve is read.
struct PushSpec {
  PushControl control = PushControl::Displacement;
  double speed = 0.001;      ///< m/s; under force control it only sets the sampling period (sample_interval / speed)
  double distance = 0.01;    ///< m; the push ends when the sleeper has moved this far
  /// Force control: a load rising at load_rate (N/s), or load steps (N) each held step_hold s (the push then
  /// also ends after the last step's hold). Exactly one of the two.
  double load_rate = 0.0;
  std::vector<double> load_steps;
  double step_hold = 1.0;  ///< s
  double sample_interval = 0.0001;  ///< m of push between samples of the curve (each the mean over its stretch)
  std::vector<double> readings{0.001, 0.002, 0.005, 0.01};  ///< displacements (m) at which the resistance is read
  double reading_window = 0.001;  ///< m: each reading is a straight-line fit over this width, centred (one-sided at the ends)
  double plateau_fraction = 0.2;  ///< the plateau is the mean over the last fraction of the push
};

/// Everything a lateral test needs, in SI units (the config file's defaults live in its schema).
struct LateralTest {
  SleeperSpec sleeper;
  BedSpec bed;
  PushSpec push;
  /// Ballast, subgrade, sleeper and mould, at kLateralBallast .. kLateralMould.
  std::vector<Material> materials;
  /// Pairs of the ballast with each of the four materials.
  std::vector<Interaction> interactions;
  std::vector<ClumpTemplate> templates;
  std::int32_t clump_template = kLoneSphere;
  Grading grading = special_grade_ballast();
  /// Compaction: the ballast-ballast static friction while the bed is rained in, which packs it denser; the
  /// calibrated friction is restored before the bed settles for the push. Negative: no lowering.
  double fill_static_friction = -1.0;
  double rayleigh_fraction = 0.2;
  std::uint64_t seed = 1;
  int threads = 2;
  double fill_settle_kinetic_energy = 1e-4;  ///< J/kg: a fill counts as settled below this
  double static_kinetic_energy = 1e-5;       ///< J/kg: the bed counts as static (ready to push) below this
  double max_fill_time = 60.0;    ///< s simulated for each of the two fills
  double max_settle_time = 30.0;  ///< s simulated for the bed to come to rest before the push
  double lowering_speed = 0.5;    ///< m/s at which the sleepers are lowered onto the levelled bed
  double max_particles = 300000.0;  ///< beds that would need more are refused before anything runs
  /// Checkpoints, as for the repose test (ReposeTest::checkpoint_file).
  std::string checkpoint_file;
  double checkpoint_interval = 300.0;
  std::string checkpoint_key;
  const std::atomic<bool>* stop = nullptr;
};

/// The bed's outline, from the test's numbers.
struct BedGeometry {
  double sleeper_base = 0.0;   ///< m, planned height of the sleepers' base (depth under sleeper)
  double shoulder_top = 0.0;   ///< m, planned height of the shoulders
  double top_half_width = 0.0;     ///< m, |x| of the shoulders' outer edge
  double bottom_half_width = 0.0;  ///< m, |x| of the slopes' toe on the subgrade
  double cell_length = 0.0;        ///< m along y
  std::vector<double> sleeper_y;   ///< m, centres
};
BedGeometry bed_geometry(const LateralTest& test);

/// The prism of SleeperSpec as a closed, outward-facing mesh.
TriangleMesh sleeper_prism(const SleeperSpec& sleeper);

/// Which face of the sleeper a contact is on, by the face's outward normal in the sleeper's own frame: the
/// base (down), the ends (along x: the shoulders' side), the sides (along y: the cribs'), the top (up).
enum class SleeperFace : std::uint8_t { Base, Cribs, Shoulder, Top };
SleeperFace sleeper_face(const Vec3& outward_normal);

/// The phases of the test, for progress reports.
enum class LateralPhase : std::uint8_t { Fill, Lower, Crib, Settle, Push };
const char* phase_name(LateralPhase phase);
using LateralProgress = std::function<void(LateralPhase, const Simulation&)>;

/// One sample of the curve: means over a stretch of the push of sample_interval.
struct LateralSample {
  double time = 0.0;          ///< s simulated, at the stretch's end
  double displacement = 0.0;  ///< m, the pushed sleeper's x since the push began (the stretch's mean)
  double lateral_force = 0.0;   ///< N, the bed's resistance: minus the x force the particles exert on it
  double vertical_force = 0.0;  ///< N, the z force the particles exert on it (its support)
  double uplift = 0.0;          ///< m, its z since the push began
  Vec3 rotation = Vec3::Zero(); ///< rad, its turn since the push began as a rotation vector (axis x angle)
  /// The lateral force split by the faces that carry it (base + cribs + shoulder + top = lateral_force).
  double base = 0.0, cribs = 0.0, shoulder = 0.0, top = 0.0;
  /// The lateral force on the neighbour sleepers (their x reaction; their x is held), N.
  double neighbours = 0.0;
  /// N: the load applied to the sleeper along x under force control (0 under displacement control).
  double applied_load = 0.0;
};

/// The resistance read at one displacement: a straight line fitted to the samples within the window.
struct LateralReading {
  double displacement = 0.0;  ///< m
  double force = 0.0;         ///< N, the line's value there
  double slope = 0.0;         ///< N/m
  double window_low = 0.0, window_high = 0.0;  ///< m, the samples used
  std::size_t samples = 0;
};

/// Bulk densities of the bed before the push.
struct BedDensity {
  /// The surface layer: from the sleepers' base to their top, between their ends (|x| <= length/2), the whole
  /// cell long, less the sleepers' volume.
  double surface_layer = 0.0;  ///< kg/m^3
  double whole_bed = 0.0;      ///< kg/m^3, all ballast over the profile's volume less the sleepers'
  double surface_layer_mass = 0.0, whole_bed_mass = 0.0;  ///< kg
  double surface_layer_volume = 0.0, whole_bed_volume = 0.0;  ///< m^3
};

struct LateralResult {
  FillResult base_fill, crib_fill;
  std::size_t struck_off = 0;  ///< particles removed to level the bed and trim it to the profile
  std::size_t body_count = 0, sphere_count = 0;  ///< in the bed before the push
  double ballast_mass = 0.0;                     ///< kg, before the push
  BedDensity density;
  double sleeper_base_height = 0.0;  ///< m, the pushed sleeper's base when the push began
  std::vector<double> sleeper_load;  ///< N, each sleeper's support (z force from the particles) before the push
  std::vector<LateralSample> curve;
  std::vector<LateralReading> readings;
  double plateau = 0.0;  ///< N, the mean lateral force over the last plateau_fraction of the push
  double plateau_from = 0.0;  ///< m, where the plateau's stretch begins
  double time_step = 0.0;
  std::uint64_t steps = 0;
  double sphere_steps = 0.0;
  double push_start_time = 0.0, simulated_time = 0.0;  ///< s
  double final_settle_kinetic_energy = 0.0;  ///< J/kg when the push began
  double wall_time = 0.0;  ///< s, over every attempt
  double fill_wall_time = 0.0, settle_wall_time = 0.0, push_wall_time = 0.0;  ///< s: the bed's preparation, its rest, the push
  std::uint32_t checkpoint_resumes = 0;
  std::vector<std::string> warnings;
  /// "bed" (ready to push) and "final".
  std::vector<ParticleSnapshot> snapshots;
  ParticleArrays final_particles;
};

/// The wall of sleeper k (0 .. sleepers - 1, in y order) in the test's scene.
std::size_t lateral_sleeper_wall(const LateralTest& test, int k);

/// The scene before the fills: subgrade, moulds, end planes and the sleepers parked above the bed. Throws
/// SceneError naming the bad setting.
Scene lateral_scene(const LateralTest& test);

/// About how many particles the bed needs (a packing fraction of 0.6 of its volume), for the limit.
double expected_bed_particles(const LateralTest& test);

/// The readings and the plateau of a curve (as run_lateral_test computes them).
std::vector<LateralReading> lateral_readings(const std::vector<LateralSample>& curve, const PushSpec& push);
double lateral_plateau(const std::vector<LateralSample>& curve, const PushSpec& push, double& plateau_from);

/// Runs the whole test. Throws SceneError for bad settings, SimulationError when a guard trips or the bed
/// does not settle, and RunCancelled when `test.stop` is set.
LateralResult run_lateral_test(const LateralTest& test, const LateralProgress& progress = {});

}  // namespace ballast::engine
