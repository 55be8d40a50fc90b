#include "engine/lateral_test.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/lateral_bed.hpp"
#include "engine/rain_fill.hpp"

namespace ballast::engine {

namespace {

void check(const LateralTest& t) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw SceneError(std::string(name) + ": must be > 0");
  };
  const SleeperSpec& s = t.sleeper;
  const BedSpec& b = t.bed;
  const PushSpec& p = t.push;
  if (!s.mesh) {
    positive(s.length, "sleeper/length");
    positive(s.base_width, "sleeper/base_width");
    positive(s.top_width, "sleeper/top_width");
    positive(s.height, "sleeper/height");
  }
  positive(s.mass, "sleeper/mass");
  if (b.sleepers < 1 || b.sleepers % 2 == 0)
    throw SceneError("bed/sleepers: must be odd (the middle one is pushed), 1 or more");
  positive(b.sleeper_spacing, "bed/sleeper_spacing");
  positive(b.depth_under_sleeper, "bed/depth_under_sleeper");
  if (!(b.shoulder_width >= 0.0)) throw SceneError("bed/shoulder_width: must be >= 0");
  if (!(b.shoulder_height >= 0.0)) throw SceneError("bed/shoulder_height: must be >= 0");
  positive(b.side_slope, "bed/side_slope");
  positive(p.speed, "push/speed");
  positive(p.distance, "push/distance");
  positive(p.sample_interval, "push/sample_interval");
  positive(p.reading_window, "push/reading_window");
  if (p.sample_interval * 4.0 > p.distance)
    throw SceneError("push/sample_interval: the push must hold at least 4 samples");
  if (p.control == PushControl::Force) {
    if ((p.load_rate > 0.0) == !p.load_steps.empty())
      throw SceneError("push/load_rate: force control needs exactly one of load_rate (> 0) and load_steps");
    if (!(p.load_rate >= 0.0) || !std::isfinite(p.load_rate)) throw SceneError("push/load_rate: must be >= 0");
    for (double step : p.load_steps) {
      if (!std::isfinite(step)) throw SceneError("push/load_steps: must be finite");
    }
    positive(p.step_hold, "push/step_hold");
  }
  if (!(p.plateau_fraction > 0.0 && p.plateau_fraction <= 1.0))
    throw SceneError("push/plateau_fraction: must be in (0, 1]");
  for (double d : p.readings) {
    if (!(d > 0.0 && d <= p.distance)) {
      std::ostringstream m;
      m << "push/readings: " << d << " m is not within the push (0, " << p.distance << " m]";
      throw SceneError(m.str());
    }
  }
  positive(t.rayleigh_fraction, "rayleigh_fraction");
  positive(t.fill_settle_kinetic_energy, "fill_settle_kinetic_energy");
  positive(t.static_kinetic_energy, "static_kinetic_energy");
  positive(t.max_fill_time, "max_fill_time");
  positive(t.max_settle_time, "max_settle_time");
  positive(t.lowering_speed, "lowering_speed");
  if (!(t.checkpoint_interval >= 0.0) || !std::isfinite(t.checkpoint_interval))
    throw SceneError("checkpoint_interval: must be >= 0");
  if (t.materials.size() != 4)
    throw SceneError("materials: the lateral test needs ballast, subgrade, sleeper and mould");
  if (t.threads < 1) throw SceneError("threads: must be >= 1");
}

// The largest stone's bounding diameter: its sieve size for a sphere, more for a clump (a stone passes a
// sieve about as wide as its intermediate dimension, and is longer than that).
double largest_stone_reach(const LateralTest& t) {
  const double size = largest_size(t.grading);
  if (t.clump_template == kLoneSphere) return size;
  const auto& spheres = t.templates.at(static_cast<std::size_t>(t.clump_template)).spheres;
  const MassProperties mass = union_mass_properties(spheres);
  return 2.0 * bounding_radius(spheres, mass) * size / sieve_size(spheres, mass);
}

// A periodic cell's faces run through the middle of the cribs at its ends, and the engine keeps every wall a
// stone's bounding diameter plus the Verlet skin from them (periodic_box.cpp); checked here, before anything
// runs, against the bed's own fields. The skin is at most a quarter of the smallest stone's size.
void check_periodic_cribs(const LateralTest& t, double sleeper_width) {
  const double needed = largest_stone_reach(t) + 0.25 * smallest_size(t.grading);
  const double half_crib = 0.5 * (t.bed.sleeper_spacing - sleeper_width);
  if (half_crib >= needed) return;
  std::ostringstream m;
  m << "bed/sleeper_spacing: a periodic cell's ends run through the middle of its end cribs, which must then be "
    << 2.0 * needed << " m wide or more (twice the largest stone's reach and the skin) so that no stone touches a "
    << "sleeper across them; " << t.bed.sleeper_spacing << " m leaves " << 2.0 * half_crib << " m";
  throw SceneError(m.str());
}

}  // namespace

TriangleMesh own_sleeper_mesh(const SleeperSpec& s) { return s.mesh ? *s.mesh : sleeper_prism(s); }

Extent extent_of(const TriangleMesh& mesh) {
  Extent e;
  for (const Vec3& v : mesh.vertices) {
    e.low = e.low.cwiseMin(v);
    e.high = e.high.cwiseMax(v);
  }
  return e;
}

double sleeper_volume(const SleeperSpec& s) { return mesh_mass_properties(own_sleeper_mesh(s), s.mass).volume; }


const char* phase_name(LateralPhase phase) {
  switch (phase) {
    case LateralPhase::Fill: return "fill";
    case LateralPhase::Lower: return "lower";
    case LateralPhase::Crib: return "crib";
    case LateralPhase::Settle: return "settle";
    case LateralPhase::Push: return "push";
  }
  return "?";
}

TriangleMesh sleeper_prism(const SleeperSpec& s) {
  TriangleMesh mesh;
  // The cross-section counter-clockwise seen from +x: base corners, then top corners; at x = -L/2, then +L/2.
  const double half[2] = {-0.5 * s.length, 0.5 * s.length};
  for (double x : half) {
    mesh.vertices.push_back(Vec3(x, -0.5 * s.base_width, 0.0));
    mesh.vertices.push_back(Vec3(x, 0.5 * s.base_width, 0.0));
    mesh.vertices.push_back(Vec3(x, 0.5 * s.top_width, s.height));
    mesh.vertices.push_back(Vec3(x, -0.5 * s.top_width, s.height));
  }
  mesh.triangles = {{4, 5, 6}, {4, 6, 7}, {0, 2, 1}, {0, 3, 2}};  // the ends: +x, -x
  for (std::uint32_t k = 0; k < 4; ++k) {
    const std::uint32_t a = k, b = (k + 1) % 4;  // the section's edge a -> b, outward to its right seen from +x
    mesh.triangles.push_back({a, b, b + 4});
    mesh.triangles.push_back({a, b + 4, a + 4});
  }
  return mesh;
}

SleeperFace sleeper_face(const Vec3& n) {
  const Vec3 u = n.normalized();
  if (u.z() < -0.7) return SleeperFace::Base;
  if (u.z() > 0.7) return SleeperFace::Top;
  return std::abs(u.x()) >= std::abs(u.y()) ? SleeperFace::Shoulder : SleeperFace::Cribs;
}

const char* cell_ends_name(CellEnds ends) { return ends == CellEnds::Periodic ? "periodic" : "mirror"; }

std::size_t lateral_sleeper_wall(const LateralTest& t, int k) {
  return (t.bed.ends == CellEnds::Periodic ? 3u : 5u) + static_cast<std::size_t>(k);
}

BedGeometry bed_geometry(const LateralTest& t) {
  const Extent e = extent_of(own_sleeper_mesh(t.sleeper));
  const double length = e.high.x() - e.low.x(), height = e.high.z() - e.low.z();
  BedGeometry g;
  g.sleeper_base = t.bed.depth_under_sleeper;
  g.shoulder_top = g.sleeper_base + height + t.bed.shoulder_height;
  g.top_half_width = 0.5 * length + t.bed.shoulder_width;
  g.bottom_half_width = g.top_half_width + t.bed.side_slope * g.shoulder_top;
  g.cell_length = t.bed.sleepers * t.bed.sleeper_spacing;
  for (int k = 0; k < t.bed.sleepers; ++k)
    g.sleeper_y.push_back((k - 0.5 * (t.bed.sleepers - 1)) * t.bed.sleeper_spacing);
  return g;
}

double expected_bed_particles(const LateralTest& t) {
  const BedGeometry g = bed_geometry(t);
  const double area = 2.0 * (g.top_half_width * g.shoulder_top + 0.5 * t.bed.side_slope * g.shoulder_top * g.shoulder_top);
  const double volume = area * g.cell_length - t.bed.sleepers * sleeper_volume(t.sleeper);
  return 0.6 * volume * particles_per_solid_volume(t.grading);  // a packing fraction of 0.6, as the repose test
}

Scene lateral_scene(const LateralTest& t) {
  check(t);
  const TriangleMesh own = own_sleeper_mesh(t.sleeper);
  const Extent e = extent_of(own);
  if (e.high.y() - e.low.y() >= t.bed.sleeper_spacing) {
    std::ostringstream m;
    m << "bed/sleeper_spacing: " << t.bed.sleeper_spacing << " m leaves no crib between sleepers "
      << e.high.y() - e.low.y() << " m wide";
    throw SceneError(m.str());
  }
  const double largest = largest_size(t.grading);
  if (t.bed.sleepers > 1 && t.bed.sleeper_spacing - (e.high.y() - e.low.y()) < largest) {
    std::ostringstream m;
    m << "bed/sleeper_spacing: the cribs (" << t.bed.sleeper_spacing - (e.high.y() - e.low.y())
      << " m) are narrower than the largest stone (" << largest << " m)";
    throw SceneError(m.str());
  }
  if (t.bed.ends == CellEnds::Periodic) check_periodic_cribs(t, e.high.y() - e.low.y());
  const double expected = expected_bed_particles(t);
  if (!(expected <= t.max_particles)) {
    std::ostringstream m;
    m << "max_particles: about " << expected << " particles would fill this bed, more than max_particles ("
      << t.max_particles << ")";
    throw SceneError(m.str());
  }
  const BedGeometry g = bed_geometry(t);
  Scene s;
  s.seed = t.seed;
  s.materials = t.materials;
  s.interactions = t.interactions;
  s.templates = t.templates;
  s.threads = t.threads;
  s.time.rayleigh_fraction = t.rayleigh_fraction;

  auto plane = [](std::uint32_t material, Vec3 point, Vec3 normal) {
    WallSpec w;
    w.material = material;
    w.shape = PlaneShape{point, normal};
    return w;
  };
  const double half_length = 0.5 * g.cell_length;
  const bool periodic = t.bed.ends == CellEnds::Periodic;
  s.walls.push_back(plane(kLateralSubgrade, Vec3::Zero(), Vec3::UnitZ()));
  s.walls.push_back(plane(kLateralMould, Vec3(-g.bottom_half_width, 0, 0), Vec3::UnitX()));
  s.walls.push_back(plane(kLateralMould, Vec3(g.bottom_half_width, 0, 0), -Vec3::UnitX()));
  if (!periodic) {
    s.walls.push_back(plane(kLateralMould, Vec3(0, -half_length, 0), Vec3::UnitY()));
    s.walls.push_back(plane(kLateralMould, Vec3(0, half_length, 0), -Vec3::UnitY()));
  }

  // The sleepers wait above the base fill's highest insertion (its slab is two largest stones deep, above
  // the bed plus half a stone), carried by a load equal to their weight until they are lowered.
  const double park = g.sleeper_base + 5.0 * largest - e.low.z();
  const std::size_t middle = static_cast<std::size_t>(t.bed.sleepers / 2);
  for (std::size_t k = 0; k < g.sleeper_y.size(); ++k) {
    TriangleMesh mesh = own;
    for (Vec3& v : mesh.vertices) v += Vec3(0, g.sleeper_y[k], park);
    WallSpec w;
    w.material = kLateralSleeper;
    w.torque_point = Vec3(0, g.sleeper_y[k], park + e.low.z());
    w.shape = MeshShape{std::move(mesh), ""};  // made here: a state file carries its triangles
    WallBody body;
    body.mass = t.sleeper.mass;
    body.free_axes = {false, false, true};
    body.free_rotation = k == middle;  // the pushed sleeper may tilt and lift; its neighbours settle under their weight
    body.load = -t.sleeper.mass * Vec3(0, 0, -9.81);
    w.body = body;
    s.walls.push_back(std::move(w));
  }

  // Stones that roll off the shoulders' slopes beyond the moulds are lost (counted), not a reason to stop.
  const double end_margin = periodic ? 0.0 : 0.5;  // a periodic box's length along y is the period
  s.domain.min = Vec3(-g.bottom_half_width - 1.0, -half_length - end_margin, -0.2);
  s.domain.max = Vec3(g.bottom_half_width + 1.0, half_length + end_margin, park + e.high.z() + 1.0);
  s.domain.max_lost_fraction = 0.05;
  if (periodic) s.domain.periodic_axis = 1;

  FillSpec fill;
  fill.region.shape = FillRegion::Shape::Box;
  fill.region.box_min = Vec3(-g.bottom_half_width, -half_length, 0.0);
  fill.region.box_max = Vec3(g.bottom_half_width, half_length, 0.0);
  fill.material = kLateralBallast;
  fill.clump_template = t.clump_template;
  fill.grading = t.grading;
  fill.target_height = g.sleeper_base + largest;  // levelled to the sleepers' base afterwards
  fill.insert_below = park + e.low.z() - 0.5 * largest;  // clear of the parked sleepers, whatever bounces high
  fill.seed = t.seed;
  fill.settle_kinetic_energy = t.fill_settle_kinetic_energy;
  fill.max_duration = t.max_fill_time;
  s.fill = fill;
  prepare_fill_scene(s, fill);
  return s;
}

std::vector<LateralReading> lateral_readings(const std::vector<LateralSample>& curve, const PushSpec& push) {
  std::vector<LateralReading> readings;
  const double end = curve.empty() ? 0.0 : curve.back().displacement;
  for (double at : push.readings) {
    LateralReading r;
    r.displacement = at;
    // Centred where the curve allows; against the push's end, the window lies before it.
    r.window_high = std::min(at + 0.5 * push.reading_window, end);
    r.window_low = r.window_high - push.reading_window;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const LateralSample& s : curve) {
      if (s.displacement < r.window_low || s.displacement > r.window_high) continue;
      const double x = s.displacement - at;
      n += 1, sx += x, sy += s.lateral_force, sxx += x * x, sxy += x * s.lateral_force;
    }
    r.samples = static_cast<std::size_t>(n);
    const double spread = n * sxx - sx * sx;
    if (n >= 2 && spread > 0.0) {
      r.slope = (n * sxy - sx * sy) / spread;
      r.force = (sy - r.slope * sx) / n;  // the line at x = 0, i.e. at `at`
    } else if (n >= 1) {
      r.force = sy / n;
    }
    readings.push_back(r);
  }
  return readings;
}

double lateral_plateau(const std::vector<LateralSample>& curve, const PushSpec& push, double& plateau_from) {
  const double end = curve.empty() ? 0.0 : curve.back().displacement;
  plateau_from = end * (1.0 - push.plateau_fraction);
  double sum = 0.0;
  std::size_t n = 0;
  for (const LateralSample& s : curve) {
    if (s.displacement < plateau_from) continue;
    sum += s.lateral_force;
    ++n;
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}
}  // namespace ballast::engine
