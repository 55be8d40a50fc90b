#pragma once
/// The inside of Simulation, shared by the files that implement it (simulation.cpp: setup and stepping;
/// simulation_state.cpp: saving and restoring the state). Not for use outside engine/.
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/body_order.hpp"
#include "engine/contact_law.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/particles.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "engine/thread_pool.hpp"
#include "engine/triangle_mesh.hpp"
#include "engine/walls.hpp"

namespace ballast::engine {
namespace detail {

// Work is split into chunks of fixed size, never by thread count, and every chunk writes only its own
// slots; sums are then taken in chunk order. This makes results bit-identical for any number of threads.
// The pair pass is chunked by the same bodies as the body passes (a pair goes with the body of its first
// sphere), so the thread that owns a block of bodies (ThreadPool) computes most of their pairs too and the
// forces it gathers are already in its cache.
constexpr std::size_t kBodyChunk = 32;
constexpr std::size_t kSphereChunk = 128;
constexpr std::uint32_t kNoTriangle = 0xffffffffu;
// A pair's force acts on its first sphere, and with the opposite sign on its second.
constexpr double kSideSign[2] = {1.0, -1.0};

/// History of one sphere-wall contact, kept per sphere sorted by (wall, triangle).
struct WallHistory {
  std::uint32_t wall = 0;
  std::uint32_t triangle = kNoTriangle;  // mesh face the contact was found on; none for analytic walls
  TangentialHistory tangential;
  RollingHistory rolling;
  Vec3 force = Vec3::Zero();  // N, on the sphere, from the last force pass (Simulation::wall_contacts)
};

/// A wall (and for a mesh, one of its triangles) within reach of a sphere at the last neighbour-list
/// build; only these are tested for contact until the next build.
struct WallCandidate {
  std::uint32_t wall;
  std::uint32_t triangle;  // kNoTriangle for analytic walls
};

/// The worst overlap seen by one chunk of work, for the guard.
struct OverlapRecord {
  double ratio = 0.0;
  std::uint32_t sphere = 0;
  std::int64_t partner = -1;  // sphere index, or -(wall + 2) for a wall
};

/// Per-chunk output of a force pass.
struct ChunkTally {
  OverlapRecord worst;
  std::size_t contacts = 0;
  /// Counts a contact of `sphere` overlapping `partner` by `overlap`, keeping the worst overlap relative to
  /// the smaller radius; the division is taken only for a new worst.
  void note(double overlap, double smaller_radius, std::uint32_t sphere, std::int64_t partner) {
    ++contacts;
    if (overlap > worst.ratio * smaller_radius) worst = {overlap / smaller_radius, sphere, partner};
  }
};

}  // namespace detail

struct Simulation::Impl {
  // Settings.
  Vec3 gravity;
  Domain domain;
  // A body is lost once its centre leaves this box: the domain's, unbounded along a periodic axis (bodies
  // are wrapped back at each neighbour-list rebuild, so they stray no farther than the skin).
  Vec3 keep_low, keep_high;
  std::optional<PeriodicAxis> periodic;  // the neighbour search's view of a periodic domain
  std::vector<std::array<double, 2>> mesh_extent;  // periodic boxes: each mesh's span along the axis, its own frame
  GuardSettings guards;
  std::unique_ptr<ThreadPool> pool;
  // How the body chunks split among the threads in each of a step's loops: pairs and bodies (which also
  // drift the bodies for the next step in a run of steps), and the drift alone when step() is called. Each
  // keeps its own split, balanced by time for its own work (wall contacts crowd the body pass's first
  // chunks), and they stay close, so each thread keeps working on nearly the same bodies and their pairs.
  ThreadPool::Schedule drift_schedule, pair_schedule, body_schedule;
  double dt = 0.0;
  double skin = 0.0;
  bool spatial_order = true;  // NeighborSettings::spatial_order
  double rayleigh = 0.0;
  std::size_t material_count = 0;
  std::vector<PairParameters> pair_table;  // [material_a * material_count + material_b]
  std::vector<std::uint8_t> pair_defined;
  std::vector<WallSpec> walls;
  std::vector<MeshIndex> mesh_index;  // one per wall; empty for analytic walls
  std::vector<std::string> warnings;

  // State. Bodies and spheres are kept in spatial order (body_order.hpp), renumbered at each neighbour-list
  // rebuild; `body_slot` finds a body by its scene index (its id), and the public accessors serve copies
  // in scene order.
  ParticleArrays bodies;
  SphereArrays spheres;
  std::vector<std::uint32_t> body_slot;  // scene index -> place in `bodies`
  std::uint64_t changes = 0;             // bumped by every public call that may change the bodies
  mutable std::uint64_t view_changes = std::numeric_limits<std::uint64_t>::max();
  mutable ParticleArrays scene_bodies;  // the bodies in scene order, as of `view_changes`
  mutable SphereArrays scene_spheres;
  void refresh_scene_view() const {
    if (view_changes == changes) return;
    gather_bodies(bodies, spheres, body_slot, scene_bodies, scene_spheres);
    view_changes = changes;
  }
  std::vector<double> smallest_inertia;  // per body, kg m^2: the conservative moment for rolling caps
  // Reciprocals of constant body properties, so a step multiplies where it would divide: 1/m, 1/I per
  // principal axis, 1/smallest moment.
  std::vector<double> inverse_mass, inverse_smallest_inertia;
  std::vector<Vec3> inverse_inertia;
  double time = 0.0;
  std::uint64_t steps = 0;
  const std::atomic<bool>* stop = nullptr;  // set from outside (a cancelled job); checked every step
  std::uint64_t rebuilds = 0;
  std::size_t initial_count = 0;
  std::vector<LostParticle> lost;

  // Neighbour lists and contact histories (per sphere).
  PairList pairs;
  std::vector<TangentialHistory> pair_tangential;
  std::vector<RollingHistory> pair_rolling;
  std::vector<Vec3> pair_force, pair_torque_first, pair_torque_second;  // force on `first`
  std::vector<std::uint8_t>
      pair_touching;  // 1 while the pair overlaps; while it does not, its loads are zero
  // Constants of each candidate pair, set at the rebuild: R* (Eq. 10) and m* (Eq. 15).
  std::vector<double> pair_effective_radius, pair_effective_mass;
  // Pairs of body chunk c (those whose first sphere belongs to one of its bodies): [start[c], start[c + 1]).
  std::vector<std::uint32_t> pair_chunk_start;
  std::vector<Vec3> position_at_build;  // per sphere
  std::vector<Vec3> wall_offset_at_build;
  std::vector<std::uint32_t> wall_candidate_start;  // CSR per sphere
  std::vector<detail::WallCandidate> wall_candidates;
  std::vector<std::vector<detail::WallHistory>> wall_history;  // per sphere

  // Per-chunk results of a step's loops, kept between steps so a step allocates nothing. The caller does not
  // read them every step: a cache line moves between this machine's cores in 60-440 ns, and a step's chunks
  // fill some fifty lines. It reads them only when asked (wall loads, the contact count) or when a chunk
  // has raised an event.
  struct StepScratch {
    std::vector<detail::ChunkTally> pair_tally, body_tally;
    std::vector<WallLoad> wall_loads;  // wall_stride per chunk
    std::size_t wall_stride = 0;
  } scratch;
  // What a chunk found that the caller must act on after the loop. Written only when it happens, so the
  // line stays shared in both cores' caches from step to step.
  struct alignas(64) StepEvents {
    std::atomic<std::uint8_t> drift{0};  // 1: a non-finite value, 2: a body outside the domain
    std::atomic<bool> rebuild{false};    // a sphere moved far enough for the neighbour lists to be rebuilt
    std::atomic<bool> overlap{false};    // an overlap above guards.max_overlap_fraction
  } events;
  double rebuild_move = 0.0;  // the largest wall move since the rebuild, after the drift under way (m)

  // Outputs of the last force pass, summed from the chunks when asked for.
  mutable std::vector<WallLoad> wall_loads;
  mutable bool wall_loads_summed = false;
  void sum_wall_loads() const;

  const PairParameters& pair(std::uint32_t a, std::uint32_t b) const {
    return pair_table[a * material_count + b];
  }
  // Each wall's translation from its scene position; walls[w].velocity is its current velocity, which a
  // test driver may change between steps (a cylinder lifted after the fill), so the offset is integrated.
  std::vector<Vec3> wall_offsets;
  Vec3 wall_offset(std::size_t w) const { return wall_offsets[w]; }
  // Walls that are rigid bodies move by velocity Verlet on their free axes: half a kick with the last
  // force pass's acceleration before the drift, half a kick with the new one after the force pass.
  bool free_walls = false;                 // some wall has a free axis (steps are then not pipelined)
  std::vector<Vec3> wall_acceleration;     // per wall, m/s^2, on its free axes (zero on the others)
  // A mesh wall that turns (WallBody::free_rotation): x_world = c0 + offset + turn (x_mesh - c0), c0 its
  // centre of mass at t = 0, integrated as a clump is (angular momentum, midpoint orientation update).
  struct WallTurn {
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();      // principal frame -> world
    Eigen::Quaterniond principal_frame = Eigen::Quaterniond::Identity();  // the same at t = 0
    Eigen::Quaterniond at_build = Eigen::Quaterniond::Identity();         // orientation at the last rebuild
    Vec3 inverse_moments = Vec3::Zero();  // 1 / principal moments, 1/(kg m^2)
    Vec3 angular_momentum = Vec3::Zero(), angular_velocity = Vec3::Zero();
    Vec3 torque = Vec3::Zero();      // about the centre of mass, from the last force pass, N m
    Vec3 centre0 = Vec3::Zero();     // centre of mass at t = 0, m
    double reach = 0.0;              // farthest vertex from centre0, m
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();  // rotation since t = 0: orientation principal_frame^-1
  };
  std::vector<WallTurn> wall_turns;  // per wall; used where turns(w)
  bool turns(std::size_t w) const { return walls[w].body && walls[w].body->free_rotation; }
  // A point in a mesh wall's own coordinates (those of its STL at t = 0).
  Vec3 mesh_local(std::size_t w, const Vec3& x) const {
    if (!turns(w)) return x - wall_offset(w);
    const WallTurn& t = wall_turns[w];
    return t.centre0 + t.turn.transpose() * (x - t.centre0 - wall_offset(w));
  }
  void setup_wall_turn(std::size_t w);
  void kick_free_walls();
  void turn_free_walls();
  void accelerate_free_walls();
  /// Closest point of analytic wall w to `x` (planes and cylinders only).
  WallPoint analytic_wall_point(std::size_t w, const Vec3& x) const {
    if (const auto* plane = std::get_if<PlaneShape>(&walls[w].shape))
      return closest_point(*plane, wall_offset(w), x);
    return closest_point(std::get<CylinderShape>(walls[w].shape), wall_offset(w), x);
  }
  double wall_distance(std::size_t w, const Vec3& x) const { return analytic_wall_point(w, x).distance; }
  std::string describe_sphere(std::uint32_t sphere) const {
    return "particle " + std::to_string(bodies.id[spheres.body[sphere]]);
  }
  std::string describe_partner(std::int64_t partner) const {
    if (partner >= 0) return describe_sphere(static_cast<std::uint32_t>(partner));
    return "wall " + std::to_string(-partner - 2);
  }

  std::vector<ClumpTemplate> templates;
  std::vector<MassProperties> template_mass;  // unit density and scale
  std::vector<double> template_reach;         // farthest sphere surface from the centre of mass, unit scale (m)
  /// About the radius of the sphere about its centre of mass that holds a body to be added (0 for a bad one).
  double bounding_radius(const ParticleSpec& p) const {
    if (p.clump_template == kLoneSphere) return p.radius;
    const auto t = static_cast<std::size_t>(p.clump_template);
    return p.clump_template >= 0 && t < template_reach.size() ? template_reach[t] * p.scale : 0.0;
  }
  std::vector<Material> materials;

  void setup(const Scene& scene);
  void check_interactions(const std::vector<ParticleSpec>& added) const;
  void append_bodies(const std::vector<ParticleSpec>& added);
  void place_spheres(std::size_t body);
  void rebuild_neighbors();
  void setup_periodic();
  std::string periodic_box_problem(double largest_diameter) const;
  double largest_body_diameter() const;
  void wrap_into_period();
  std::vector<std::uint32_t> reorder_bodies();
  /// Settings and base pointers for drifting bodies, taken once per chunk of work: the loops store doubles,
  /// which the compiler must otherwise assume may change dt or the domain's corners.
  struct DriftKit {
    double step, half_step;
    Vec3 low, high;
    const std::uint8_t* active;
    const std::int32_t* shape;
    const double* inverse_masses;
    const Vec3* inverse_moments_of;
    const Vec3* force;
    const Vec3* torque;
    Vec3* position;
    Vec3* velocity;
    Vec3* momentum_of;
    Vec3* omega_of;
    Vec3* sphere_position;
    Vec3* sphere_velocity;
    const Vec3* built_at;
  };
  DriftKit drift_kit();
  void drift_body(const DriftKit& kit, std::size_t b, double& max_move_sq, std::uint8_t& flag);
  void compute_forces(bool finish_step, bool drift_next = false);
  void sphere_wall_contacts(std::uint32_t i, std::size_t b, WallLoad* loads, detail::ChunkTally& tally, Vec3& force,
                            Vec3& torque);
  void check_guard(const detail::OverlapRecord& worst) const;
  void kick_and_drift();
  void start_drift();
  void note_drift(double max_move_sq, std::uint8_t flag);
  void finish_drift();
  void step_once();
  template <class More>
  void run_steps(More more);
};

}  // namespace ballast::engine
