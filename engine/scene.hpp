#pragma once
/// The plain description of a simulation: what the scene file says, already validated and in SI units.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/clump_template.hpp"
#include "engine/fill_spec.hpp"
#include "engine/material.hpp"
#include "engine/sharing_policy.hpp"
#include "engine/triangle_mesh.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// A clump template: a rigid set of overlapping spheres in the template's own frame (m).
struct ClumpTemplate {
  std::string name;
  std::vector<TemplateSphere> spheres;
};

/// One particle at the start of a run: a lone sphere, or a clump of a template scaled by `scale`.
struct ParticleSpec {
  std::uint32_t material = 0;
  double radius = 0.01;                  ///< m; lone spheres only
  std::int32_t clump_template = kLoneSphere;  ///< index into Scene::templates, or kLoneSphere
  double scale = 1.0;                    ///< clumps: template lengths are multiplied by this
  Vec3 position = Vec3::Zero();          ///< m; the centre of mass
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< clumps: template frame to world
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s
  /// Held in place (a support, a mould): it neither moves nor turns whatever acts on it, and counts as
  /// infinitely heavy in its contacts, as a wall does. Its velocities must be zero.
  bool fixed = false;
};

/// An infinite plane; particles touch the side the normal points to.
struct PlaneShape {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

/// A finite open tube of zero thickness (touched from inside or outside, and at its rims).
struct CylinderShape {
  Vec3 base = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  ///< unit vector from the base circle toward the top circle
  double radius = 0.125;      ///< m
  double height = 0.9;        ///< m
};

/// A triangle mesh wall.
struct MeshShape {
  TriangleMesh mesh;
  std::string source;  ///< the STL path it was read from
};

/// A wall that is a rigid body: along each free axis it moves under gravity, the particles' contact forces
/// and its external load (m a = F_contacts + m g + load); along the others it keeps its prescribed velocity.
/// A mesh wall may also turn freely about its centre of mass under the contacts' torque (dL/dt = T), with
/// the centre of mass and inertia of the solid its closed mesh bounds at uniform density.
struct WallBody {
  double mass = 0.0;                ///< kg
  std::array<bool, 3> free_axes{};  ///< world x, y, z: integrated (true) or prescribed (false)
  Vec3 load = Vec3::Zero();         ///< N, an external force (a weight on it, a jack); a driver may change it
  bool free_rotation = false;       ///< turns under the contacts' torque (meshes only); else it does not turn
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s at t = 0, world frame (free_rotation only)
};

/// A wall: a shape, a material, and a prescribed translation velocity, or a rigid body's motion.
struct WallSpec {
  std::uint32_t material = 0;
  Vec3 velocity = Vec3::Zero();      ///< m/s; constant unless a test driver changes it between steps
  Vec3 torque_point = Vec3::Zero();  ///< point (at t = 0, moving with the wall) about which torque is reported
  std::variant<PlaneShape, CylinderShape, MeshShape> shape;
  std::optional<WallBody> body;  ///< a wall that moves under its loads along its free axes
};

/// The box outside which particles are removed as lost.
struct Domain {
  Vec3 min = Vec3::Constant(-1.0);
  Vec3 max = Vec3::Constant(1.0);
  double max_lost_fraction = 0.05;  ///< a run stops once more than this fraction is lost
  /// 0, 1 or 2: the box is periodic along world x, y or z, with period max - min along it; a body that
  /// leaves through one face enters through the other and touches bodies across it (minimum image). A wall
  /// must then be clear of the two faces or unchanged along the axis (a plane whose normal is across it).
  /// kNotPeriodic: every face bounds the box.
  int periodic_axis = kNotPeriodic;
  static constexpr int kNotPeriodic = -1;
  bool periodic() const { return periodic_axis != kNotPeriodic; }
  double period() const { return periodic() ? max[periodic_axis] - min[periodic_axis] : 0.0; }
};

/// Run length and time stepping.
struct TimeSettings {
  double duration = 0.01;            ///< s
  std::optional<double> time_step;   ///< s; empty means rayleigh_fraction x Rayleigh time
  double rayleigh_fraction = 0.2;    ///< of the smallest sphere's Rayleigh time
  double output_interval = 0.001;    ///< s between samples of energy and wall loads
};

/// Neighbour search settings.
struct NeighborSettings {
  double skin_fraction = 0.5;  ///< Verlet skin as a fraction of the smallest radius
  std::optional<double> skin;  ///< m; overrides skin_fraction (for runs that add particles later)
  /// Renumber bodies in spatial order at each rebuild (body_order.hpp). Off keeps the scene's order, which
  /// changes only the order of sums: the tests compare the two.
  bool spatial_order = true;
};

/// Run guards.
struct GuardSettings {
  double max_overlap_fraction = 0.3;  ///< overlap / smaller radius above which the run stops
};

/// Everything a run needs.
struct Scene {
  std::uint64_t seed = 1;
  Vec3 gravity{0.0, 0.0, -9.81};
  std::vector<Material> materials;
  std::vector<Interaction> interactions;
  std::vector<ClumpTemplate> templates;
  std::vector<ParticleSpec> particles;
  std::vector<WallSpec> walls;
  std::optional<FillSpec> fill;  ///< rain particles in before the timed run
  Domain domain;
  TimeSettings time;
  NeighborSettings neighbor;
  GuardSettings guards;
  int threads = 1;
  /// Loops over fewer spheres or pairs run on one thread whatever `threads` says, as sharing them costs more
  /// than it saves; unset, the pool's measured default (ThreadPool::kDefaultMinItemsToShare). Tests set 0 to
  /// exercise the shared loops on small scenes.
  std::optional<std::size_t> min_items_to_share;
  /// When the pool shares its loops and when it runs them on one thread (engine/sharing_policy.hpp). Tests
  /// set short periods to run both ways within a few thousand steps.
  SharingPolicy thread_sharing;
};

}  // namespace ballast::engine
