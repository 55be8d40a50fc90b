#include "engine/rain_fill.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "engine/clump_template.hpp"
#include "engine/errors.hpp"
#include "engine/state_io.hpp"
#include "engine/time_step.hpp"

namespace ballast::engine {
namespace {

// Uniform doubles from the generator's bits, the same on every platform (see grading.cpp).
double unit_uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A uniformly random rotation (Shoemake 1992, from three uniform numbers).
Eigen::Quaterniond random_orientation(std::mt19937_64& rng) {
  const double u1 = unit_uniform(rng), u2 = unit_uniform(rng), u3 = unit_uniform(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double tau = 2.0 * std::numbers::pi;
  return Eigen::Quaterniond(b * std::cos(tau * u3), a * std::sin(tau * u2), a * std::cos(tau * u2),
                            b * std::sin(tau * u3));
}

double region_area(const FillRegion& r) {
  if (r.shape == FillRegion::Shape::Cylinder) return std::numbers::pi * r.radius * r.radius;
  return (r.box_max.x() - r.box_min.x()) * (r.box_max.y() - r.box_min.y());
}

double region_base(const FillRegion& r) {
  return r.shape == FillRegion::Shape::Cylinder ? r.base_centre.z() : r.box_min.z();
}

// Whether a point lies over the region's cross-section and above its base.
bool inside(const FillRegion& r, const Vec3& p) {
  if (p.z() < region_base(r)) return false;
  if (r.shape == FillRegion::Shape::Cylinder) {
    return std::hypot(p.x() - r.base_centre.x(), p.y() - r.base_centre.y()) <= r.radius;
  }
  return p.x() >= r.box_min.x() && p.x() <= r.box_max.x() && p.y() >= r.box_min.y() && p.y() <= r.box_max.y();
}

// A random horizontal position whose disc of radius `margin` lies inside the region, or false if none fits.
bool random_spot(const FillRegion& r, double margin, std::mt19937_64& rng, double& x, double& y) {
  if (r.shape == FillRegion::Shape::Cylinder) {
    const double reach = r.radius - margin;
    if (reach <= 0.0) return false;
    const double rho = reach * std::sqrt(unit_uniform(rng)), phi = 2.0 * std::numbers::pi * unit_uniform(rng);
    x = r.base_centre.x() + rho * std::cos(phi);
    y = r.base_centre.y() + rho * std::sin(phi);
    return true;
  }
  const double wx = r.box_max.x() - r.box_min.x() - 2.0 * margin, wy = r.box_max.y() - r.box_min.y() - 2.0 * margin;
  if (wx <= 0.0 || wy <= 0.0) return false;
  x = r.box_min.x() + margin + wx * unit_uniform(rng);
  y = r.box_min.y() + margin + wy * unit_uniform(rng);
  return true;
}

}  // namespace

FillShape fill_shape(const Scene& scene, const FillSpec& fill) {
  FillShape shape;
  if (fill.clump_template == kLoneSphere) {
    shape.volume_per_cubed_size = std::numbers::pi / 6.0;  // size = diameter
    return shape;
  }
  if (fill.clump_template < 0 || static_cast<std::size_t>(fill.clump_template) >= scene.templates.size())
    throw SceneError("fill/template: unknown template index");
  const auto& spheres = scene.templates[static_cast<std::size_t>(fill.clump_template)].spheres;
  const MassProperties mass = union_mass_properties(spheres);
  const double sieve = sieve_size(spheres, mass);
  double smallest = std::numeric_limits<double>::max();
  for (const TemplateSphere& s : spheres) smallest = std::min(smallest, s.radius);
  shape.sieve_size_per_scale = sieve;
  shape.smallest_sphere_per_size = smallest / sieve;
  shape.volume_per_cubed_size = mass.volume / (sieve * sieve * sieve);
  shape.bound_per_size = bounding_radius(spheres, mass) / sieve;
  return shape;
}

void prepare_fill_scene(Scene& scene, const FillSpec& fill) {
  if (fill.material >= scene.materials.size()) throw SceneError("fill/material: unknown material index");
  const FillShape shape = fill_shape(scene, fill);
  // The largest stone must fit the region with room to spare, or the fill would stop at its first batch
  // (random_spot finds no place); say so before the run rather than after it started.
  if (!fill.grading.bands.empty()) {
    const double largest_bound = shape.bound_per_size * largest_size(fill.grading);
    const bool cylinder = fill.region.shape == FillRegion::Shape::Cylinder;
    const double room = cylinder ? fill.region.radius
                                 : 0.5 * std::min(fill.region.box_max.x() - fill.region.box_min.x(),
                                                  fill.region.box_max.y() - fill.region.box_min.y());
    if (room > 0.0 && largest_bound >= room) {
      std::ostringstream m;
      m << "fill/region: too narrow for the largest particle of the grading: its bounding radius is "
        << largest_bound << " m, the region's " << (cylinder ? "radius" : "half width") << " " << room << " m";
      throw SceneError(m.str());
    }
  }
  const double smallest_sphere = shape.smallest_sphere_per_size * smallest_size(fill.grading);
  if (!scene.time.time_step) {
    scene.time.time_step = scene.time.rayleigh_fraction * rayleigh_time(smallest_sphere, scene.materials[fill.material]);
  }
  if (!scene.neighbor.skin) scene.neighbor.skin = scene.neighbor.skin_fraction * smallest_sphere;
}

RainFill::RainFill(const Scene& scene, const FillSpec& fill) : fill_(fill) {
  if ((fill.target_mass > 0.0) == (fill.target_height > 0.0))
    throw SceneError("fill: give exactly one of target_mass and target_height (> 0)");
  if (fill.grading.bands.empty()) throw SceneError("fill/grading: no band holds any mass");
  if (!(region_area(fill.region) > 0.0)) throw SceneError("fill/region: the region has no area");
  shape_ = fill_shape(scene, fill);
  mass_per_cubed_size_ = scene.materials.at(fill.material).density * shape_.volume_per_cubed_size;
  const double largest = largest_size(fill.grading);
  const double gravity = std::max(1e-9, -scene.gravity.z());
  base_ = region_base(fill.region);
  slab_height_ = 2.0 * largest;
  gap_ = 0.5 * largest;
  // Time for a particle to fall through the slab and the gap at the drop speed plus gravity.
  const double fall = slab_height_ + gap_;
  fall_time_ = (-fill.drop_speed + std::sqrt(fill.drop_speed * fill.drop_speed + 2.0 * gravity * fall)) / gravity;
  placement_.seed(fill.seed * 0x9E3779B97F4A7C15ull + 1);
}

// Sizes come from one seeded sequence; a longer draw repeats a shorter one's start, so it can grow.
double RainFill::next_size() {
  if (next_ == sizes_.size()) resample(std::max<std::size_t>(1024, 2 * sizes_.size()));
  return sizes_[next_++];
}

void RainFill::resample(std::size_t count) {
  sizes_ = count == 0 ? std::vector<double>{} : sample_sizes(fill_.grading, count, mass_per_cubed_size_, fill_.seed);
}

bool RainFill::advance(Simulation& sim) {
  if (phase_ == Phase::Inserting) {
    insert_batch(sim);
    return true;
  }
  if (phase_ == Phase::Done) return false;
  // Settle: kinetic energy per kilogram below the threshold.
  if (sim.kinetic_energy() / total_mass_ <= fill_.settle_kinetic_energy) {
    phase_ = Phase::Done;
    return false;
  }
  if (sim.time() > fill_.max_duration) {
    std::ostringstream s;
    s << "fill: the pack did not settle within " << fill_.max_duration << " s (kinetic energy "
      << sim.kinetic_energy() / total_mass_ << " J/kg, threshold " << fill_.settle_kinetic_energy << ")";
    throw SimulationError(s.str());
  }
  sim.advance_to(sim.time() + 0.01);
  return true;
}

void RainFill::insert_batch(Simulation& sim) {
  const FillSpec& fill = fill_;
  const ParticleArrays& bodies = sim.particles();
  double top = base_;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (bodies.active[b]) top = std::max(top, bodies.position[b].z() + bodies.radius[b]);
  }
  const double slab_bottom = std::max(top + gap_, fill.insert_above);
  const double slab_height = std::min(slab_height_, fill.insert_below - slab_bottom);
  if (sim.time() > fill.max_duration) {
    std::ostringstream s;
    s << "fill: the target was not reached within " << fill.max_duration << " s (inserted " << inserted_mass_
      << " kg in " << inserted_sizes_.size() << " particles): ";
    if (slab_height < slab_height_) {
      s << "the highest particle's top (" << top << " m) leaves too little room under the ceiling at "
        << fill.insert_below << " m for the next one";
    } else {
      s << "is the region closed at its bottom?";
    }
    throw SimulationError(s.str());
  }
  bool inserting = true;
  std::vector<ParticleSpec> batch;
  std::vector<double> batch_bound;
  for (;;) {
    const double size = next_size();
    const double bound = shape_.bound_per_size * size;
    bool placed = false;
    ParticleSpec p;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      if (slab_height < slab_height_ && slab_height < 2.0 * bound) break;  // under the ceiling: this size waits
      double x = 0.0, y = 0.0;
      if (!random_spot(fill.region, bound, placement_, x, y)) break;
      const double z = slab_bottom + bound + (slab_height - 2.0 * bound) * unit_uniform(placement_);
      const Vec3 at(x, y, z);
      placed = std::none_of(batch.begin(), batch.end(), [&](const ParticleSpec& q) {
        return (q.position - at).norm() < bound + batch_bound[static_cast<std::size_t>(&q - batch.data())];
      });
      p.position = at;
    }
    if (!placed) {
      --next_;  // this size waits for the next batch
      break;
    }
    p.material = fill.material;
    p.velocity = Vec3(0, 0, -fill.drop_speed);
    if (fill.clump_template == kLoneSphere) {
      p.radius = 0.5 * size;
    } else {
      p.clump_template = fill.clump_template;
      p.scale = size / shape_.sieve_size_per_scale;
      p.orientation = random_orientation(placement_);
    }
    batch.push_back(p);
    batch_bound.push_back(bound);
    inserted_sizes_.push_back(size);
    inserted_mass_ += mass_per_cubed_size_ * size * size * size;
    if (fill.target_mass > 0.0 && inserted_mass_ >= fill.target_mass) {
      inserting = false;
      break;
    }
  }
  if (batch.empty() && slab_height >= slab_height_)
    throw SceneError("fill/region: too narrow for the largest particle of the grading");
  if (!batch.empty()) sim.add_particles(batch);
  sim.advance_to(sim.time() + fall_time_);
  if (fill.target_height > 0.0) {
    // The bed's height: the highest top among particles that have come to rest on it.
    const ParticleArrays& now = sim.particles();
    double bed = base_;
    for (std::size_t b = 0; b < now.size(); ++b) {
      if (now.active[b] && now.velocity[b].norm() < 0.05) bed = std::max(bed, now.position[b].z() + now.radius[b]);
    }
    if (bed - base_ >= fill.target_height) inserting = false;
  }
  if (!inserting) {
    phase_ = Phase::Settling;
    total_mass_ = 0.0;
    for (std::size_t b = 0; b < sim.particles().size(); ++b) {
      if (sim.particles().active[b]) total_mass_ += sim.particles().mass[b];
    }
  }
}

FillResult RainFill::result(const Simulation& sim) const {
  FillResult result;
  const ParticleArrays& bodies = sim.particles();
  double top = base_;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies.active[b]) continue;
    if (!inside(fill_.region, bodies.position[b])) {
      ++result.spilled;  // over the rim: neither part of the fill's mass nor of its height
      continue;
    }
    ++result.particles;
    result.mass += bodies.mass[b];
    top = std::max(top, bodies.position[b].z() + bodies.radius[b]);
  }
  result.fill_height = top - base_;
  result.bulk_density = result.mass / (region_area(fill_.region) * result.fill_height);
  result.settled_at = sim.time();
  result.kinetic_energy_per_mass = sim.kinetic_energy() / result.mass;
  result.settle_kinetic_energy = fill_.settle_kinetic_energy;
  result.sieve_sizes = fill_.grading.sieve_sizes;
  result.realised_passing_pct = passing_percent(fill_.grading, inserted_sizes_, mass_per_cubed_size_);
  result.target_passing_pct = target_passing_percent(fill_.grading);
  return result;
}

void RainFill::save(StateWriter& io) const {
  io(static_cast<std::uint8_t>(phase_)), io(static_cast<std::uint64_t>(sizes_.size()));
  io(static_cast<std::uint64_t>(next_)), io(placement_), io(inserted_mass_), io(inserted_sizes_), io(total_mass_);
}

void RainFill::load(StateReader& io) {
  std::uint8_t phase = 0;
  std::uint64_t sampled = 0, next = 0;
  io(phase), io(sampled), io(next), io(placement_), io(inserted_mass_), io(inserted_sizes_), io(total_mass_);
  // Every size drawn was inserted, and the draw is at most twice what was used (next_size).
  if (phase > static_cast<std::uint8_t>(Phase::Done) || next != inserted_sizes_.size() ||
      sampled > std::max<std::uint64_t>(1024, 2 * next)) {
    throw SceneError("checkpoint: damaged (the fill's counters)");
  }
  phase_ = static_cast<Phase>(phase);
  resample(static_cast<std::size_t>(sampled));
  next_ = static_cast<std::size_t>(next);
}

FillResult rain_fill(Simulation& sim, const Scene& scene, const FillSpec& fill, const ProgressCallback& progress) {
  RainFill rain(scene, fill);
  while (rain.advance(sim)) {
    if (progress) progress(sim);
  }
  return rain.result(sim);
}

}  // namespace ballast::engine
