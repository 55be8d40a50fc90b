#include "bench/liggghts_deck.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"

namespace ballast::bench {
namespace {

using engine::Interaction;
using engine::RollingModel;

// LIGGGHTS type numbers of the repose test's three materials (1-based, in the engine's order).
constexpr int kTypes = 3;
constexpr int kBallastType = engine::kReposeBallast + 1, kFloorType = engine::kReposeFloor + 1,
              kTubeType = engine::kReposeCylinder + 1;
// Mirrors of engine constants that its headers keep private: repose_test.cpp's kCheckInterval (s between
// looks at the heap), rain_fill.cpp's 40 placement attempts and its 0.05 m/s for "come to rest on the bed".
constexpr double kCheckInterval = 0.01;
constexpr int kPlacementAttempts = 40;
constexpr double kRestingSpeed = 0.05;

std::string number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

bool is_prime(std::uint64_t n) {
  if (n < 2) return false;
  for (std::uint64_t d = 2; d * d <= n; ++d) {
    if (n % d == 0) return false;
  }
  return true;
}

// LIGGGHTS 3.8 takes only primes above 10000 as random seeds (src/random_park.cpp); each seed of the peer
// study gets its own run of them.
std::vector<std::uint64_t> seed_primes(std::uint64_t seed, std::size_t count) {
  std::vector<std::uint64_t> primes;
  for (std::uint64_t n = 15485863 + 1000003 * (seed % 1000); primes.size() < count; ++n) {
    if (is_prime(n)) primes.push_back(n);
  }
  return primes;
}

const Interaction& pair_of(const engine::ReposeTest& t, std::uint32_t a, std::uint32_t b) {
  for (const Interaction& i : t.interactions) {
    if (std::minmax(i.material_a, i.material_b) == std::minmax(a, b)) return i;
  }
  throw engine::SceneError("interactions: the peer deck needs the pair " + t.materials.at(a).name + " - " +
                           t.materials.at(b).name);
}

// One value per type pair, row-major (LIGGGHTS's peratomtypepair); pairs of two walls never touch and take
// `walls`.
std::string type_pair_matrix(const engine::ReposeTest& t, double (*value)(const Interaction&), double walls) {
  std::string out = std::to_string(kTypes);
  for (int a = 0; a < kTypes; ++a)
    for (int b = 0; b < kTypes; ++b) {
      const bool touches = a == engine::kReposeBallast || b == engine::kReposeBallast;
      out.append(" ").append(number(touches ? value(pair_of(t, a, b)) : walls));
    }
  return out;
}

// The model chain of LIGGGHTS's pair style and wall fixes for one interaction (gran_model_hertz: model,
// tangential, rolling_friction in this order).
std::string model_chain(const Interaction& i) {
  std::string chain = "model hertz tangential history";
  if (i.rolling_model == RollingModel::None) return chain;
  if (i.rolling_stiffness) {
    throw engine::SceneError("interactions: rolling_stiffness (a fixed k_r) has no LIGGGHTS twin");
  }
  return chain + " rolling_friction " + engine::rolling_model_name(i.rolling_model);
}

void check_for_liggghts(const engine::ReposeTest& t) {
  if (t.clump_template != engine::kLoneSphere) {
    throw engine::SceneError(
        "shape: LIGGGHTS-PUBLIC has no clumps; the peer case needs \"shape\": \"sphere\"");
  }
  for (const Interaction& i : t.interactions) {
    // LIGGGHTS refuses a restitution of 0.05 or less (src/global_properties.cpp).
    if (!(i.restitution > 0.05)) throw engine::SceneError("interactions: LIGGGHTS needs restitution > 0.05");
  }
}

// rain_fill.cpp: the fall time of a batch through its slab (2 largest sizes) and the gap (half one) at the
// drop speed plus gravity.
double batch_fall_time(const engine::FillSpec& fill, double largest, double gravity) {
  const double fall = 2.5 * largest, v0 = fill.drop_speed;
  return (-v0 + std::sqrt(v0 * v0 + 2.0 * gravity * fall)) / gravity;
}

long steps_for(double duration, double dt) { return static_cast<long>(std::ceil(duration / dt - 1e-9)); }

void write_materials(std::ostream& d, const engine::ReposeTest& t) {
  d << "fix m1 all property/global youngsModulus peratomtype";
  for (const engine::Material& m : t.materials) d << " " << number(m.youngs_modulus);
  d << "\nfix m2 all property/global poissonsRatio peratomtype";
  for (const engine::Material& m : t.materials) d << " " << number(m.poisson_ratio);
  d << "\nfix m3 all property/global coefficientRestitution peratomtypepair "
    << type_pair_matrix(
           t, [](const Interaction& i) { return i.restitution; }, 0.5)
    << "\nfix m4 all property/global coefficientFriction peratomtypepair "
    << type_pair_matrix(
           t, [](const Interaction& i) { return i.static_friction; }, 0.0)
    << "\nfix m5 all property/global coefficientRollingFriction peratomtypepair "
    << type_pair_matrix(
           t, [](const Interaction& i) { return i.rolling_friction; }, 0.0)
    << "\nfix m6 all property/global coefficientRollingViscousDamping peratomtypepair "
    << type_pair_matrix(
           t, [](const Interaction& i) { return i.rolling_damping_ratio; }, 0.0)
    << "\n";
  // epsd3's stiffness prefactor is one number for the whole run in LIGGGHTS (src/rolling_model_epsd3.h).
  const Interaction& ballast = pair_of(t, engine::kReposeBallast, engine::kReposeBallast);
  if (ballast.rolling_model == RollingModel::ElasticPlasticScaled) {
    d << "fix m7 all property/global rollingStiffness scalar " << number(ballast.rolling_stiffness_factor)
      << "\n";
  }
}

void write_walls(std::ostream& d, const engine::ReposeTest& t, const DeckSettings& s) {
  d << "fix floor all wall/gran " << model_chain(pair_of(t, engine::kReposeBallast, engine::kReposeFloor))
    << " primitive type " << kFloorType << " zplane 0.0\n"
    << "fix tube all mesh/surface file " << s.tube_stl << " type " << kTubeType << "\n"
    << "fix tube_wall all wall/gran "
    << model_chain(pair_of(t, engine::kReposeBallast, engine::kReposeCylinder))
    << " mesh n_meshes 1 meshes tube\n";
}

void write_size_classes(std::ostream& d, const engine::ReposeTest& t,
                        const std::vector<std::uint64_t>& primes) {
  const SizeClasses classes = size_classes(t.grading);
  const double density = t.materials[engine::kReposeBallast].density;
  std::string distribution;
  for (std::size_t k = 0; k < classes.sizes.size(); ++k) {
    d << "fix size" << k + 1 << " all particletemplate/sphere " << primes[k] << " atom_type " << kBallastType
      << " density constant " << number(density) << " radius constant " << number(0.5 * classes.sizes[k])
      << "\n";
    distribution.append(" size")
        .append(std::to_string(k + 1))
        .append(" ")
        .append(number(classes.mass_fractions[k]));
  }
  // Weights are mass fractions (fix particledistribution/discrete; the /numberbased variant takes numbers).
  d << "fix sizes all particledistribution/discrete " << primes[classes.sizes.size()] << " "
    << classes.sizes.size() << distribution << "\n";
}

// Per-atom tops, the tops of particles at rest, and the tops of particles under the lifted tube, reduced to
// their maxima; kinetic energy per kilogram, translational plus rotational, as Simulation::kinetic_energy.
void write_measures(std::ostream& d, double tube_radius) {
  d << "compute radius all property/atom radius\n"
    << "variable top atom z+c_radius\n"
    << "variable resting_top atom (vx*vx+vy*vy+vz*vz<" << number(kRestingSpeed * kRestingSpeed)
    << ")*(z+c_radius)\n"
    << "variable under_top atom (x*x+y*y<(" << number(tube_radius) << "+c_radius)^2)*(z+c_radius)\n"
    << "compute top all reduce max v_top\n"
    << "compute resting_top all reduce max v_resting_top\n"
    << "compute under_top all reduce max v_under_top\n"
    << "compute ke all ke\n"
    << "compute rotation all erotate/sphere\n"
    << "variable mass equal mass(all)\n"
    << "variable ke_per_kg equal (c_ke+c_rotation)/(v_mass+1e-300)\n"
    // Every compute a loop's `if` reads is in the thermo line, so it is current after each run.
    << "thermo_style custom step atoms c_ke c_rotation c_top c_resting_top c_under_top\n"
    << "thermo 100000\n"
    << "thermo_modify lost ignore norm no\n";
}

// rain_fill.cpp: batches into a slab two largest sizes high, half a largest size above the highest top,
// each left to fall for the fall time, until the bed (tops of particles at rest) reaches the rim; then
// settled. `if` and `jump SELF` loops as in the LAMMPS manual; a `run` after a fix comes or goes is a full
// one (a `pre no` run there crashes LIGGGHTS 3.8 in Neighbor::decide).
void write_fill(std::ostream& d, const engine::ReposeTest& t, const engine::Scene& scene,
                const DeckSettings& s, const std::vector<std::uint64_t>& batch_primes) {
  const double dt = *scene.time.time_step, largest = engine::largest_size(t.grading);
  const double radius = 0.5 * t.cylinder_diameter;
  const long fall_steps = steps_for(batch_fall_time(*scene.fill, largest, -scene.gravity.z()), dt);
  const long check_steps = steps_for(kCheckInterval, dt);
  d << "variable batch loop 1000000\n"
    << "variable batch_seed index";
  for (std::uint64_t p : batch_primes) d << " " << p;
  d << "\nrun 0\n"
    << "label fill\n"
    << "if \"$(step*dt) > " << number(t.max_fill_time)
    << "\" then \"print 'PEER error fill: the target was not "
    << "reached within " << number(t.max_fill_time) << " s'\" \"jump SELF end\"\n"
    << "variable slab_bottom equal (c_top>0)*c_top+" << number(0.5 * largest) << "\n"
    << "region batch${batch} cylinder z 0 0 " << number(radius) << " ${slab_bottom} $(v_slab_bottom+"
    << number(2.0 * largest) << ") units box\n"
    << "fix insert all insert/pack seed ${batch_seed} distributiontemplate sizes insert_every once "
       "overlapcheck yes "
    << "all_in yes vel constant 0 0 " << number(-scene.fill->drop_speed) << " maxattempt "
    << kPlacementAttempts << " volumefraction_region " << number(s.batch_solid_fraction)
    << " region batch${batch}\n"
    << "run " << fall_steps << "\n"
    << "unfix insert\n"
    << "print \"PEER batch ${batch} atoms $(atoms) bed $(c_resting_top)\"\n"
    << "if \"$(c_resting_top) >= " << number(t.cylinder_height) << "\" then \"jump SELF filled\"\n"
    << "next batch_seed\n"
    << "next batch\n"
    << "jump SELF fill\n"
    << "label filled\n"
    << "run 0\n"
    << "label fill_settle\n"
    << "if \"${ke_per_kg} < " << number(t.fill_settle_kinetic_energy)
    << "\" then \"jump SELF fill_settled\"\n"
    << "if \"$(step*dt) > " << number(t.max_fill_time)
    << "\" then \"print 'PEER error fill: the pack did not "
    << "settle within " << number(t.max_fill_time) << " s (kinetic energy ${ke_per_kg} J/kg)'\" \"jump SELF end\"\n"
    << "run " << check_steps << " pre no post no\n"
    << "jump SELF fill_settle\n"
    << "label fill_settled\n";
}

// repose_test.cpp steps 2-4: strike off the centres above the rim or outside the cylinder, lift until the
// lower rim clears every particle within reach (or by the height plus the radius, with a warning), stop
// the tube there, and settle until static or the settle time is out.
void write_test(std::ostream& d, const engine::ReposeTest& t, double dt, const DeckSettings& s) {
  const double radius = 0.5 * t.cylinder_diameter, v = t.lift_speed;
  const long check_steps = steps_for(kCheckInterval, dt);
  const std::string dump_columns = " id type x y z vx vy vz radius\n";
  d << "region strike cylinder z 0 0 " << number(radius) << " -1 " << number(t.cylinder_height)
    << " side out units box\n"
    << "delete_atoms region strike\n"
    << "dump filled all custom 1 " << s.filled_dump << dump_columns << "run 0\nundump filled\n"
    << "print \"PEER filled time $(step*dt) atoms $(atoms)\"\n"
    << "variable lift_start equal $(step)\n"
    << "variable rim equal " << number(v) << "*(step-v_lift_start)*dt\n"
    << "fix lift all move/mesh mesh tube linear 0 0 " << number(v) << "\n"
    << "run 0\n"
    << "label lift\n"
    << "run " << check_steps << " pre no post no\n"
    << "if \"${rim} > $(c_under_top)\" then \"jump SELF cleared\"\n"
    << "if \"${rim} > " << number(t.cylinder_height + radius)
    << "\" then \"print 'PEER warning the cylinder was "
    << "lifted by its height plus its radius and particles still reach into it'\" \"jump SELF cleared\"\n"
    << "jump SELF lift\n"
    << "label cleared\n"
    << "unfix lift\n"
    << "run 0\n"
    << "print \"PEER cleared time $(step*dt) rim ${rim}\"\n"
    << "variable settle_end equal $(step*dt+" << number(t.max_settle_time) << ")\n"
    << "label settle\n"
    << "if \"${ke_per_kg} < " << number(t.static_kinetic_energy)
    << "\" then \"print 'PEER static 1 ke_per_kg ${ke_per_kg} time $(step*dt)'\" \"jump SELF settled\"\n"
    << "if \"$(step*dt) > ${settle_end}\" then \"print 'PEER static 0 ke_per_kg ${ke_per_kg} time "
       "$(step*dt)'\" "
    << "\"jump SELF settled\"\n"
    << "run " << check_steps << " pre no post no\n"
    << "jump SELF settle\n"
    << "label settled\n"
    << "dump final all custom 1 " << s.final_dump << dump_columns << "run 0\nundump final\n"
    << "label end\n";
}

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The number after `label` in a PEER line ("PEER filled time 1.2 atoms 916"), or 0.
double value_after(const std::vector<std::string>& words, const std::string& label) {
  const auto it = std::find(words.begin(), words.end(), label);
  return it == words.end() || it + 1 == words.end() ? 0.0 : std::atof((it + 1)->c_str());
}

// The deck's own report lines (write_fill and write_test print them).
void read_peer_line(const std::vector<std::string>& words, const std::string& line, LiggghtsLog& log) {
  const std::string& kind = words[1];
  const std::string rest = line.substr(std::min(line.size(), line.find(kind) + kind.size() + 1));
  if (kind == "batch") {
    log.batches = words.size() > 2 ? static_cast<std::size_t>(std::atol(words[2].c_str())) : 0;
    log.inserted_particles = value_after(words, "atoms");
  } else if (kind == "filled") {
    log.filled_particles = static_cast<std::size_t>(value_after(words, "atoms"));
  } else if (kind == "cleared") {
    log.cylinder_clear_time = value_after(words, "time");
  } else if (kind == "static") {
    log.static_reached = words.size() > 2 && words[2] == "1";
    log.final_kinetic_energy_per_mass = value_after(words, "ke_per_kg");
    log.simulated_time = value_after(words, "time");
  } else if (kind == "warning") {
    log.warnings.push_back(rest);
  } else if (kind == "error") {
    log.errors.push_back(rest);
  }
}

}  // namespace

void write_tube_stl(const std::string& path, double radius, double height, const TubeMesh& mesh) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  out.precision(12);
  const double pi = std::numbers::pi, corner = radius / std::cos(pi / mesh.segments);
  out << "solid tube\n";
  for (int i = 0; i < mesh.segments; ++i) {
    const double a0 = 2.0 * pi * i / mesh.segments, a1 = 2.0 * pi * (i + 1) / mesh.segments,
                 mid = 0.5 * (a0 + a1);
    for (int j = 0; j < mesh.rows; ++j) {
      const double z0 = height * j / mesh.rows, z1 = height * (j + 1) / mesh.rows;
      const engine::Vec3 p[4] = {{corner * std::cos(a0), corner * std::sin(a0), z0},
                                 {corner * std::cos(a1), corner * std::sin(a1), z0},
                                 {corner * std::cos(a1), corner * std::sin(a1), z1},
                                 {corner * std::cos(a0), corner * std::sin(a0), z1}};
      for (const auto& tri : {std::array<int, 3>{0, 2, 1}, std::array<int, 3>{0, 3, 2}}) {
        out << "facet normal " << -std::cos(mid) << " " << -std::sin(mid) << " 0\n outer loop\n";
        for (int v : tri) out << "  vertex " << p[v].x() << " " << p[v].y() << " " << p[v].z() << "\n";
        out << " endloop\nendfacet\n";
      }
    }
  }
  out << "endsolid tube\n";
  if (!out) throw std::runtime_error(path + ": cannot be written");
}

SizeClasses size_classes(const engine::Grading& grading) {
  SizeClasses c;
  for (const auto& band : grading.bands) {
    c.sizes.push_back(std::sqrt(band.smallest * band.largest));
    c.mass_fractions.push_back(band.mass_fraction);
  }
  return c;
}

double ballast_batch_solid_fraction(const engine::ReposeTest& t, int batches) {
  const double radius = 0.5 * t.cylinder_diameter, slab = 2.0 * engine::largest_size(t.grading);
  const double pi = std::numbers::pi;
  const std::vector<double> sizes =
      engine::sample_sizes(t.grading, 200000, t.materials[engine::kReposeBallast].density * pi / 6.0, t.seed);
  std::mt19937_64 rng(t.seed * 0x9E3779B97F4A7C15ull + 1);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::size_t next = 0;
  double volume = 0.0;
  for (int b = 0; b < batches && next < sizes.size(); ++b) {
    std::vector<engine::Vec3> centres;
    std::vector<double> radii;
    for (; next < sizes.size(); ++next) {
      const double r = 0.5 * sizes[next], reach = radius - r;
      bool placed = false;
      for (int attempt = 0; attempt < kPlacementAttempts && !placed && reach > 0.0; ++attempt) {
        const double rho = reach * std::sqrt(uniform()), phi = 2.0 * pi * uniform();
        const engine::Vec3 at(rho * std::cos(phi), rho * std::sin(phi), r + (slab - 2.0 * r) * uniform());
        placed = true;
        for (std::size_t k = 0; k < centres.size() && placed; ++k)
          placed = (centres[k] - at).norm() >= r + radii[k];
        if (placed) {
          centres.push_back(at);
          radii.push_back(r);
        }
      }
      if (!placed) break;  // the batch is full; this size opens the next one
      volume += 4.0 / 3.0 * pi * r * r * r;
    }
  }
  return volume / (batches * pi * radius * radius * slab);
}

std::string liggghts_deck(const engine::ReposeTest& t, const DeckSettings& s) {
  check_for_liggghts(t);
  const engine::Scene scene = engine::repose_scene(t);
  const double dt = *scene.time.time_step;
  const double g = scene.gravity.norm();
  const double fall_time = batch_fall_time(*scene.fill, engine::largest_size(t.grading), -scene.gravity.z());
  const std::size_t classes = size_classes(t.grading).sizes.size();
  const std::vector<std::uint64_t> primes =
      seed_primes(s.seed, classes + 1 + static_cast<std::size_t>(t.max_fill_time / fall_time) + 2);
  const std::vector<std::uint64_t> batch_primes(primes.begin() + static_cast<long>(classes) + 1,
                                                primes.end());
  std::ostringstream d;
  d << "# ballast repose test as a LIGGGHTS-PUBLIC 3.8 deck (written by ballast_bench_peer, "
       "bench/liggghts_deck.cpp)\n"
    << "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
    << "units si\n"
    << "region domain block " << number(scene.domain.min.x()) << " " << number(scene.domain.max.x()) << " "
    << number(scene.domain.min.y()) << " " << number(scene.domain.max.y()) << " "
    << number(scene.domain.min.z()) << " " << number(scene.domain.max.z()) << " units box\n"
    << "create_box " << kTypes << " domain\n"
    << "neighbor " << number(*scene.neighbor.skin) << " bin\nneigh_modify delay 0\n";
  write_materials(d, t);
  d << "pair_style gran " << model_chain(pair_of(t, engine::kReposeBallast, engine::kReposeBallast)) << "\n"
    << "pair_coeff * *\n"
    << "timestep " << number(dt) << "\n"
    << "fix gravity all gravity " << number(g) << " vector " << number(scene.gravity.x() / g) << " "
    << number(scene.gravity.y() / g) << " " << number(scene.gravity.z() / g) << "\n";
  write_walls(d, t, s);
  write_size_classes(d, t, primes);
  d << "fix integrate all nve/sphere\n";
  write_measures(d, 0.5 * t.cylinder_diameter);
  write_fill(d, t, scene, s, batch_primes);
  write_test(d, t, dt, s);
  return d.str();
}

LiggghtsLog read_liggghts_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  LiggghtsLog log;
  std::string line;
  while (std::getline(in, line)) {
    const std::vector<std::string> words = split_words(line);
    if (words.empty()) continue;
    unsigned long long steps = 0, atoms = 0;
    if (std::sscanf(line.c_str(), "Loop time of %*g on %*d procs for %llu steps with %llu atoms", &steps,
                    &atoms) == 2) {
      log.steps += steps;
      log.sphere_steps += static_cast<double>(steps) * static_cast<double>(atoms);
    } else if (words[0] == "PEER" && words.size() > 1) {
      read_peer_line(words, line, log);
    } else if (words[0] == "ERROR:" || words[0] == "ERROR") {
      log.errors.push_back(line);
    } else if (words[0] == "WARNING:" &&
               std::find(log.warnings.begin(), log.warnings.end(), line) == log.warnings.end()) {
      log.warnings.push_back(line);
    }
  }
  return log;
}

}  // namespace ballast::bench
