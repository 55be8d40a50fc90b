#include "engine/simulation.hpp"

#include "engine/simulation_impl.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "engine/body_order.hpp"
#include "engine/clump_template.hpp"
#include "engine/contact_law.hpp"
#include "engine/errors.hpp"
#include "engine/neighbor_list.hpp"
#include "engine/pair_batch.hpp"
#include "engine/thread_pool.hpp"
#include "engine/time_step.hpp"
#include "engine/walls.hpp"

#ifndef BALLAST_ENGINE_VERSION
#define BALLAST_ENGINE_VERSION "unknown"
#endif

namespace ballast::engine {
using namespace detail;

namespace {

/// World-frame angular velocity of a body from its angular momentum: omega = R I^-1 R^T L, with I^-1 given
/// as the reciprocals of the principal moments.
Vec3 angular_velocity_of(const Eigen::Quaterniond& orientation, const Vec3& inverse_principal_inertia,
                         const Vec3& momentum) {
  const Eigen::Matrix3d r = orientation.toRotationMatrix();
  return r * (r.transpose() * momentum).cwiseProduct(inverse_principal_inertia);
}

/// Rotation by omega dt (world frame) applied to `orientation`.
Eigen::Quaterniond rotated(const Eigen::Quaterniond& orientation, const Vec3& omega, double dt) {
  const double angle = omega.norm() * dt;
  if (angle == 0.0) return orientation;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized())) * orientation).normalized();
}

}  // namespace

void Simulation::Impl::setup(const Scene& scene) {
  gravity = scene.gravity;
  domain = scene.domain;
  guards = scene.guards;
  pool = std::make_unique<ThreadPool>(std::max(1, scene.threads),
                                      scene.min_items_to_share.value_or(ThreadPool::kDefaultMinItemsToShare),
                                      scene.thread_sharing);
  walls = scene.walls;
  wall_offsets.assign(walls.size(), Vec3::Zero());
  wall_acceleration.assign(walls.size(), Vec3::Zero());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!walls[w].body) continue;
    const WallBody& body = *walls[w].body;
    const std::string where = "walls/" + std::to_string(w) + "/body";
    if (!body.load.allFinite()) throw SceneError(where + "/load: must be finite");
    if (!body.angular_velocity.allFinite()) throw SceneError(where + "/angular_velocity: must be finite");
    if (body.free_rotation && !std::holds_alternative<MeshShape>(walls[w].shape))
      throw SceneError(where + "/free_rotation: only a mesh wall can turn");
    if (std::none_of(body.free_axes.begin(), body.free_axes.end(), [](bool free) { return free; }) &&
        !body.free_rotation)
      continue;
    if (!(body.mass > 0.0) || !std::isfinite(body.mass))
      throw SceneError(where + "/mass: a wall free to move needs a positive, finite mass");
    free_walls = true;
  }
  wall_turns.assign(walls.size(), WallTurn{});
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (turns(w)) setup_wall_turn(w);
  }
  material_count = scene.materials.size();
  if (material_count == 0) throw SceneError("materials: at least one material is needed");

  pair_table.assign(material_count * material_count, PairParameters{});
  pair_defined.assign(material_count * material_count, 0);
  for (const Interaction& interaction : scene.interactions) {
    const auto a = interaction.material_a, b = interaction.material_b;
    if (a >= material_count || b >= material_count) throw SceneError("interactions: unknown material index");
    if (pair_defined[a * material_count + b]) {
      throw SceneError("interactions: materials '" + scene.materials[a].name + "' and '" + scene.materials[b].name +
                       "' have more than one interaction entry");
    }
    const PairParameters p = pair_parameters(scene.materials[a], scene.materials[b], interaction);
    pair_table[a * material_count + b] = pair_table[b * material_count + a] = p;
    pair_defined[a * material_count + b] = pair_defined[b * material_count + a] = 1;
  }

  materials = scene.materials;
  templates = scene.templates;
  template_mass.reserve(templates.size());
  for (const ClumpTemplate& t : templates) {
    if (t.spheres.empty()) throw SceneError("templates/" + t.name + ": a template needs at least one sphere");
    template_mass.push_back(union_mass_properties(t.spheres));
    template_reach.push_back(engine::bounding_radius(t.spheres, template_mass.back()));
  }
  rayleigh = std::numeric_limits<double>::max();
  check_interactions(scene.particles);
  append_bodies(scene.particles);
  const std::size_t sphere_total = spheres.size();
  double min_radius = std::numeric_limits<double>::max(), max_radius = 0.0;
  for (double r : spheres.radius) {
    min_radius = std::min(min_radius, r);
    max_radius = std::max(max_radius, r);
  }

  // Time step: a fraction of the smallest sphere's Rayleigh time unless set by hand.
  if (scene.time.time_step) {
    dt = *scene.time.time_step;
    if (sphere_total > 0 && dt > 0.3 * rayleigh) {
      std::ostringstream s;
      s << "time.time_step " << dt << " s is " << dt / rayleigh
        << " Rayleigh times of the smallest sphere (above 0.3): the run may be unstable";
      warnings.push_back(s.str());
    }
  } else {
    if (sphere_total == 0) throw SceneError("time/time_step: 'auto' needs at least one particle; give a number");
    dt = scene.time.rayleigh_fraction * rayleigh;
  }
  if (!(dt > 0.0)) throw SceneError("time/time_step: must be > 0");
  skin = scene.neighbor.skin ? *scene.neighbor.skin
                             : scene.neighbor.skin_fraction * (sphere_total > 0 ? min_radius : 0.0);
  if (!(skin >= 0.0)) throw SceneError("neighbor/skin: must be >= 0");
  spatial_order = scene.neighbor.spatial_order;

  mesh_index.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (const auto* mesh = std::get_if<MeshShape>(&walls[w].shape)) {
      if (mesh->mesh.triangles.empty()) throw SceneError("walls/" + std::to_string(w) + ": mesh has no triangles");
      mesh_index[w] = MeshIndex(mesh->mesh, std::max({2.0 * max_radius + skin, 4.0 * skin, 1e-6}));
    }
  }

  setup_periodic();
  wall_loads.assign(walls.size(), WallLoad{});
  rebuild_neighbors();
  compute_forces(false);
  if (free_walls) accelerate_free_walls();
}

// Every pair of materials that can touch needs its own contact parameters; refuse the particles otherwise.
void Simulation::Impl::check_interactions(const std::vector<ParticleSpec>& added) const {
  std::vector<std::uint8_t> present(material_count, 0);
  for (std::uint32_t m : bodies.material) present[m] = 1;
  for (std::size_t k = 0; k < added.size(); ++k) {
    if (added[k].material >= material_count) {
      throw SceneError("particles/" + std::to_string(bodies.size() + k) + "/material: unknown material index " +
                       std::to_string(added[k].material));
    }
    present[added[k].material] = 1;
  }
  for (std::size_t a = 0; a < material_count; ++a) {
    if (!present[a]) continue;
    for (std::size_t b = 0; b < material_count; ++b) {
      if (present[b] && !pair_defined[a * material_count + b]) {
        throw SceneError("interactions: particles of '" + materials[a].name + "' and '" + materials[b].name +
                         "' can touch but have no interaction entry");
      }
    }
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].material >= material_count) throw SceneError("walls: unknown material index");
      if (!pair_defined[a * material_count + walls[w].material]) {
        throw SceneError("interactions: particles of '" + materials[a].name + "' and wall " + std::to_string(w) +
                         " of '" + materials[walls[w].material].name + "' can touch but have no interaction entry");
      }
    }
  }
}

// Appends bodies and their spheres; ids continue the scene's numbering. Every spec is checked before any
// array grows, so a refused batch leaves the simulation as it was, and able to go on.
void Simulation::Impl::append_bodies(const std::vector<ParticleSpec>& added) {
  const std::size_t start = bodies.size();
  for (std::size_t k = 0; k < added.size(); ++k) {
    const ParticleSpec& s = added[k];
    const std::string where = "particles/" + std::to_string(start + k);
    // A non-finite position would also never let the neighbour grid be sized.
    if (!s.position.allFinite()) throw SceneError(where + "/position: must be finite");
    if (!s.velocity.allFinite()) throw SceneError(where + "/velocity: must be finite");
    if (!s.angular_velocity.allFinite()) throw SceneError(where + "/angular_velocity: must be finite");
    if (s.clump_template == kLoneSphere) {
      if (!(s.radius > 0.0 && std::isfinite(s.radius))) throw SceneError(where + "/radius: must be > 0 and finite");
    } else {
      if (s.clump_template < 0 || static_cast<std::size_t>(s.clump_template) >= template_mass.size())
        throw SceneError(where + "/template: unknown template index");
      if (!(s.scale > 0.0 && std::isfinite(s.scale))) throw SceneError(where + "/scale: must be > 0 and finite");
      if (!s.orientation.coeffs().allFinite() || !(s.orientation.norm() > 0.0))
        throw SceneError(where + "/orientation: must be a finite, non-zero quaternion");
    }
  }
  const std::size_t n = start + added.size();
  initial_count = n;
  ParticleArrays& b = bodies;
  b.id.resize(n);
  b.material.resize(n);
  b.clump_template.resize(n);
  b.scale.resize(n, 1.0);
  b.radius.resize(n);
  b.mass.resize(n);
  b.inertia.resize(n);
  b.position.resize(n);
  b.orientation.resize(n, Eigen::Quaterniond::Identity());
  b.principal_frame.resize(n, Eigen::Quaterniond::Identity());
  b.velocity.resize(n);
  b.angular_velocity.resize(n);
  b.angular_momentum.resize(n);
  b.force.resize(n, Vec3::Zero());
  b.torque.resize(n, Vec3::Zero());
  b.first_sphere.resize(n);
  b.sphere_count.resize(n);
  b.active.resize(n, 1);
  smallest_inertia.resize(n);
  inverse_mass.resize(n);
  inverse_smallest_inertia.resize(n);
  inverse_inertia.resize(n);
  body_slot.resize(n);
  auto add_sphere = [&](std::uint32_t body, std::uint32_t material, double radius, const Vec3& offset) {
    spheres.body.push_back(body);
    spheres.material.push_back(material);
    spheres.radius.push_back(radius);
    spheres.offset.push_back(offset);
    rayleigh = std::min(rayleigh, engine::rayleigh_time(radius, materials[material]));
  };
  for (std::size_t i = start; i < n; ++i) {
    const ParticleSpec& s = added[i - start];
    const Material& m = materials[s.material];
    const auto body = static_cast<std::uint32_t>(i);
    b.id[i] = body;  // bodies are never taken out of the arrays, so the next place is the next scene index
    body_slot[i] = body;
    b.material[i] = s.material;
    b.clump_template[i] = s.clump_template;
    b.first_sphere[i] = static_cast<std::uint32_t>(spheres.body.size());
    if (s.clump_template == kLoneSphere) {
      b.radius[i] = s.radius;
      b.mass[i] = m.density * 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
      b.inertia[i] = Vec3::Constant(0.4 * b.mass[i] * s.radius * s.radius);  // solid sphere
      add_sphere(body, s.material, s.radius, Vec3::Zero());
    } else {
      const MassProperties& mp = template_mass[static_cast<std::size_t>(s.clump_template)];
      const double k = s.scale;
      b.scale[i] = k;
      b.mass[i] = m.density * mp.volume * k * k * k;
      b.inertia[i] = m.density * mp.principal_moments * std::pow(k, 5);
      // The body frame is the template's principal frame: principal -> template -> world.
      b.principal_frame[i] = Eigen::Quaterniond(mp.principal_axes).normalized();
      b.orientation[i] = (s.orientation.normalized() * b.principal_frame[i]).normalized();
      double bound = 0.0;
      for (const TemplateSphere& ts : templates[static_cast<std::size_t>(s.clump_template)].spheres) {
        const Vec3 offset = mp.principal_axes.transpose() * (ts.centre - mp.centre_of_mass) * k;
        add_sphere(body, s.material, ts.radius * k, offset);
        bound = std::max(bound, offset.norm() + ts.radius * k);
      }
      b.radius[i] = bound;
    }
    b.sphere_count[i] = static_cast<std::uint32_t>(spheres.body.size()) - b.first_sphere[i];
    smallest_inertia[i] = b.inertia[i].minCoeff();
    inverse_mass[i] = 1.0 / b.mass[i];
    inverse_smallest_inertia[i] = 1.0 / smallest_inertia[i];
    inverse_inertia[i] = b.inertia[i].cwiseInverse();
    if (s.fixed) {
      // Infinitely heavy: no force moves it, no torque turns it, and its contacts see the other body alone
      // (the rolling inertia's harmonic sum drops its term, m* is the other's mass).
      if (!s.velocity.isZero(0.0) || !s.angular_velocity.isZero(0.0))
        throw SceneError("particles/" + std::to_string(i) + ": a fixed particle cannot have a velocity");
      inverse_mass[i] = 0.0;
      inverse_smallest_inertia[i] = 0.0;
      inverse_inertia[i] = Vec3::Zero();
      smallest_inertia[i] = std::numeric_limits<double>::infinity();
    }
    b.position[i] = s.position;
    b.velocity[i] = s.velocity;
    b.angular_velocity[i] = s.angular_velocity;
    const Eigen::Matrix3d r = b.orientation[i].toRotationMatrix();
    b.angular_momentum[i] = r * (b.inertia[i].asDiagonal() * (r.transpose() * s.angular_velocity));
    b.force[i] = b.mass[i] * gravity;  // placed apart from everything: gravity is its only load yet
  }
  const std::size_t count = spheres.body.size();
  spheres.arm.resize(count, Vec3::Zero());
  spheres.position.resize(count, Vec3::Zero());
  spheres.velocity.resize(count, Vec3::Zero());
  spheres.force.resize(count, Vec3::Zero());
  spheres.torque.resize(count, Vec3::Zero());
  spheres.active.resize(count, 1);
  wall_history.resize(count);
  for (std::size_t i = start; i < n; ++i) place_spheres(i);
}

// Moves a body's spheres to follow it: world arm, centre and centre velocity.
void Simulation::Impl::place_spheres(std::size_t body) {
  const std::uint32_t first = bodies.first_sphere[body], end = first + bodies.sphere_count[body];
  const Vec3& x = bodies.position[body];
  const Vec3& v = bodies.velocity[body];
  if (bodies.clump_template[body] == kLoneSphere) {
    spheres.position[first] = x;
    spheres.velocity[first] = v;
    return;
  }
  const Eigen::Matrix3d r = bodies.orientation[body].toRotationMatrix();
  const Vec3& w = bodies.angular_velocity[body];
  for (std::uint32_t s = first; s < end; ++s) {
    spheres.arm[s] = r * spheres.offset[s];
    spheres.position[s] = x + spheres.arm[s];
    spheres.velocity[s] = v + w.cross(spheres.arm[s]);
  }
}

// Renumbers bodies and spheres in spatial order, with every per-body and per-sphere array; returns each old
// sphere index's new one.
std::vector<std::uint32_t> Simulation::Impl::reorder_bodies() {
  double largest = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (bodies.active[b]) largest = std::max(largest, bodies.radius[b]);
  }
  // Cells of one body's bounding diameter: consecutive bodies are then neighbours in space.
  const std::vector<std::uint32_t> order = engine::spatial_order(bodies, largest > 0.0 ? 2.0 * largest : 1.0);
  ParticleArrays moved;
  SphereArrays moved_spheres;
  const std::vector<std::uint32_t> sphere_order = gather_bodies(bodies, spheres, order, moved, moved_spheres);
  bodies = std::move(moved);
  spheres = std::move(moved_spheres);
  smallest_inertia = gathered(std::move(smallest_inertia), order);
  inverse_mass = gathered(std::move(inverse_mass), order);
  inverse_smallest_inertia = gathered(std::move(inverse_smallest_inertia), order);
  inverse_inertia = gathered(std::move(inverse_inertia), order);
  wall_history = gathered(std::move(wall_history), sphere_order);
  for (std::size_t k = 0; k < bodies.size(); ++k) body_slot[bodies.id[k]] = static_cast<std::uint32_t>(k);
  std::vector<std::uint32_t> new_index(sphere_order.size());
  for (std::size_t k = 0; k < sphere_order.size(); ++k) new_index[sphere_order[k]] = static_cast<std::uint32_t>(k);
  return new_index;
}

void Simulation::Impl::rebuild_neighbors() {
  PairHistories old{std::move(pairs.first), std::move(pairs.second), std::move(pair_tangential),
                    std::move(pair_rolling), std::move(pair_touching)};
  if (periodic) {
    // A wall that moves (a sleeper pushed, a lid lowered) may have come near the periodic faces.
    const std::string problem = periodic_box_problem(largest_body_diameter());
    if (!problem.empty()) throw SimulationError(problem + " (at t = " + std::to_string(time) + " s)");
    wrap_into_period();
  }
  if (spatial_order) old = renumbered(std::move(old), reorder_bodies());
  build_pair_list(spheres, skin, *pool, pairs, periodic ? &*periodic : nullptr);
  ++rebuilds;

  // Carry each surviving pair's history over: both lists are sorted by (first, second).
  const std::size_t count = pairs.size();
  pair_tangential.assign(count, TangentialHistory{});
  pair_rolling.assign(count, RollingHistory{});
  pair_touching.assign(count, 0);
  std::size_t k = 0;
  for (std::size_t p = 0; p < count; ++p) {
    const auto key = std::make_pair(pairs.first[p], pairs.second[p]);
    while (k < old.first.size() && std::make_pair(old.first[k], old.second[k]) < key) ++k;
    if (k < old.first.size() && old.first[k] == key.first && old.second[k] == key.second) {
      pair_tangential[p] = old.tangential[k];
      pair_rolling[p] = old.rolling[k];
      pair_touching[p] = old.touching[k];
    }
  }
  pair_force.assign(count, Vec3::Zero());
  pair_torque_first.assign(count, Vec3::Zero());
  pair_torque_second.assign(count, Vec3::Zero());
  const std::size_t body_chunks = (bodies.size() + kBodyChunk - 1) / kBodyChunk;
  pair_chunk_start.assign(body_chunks + 1, static_cast<std::uint32_t>(count));
  for (std::size_t c = 0, p = 0; c < body_chunks; ++c) {
    const std::uint32_t first_sphere = bodies.first_sphere[c * kBodyChunk];
    while (p < count && pairs.first[p] < first_sphere) ++p;
    pair_chunk_start[c] = static_cast<std::uint32_t>(p);
  }
  pair_effective_radius.resize(count);
  pair_effective_mass.resize(count);
  for (std::size_t p = 0; p < count; ++p) {
    const std::uint32_t i = pairs.first[p], j = pairs.second[p];
    const std::uint32_t bi = spheres.body[i], bj = spheres.body[j];
    pair_effective_radius[p] = spheres.radius[i] * spheres.radius[j] / (spheres.radius[i] + spheres.radius[j]);
    // Eq. (15); a fixed body counts as infinitely heavy, as a wall does.
    if (inverse_mass[bi] == 0.0 && inverse_mass[bj] != 0.0) {
      pair_effective_mass[p] = bodies.mass[bj];
    } else if (inverse_mass[bj] == 0.0 && inverse_mass[bi] != 0.0) {
      pair_effective_mass[p] = bodies.mass[bi];
    } else {
      pair_effective_mass[p] = bodies.mass[bi] * bodies.mass[bj] / (bodies.mass[bi] + bodies.mass[bj]);
    }
  }

  // Walls and mesh triangles within reach of each sphere until the next rebuild, in wall order.
  const std::size_t n = spheres.size();
  wall_candidate_start.assign(n + 1, 0);
  wall_candidates.clear();
  if (!walls.empty()) {
    const std::size_t chunks = (n + kSphereChunk - 1) / kSphereChunk;
    std::vector<std::vector<WallCandidate>> per_chunk(chunks);
    pool->for_each_chunk(chunks, n, [&](std::size_t chunk) {
      std::vector<std::uint32_t> found;
      const std::size_t end = std::min(n, (chunk + 1) * kSphereChunk);
      for (std::size_t i = chunk * kSphereChunk; i < end; ++i) {
        const std::size_t before = per_chunk[chunk].size();
        const double reach = spheres.radius[i] + skin;
        for (std::uint32_t w = 0; spheres.active[i] && w < walls.size(); ++w) {
          const Vec3& x = spheres.position[i];
          if (const auto* mesh = std::get_if<MeshShape>(&walls[w].shape)) {
            const Vec3 local = mesh_local(w, x);
            found.clear();
            mesh_index[w].candidates(local, reach, found);
            for (std::uint32_t t : found) {
              MeshFeature feature;
              std::array<int, 2> corners;
              const auto& tri = mesh->mesh.triangles[t];
              const Vec3 q = closest_point_on_triangle(local, mesh->mesh.vertices[tri[0]], mesh->mesh.vertices[tri[1]],
                                                       mesh->mesh.vertices[tri[2]], feature, corners);
              if ((q - local).squaredNorm() < reach * reach) per_chunk[chunk].push_back({w, t});
            }
          } else if (wall_distance(w, x) < reach) {
            per_chunk[chunk].push_back({w, kNoTriangle});
          }
        }
        wall_candidate_start[i + 1] = static_cast<std::uint32_t>(per_chunk[chunk].size() - before);
      }
    });
    for (std::size_t i = 0; i < n; ++i) wall_candidate_start[i + 1] += wall_candidate_start[i];
    wall_candidates.reserve(wall_candidate_start[n]);
    for (auto& c : per_chunk) wall_candidates.insert(wall_candidates.end(), c.begin(), c.end());
  }

  position_at_build = spheres.position;
  wall_offset_at_build.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    wall_offset_at_build[w] = wall_offset(w);
    wall_turns[w].at_build = wall_turns[w].orientation;
  }
}

// Forces at the current positions. With `finish_step`, each body's second velocity-Verlet half kick is
// applied as soon as its force is known, which saves a pass over the bodies (and a thread barrier). With
// `drift_next` as well, the next step's first half kick and drift follow at once, body by body, which saves
// another; the caller then runs finish_drift. The pass reads no other body's position (the pair loads are
// already summed), so moving body b early changes nothing another body sees.
void Simulation::Impl::compute_forces(bool finish_step, bool drift_next) {
  const std::size_t body_count = bodies.size();
  const std::size_t pair_count = pairs.size();
  const std::size_t body_chunks = (body_count + kBodyChunk - 1) / kBodyChunk;
  const std::size_t pair_chunks = body_chunks;
  std::vector<ChunkTally>& pair_tally = scratch.pair_tally;
  std::vector<ChunkTally>& body_tally = scratch.body_tally;
  // Sized here, filled by the chunks: every chunk writes its own slots, so nothing is cleared on one thread.
  pair_tally.resize(pair_chunks);
  body_tally.resize(body_chunks);
  const std::size_t wall_count = walls.size();
  // Each chunk's wall loads start a cache line (or more) away from its neighbours': they are summed per wall
  // contact, and two threads adding into one line would take it from each other every time.
  const std::size_t wall_stride = (wall_count + 3) / 4 * 4;  // 4 loads of 48 bytes = 3 cache lines
  std::vector<WallLoad>& chunk_wall_loads = scratch.wall_loads;
  chunk_wall_loads.resize(body_chunks * wall_stride);
  scratch.wall_stride = wall_stride;
  wall_loads_summed = false;
  const double overlap_limit = guards.max_overlap_fraction;
  const SphereArrays& S = spheres;
  ParticleArrays& B = bodies;

  // Pass 1: every candidate pair's contact force, stored per pair. The list holds active spheres only (a
  // lost body forces a rebuild).
  PairBatchArrays arrays;
  arrays.first = pairs.first.data();
  arrays.second = pairs.second.data();
  arrays.effective_radius = pair_effective_radius.data();
  arrays.effective_mass = pair_effective_mass.data();
  arrays.tangential = pair_tangential.data();
  arrays.rolling = pair_rolling.data();
  arrays.force = pair_force.data();
  arrays.torque_first = pair_torque_first.data();
  arrays.torque_second = pair_torque_second.data();
  arrays.position = S.position.data();
  arrays.velocity = S.velocity.data();
  arrays.arm = S.arm.data();
  arrays.radius = S.radius.data();
  arrays.body = S.body.data();
  arrays.material = S.material.data();
  arrays.angular_velocity = B.angular_velocity.data();
  arrays.sphere_count = B.sphere_count.data();
  arrays.inverse_smallest_inertia = inverse_smallest_inertia.data();
  arrays.smallest_inertia = smallest_inertia.data();
  arrays.mass = B.mass.data();
  arrays.table = pair_table.data();
  arrays.materials = material_count;
  arrays.dt = dt;
  if (periodic) {
    arrays.image = pairs.image.data();
    arrays.periodic_axis = periodic->axis;
    arrays.period = periodic->length;
  }
  pool->for_each_chunk(pair_chunks, pair_count, [&](std::size_t chunk) {
    // Plain local pointers: the stores to the byte flags below may alias any object as far as the compiler
    // knows, so reading through the vectors would reload every base address after each of them.
    const PairBatchArrays a = arrays;
    std::uint8_t* const touching = pair_touching.data();
    const std::size_t materials = material_count;
    // Touching pairs wait here until a batch is full; those of a rolling convention the batch does not
    // compute (PairParameters::batched_rolling) are computed one by one at once.
    constexpr std::size_t kBatch = 64;
    std::uint32_t batch[kBatch];
    double overlap[kBatch];
    std::size_t batched = 0;
    ChunkTally tally;
    const auto note = [&](std::uint32_t p, double contact_overlap) {
      const std::uint32_t i = a.first[p], j = a.second[p];
      tally.note(contact_overlap, std::min(a.radius[i], a.radius[j]), i, static_cast<std::int64_t>(j));
    };
    const auto flush = [&] {
      touching_pairs_batch(a, batch, batched, overlap);
      for (std::size_t k = 0; k < batched; ++k) note(batch[k], overlap[k]);
      batched = 0;
    };
    const std::size_t end = pair_chunk_start[chunk + 1];
    for (std::size_t p = pair_chunk_start[chunk]; p < end; ++p) {
      const std::uint32_t i = a.first[p], j = a.second[p];
      const double contact_distance = a.radius[i] + a.radius[j];
      if (pair_separation(a, static_cast<std::uint32_t>(p)).squaredNorm() >= contact_distance * contact_distance) {
        // Many candidate pairs are apart; touch their history only when a contact has just ended, so an
        // apart pair costs its two positions and radii and nothing more.
        if (touching[p]) {
          touching[p] = 0;
          a.tangential[p] = TangentialHistory{};
          a.rolling[p] = RollingHistory{};
          // An apart pair's loads are zero (as from the rebuild on), so pass 2 adds them without a test.
          a.force[p] = a.torque_first[p] = a.torque_second[p] = Vec3::Zero();
        }
        continue;
      }
      touching[p] = 1;
      if (!a.table[a.material[i] * materials + a.material[j]].batched_rolling()) {
        note(static_cast<std::uint32_t>(p), touching_pair_contact(a, static_cast<std::uint32_t>(p)));
        continue;
      }
      batch[batched++] = static_cast<std::uint32_t>(p);
      if (batched == kBatch) flush();
    }
    if (batched > 0) flush();
    pair_tally[chunk] = tally;
    if (tally.worst.ratio > overlap_limit) events.overlap.store(true, std::memory_order_relaxed);
  }, &pair_schedule);

  // Pass 2: per body, per sphere: gather its pairs in fixed order, then its wall contacts; sum the spheres
  // into the body's force and torque about its centre of mass.
  if (drift_next) start_drift();
  pool->for_each_chunk(body_chunks, S.size(), [&](std::size_t chunk) {  // a body's cost is its spheres
    ChunkTally tally;
    const DriftKit kit = drift_kit();
    double max_move_sq = 0.0;
    std::uint8_t drift_flag = 0;
    WallLoad* loads = chunk_wall_loads.data() + chunk * wall_stride;
    std::fill(loads, loads + wall_count, WallLoad{});
    // Local pointers for the gather, as in pass 1.
    const std::uint32_t* const entry_start = pairs.particle_start.data();
    const std::uint32_t* const entries = pairs.particle_entries.data();
    const Vec3* const pair_force_in = pair_force.data();
    const Vec3* const torque_first_in = pair_torque_first.data();
    const Vec3* const torque_second_in = pair_torque_second.data();
    const std::uint32_t* const candidate_start = wall_candidate_start.data();
    const std::size_t end = std::min(body_count, (chunk + 1) * kBodyChunk);
    for (std::size_t b = chunk * kBodyChunk; b < end; ++b) {
      if (!B.active[b]) {
        B.force[b].setZero();
        B.torque[b].setZero();
        continue;
      }
      Vec3 body_force = B.mass[b] * gravity;
      Vec3 body_torque = Vec3::Zero();
      const std::uint32_t first_sphere = B.first_sphere[b], end_sphere = first_sphere + B.sphere_count[b];
      const bool lone = B.sphere_count[b] == 1;  // its sphere's centre is the body's
      for (std::uint32_t i = first_sphere; i < end_sphere; ++i) {
        Vec3 force = Vec3::Zero();
        Vec3 torque = Vec3::Zero();
        // Without branches: which side of a pair a sphere is on, and whether the pair touches, follow no
        // pattern a predictor could learn. An apart pair's loads are zero; adding zero, or -1 times the
        // force, gives the same sum as skipping it or subtracting the force.
        const std::uint32_t entries_end = entry_start[i + 1];
        for (std::uint32_t k = entry_start[i]; k < entries_end; ++k) {
          const std::uint32_t entry = entries[k];
          const std::uint32_t p = entry >> 1, side = entry & 1u;
          force += pair_force_in[p] * kSideSign[side];
          torque += (side ? torque_second_in : torque_first_in)[p];
        }

        // Walls: most spheres have no wall within reach and no record to clear.
        if (candidate_start[i] != candidate_start[i + 1] || !wall_history[i].empty()) {
          sphere_wall_contacts(i, b, loads, tally, force, torque);
        }
        spheres.force[i] = force;
        spheres.torque[i] = torque;
        body_force += force;
        body_torque += lone ? torque : Vec3(torque + S.arm[i].cross(force));
      }
      B.force[b] = body_force;
      B.torque[b] = body_torque;
      if (finish_step) {
        B.velocity[b] += body_force * (0.5 * dt * inverse_mass[b]);
        B.angular_momentum[b] += body_torque * (0.5 * dt);
        B.angular_velocity[b] = B.clump_template[b] == kLoneSphere
                                    ? Vec3(B.angular_momentum[b] * inverse_inertia[b].x())
                                    : angular_velocity_of(B.orientation[b], inverse_inertia[b], B.angular_momentum[b]);
        if (drift_next) drift_body(kit, b, max_move_sq, drift_flag);
      }
    }
    body_tally[chunk] = tally;
    if (tally.worst.ratio > overlap_limit) events.overlap.store(true, std::memory_order_relaxed);
    if (drift_next) note_drift(max_move_sq, drift_flag);
  }, &body_schedule);

  if (events.overlap.load(std::memory_order_relaxed)) {
    // The worst overlap of all, in chunk order (the first of equal ones), for the message.
    events.overlap.store(false, std::memory_order_relaxed);
    OverlapRecord worst;
    for (const std::vector<ChunkTally>* tallies : {&pair_tally, &body_tally}) {
      for (const ChunkTally& t : *tallies) {
        if (t.worst.ratio > worst.ratio) worst = t.worst;
      }
    }
    check_guard(worst);
  }
}

// One sphere's contacts with the walls within reach: one history record per (wall, triangle) in contact,
// looked up in the last step's records. Adds the forces and torques on the sphere to `force` and `torque`
// and the opposite ones to the walls' `loads`.
void Simulation::Impl::sphere_wall_contacts(std::uint32_t i, std::size_t b, WallLoad* loads, detail::ChunkTally& tally,
                                            Vec3& force, Vec3& torque) {
  using detail::WallHistory;
  // Per thread and kept, so a chunk with wall contacts allocates nothing.
  static thread_local std::vector<std::uint32_t> triangles;
  static thread_local std::vector<MeshContact> mesh_contacts;
  static thread_local std::vector<WallHistory> new_history;
  const SphereArrays& S = spheres;
  const ParticleArrays& B = bodies;
  const bool lone = B.sphere_count[b] == 1;
  const std::vector<WallHistory>& old_history = wall_history[i];
  new_history.clear();
  auto wall_contact = [&](std::uint32_t w, std::uint32_t triangle, const Vec3& normal, double overlap) {
    WallHistory record{w, triangle, {}, {}, Vec3::Zero()};
    for (const WallHistory& h : old_history) {
      if (h.wall == w && h.triangle == triangle) {
        record = h;
        break;
      }
    }
    const WallSpec& wall = walls[w];
    const double radius = S.radius[i];
    tally.note(overlap, radius, i, -static_cast<std::int64_t>(w) - 2);
    ContactGeometry g;
    g.normal = normal;
    g.overlap = overlap;
    // The contact point is at arm = -a n from the sphere's centre (see pass 1 for the cross products).
    const double reach = radius - 0.5 * overlap;  // a
    const Vec3 arm = normal * -reach;
    g.effective_radius = radius;  // a wall has infinite radius and mass
    g.effective_mass = B.mass[b];
    const Vec3 contact_point = S.position[i] + arm;
    // A wall that turns moves at its contact point with v + omega x (p - c), and its spin counts in the
    // relative rolling.
    const bool turning = turns(w);
    const Vec3 wall_spin = turning ? wall_turns[w].angular_velocity : Vec3::Zero();
    const Vec3 wall_centre = turning ? Vec3(wall_turns[w].centre0 + wall_offset(w)) : Vec3::Zero();
    const Vec3 wall_velocity =
        turning ? Vec3(wall.velocity + wall_spin.cross(contact_point - wall_centre)) : wall.velocity;
    g.relative_velocity = S.velocity[i] - wall_velocity + normal.cross(B.angular_velocity[b]) * reach;
    const PairParameters& params = pair(S.material[i], wall.material);
    const ContactForce cf = hertz_mindlin(params, g, record.tangential, dt);
    Vec3 rolling_torque = Vec3::Zero();
    if (params.rolling_model != RollingModel::None) {
      RollingGeometry r;
      r.normal = normal;
      r.relative_angular_velocity = turning ? Vec3(B.angular_velocity[b] - wall_spin) : B.angular_velocity[b];
      r.lever_i = lone ? reach : (S.arm[i] + arm).norm();  // Eq. (18), as for pairs
      r.inverse_inertia_i = inverse_smallest_inertia[b];
      r.effective_radius = radius;
      r.rolling_inertia = smallest_inertia[b] + B.mass[b] * r.lever_i * r.lever_i;
      r.normal_stiffness = cf.normal_stiffness;
      rolling_torque = rolling_resistance(params, r, cf, record.rolling, dt).on_i;
    }
    force += cf.force;
    torque += normal.cross(cf.force) * -reach + rolling_torque;
    // The wall receives the opposite force, and the opposite rolling couple.
    const Vec3 torque_point = turning ? Vec3(wall_centre + wall_turns[w].turn * (wall.torque_point - wall_turns[w].centre0))
                                      : Vec3(wall.torque_point + wall_offset(w));
    const Vec3 lever = contact_point - torque_point;
    loads[w].force -= cf.force;
    loads[w].torque += lever.cross(-cf.force) - rolling_torque;
    record.force = cf.force;
    new_history.push_back(record);
  };

  // Candidates come grouped by wall: one analytic entry, or a run of a mesh's triangles.
  const std::uint32_t candidates_end = wall_candidate_start[i + 1];
  for (std::uint32_t k = wall_candidate_start[i]; k < candidates_end;) {
    const std::uint32_t w = wall_candidates[k].wall;
    if (wall_candidates[k].triangle == kNoTriangle) {
      const WallPoint wp = analytic_wall_point(w, S.position[i]);
      if (wp.distance < S.radius[i]) wall_contact(w, kNoTriangle, wp.normal, S.radius[i] - wp.distance);
      ++k;
      continue;
    }
    triangles.clear();
    for (; k < candidates_end && wall_candidates[k].wall == w; ++k) triangles.push_back(wall_candidates[k].triangle);
    mesh_contacts.clear();
    sphere_mesh_contacts(std::get<MeshShape>(walls[w].shape).mesh, mesh_local(w, S.position[i]), S.radius[i],
                         triangles, mesh_contacts);
    for (const MeshContact& c : mesh_contacts) {
      const Vec3 normal = turns(w) ? Vec3(wall_turns[w].turn * c.normal) : c.normal;
      wall_contact(w, c.triangle, normal, S.radius[i] - c.distance);
    }
  }
  wall_history[i].assign(new_history.begin(), new_history.end());
}

// The wall loads of the last force pass, summed over the chunks in chunk order.
void Simulation::Impl::sum_wall_loads() const {
  if (wall_loads_summed) return;
  const std::size_t stride = scratch.wall_stride;
  const std::size_t chunks = stride == 0 ? 0 : scratch.wall_loads.size() / stride;
  for (std::size_t w = 0; w < wall_loads.size(); ++w) {
    WallLoad total;
    for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
      total.force += scratch.wall_loads[chunk * stride + w].force;
      total.torque += scratch.wall_loads[chunk * stride + w].torque;
    }
    wall_loads[w] = total;
  }
  wall_loads_summed = true;
}

// Steps as step() takes them while `more()` holds, except that each force pass but the last also drifts the
// bodies for the next step (compute_forces): one thread barrier fewer per step, and the same results bit
// for bit. A cancelled run stops at a step's end, where step() throws.
template <class More>
void Simulation::Impl::run_steps(More more) {
  // A free wall's kick needs the whole force pass's load on it, which a pipelined step does not wait for.
  if (free_walls) {
    while (more()) step_once();
    return;
  }
  const auto continues = [&] { return more() && !(stop && stop->load(std::memory_order_relaxed)); };
  if (continues()) {
    kick_and_drift();
    ++steps;
    for (;;) {
      const bool next = continues();
      compute_forces(true, next);
      if (!next) break;
      finish_drift();
      ++steps;
    }
  }
  while (more()) step_once();
}

void Simulation::Impl::step_once() {
  // A relaxed load per step costs nothing against the force pass and stops a run within one step.
  if (stop && stop->load(std::memory_order_relaxed)) {
    throw RunCancelled("the run was cancelled at t = " + std::to_string(time) + " s");
  }
  kick_and_drift();
  ++steps;
  compute_forces(true);
  if (free_walls) {
    accelerate_free_walls();
    kick_free_walls();
  }
}

// Velocity Verlet on the free axes of rigid-body walls, as drift_body does for the particles: half a kick
// of the velocity and, for a wall that turns, of its angular momentum.
void Simulation::Impl::kick_free_walls() {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!walls[w].body) continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (walls[w].body->free_axes[static_cast<std::size_t>(axis)])
        walls[w].velocity[axis] += 0.5 * dt * wall_acceleration[w][axis];
    }
    if (!turns(w)) continue;
    WallTurn& t = wall_turns[w];
    t.angular_momentum += t.torque * (0.5 * dt);
    t.angular_velocity = angular_velocity_of(t.orientation, t.inverse_moments, t.angular_momentum);
  }
}

// The orientation of the walls that turn, over the step, by the midpoint rule the clumps use.
void Simulation::Impl::turn_free_walls() {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!turns(w)) continue;
    WallTurn& t = wall_turns[w];
    const Vec3 start = angular_velocity_of(t.orientation, t.inverse_moments, t.angular_momentum);
    const Vec3 middle = angular_velocity_of(rotated(t.orientation, start, 0.5 * dt), t.inverse_moments, t.angular_momentum);
    t.orientation = rotated(t.orientation, middle, dt);
    t.angular_velocity = angular_velocity_of(t.orientation, t.inverse_moments, t.angular_momentum);
    t.turn = (t.orientation * t.principal_frame.conjugate()).toRotationMatrix();
  }
}

// A closed mesh's solid at uniform density: its centre of mass is what it turns about, its principal frame
// what the angular momentum is resolved in.
void Simulation::Impl::setup_wall_turn(std::size_t w) {
  const TriangleMesh& mesh = std::get<MeshShape>(walls[w].shape).mesh;
  const WallBody& body = *walls[w].body;
  const MeshMassProperties mp = mesh_mass_properties(mesh, body.mass);
  if (!(mp.volume > 0.0)) {
    std::ostringstream s;
    s << "walls/" << w << "/body/free_rotation: a wall that turns needs a closed, outward-facing mesh (its "
      << "volume comes out as " << mp.volume << " m^3)";
    throw SceneError(s.str());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(mp.inertia);
  if (!(eigen.eigenvalues().minCoeff() > 0.0))
    throw SceneError("walls/" + std::to_string(w) + "/body/free_rotation: the mesh's solid has no inertia");
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) *= -1.0;
  WallTurn& t = wall_turns[w];
  t.principal_frame = Eigen::Quaterniond(axes).normalized();
  t.orientation = t.at_build = t.principal_frame;
  t.inverse_moments = eigen.eigenvalues().cwiseInverse();
  t.centre0 = mp.centre_of_mass;
  for (const Vec3& v : mesh.vertices) t.reach = std::max(t.reach, (v - t.centre0).norm());
  const Eigen::Matrix3d r = t.orientation.toRotationMatrix();
  t.angular_momentum = r * (r.transpose() * body.angular_velocity).cwiseQuotient(t.inverse_moments);
  t.angular_velocity = body.angular_velocity;
}

// m a = F_contacts + m g + load on each free axis, from the force pass just made.
void Simulation::Impl::accelerate_free_walls() {
  sum_wall_loads();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!walls[w].body) continue;
    const WallBody& body = *walls[w].body;
    for (int axis = 0; axis < 3; ++axis) {
      wall_acceleration[w][axis] =
          body.free_axes[static_cast<std::size_t>(axis)]
              ? (wall_loads[w].force[axis] + body.load[axis]) / body.mass + gravity[axis]
              : 0.0;
    }
    if (!turns(w)) continue;
    // The torque was taken about the (turning) torque point; about the centre of mass it gains (p - c) x F.
    WallTurn& t = wall_turns[w];
    const Vec3 centre = t.centre0 + wall_offset(w);
    const Vec3 torque_point = centre + t.turn * (walls[w].torque_point - t.centre0);
    t.torque = wall_loads[w].torque + (torque_point - centre).cross(wall_loads[w].force);
  }
}

void Simulation::Impl::check_guard(const OverlapRecord& worst) const {
  if (worst.ratio <= guards.max_overlap_fraction) return;
  std::ostringstream s;
  s << describe_sphere(worst.sphere) << " overlaps " << describe_partner(worst.partner) << " by "
    << worst.ratio * 100.0 << "% of its radius (limit " << guards.max_overlap_fraction * 100.0 << "%) at t = " << time
    << " s, step " << steps << ": ";
  if (steps == 0) {
    s << "the initial positions overlap";
  } else {
    s << "the time step (" << dt << " s, " << dt / rayleigh
      << " Rayleigh times) is likely too large for the stiffness and speeds, or the initial positions overlap";
  }
  throw SimulationError(s.str());
}

Simulation::Impl::DriftKit Simulation::Impl::drift_kit() {
  ParticleArrays& B = bodies;
  return {dt,
          0.5 * dt,
          keep_low,
          keep_high,
          B.active.data(),
          B.clump_template.data(),
          inverse_mass.data(),
          inverse_inertia.data(),
          B.force.data(),
          B.torque.data(),
          B.position.data(),
          B.velocity.data(),
          B.angular_momentum.data(),
          B.angular_velocity.data(),
          spheres.position.data(),
          spheres.velocity.data(),
          position_at_build.data()};
}

// The first velocity-Verlet half kick and the drift of body b, with moving its spheres; records the largest
// squared move of its spheres since the last rebuild, and in `flag` a non-finite value (1) or a body outside
// the domain (2). A clump's orientation advances by the midpoint rule: omega is taken at the half rotation,
// with the angular momentum held, which keeps a free body's L exactly.
[[gnu::always_inline]] inline void Simulation::Impl::drift_body(const DriftKit& k, std::size_t b, double& max_move_sq,
                                                                std::uint8_t& flag) {
  if (!k.active[b]) return;
  const Vec3 v = k.velocity[b] + k.force[b] * (k.half_step * k.inverse_masses[b]);
  const Vec3 momentum = k.momentum_of[b] + k.torque[b] * k.half_step;
  const Vec3 x = k.position[b] + v * k.step;
  k.velocity[b] = v;
  k.momentum_of[b] = momentum;
  k.position[b] = x;
  const Vec3& inverse_moments = k.inverse_moments_of[b];
  Vec3 omega;
  if (k.shape[b] == kLoneSphere) {
    omega = momentum * inverse_moments.x();
  } else {
    ParticleArrays& B = bodies;
    const Vec3 start = angular_velocity_of(B.orientation[b], inverse_moments, momentum);
    const Vec3 middle = angular_velocity_of(rotated(B.orientation[b], start, k.half_step), inverse_moments, momentum);
    B.orientation[b] = rotated(B.orientation[b], middle, k.step);
    omega = angular_velocity_of(B.orientation[b], inverse_moments, momentum);
  }
  k.omega_of[b] = omega;
  // One test for all nine values: a sum is finite only if every term is (a false alarm from finite values
  // summing past 1e308 only sends the check in finish_drift to look body by body).
  if (!std::isfinite(x.sum() + v.sum() + omega.sum())) {
    flag |= 1;
    return;
  }
  if (x.x() < k.low.x() || x.y() < k.low.y() || x.z() < k.low.z() || x.x() > k.high.x() || x.y() > k.high.y() ||
      x.z() > k.high.z()) {
    flag |= 2;
  }
  if (k.shape[b] == kLoneSphere) {
    const std::uint32_t s = bodies.first_sphere[b];
    k.sphere_position[s] = x;
    k.sphere_velocity[s] = v;
    max_move_sq = std::max(max_move_sq, (x - k.built_at[s]).squaredNorm());
    return;
  }
  place_spheres(b);
  const std::uint32_t first = bodies.first_sphere[b], last = first + bodies.sphere_count[b];
  for (std::uint32_t s = first; s < last; ++s) {
    max_move_sq = std::max(max_move_sq, (k.sphere_position[s] - k.built_at[s]).squaredNorm());
  }
}

// Before a drift: how far a sphere may move before the neighbour lists must be rebuilt depends on the walls'
// moves since the rebuild, as they will be after this step (finish_drift moves them by the same sums).
void Simulation::Impl::start_drift() {
  rebuild_move = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Vec3 offset = wall_offsets[w] + walls[w].velocity * dt;
    double move = (offset - wall_offset_at_build[w]).norm();
    // A turn by angle theta moves no point of the mesh farther than theta times its reach.
    if (turns(w)) move += wall_turns[w].orientation.angularDistance(wall_turns[w].at_build) * wall_turns[w].reach;
    rebuild_move = std::max(rebuild_move, move);
  }
}

// At the end of a chunk of the drift: raises the events its bodies call for. A pair can close by twice the
// largest sphere move; a sphere and a wall by that move plus the wall's.
void Simulation::Impl::note_drift(double max_move_sq, std::uint8_t flag) {
  const double max_move = std::sqrt(max_move_sq);
  if (2.0 * max_move >= skin || max_move + rebuild_move >= skin) events.rebuild.store(true, std::memory_order_relaxed);
  if (flag != 0) events.drift.fetch_or(flag, std::memory_order_relaxed);
}

void Simulation::Impl::kick_and_drift() {
  const std::size_t n = bodies.size();
  const std::size_t chunks = (n + kBodyChunk - 1) / kBodyChunk;
  if (free_walls) {
    kick_free_walls();
    turn_free_walls();
  }
  start_drift();
  pool->for_each_chunk(chunks, spheres.size(), [&](std::size_t chunk) {  // a clump moves all its spheres
    const DriftKit kit = drift_kit();
    double max_move_sq = 0.0;
    std::uint8_t flag = 0;
    const std::size_t end = std::min(n, (chunk + 1) * kBodyChunk);
    for (std::size_t b = chunk * kBodyChunk; b < end; ++b) drift_body(kit, b, max_move_sq, flag);
    note_drift(max_move_sq, flag);
  }, &drift_schedule);
  finish_drift();
}

// After the drift: the clock, the walls' moves, the guards that need the new positions (non-finite values,
// bodies outside the domain) and the neighbour-list rebuild test.
void Simulation::Impl::finish_drift() {
  const std::size_t n = bodies.size();
  ParticleArrays& B = bodies;
  time = static_cast<double>(steps + 1) * dt;
  for (std::size_t w = 0; w < walls.size(); ++w) wall_offsets[w] += walls[w].velocity * dt;

  const std::uint8_t flags = events.drift.exchange(0, std::memory_order_relaxed);
  const bool moved_far = events.rebuild.exchange(false, std::memory_order_relaxed);
  if (flags & 1) {
    for (std::size_t b = 0; b < n; ++b) {
      if (B.active[b] &&
          (!B.position[b].allFinite() || !B.velocity[b].allFinite() || !B.angular_velocity[b].allFinite())) {
        std::ostringstream s;
        s << "particle " << B.id[b] << " has a non-finite position or velocity at t = " << time << " s, step "
          << steps + 1 << ": the time step (" << dt << " s, " << dt / rayleigh
          << " Rayleigh times) is likely too large, or the initial positions overlap";
        throw SimulationError(s.str());
      }
    }
  }
  if (flags & 2) {
    const std::size_t lost_before = lost.size();
    for (std::size_t b = 0; b < n; ++b) {
      const Vec3& x = B.position[b];
      if (B.active[b] && ((x.array() < keep_low.array()).any() || (x.array() > keep_high.array()).any())) {
        B.active[b] = 0;
        lost.push_back({B.id[b], time, x});
        for (std::uint32_t s = B.first_sphere[b]; s < B.first_sphere[b] + B.sphere_count[b]; ++s) {
          spheres.active[s] = 0;
          wall_history[s].clear();
        }
      }
    }
    // Bodies lost in one step are listed in scene order, as they would be without the spatial order.
    std::sort(lost.begin() + static_cast<std::ptrdiff_t>(lost_before), lost.end(),
              [](const LostParticle& a, const LostParticle& b) { return a.id < b.id; });
    if (static_cast<double>(lost.size()) > domain.max_lost_fraction * static_cast<double>(initial_count)) {
      const LostParticle& last = lost.back();
      std::ostringstream s;
      s << lost.size() << " of " << initial_count << " particles left the domain box by t = " << time
        << " s, more than domain.max_lost_fraction = " << domain.max_lost_fraction << "; the last, particle "
        << last.id << ", at (" << last.position.x() << ", " << last.position.y() << ", " << last.position.z()
        << "): check the domain box and that the walls hold the particles";
      throw SimulationError(s.str());
    }
  }

  // A lost body's pairs leave the lists at once, so the pair loop never meets an inactive sphere.
  if (moved_far || (flags & 2)) rebuild_neighbors();
}

Simulation::Simulation(const Scene& scene) : impl_(std::make_unique<Impl>()) { impl_->setup(scene); }
Simulation::~Simulation() = default;

void Simulation::step() {
  ++impl_->changes;
  impl_->step_once();
}

void Simulation::add_particles(const std::vector<ParticleSpec>& added) {
  Impl& s = *impl_;
  s.check_interactions(added);
  if (s.periodic) {
    // Refused before anything is added: the simulation stays as it was.
    double largest = s.largest_body_diameter();
    for (const ParticleSpec& p : added) largest = std::max(largest, 2.0 * s.bounding_radius(p));
    const std::string problem = s.periodic_box_problem(largest);
    if (!problem.empty()) throw SceneError(problem);
  }
  ++s.changes;
  const double rayleigh_before = s.rayleigh;
  s.append_bodies(added);
  if (s.rayleigh < rayleigh_before && s.dt > 0.3 * s.rayleigh) {
    std::ostringstream w;
    w << "added particles make the time step " << s.dt / s.rayleigh
      << " Rayleigh times of the smallest sphere (above 0.3): the run may be unstable";
    s.warnings.push_back(w.str());
  }
  s.rebuild_neighbors();
}

void Simulation::remove_bodies(const std::vector<std::uint32_t>& removed) {
  Impl& s = *impl_;
  for (std::uint32_t b : removed) {
    if (b >= s.bodies.size()) throw SceneError("remove_bodies: no body " + std::to_string(b));
  }
  ++s.changes;
  for (std::uint32_t scene_index : removed) {
    const std::uint32_t b = s.body_slot[scene_index];
    s.bodies.active[b] = 0;
    for (std::uint32_t k = s.bodies.first_sphere[b]; k < s.bodies.first_sphere[b] + s.bodies.sphere_count[b]; ++k) {
      s.spheres.active[k] = 0;
      s.wall_history[k].clear();
    }
  }
  // Their pairs leave the neighbour list at once. The forces already summed for the next half kick keep
  // their pushes for that half step: recomputing them here would advance the tangential springs twice.
  s.rebuild_neighbors();
}

void Simulation::advance_to(double end_time) {
  Impl& s = *impl_;
  ++s.changes;
  s.run_steps([&] { return s.time + 0.5 * s.dt < end_time; });
}

void Simulation::advance_steps(std::uint64_t count) {
  Impl& s = *impl_;
  ++s.changes;
  const std::uint64_t end = s.steps + count;
  s.run_steps([&] { return s.steps < end; });
}

double Simulation::time() const { return impl_->time; }
double Simulation::time_step() const { return impl_->dt; }
std::uint64_t Simulation::steps() const { return impl_->steps; }
const ParticleArrays& Simulation::particles() const {
  impl_->refresh_scene_view();
  return impl_->scene_bodies;
}
const SphereArrays& Simulation::spheres() const {
  impl_->refresh_scene_view();
  return impl_->scene_spheres;
}
const std::vector<WallLoad>& Simulation::wall_loads() const {
  impl_->sum_wall_loads();
  return impl_->wall_loads;
}
std::vector<WallContact> Simulation::wall_contacts(std::size_t wall) const {
  const Impl& s = *impl_;
  if (wall >= s.walls.size()) throw SceneError("wall_contacts: no wall " + std::to_string(wall));
  std::vector<WallContact> contacts;
  for (std::size_t i = 0; i < s.wall_history.size(); ++i) {
    for (const detail::WallHistory& h : s.wall_history[i]) {
      if (h.wall == wall) contacts.push_back({h.triangle, s.bodies.id[s.spheres.body[i]], h.force});
    }
  }
  return contacts;
}
Vec3 Simulation::wall_displacement(std::size_t wall) const { return impl_->wall_offset(wall); }
Eigen::Quaterniond Simulation::wall_turn(std::size_t wall) const {
  const Impl& s = *impl_;
  if (!s.turns(wall)) return Eigen::Quaterniond::Identity();
  return (s.wall_turns[wall].orientation * s.wall_turns[wall].principal_frame.conjugate()).normalized();
}
Vec3 Simulation::wall_turn_centre(std::size_t wall) const {
  return impl_->turns(wall) ? impl_->wall_turns[wall].centre0 : Vec3::Zero();
}
Vec3 Simulation::wall_angular_velocity(std::size_t wall) const {
  return impl_->turns(wall) ? impl_->wall_turns[wall].angular_velocity : Vec3::Zero();
}
void Simulation::set_stop_flag(const std::atomic<bool>* stop) { impl_->stop = stop; }
Vec3 Simulation::wall_velocity(std::size_t wall) const { return impl_->walls.at(wall).velocity; }
void Simulation::set_wall_velocity(std::size_t wall, const Vec3& velocity) {
  if (wall >= impl_->walls.size()) throw SceneError("set_wall_velocity: no wall " + std::to_string(wall));
  if (!velocity.allFinite()) throw SceneError("set_wall_velocity: velocity must be finite");
  impl_->walls[wall].velocity = velocity;
}
void Simulation::set_wall_load(std::size_t wall, const Vec3& load) {
  if (wall >= impl_->walls.size()) throw SceneError("set_wall_load: no wall " + std::to_string(wall));
  if (!impl_->walls[wall].body) throw SceneError("set_wall_load: wall " + std::to_string(wall) + " is not a rigid body");
  if (!load.allFinite()) throw SceneError("set_wall_load: the load must be finite");
  impl_->walls[wall].body->load = load;
}
void Simulation::set_free_axes(std::size_t wall, const std::array<bool, 3>& free_axes) {
  Impl& s = *impl_;
  if (wall >= s.walls.size()) throw SceneError("set_free_axes: no wall " + std::to_string(wall));
  if (!s.walls[wall].body) throw SceneError("set_free_axes: wall " + std::to_string(wall) + " is not a rigid body");
  const bool any = std::any_of(free_axes.begin(), free_axes.end(), [](bool f) { return f; });
  if (any && !(s.walls[wall].body->mass > 0.0))
    throw SceneError("set_free_axes: wall " + std::to_string(wall) + " needs a positive mass to move freely");
  s.walls[wall].body->free_axes = free_axes;
  s.free_walls = std::any_of(s.walls.begin(), s.walls.end(), [](const WallSpec& w) {
    return w.body && (w.body->free_rotation || std::any_of(w.body->free_axes.begin(), w.body->free_axes.end(),
                                                           [](bool f) { return f; }));
  });
}
void Simulation::set_static_friction(std::uint32_t material_a, std::uint32_t material_b, double friction) {
  Impl& s = *impl_;
  if (material_a >= s.material_count || material_b >= s.material_count)
    throw SceneError("set_static_friction: no material " + std::to_string(std::max(material_a, material_b)));
  if (!s.pair_defined[material_a * s.material_count + material_b])
    throw SceneError("set_static_friction: the scene defines no interaction of materials " + std::to_string(material_a) +
                     " and " + std::to_string(material_b));
  if (!(friction >= 0.0) || !std::isfinite(friction))
    throw SceneError("set_static_friction: the friction must be finite and >= 0");
  s.pair_table[material_a * s.material_count + material_b].static_friction = friction;
  s.pair_table[material_b * s.material_count + material_a].static_friction = friction;
}
double Simulation::static_friction(std::uint32_t material_a, std::uint32_t material_b) const {
  const Impl& s = *impl_;
  if (material_a >= s.material_count || material_b >= s.material_count)
    throw SceneError("static_friction: no material " + std::to_string(std::max(material_a, material_b)));
  return s.pair_table[material_a * s.material_count + material_b].static_friction;
}
const std::vector<LostParticle>& Simulation::lost_particles() const { return impl_->lost; }
std::size_t Simulation::contact_count() const {
  std::size_t contacts = 0;
  for (const ChunkTally& t : impl_->scratch.pair_tally) contacts += t.contacts;
  for (const ChunkTally& t : impl_->scratch.body_tally) contacts += t.contacts;
  return contacts;
}
std::uint64_t Simulation::neighbor_rebuilds() const { return impl_->rebuilds; }
std::size_t Simulation::candidate_pairs() const { return impl_->pairs.size(); }
const std::vector<std::string>& Simulation::warnings() const { return impl_->warnings; }
double Simulation::rayleigh_time() const { return impl_->rayleigh; }

double Simulation::kinetic_energy() const {
  const ParticleArrays& b = impl_->bodies;
  double energy = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b.active[i]) continue;
    energy += 0.5 * b.mass[i] * b.velocity[i].squaredNorm() + 0.5 * b.angular_velocity[i].dot(b.angular_momentum[i]);
  }
  return energy;
}

}  // namespace ballast::engine
