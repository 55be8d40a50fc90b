#include "engine/lateral_test.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>

#include "engine/checkpoint_file.hpp"
#include "engine/errors.hpp"
#include "engine/lateral_bed.hpp"
#include "engine/rain_fill.hpp"
#include "engine/state_fields.hpp"
#include "engine/state_io.hpp"

namespace ballast::engine {

template <class Io>
void state_fields(Io& io, LateralSample& s) {
  io(s.time), io(s.displacement), io(s.lateral_force), io(s.vertical_force), io(s.uplift), io(s.rotation);
  io(s.base), io(s.cribs), io(s.shoulder), io(s.top), io(s.neighbours), io(s.applied_load);
}
template <class Io>
void state_fields(Io& io, BedDensity& d) {
  io(d.surface_layer), io(d.whole_bed), io(d.surface_layer_mass), io(d.whole_bed_mass);
  io(d.surface_layer_volume), io(d.whole_bed_volume);
}

namespace {

// How often (s simulated) the preparation looks at the bed: short against the time a stone needs to fall
// its size, long against the time step.
constexpr double kCheckInterval = 0.01;
// Each sample of the curve is the mean of this many looks at the loads, spread over its stretch: a single
// look catches the force chains' vibration, which is far faster than the push.
constexpr int kLooksPerSample = 20;

constexpr char kCheckpointMagic[] = "ballast lateral checkpoint";
// 2: snapshots keep their walls' turns (a tilted sleeper is drawn tilted). 3: a checksum closes the file.
constexpr std::uint32_t kCheckpointFormat = 3;

// The test as a sequence of stretches, as ReposeRun: a checkpoint between two of them resumes to the bit.
class LateralRun {
 public:
  LateralRun(const LateralTest& t, const LateralProgress& progress)
      : t_(t),
        progress_(progress),
        scene_(lateral_scene(t)),
        geometry_(bed_geometry(t)),
        checkpoint_(t.checkpoint_file, t.checkpoint_interval, kCheckpointMagic, kCheckpointFormat, t.checkpoint_key) {
    const TriangleMesh own = own_sleeper_mesh(t.sleeper);
    extent_ = extent_of(own);
    for (const auto& tri : own.triangles) {
      const Vec3 n = (own.vertices[tri[1]] - own.vertices[tri[0]]).cross(own.vertices[tri[2]] - own.vertices[tri[0]]);
      faces_.push_back(sleeper_face(n));
    }
    middle_ = lateral_sleeper_wall(t, t.bed.sleepers / 2);
    scene_base_ = extent_of(std::get<MeshShape>(scene_.walls[middle_].shape).mesh).low.z();
    calibrated_friction_ = ballast_friction_in_scene();
    start_over();
  }
  LateralRun(const LateralRun&) = delete;
  LateralRun& operator=(const LateralRun&) = delete;

  LateralResult run() {
    const auto start = std::chrono::steady_clock::now();
    resume();
    while (p_.phase != Phase::Done) {
      if (checkpoint_.due()) write_checkpoint();
      const auto stretch_start = std::chrono::steady_clock::now();
      const Phase phase = p_.phase;
      switch (phase) {
        case Phase::Fill: fill_stretch(); break;
        case Phase::Lower: lower_stretch(); break;
        case Phase::Crib: crib_stretch(); break;
        case Phase::Settle: settle_stretch(); break;
        case Phase::Push: push_stretch(); break;
        case Phase::Done: break;
      }
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - stretch_start).count();
      (phase == Phase::Push ? r_.push_wall_time : phase == Phase::Settle ? r_.settle_wall_time : r_.fill_wall_time) += spent;
    }
    finish();
    r_.wall_time = p_.earlier_wall_time + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    checkpoint_.remove();
    return std::move(p_.result);
  }

 private:
  enum class Phase : std::uint8_t { Fill, Lower, Crib, Settle, Push, Done };

  double ballast_friction_in_scene() const {
    for (const Interaction& i : t_.interactions) {
      if (i.material_a == kLateralBallast && i.material_b == kLateralBallast) return i.static_friction;
    }
    throw SceneError("interactions: the ballast-ballast pair is missing");
  }

  // The friction the phase runs at: lowered while the bed is rained in (compaction), calibrated after.
  void apply_phase_friction() {
    const bool filling = p_.phase == Phase::Fill || p_.phase == Phase::Lower || p_.phase == Phase::Crib;
    const double friction = filling && t_.fill_static_friction >= 0.0 ? t_.fill_static_friction : calibrated_friction_;
    sim_->set_static_friction(kLateralBallast, kLateralBallast, friction);
  }

  void advance(double duration) {
    const std::uint64_t before = sim_->steps();
    sim_->advance_to(sim_->time() + duration);
    p_.sphere_steps +=
        static_cast<double>(sim_->steps() - before) * static_cast<double>(active_count(sim_->spheres().active));
  }

  void report(LateralPhase phase) {
    if (progress_) progress_(phase, *sim_);
  }

  // Fills count their sphere-steps after each stretch, when all their particles are in.
  void count_fill_steps() {
    p_.sphere_steps +=
        static_cast<double>(sim_->steps() - p_.counted) * static_cast<double>(active_count(sim_->spheres().active));
    p_.counted = sim_->steps();
  }

  // 1. Rain the base layer in to a stone above the sleepers' base, then level it there.
  void fill_stretch() {
    if (rain_->advance(*sim_)) {
      count_fill_steps();
      return report(LateralPhase::Fill);
    }
    count_fill_steps();
    r_.base_fill = rain_->result(*sim_);
    const ParticleArrays& bodies = sim_->particles();
    std::vector<std::uint32_t> above;
    for (std::uint32_t b = 0; b < bodies.size(); ++b) {
      if (bodies.active[b] && bodies.position[b].z() > geometry_.sleeper_base) above.push_back(b);
    }
    sim_->remove_bodies(above);
    r_.struck_off += above.size();
    rain_.reset();
    p_.phase = Phase::Lower;
    p_.seated.assign(static_cast<std::size_t>(t_.bed.sleepers), 0);
  }

  // The gap between a sleeper's base and the highest sphere top under its footprint.
  double gap_under(std::size_t k) const {
    const SphereArrays& s = sim_->spheres();
    const double y = geometry_.sleeper_y[k];
    double top = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s.active[i]) continue;
      const Vec3& x = s.position[i];
      if (x.x() >= extent_.low.x() && x.x() <= extent_.high.x() && x.y() >= y + extent_.low.y() - s.radius[i] &&
          x.y() <= y + extent_.high.y() + s.radius[i]) {
        top = std::max(top, x.z() + s.radius[i]);
      }
    }
    return base_height(lateral_sleeper_wall(t_, static_cast<int>(k))) - top;
  }

  double base_height(std::size_t wall) const {
    return scene_base_ + sim_->wall_displacement(wall).z();
  }

  // 2. Lower the sleepers at lowering_speed until each nearly touches the bed, then let its weight seat it.
  void lower_stretch() {
    const double close = 0.05 * smallest_radius();
    double step = kCheckInterval;
    bool all_seated = true;
    for (std::size_t k = 0; k < p_.seated.size(); ++k) {
      if (p_.seated[k]) continue;
      const std::size_t wall = lateral_sleeper_wall(t_, static_cast<int>(k));
      const double gap = gap_under(k);
      if (gap <= close) {
        sim_->set_wall_velocity(wall, Vec3::Zero());
        sim_->set_wall_load(wall, Vec3::Zero());  // its weight now bears on the bed
        p_.seated[k] = 1;
        continue;
      }
      all_seated = false;
      sim_->set_wall_velocity(wall, Vec3(0, 0, -t_.lowering_speed));
      step = std::min(step, (gap - 0.5 * close) / t_.lowering_speed);
    }
    if (all_seated) return begin_crib_fill();
    advance(std::max(step, sim_->time_step()));
    report(LateralPhase::Lower);
  }

  double smallest_radius() const {
    const SphereArrays& s = sim_->spheres();
    double r = 1e300;
    for (std::size_t i = 0; i < s.size(); ++i) r = std::min(r, s.radius[i]);
    return r;
  }

  FillSpec crib_fill_spec() const {
    FillSpec fill = *scene_.fill;
    fill.target_height = p_.shoulder_top + largest_size(t_.grading);  // trimmed to the profile afterwards
    fill.insert_above = p_.crib_insert_above;
    fill.insert_below = FillSpec{}.insert_below;  // the sleepers are down now
    fill.seed = t_.seed * 0x9E3779B97F4A7C15ull + 0x5851F42D4C957F2Dull;  // draws of their own
    fill.max_duration = p_.crib_fill_deadline;
    return fill;
  }

  // 3. Rain the cribs and shoulders in over the seated sleepers, to the shoulders' height.
  void begin_crib_fill() {
    const double sleeper_height = extent_.high.z() - extent_.low.z();
    p_.shoulder_top = base_height(middle_) + sleeper_height + t_.bed.shoulder_height;
    p_.crib_fill_deadline = sim_->time() + t_.max_fill_time;
    // Batches start half a stone above the highest sleeper's top, clear of every sleeper.
    double highest_base = 0.0;
    for (int k = 0; k < t_.bed.sleepers; ++k)
      highest_base = std::max(highest_base, base_height(lateral_sleeper_wall(t_, k)));
    p_.crib_insert_above = highest_base + sleeper_height + 0.5 * largest_size(t_.grading);
    p_.counted = sim_->steps();
    rain_.emplace(scene_, crib_fill_spec());
    p_.phase = Phase::Crib;
  }

  void crib_stretch() {
    if (rain_->advance(*sim_)) {
      count_fill_steps();
      return report(LateralPhase::Crib);
    }
    count_fill_steps();
    r_.crib_fill = rain_->result(*sim_);
    rain_.reset();
    trim_to_profile();
    begin_settle();
  }

  // The bed's top at x: the sleepers' top between their ends, then the shoulder, then the side slope.
  double profile_top(double x) const {
    const double crib_top = base_height(middle_) + (extent_.high.z() - extent_.low.z());
    if (x >= extent_.low.x() && x <= extent_.high.x()) return crib_top;
    return std::min(p_.shoulder_top, (geometry_.bottom_half_width - std::abs(x)) / t_.bed.side_slope);
  }

  // Remove what stands above the profile (stones on the sleepers' tops, the excess over cribs and shoulders,
  // what lies outside the slopes), as the track gang dresses the bed.
  void trim_to_profile() {
    const ParticleArrays& bodies = sim_->particles();
    std::vector<std::uint32_t> excess;
    for (std::uint32_t b = 0; b < bodies.size(); ++b) {
      if (bodies.active[b] && bodies.position[b].z() > profile_top(bodies.position[b].x())) excess.push_back(b);
    }
    sim_->remove_bodies(excess);
    r_.struck_off += excess.size();
  }

  // 4. Take the side moulds away (they move out by two stones' sizes) and restore the calibrated friction;
  //    the bed then comes to rest.
  void begin_settle() {
    p_.phase = Phase::Settle;
    apply_phase_friction();
    p_.mould_stop = sim_->time() + 2.0 * largest_size(t_.grading) / t_.lowering_speed;
    sim_->set_wall_velocity(1, Vec3(-t_.lowering_speed, 0, 0));
    sim_->set_wall_velocity(2, Vec3(t_.lowering_speed, 0, 0));
    p_.settle_limit = sim_->time() + t_.max_settle_time;
  }

  void settle_stretch() {
    if (sim_->time() >= p_.mould_stop) {
      sim_->set_wall_velocity(1, Vec3::Zero());
      sim_->set_wall_velocity(2, Vec3::Zero());
      const double mass = active_mass(sim_->particles());
      r_.final_settle_kinetic_energy = mass > 0.0 ? sim_->kinetic_energy() / mass : 0.0;
      if (r_.final_settle_kinetic_energy < t_.static_kinetic_energy) return begin_push();
    }
    if (sim_->time() > p_.settle_limit) {
      std::ostringstream m;
      m << "max_settle_time: the bed was not at rest " << t_.max_settle_time << " s after the moulds came off "
        << "(kinetic energy " << r_.final_settle_kinetic_energy << " J/kg, static_kinetic_energy "
        << t_.static_kinetic_energy << "); a push on a moving bed would not measure its resistance";
      throw SimulationError(m.str());
    }
    advance(kCheckInterval);
    report(LateralPhase::Settle);
  }

  void measure_bed() {
    const ParticleArrays& bodies = sim_->particles();
    const double base = base_height(middle_), sleeper_height = extent_.high.z() - extent_.low.z();
    BedDensity& d = r_.density;
    const double one_sleeper = sleeper_volume(t_.sleeper);
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (!bodies.active[b]) continue;
      const Vec3& x = bodies.position[b];
      d.whole_bed_mass += bodies.mass[b];
      if (x.z() >= base && x.z() <= base + sleeper_height && x.x() >= extent_.low.x() && x.x() <= extent_.high.x())
        d.surface_layer_mass += bodies.mass[b];
    }
    const double length = extent_.high.x() - extent_.low.x(), z_s = p_.shoulder_top;
    const double shoulder_width = geometry_.bottom_half_width - t_.bed.side_slope * z_s - 0.5 * length;
    const double area = length * (base + sleeper_height) +
                        2.0 * (shoulder_width * z_s + 0.5 * t_.bed.side_slope * z_s * z_s);
    d.surface_layer_volume = (length * sleeper_height * geometry_.cell_length) - t_.bed.sleepers * one_sleeper;
    d.whole_bed_volume = area * geometry_.cell_length - t_.bed.sleepers * one_sleeper;
    d.surface_layer = d.surface_layer_mass / d.surface_layer_volume;
    d.whole_bed = d.whole_bed_mass / d.whole_bed_volume;
    r_.ballast_mass = d.whole_bed_mass;
    r_.body_count = active_count(bodies.active);
    r_.sphere_count = active_count(sim_->spheres().active);
    r_.sleeper_base_height = base;
    r_.sleeper_load.clear();
    for (int k = 0; k < t_.bed.sleepers; ++k)
      r_.sleeper_load.push_back(sim_->wall_loads()[lateral_sleeper_wall(t_, k)].force.z());
  }

  // 5. Push the middle sleeper along x at the push speed; it stays free to lift and tilt.
  void begin_push() {
    measure_bed();
    r_.snapshots.push_back(take_snapshot(*sim_, "bed"));
    r_.push_start_time = sim_->time();
    p_.start_offset = sim_->wall_displacement(middle_);
    p_.start_turn = sim_->wall_turn(middle_);
    if (t_.push.control == PushControl::Displacement) {
      sim_->set_wall_velocity(middle_, Vec3(t_.push.speed, 0, sim_->wall_velocity(middle_).z()));
    } else {
      apply_push_control();
    }
    p_.sum = LateralSample{};
    p_.looks = 0;
    p_.phase = Phase::Push;
  }

  // Force control: the sleeper is free along the push, under the jack's load (its weight and the contacts as
  // before). Not part of the simulation's saved state, so a resumed push sets it again.
  void apply_push_control() {
    if (t_.push.control != PushControl::Force) return;
    sim_->set_free_axes(middle_, {true, false, true});
    sim_->set_wall_load(middle_, Vec3(applied_load(), 0, 0));
  }

  // The jack's load now: the ramp, or the step under way (the last one held on).
  double applied_load() const {
    const double since = sim_->time() - r_.push_start_time;
    if (t_.push.load_rate > 0.0) return t_.push.load_rate * since;
    const auto step = static_cast<std::size_t>(since / t_.push.step_hold);
    return t_.push.load_steps[std::min(step, t_.push.load_steps.size() - 1)];
  }

  // Under force control the load steps end the push after the last one's hold.
  bool load_schedule_done() const {
    if (t_.push.control != PushControl::Force || t_.push.load_steps.empty()) return false;
    return sim_->time() - r_.push_start_time >= t_.push.step_hold * static_cast<double>(t_.push.load_steps.size()) - 1e-12;
  }

  // One look at the pushed sleeper and its neighbours, added to the sample under way.
  void look() {
    const std::vector<WallLoad>& loads = sim_->wall_loads();
    LateralSample& s = p_.sum;
    const Vec3 offset = sim_->wall_displacement(middle_) - p_.start_offset;
    s.displacement += offset.x();
    s.uplift += offset.z();
    s.lateral_force += -loads[middle_].force.x();
    s.vertical_force += loads[middle_].force.z();
    const Eigen::AngleAxisd turn(sim_->wall_turn(middle_) * p_.start_turn.conjugate());
    s.rotation += turn.axis() * turn.angle();
    for (const WallContact& c : sim_->wall_contacts(middle_)) {
      // The particle feels c.force; the sleeper the opposite, so its resistance along -x is +c.force.x.
      switch (faces_[c.triangle]) {
        case SleeperFace::Base: s.base += c.force.x(); break;
        case SleeperFace::Cribs: s.cribs += c.force.x(); break;
        case SleeperFace::Shoulder: s.shoulder += c.force.x(); break;
        case SleeperFace::Top: s.top += c.force.x(); break;
      }
    }
    for (int k = 0; k < t_.bed.sleepers; ++k) {
      const std::size_t wall = lateral_sleeper_wall(t_, k);
      if (wall != middle_) s.neighbours += -loads[wall].force.x();
    }
    if (t_.push.control == PushControl::Force) s.applied_load += applied_load();
    ++p_.looks;
  }

  // The time between two looks: a twentieth of a sample's push at the push's speed. Under a jack the sleeper
  // may run away once the load passes the resistance, so a look then covers at most a twentieth of a sample
  // at the sleeper's own speed, and the curve keeps a sample every sample_interval of displacement (never
  // less than a time step, so that every look moves on).
  double look_stretch() const {
    const double stretch = t_.push.sample_interval / t_.push.speed / kLooksPerSample;
    if (t_.push.control != PushControl::Force) return stretch;
    const double speed = std::abs(sim_->wall_velocity(middle_).x());
    const double running = speed > 0.0 ? t_.push.sample_interval / kLooksPerSample / speed : stretch;
    return std::max(std::min(stretch, running), sim_->time_step());
  }

  void push_stretch() {
    const double stretch = look_stretch();
    if (t_.push.control == PushControl::Force) sim_->set_wall_load(middle_, Vec3(applied_load(), 0, 0));
    advance(stretch);
    look();
    report(LateralPhase::Push);
    if (p_.looks < kLooksPerSample) return;
    LateralSample s = p_.sum;
    const double n = static_cast<double>(p_.looks);
    s.time = sim_->time();
    for (double* v : {&s.displacement, &s.lateral_force, &s.vertical_force, &s.uplift, &s.base, &s.cribs,
                      &s.shoulder, &s.top, &s.neighbours, &s.applied_load})
      *v /= n;
    s.rotation /= n;
    r_.curve.push_back(s);
    p_.sum = LateralSample{};
    p_.looks = 0;
    // The push ends when the sleeper has moved the whole distance (to rounding of the stretches).
    if (sim_->wall_displacement(middle_).x() - p_.start_offset.x() >= t_.push.distance * (1.0 - 1e-9) ||
        load_schedule_done())
      p_.phase = Phase::Done;
  }

  void finish() {
    if (t_.push.control == PushControl::Force) {
      sim_->set_free_axes(middle_, {false, false, true});
      sim_->set_wall_load(middle_, Vec3::Zero());
    }
    sim_->set_wall_velocity(middle_, Vec3::Zero());
    r_.readings = lateral_readings(r_.curve, t_.push);
    r_.plateau = lateral_plateau(r_.curve, t_.push, r_.plateau_from);
    r_.snapshots.push_back(take_snapshot(*sim_, "final"));
    r_.final_particles = sim_->particles();
    r_.time_step = sim_->time_step();
    r_.steps = sim_->steps();
    r_.sphere_steps = p_.sphere_steps;
    r_.simulated_time = sim_->time();
    const std::size_t lost = sim_->lost_particles().size();
    if (lost > 0) r_.warnings.push_back(std::to_string(lost) + " particles left the domain (rolled off the slopes)");
    for (const std::string& w : sim_->warnings()) r_.warnings.push_back(w);
  }

  template <class Io>
  void protocol_fields(Io& io) {
    io(p_.phase), io(p_.sphere_steps), io(p_.counted), io(p_.seated), io(p_.shoulder_top), io(p_.crib_fill_deadline);
    io(p_.crib_insert_above);
    io(p_.mould_stop), io(p_.settle_limit), io(p_.start_offset), io(p_.start_turn), io(p_.sum), io(p_.looks);
    io(r_.base_fill), io(r_.crib_fill), io(r_.struck_off), io(r_.body_count), io(r_.sphere_count), io(r_.ballast_mass);
    io(r_.density), io(r_.sleeper_base_height), io(r_.sleeper_load), io(r_.curve), io(r_.push_start_time);
    io(r_.final_settle_kinetic_energy), io(r_.fill_wall_time), io(r_.settle_wall_time), io(r_.push_wall_time);
    io(r_.checkpoint_resumes), io(r_.warnings), io(r_.snapshots);
  }

  bool filling() const { return p_.phase == Phase::Fill || p_.phase == Phase::Crib; }

  void write_checkpoint() {
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
    checkpoint_.write(p_.earlier_wall_time + spent, [&](StateWriter& io, std::ostream& out) {
      protocol_fields(io);
      if (filling()) rain_->save(io);
      if (out) sim_->save_state(out);
    }, r_.warnings);
  }

  void resume() {
    run_start_ = std::chrono::steady_clock::now();
    try {
      const bool resumed = checkpoint_.read(p_.earlier_wall_time, [&](StateReader& io, std::istream& in, std::uint64_t bytes) {
        protocol_fields(io);
        if (p_.phase > Phase::Done) throw SceneError("checkpoint: damaged (the phase)");
        rain_.reset();
        if (p_.phase == Phase::Fill) rain_.emplace(scene_, *scene_.fill);
        if (p_.phase == Phase::Crib) rain_.emplace(scene_, crib_fill_spec());
        if (filling()) rain_->load(io);
        sim_->load_state(in, bytes);
        apply_phase_friction();  // the scene's friction and the push's control are not part of the saved state
        if (p_.phase == Phase::Push) apply_push_control();
      });
      if (resumed) ++r_.checkpoint_resumes;
    } catch (const SceneError& error) {
      start_over();
      r_.warnings.push_back(checkpoint_.set_aside(error.what()));
    }
  }

  void start_over() {
    sim_ = std::make_unique<Simulation>(scene_);
    sim_->set_stop_flag(t_.stop);
    rain_.emplace(scene_, *scene_.fill);
    p_ = Protocol{};
    p_.counted = sim_->steps();
    apply_phase_friction();
  }

  struct Protocol {
    Phase phase = Phase::Fill;
    LateralResult result;
    double sphere_steps = 0.0;
    std::uint64_t counted = 0;
    std::vector<std::uint8_t> seated;  // per sleeper: lowered onto the bed
    double shoulder_top = 0.0, crib_fill_deadline = 0.0, crib_insert_above = 0.0, mould_stop = 0.0, settle_limit = 0.0;
    Vec3 start_offset = Vec3::Zero();
    Eigen::Quaterniond start_turn = Eigen::Quaterniond::Identity();
    LateralSample sum;  // the sample under way: sums of its looks
    int looks = 0;
    double earlier_wall_time = 0.0;
  };

  const LateralTest& t_;
  LateralProgress progress_;
  Scene scene_;
  BedGeometry geometry_;
  Extent extent_;
  std::vector<SleeperFace> faces_;  // per triangle of the sleeper's mesh
  std::size_t middle_ = 0;
  double calibrated_friction_ = 0.0;
  double scene_base_ = 0.0;  // z of the sleepers' base in the scene (parked)
  std::unique_ptr<Simulation> sim_;
  std::optional<RainFill> rain_;
  Protocol p_;
  LateralResult& r_ = p_.result;
  CheckpointFile checkpoint_;
  std::chrono::steady_clock::time_point run_start_;
};

}  // namespace

LateralResult run_lateral_test(const LateralTest& t, const LateralProgress& progress) {
  return LateralRun(t, progress).run();
}

}  // namespace ballast::engine