#include "engine/repose_test.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "engine/checkpoint_file.hpp"
#include "engine/errors.hpp"
#include "engine/rain_fill.hpp"
#include "engine/state_fields.hpp"
#include "engine/state_io.hpp"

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
  if (!(t.checkpoint_interval >= 0.0) || !std::isfinite(t.checkpoint_interval))
    throw SceneError("checkpoint_interval must be >= 0");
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
  return kPackingFraction * volume * particles_per_solid_volume(t.grading);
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

namespace {

constexpr char kCheckpointMagic[] = "ballast repose checkpoint";
// 2: snapshots keep their walls' turns (a tilted sleeper is drawn tilted). 3: a checksum closes the file.
constexpr std::uint32_t kCheckpointFormat = 3;

// The test as a sequence of stretches (a fill batch, a look at the lift or the settle), so that it can
// write a checkpoint between two of them and a later run can resume there with the same bits.
class ReposeRun {
 public:
  ReposeRun(const ReposeTest& t, const ReposeProgress& progress)
      : t_(t),
        progress_(progress),
        scene_(repose_scene(t)),
        checkpoint_(t.checkpoint_file, t.checkpoint_interval, kCheckpointMagic, kCheckpointFormat, t.checkpoint_key) {
    wanted_ = t.snapshot_times;
    std::sort(wanted_.begin(), wanted_.end());
    start_over();
  }
  ReposeRun(const ReposeRun&) = delete;
  ReposeRun& operator=(const ReposeRun&) = delete;

  ReposeResult run() {
    const auto start = std::chrono::steady_clock::now();
    resume();
    while (p_.phase != Phase::Done) {
      maybe_checkpoint();
      const auto stretch_start = std::chrono::steady_clock::now();
      const Phase phase = p_.phase;
      switch (phase) {
        case Phase::Fill: fill_stretch(); break;
        case Phase::Lift: lift_stretch(); break;
        case Phase::Settle: settle_stretch(); break;
        case Phase::Done: break;
      }
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - stretch_start).count();
      (phase == Phase::Fill ? r_.fill_wall_time : phase == Phase::Lift ? r_.lift_wall_time : r_.settle_wall_time) += spent;
    }
    measure();
    r_.wall_time = p_.earlier_wall_time + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    checkpoint_.remove();
    return std::move(p_.result);
  }

 private:
  enum class Phase : std::uint8_t { Fill, Lift, Settle, Done };

  void advance(double duration) {
    const std::uint64_t before = sim_->steps();
    sim_->advance_to(sim_->time() + duration);
    p_.sphere_steps +=
        static_cast<double>(sim_->steps() - before) * static_cast<double>(active_count(sim_->spheres().active));
  }

  // Requested snapshots, taken at the first look at the run at or after each time.
  void keep_requested() {
    while (p_.next_wanted < wanted_.size() && sim_->time() >= wanted_[p_.next_wanted]) {
      p_.requested.push_back(take_snapshot(*sim_, "t=" + std::to_string(wanted_[p_.next_wanted])));
      ++p_.next_wanted;
    }
  }

  // 1. Fill to the rim. The fill's stretches have its particles all present, so the sphere-steps are
  //    counted exactly after each.
  void fill_stretch() {
    if (rain_->advance(*sim_)) {
      p_.sphere_steps +=
          static_cast<double>(sim_->steps() - p_.counted) * static_cast<double>(active_count(sim_->spheres().active));
      p_.counted = sim_->steps();
      keep_requested();
      if (progress_) progress_(ReposePhase::Fill, *sim_);
      return;
    }
    r_.fill = rain_->result(*sim_);
    r_.fill_end_time = sim_->time();
    strike_off();
    begin_lift();
  }

  // 2. Strike off what lies above the rim or outside the cylinder, as the lab levels the fill.
  void strike_off() {
    const std::vector<std::uint32_t> excess = struck_off_bodies(sim_->particles(), t_);
    sim_->remove_bodies(excess);
    p_.lost_in_fill = sim_->lost_particles().size();  // spilled over the rim and rolled far
    r_.struck_off = excess.size() + p_.lost_in_fill;
    r_.body_count = active_count(sim_->particles().active);
    r_.sphere_count = active_count(sim_->spheres().active);
    r_.mass = active_mass(sim_->particles());
    if (r_.body_count == 0) throw SceneError("cylinder: the fill left no particle inside the cylinder");
    r_.snapshots.push_back(take_snapshot(*sim_, "filled"));
  }

  // 3. Lift until the cylinder's lower rim clears every particle, then stop it there. Frames every
  //    kLiftFrameInterval, thinned to every other one when there are too many, so the one nearest the middle
  //    of the lift can be kept without knowing in advance when the lift ends.
  static constexpr double kLiftFrameInterval = 0.25;
  static constexpr std::size_t kMaxLiftFrames = 16;

  void begin_lift() {
    r_.lift_start_time = sim_->time();
    sim_->set_wall_velocity(kReposeCylinderWall, Vec3(0, 0, t_.lift_speed));
    p_.lift_limit = r_.lift_start_time + (t_.cylinder_height + 0.5 * t_.cylinder_diameter) / t_.lift_speed;
    p_.frame_every = kLiftFrameInterval;
    p_.next_frame = sim_->time();
    p_.phase = Phase::Lift;
  }

  void lift_stretch() {
    advance(kCheckInterval);
    keep_requested();
    if (sim_->time() >= p_.next_frame) {
      p_.lift_frames.push_back(take_snapshot(*sim_, "lift"));
      p_.next_frame = sim_->time() + p_.frame_every;
      if (p_.lift_frames.size() > kMaxLiftFrames) {
        for (std::size_t k = 1; k < p_.lift_frames.size() / 2 + 1; ++k) p_.lift_frames[k] = std::move(p_.lift_frames[2 * k]);
        p_.lift_frames.resize(p_.lift_frames.size() / 2 + 1);
        p_.frame_every *= 2.0;
      }
    }
    if (progress_) progress_(ReposePhase::Lift, *sim_);
    const double rim = sim_->wall_displacement(kReposeCylinderWall).z();
    const double radius = 0.5 * t_.cylinder_diameter;
    if (rim > highest_top_under_cylinder(sim_->spheres(), radius)) return end_lift();
    if (sim_->time() > p_.lift_limit) {
      r_.warnings.push_back("the cylinder was lifted by its height plus its radius and particles still reach into it");
      end_lift();
    }
  }

  void end_lift() {
    sim_->set_wall_velocity(kReposeCylinderWall, Vec3::Zero());
    r_.cylinder_clear_time = sim_->time();
    if (!p_.lift_frames.empty()) {
      const double middle = 0.5 * (r_.lift_start_time + r_.cylinder_clear_time);
      const auto nearest = std::min_element(p_.lift_frames.begin(), p_.lift_frames.end(), [&](const auto& a, const auto& b) {
        return std::abs(a.time - middle) < std::abs(b.time - middle);
      });
      r_.snapshots.push_back(std::move(*nearest));
    }
    p_.lift_frames.clear();
    p_.settle_limit = sim_->time() + t_.max_settle_time;
    p_.phase = Phase::Settle;
  }

  // 4. Leave the heap until it is static: kinetic energy per kilogram below the threshold.
  void settle_stretch() {
    const double mass = active_mass(sim_->particles());
    r_.final_kinetic_energy_per_mass = mass > 0.0 ? sim_->kinetic_energy() / mass : 0.0;
    if (r_.final_kinetic_energy_per_mass < t_.static_kinetic_energy) {
      r_.static_reached = true;
      p_.phase = Phase::Done;
      return;
    }
    if (sim_->time() > p_.settle_limit) {
      std::ostringstream w;
      w << "the heap was not static " << t_.max_settle_time << " s after the cylinder cleared (kinetic energy "
        << r_.final_kinetic_energy_per_mass << " J/kg, threshold " << t_.static_kinetic_energy
        << "): measured as it stood";
      r_.warnings.push_back(w.str());
      p_.phase = Phase::Done;
      return;
    }
    advance(kCheckInterval);
    keep_requested();
    if (progress_) progress_(ReposePhase::Settle, *sim_);
  }

  // 5. Measure: every active sphere, each body sized by its sieve size (from its mass and the shape).
  void measure() {
    const ParticleArrays& bodies = sim_->particles();
    const SphereArrays& spheres = sim_->spheres();
    const FillShape shape = fill_shape(scene_, *scene_.fill);
    const double mass_per_cubed_size = t_.materials[kReposeBallast].density * shape.volume_per_cubed_size;
    HeapInput in;
    in.cylinder_radius = 0.5 * t_.cylinder_diameter;
    in.absent_bodies = sim_->lost_particles().size() - p_.lost_in_fill;
    in.body_sizes.resize(bodies.size());
    for (std::size_t b = 0; b < bodies.size(); ++b) in.body_sizes[b] = std::cbrt(bodies.mass[b] / mass_per_cubed_size);
    for (std::size_t k = 0; k < spheres.size(); ++k) {
      if (!spheres.active[k]) continue;
      in.centres.push_back(spheres.position[k]);
      in.radii.push_back(spheres.radius[k]);
      in.body.push_back(spheres.body[k]);
    }
    r_.heap = measure_heap(in, t_.heap_rule);

    r_.final_particles = bodies;
    for (ParticleSnapshot& snapshot : p_.requested) r_.snapshots.push_back(std::move(snapshot));
    r_.snapshots.push_back(take_snapshot(*sim_, "final"));
    r_.lost_particles = sim_->lost_particles();
    r_.time_step = sim_->time_step();
    r_.steps = sim_->steps();
    r_.sphere_steps = p_.sphere_steps;
    r_.simulated_time = sim_->time();
    for (const std::string& w : sim_->warnings()) r_.warnings.push_back(w);
  }

  // The protocol's own state; the simulation and the fill save theirs.
  template <class Io>
  void protocol_fields(Io& io) {
    io(p_.phase), io(p_.sphere_steps), io(p_.counted), io(p_.next_wanted), io(p_.requested), io(p_.lost_in_fill);
    io(p_.lift_limit), io(p_.frame_every), io(p_.next_frame), io(p_.lift_frames), io(p_.settle_limit);
    io(r_.fill), io(r_.struck_off), io(r_.body_count), io(r_.sphere_count), io(r_.mass), io(r_.fill_end_time);
    io(r_.lift_start_time), io(r_.cylinder_clear_time), io(r_.final_kinetic_energy_per_mass), io(r_.warnings);
    io(r_.snapshots), io(r_.checkpoint_resumes), io(r_.fill_wall_time), io(r_.lift_wall_time), io(r_.settle_wall_time);
  }

  // A fresh simulation, fill and protocol: the run from its beginning.
  void start_over() {
    sim_ = std::make_unique<Simulation>(scene_);
    sim_->set_stop_flag(t_.stop);
    rain_.emplace(scene_, *scene_.fill);
    p_ = Protocol{};
    p_.counted = sim_->steps();
  }

  // Between two stretches: the protocol's state, the fill's and the simulation's (CheckpointFile::write).
  void maybe_checkpoint() {
    if (!checkpoint_.due()) return;
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
    checkpoint_.write(p_.earlier_wall_time + spent, [&](StateWriter& io, std::ostream& out) {
      protocol_fields(io);
      rain_->save(io);
      if (out) sim_->save_state(out);
    }, r_.warnings);
  }

  // Resumes from the checkpoint file if there is one of this config and engine version; a file that does not
  // match or does not read is set aside with a warning and the run starts from the beginning.
  void resume() {
    run_start_ = std::chrono::steady_clock::now();
    try {
      const bool resumed = checkpoint_.read(p_.earlier_wall_time, [&](StateReader& io, std::istream& in, std::uint64_t bytes) {
        protocol_fields(io);
        rain_->load(io);
        sim_->load_state(in, bytes);
        if (p_.phase > Phase::Done) throw SceneError("checkpoint: damaged (the phase)");
      });
      if (resumed) ++r_.checkpoint_resumes;
    } catch (const SceneError& error) {
      start_over();
      r_.warnings.push_back(checkpoint_.set_aside(error.what()));
    }
  }

  // Where the protocol is: everything a checkpoint keeps besides the simulation and the fill.
  struct Protocol {
    Phase phase = Phase::Fill;
    ReposeResult result;
    std::size_t next_wanted = 0;
    std::vector<ParticleSnapshot> requested;
    double sphere_steps = 0.0;
    std::uint64_t counted = 0;
    std::size_t lost_in_fill = 0;
    double lift_limit = 0.0, frame_every = kLiftFrameInterval, next_frame = 0.0, settle_limit = 0.0;
    std::vector<ParticleSnapshot> lift_frames;
    double earlier_wall_time = 0.0;  // s of wall time spent before the checkpoint this run resumed from
  };

  const ReposeTest& t_;
  ReposeProgress progress_;
  Scene scene_;
  std::unique_ptr<Simulation> sim_;
  std::optional<RainFill> rain_;
  std::vector<double> wanted_;
  Protocol p_;
  ReposeResult& r_ = p_.result;
  CheckpointFile checkpoint_;
  std::chrono::steady_clock::time_point run_start_;
};

}  // namespace

ReposeResult run_repose_test(const ReposeTest& t, const ReposeProgress& progress) {
  return ReposeRun(t, progress).run();
}

}  // namespace ballast::engine
