#include "engine/repose_test.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/rain_fill.hpp"

namespace ballast::engine {
namespace {

// How often (s simulated) the lift and settle loops look at the heap: short against the 0.1 s a particle
// needs to move a diameter at the lift speed, long against the time step.
constexpr double kCheckInterval = 0.01;

void check(const ReposeTest& t) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw SceneError(std::string(name) + " must be > 0");
  };
  positive(t.cylinder_diameter, "cylinder/diameter");
  positive(t.cylinder_height, "cylinder/height");
  positive(t.lift_speed, "cylinder/lift_speed");
  positive(t.rayleigh_fraction, "rayleigh_fraction");
  positive(t.fill_settle_kinetic_energy, "fill_settle_kinetic_energy");
  positive(t.static_kinetic_energy, "static_kinetic_energy");
  positive(t.max_fill_time, "max_fill_time");
  positive(t.max_settle_time, "max_settle_time");
  if (t.materials.size() != 3) throw SceneError("materials: the repose test needs ballast, floor and cylinder");
  if (t.threads < 1) throw SceneError("threads must be >= 1");
  const double expected = expected_fill_particles(t);
  if (!(expected <= t.max_particles)) {
    std::ostringstream s;
    s << "about " << expected << " particles would fill a " << t.cylinder_diameter << " x " << t.cylinder_height
      << " m cylinder with this grading, more than max_particles (" << t.max_particles
      << "); the paper's 250 x 900 mm test holds about 900";
    throw SceneError(s.str());
  }
}

double active_mass(const ParticleArrays& b) {
  double mass = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.active[i]) mass += b.mass[i];
  }
  return mass;
}

std::size_t active_count(const std::vector<std::uint8_t>& active) {
  return static_cast<std::size_t>(std::count(active.begin(), active.end(), std::uint8_t{1}));
}

// The highest sphere top inside the cylinder's (lifted) reach: the cylinder is clear once its lower rim is
// above it.
double highest_top_under_cylinder(const SphereArrays& s, double cylinder_radius) {
  double top = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.active[i]) continue;
    if (std::hypot(s.position[i].x(), s.position[i].y()) < cylinder_radius + s.radius[i]) {
      top = std::max(top, s.position[i].z() + s.radius[i]);
    }
  }
  return top;
}

}  // namespace

const char* phase_name(ReposePhase phase) {
  switch (phase) {
    case ReposePhase::Fill: return "fill";
    case ReposePhase::Lift: return "lift";
    case ReposePhase::Settle: return "settle";
  }
  return "?";
}

std::size_t moving_bodies(const Simulation& sim, double speed) {
  const ParticleArrays& b = sim.particles();
  std::size_t moving = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.active[i] && b.velocity[i].squaredNorm() > speed * speed) ++moving;
  }
  return moving;
}

double expected_fill_particles(const ReposeTest& t) {
  constexpr double kPackingFraction = 0.6;
  const double volume = M_PI * 0.25 * t.cylinder_diameter * t.cylinder_diameter * t.cylinder_height;
  // Particles per unit of solid volume: sum of f_k E_k[1 / v(d)], v(d) = pi d^3 / 6, with d uniform over
  // [a, b] in band k (E[1/d^3] = (1/a^2 - 1/b^2) / (2 (b - a))) or d = a for a discrete class.
  double per_volume = 0.0;
  for (const Grading::Band& band : t.grading.bands) {
    const double a = band.smallest, b = band.largest;
    const double inverse_cube = b > a ? (1.0 / (a * a) - 1.0 / (b * b)) / (2.0 * (b - a)) : 1.0 / (a * a * a);
    per_volume += band.mass_fraction * 6.0 / M_PI * inverse_cube;
  }
  return kPackingFraction * volume * per_volume;
}

Scene repose_scene(const ReposeTest& t) {
  check(t);
  Scene s;
  s.seed = t.seed;
  s.materials = t.materials;
  s.interactions = t.interactions;
  s.templates = t.templates;
  s.threads = t.threads;
  s.time.rayleigh_fraction = t.rayleigh_fraction;
  const double radius = 0.5 * t.cylinder_diameter;

  WallSpec floor;
  floor.material = kReposeFloor;
  floor.shape = PlaneShape{Vec3::Zero(), Vec3::UnitZ()};
  WallSpec cylinder;
  cylinder.material = kReposeCylinder;
  cylinder.shape = CylinderShape{Vec3::Zero(), Vec3::UnitZ(), radius, t.cylinder_height};
  s.walls = {floor, cylinder};

  FillSpec fill;
  fill.region.shape = FillRegion::Shape::Cylinder;
  fill.region.radius = radius;
  fill.material = kReposeBallast;
  fill.clump_template = t.clump_template;
  fill.grading = t.grading;
  fill.target_height = t.cylinder_height;
  fill.seed = t.seed;
  fill.settle_kinetic_energy = t.fill_settle_kinetic_energy;
  fill.max_duration = t.max_fill_time;
  s.fill = fill;

  // A heap spreads to a few times the cylinder's height; particles that roll beyond this box are lost
  // (reported), not a reason to stop: the measurement leaves strays out anyway.
  const double reach = 4.0 * t.cylinder_height + radius;
  s.domain.min = Vec3(-reach, -reach, -0.1 * t.cylinder_height);
  s.domain.max = Vec3(reach, reach, 2.5 * t.cylinder_height + 0.5);
  s.domain.max_lost_fraction = 1.0;
  prepare_fill_scene(s, fill);
  return s;
}

std::vector<std::uint32_t> struck_off_bodies(const ParticleArrays& bodies, const ReposeTest& t) {
  const double radius = 0.5 * t.cylinder_diameter;
  std::vector<std::uint32_t> excess;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    if (!bodies.active[b]) continue;
    const Vec3& x = bodies.position[b];
    if (x.z() > t.cylinder_height || std::hypot(x.x(), x.y()) > radius) excess.push_back(b);
  }
  return excess;
}

ReposeResult run_repose_test(const ReposeTest& t, const ReposeProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = repose_scene(t);
  Simulation sim(scene);
  sim.set_stop_flag(t.stop);
  ReposeResult r;
  // Requested snapshots, taken at the first look at the run at or after each time.
  std::vector<double> wanted = t.snapshot_times;
  std::sort(wanted.begin(), wanted.end());
  std::size_t next_wanted = 0;
  std::vector<ParticleSnapshot> requested;
  auto keep_requested = [&](const Simulation& s) {
    while (next_wanted < wanted.size() && s.time() >= wanted[next_wanted]) {
      requested.push_back(take_snapshot(s, "t=" + std::to_string(wanted[next_wanted])));
      ++next_wanted;
    }
  };
  double sphere_steps = 0.0;
  auto advance = [&](double duration) {
    const std::uint64_t before = sim.steps();
    sim.advance_to(sim.time() + duration);
    sphere_steps += static_cast<double>(sim.steps() - before) * static_cast<double>(active_count(sim.spheres().active));
  };

  // 1. Fill to the rim. rain_fill reports after each batch has fallen and during its settle, with the
  //    particles of that stretch all present, so the sphere-steps are counted exactly there.
  std::uint64_t counted = sim.steps();
  r.fill = rain_fill(sim, scene, *scene.fill, [&](const Simulation& s) {
    sphere_steps += static_cast<double>(s.steps() - counted) * static_cast<double>(active_count(s.spheres().active));
    counted = s.steps();
    keep_requested(s);
    if (progress) progress(ReposePhase::Fill, s);
  });
  r.fill_end_time = sim.time();

  // 2. Strike off what lies above the rim or outside the cylinder, as the lab levels the fill.
  const double radius = 0.5 * t.cylinder_diameter;
  const std::vector<std::uint32_t> excess = struck_off_bodies(sim.particles(), t);
  sim.remove_bodies(excess);
  const std::size_t lost_in_fill = sim.lost_particles().size();  // spilled over the rim and rolled far
  r.struck_off = excess.size() + lost_in_fill;
  r.body_count = active_count(sim.particles().active);
  r.sphere_count = active_count(sim.spheres().active);
  r.mass = active_mass(sim.particles());
  if (r.body_count == 0) throw SceneError("cylinder: the fill left no particle inside the cylinder");
  r.snapshots.push_back(take_snapshot(sim, "filled"));

  // 3. Lift until the cylinder's lower rim clears every particle, then stop it there.
  r.lift_start_time = sim.time();
  sim.set_wall_velocity(kReposeCylinderWall, Vec3(0, 0, t.lift_speed));
  const double lift_limit = r.lift_start_time + (t.cylinder_height + 0.5 * t.cylinder_diameter) / t.lift_speed;
  // Frames every kLiftFrameInterval, thinned to every other one when there are too many, so the one
  // nearest the middle of the lift can be kept without knowing in advance when the lift ends.
  constexpr double kLiftFrameInterval = 0.25;
  constexpr std::size_t kMaxLiftFrames = 16;
  std::vector<ParticleSnapshot> lift_frames;
  double frame_every = kLiftFrameInterval, next_frame = sim.time();
  for (;;) {
    advance(kCheckInterval);
    keep_requested(sim);
    if (sim.time() >= next_frame) {
      lift_frames.push_back(take_snapshot(sim, "lift"));
      next_frame = sim.time() + frame_every;
      if (lift_frames.size() > kMaxLiftFrames) {
        for (std::size_t k = 1; k < lift_frames.size() / 2 + 1; ++k) lift_frames[k] = std::move(lift_frames[2 * k]);
        lift_frames.resize(lift_frames.size() / 2 + 1);
        frame_every *= 2.0;
      }
    }
    if (progress) progress(ReposePhase::Lift, sim);
    const double rim = sim.wall_displacement(kReposeCylinderWall).z();
    if (rim > highest_top_under_cylinder(sim.spheres(), radius)) break;
    if (sim.time() > lift_limit) {
      r.warnings.push_back("the cylinder was lifted by its height plus its radius and particles still reach into it");
      break;
    }
  }
  sim.set_wall_velocity(kReposeCylinderWall, Vec3::Zero());
  r.cylinder_clear_time = sim.time();
  if (!lift_frames.empty()) {
    const double middle = 0.5 * (r.lift_start_time + r.cylinder_clear_time);
    const auto nearest = std::min_element(lift_frames.begin(), lift_frames.end(), [&](const auto& a, const auto& b) {
      return std::abs(a.time - middle) < std::abs(b.time - middle);
    });
    r.snapshots.push_back(std::move(*nearest));
  }
  lift_frames.clear();

  // 4. Leave the heap until it is static: kinetic energy per kilogram below the threshold.
  const double settle_limit = sim.time() + t.max_settle_time;
  for (;;) {
    const double mass = active_mass(sim.particles());
    r.final_kinetic_energy_per_mass = mass > 0.0 ? sim.kinetic_energy() / mass : 0.0;
    if (r.final_kinetic_energy_per_mass < t.static_kinetic_energy) {
      r.static_reached = true;
      break;
    }
    if (sim.time() > settle_limit) break;
    advance(kCheckInterval);
    keep_requested(sim);
    if (progress) progress(ReposePhase::Settle, sim);
  }
  if (!r.static_reached) {
    std::ostringstream w;
    w << "the heap was not static " << t.max_settle_time << " s after the cylinder cleared (kinetic energy "
      << r.final_kinetic_energy_per_mass << " J/kg, threshold " << t.static_kinetic_energy
      << "): measured as it stood";
    r.warnings.push_back(w.str());
  }

  // 5. Measure: every active sphere, each body sized by its sieve size (from its mass and the shape).
  const ParticleArrays& bodies = sim.particles();
  const SphereArrays& spheres = sim.spheres();
  const FillShape shape = fill_shape(scene, *scene.fill);
  const double mass_per_cubed_size = t.materials[kReposeBallast].density * shape.volume_per_cubed_size;
  HeapInput in;
  in.cylinder_radius = radius;
  in.absent_bodies = sim.lost_particles().size() - lost_in_fill;
  in.body_sizes.resize(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) in.body_sizes[b] = std::cbrt(bodies.mass[b] / mass_per_cubed_size);
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    if (!spheres.active[k]) continue;
    in.centres.push_back(spheres.position[k]);
    in.radii.push_back(spheres.radius[k]);
    in.body.push_back(spheres.body[k]);
  }
  r.heap = measure_heap(in, t.heap_rule);

  r.final_particles = bodies;
  for (ParticleSnapshot& snapshot : requested) r.snapshots.push_back(std::move(snapshot));
  r.snapshots.push_back(take_snapshot(sim, "final"));
  r.lost_particles = sim.lost_particles();
  r.time_step = sim.time_step();
  r.steps = sim.steps();
  r.sphere_steps = sphere_steps;
  r.simulated_time = sim.time();
  for (const std::string& w : sim.warnings()) r.warnings.push_back(w);
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace ballast::engine
