// Peer benchmark: the same repose test in ballast and in LIGGGHTS-PUBLIC 3.8, both heaps measured with
// ballast's rule, side by side per seed, then the codes' means, Welch's t test and TOST (equivalence within
// 1.5 deg for the angle and one mean particle size for H), and the per-core speed ratio. docs/peer.md says
// what the bench does and every way the two codes still differ.
//
//   ballast_bench_peer [--config REPOSE.json] [--seeds 1,2] [--lift-speed V] [--parameters e,mu_s,mu_r]
//                      [--mode together|turns] [--work DIR] [--liggghts PATH]
//                      [--ballast-only|--liggghts-only]
//                      [--csv OUT.csv]
//   ballast_bench_peer --summary STUDY.csv [--config REPOSE.json]   (the comparison per condition of a study)
#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/liggghts_deck.hpp"
#include "bench/peer_summary.hpp"
#include "engine/repose_test.hpp"
#include "scene/particle_dump.hpp"
#include "scene/repose_config.hpp"
#include "scene/repose_result_writer.hpp"
#include "scene/sha256.hpp"

using namespace ballast;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kUsage = R"(usage: ballast_bench_peer [options]

Runs the repose test in ballast (one thread, LIGGGHTS's conventions: rolling_lever effective,
rolling_torque_cap false, secant stiffness, |F_n| limit, tangential spring projected) and in LIGGGHTS (one rank) from one config, measures
both heaps with ballast's rule and prints them per seed, then the means, Welch's t test, TOST (1.5 deg on
the angles, one mean particle size on H) and the per-core speed ratio.
  --config FILE          a repose config (schemas/repose.schema.json); default: issue 16's LIGGGHTS case
                         (spheres of 26.56/35.50/44.72/56.12 mm by mass 0.117/0.350/0.376/0.157, E 5.45e8 Pa,
                         250 x 900 mm tube, 10 mm/s, e 0.72, mu_s 0.56, mu_r 0.27 cdt, floor mu_s 0.52)
  --seeds LIST           comma-separated seeds (default 1,2)
  --lift-speed V         m/s (default the config's)
  --parameters E,MS,MR   restitution, static and rolling friction of ballast-ballast (default the config's)
  --tangential-spring rotate|project   ballast's tangential spring when the contact plane turns:
                         projected (default, LIGGGHTS's) or turned keeping its length (ballast's own
                         default elsewhere, the study of docs/peer.md); docs/peer.md
  --mode together|turns  together (default): both codes at once, each pinned to its own core, the cores
                         swapped every seed; turns: one after the other on the same core
  --work DIR             where decks, logs, dumps and ballast's results go (default peer-work)
  --liggghts PATH        the LIGGGHTS executable (default liggghts, from scripts/setup --peer)
  --ballast-only, --liggghts-only   run one code only
  --csv FILE             append one row per run (code, seed, lift speed, parameters, angles, H, L_i, count,
                         wall time, sphere-steps/s), with a header when the file is new
  --summary FILE         run nothing: the comparison of the runs in a CSV of --csv rows (a leading
                         `condition` column, as bench/peer-study writes, groups them), per condition
)";

// Issue 16's case: the special-grade bands' geometric means with the bands' mass, everything else the
// repose test's defaults; spheres, since LIGGGHTS-PUBLIC has no clumps.
const char* kDefaultConfig = R"json({
  "shape": "sphere",
  "grading": {"sizes": [0.02656, 0.03550, 0.04472, 0.05612], "mass_fractions": [0.117, 0.350, 0.376, 0.157],
              "source": "special-grade ballast bands' geometric means (issue 16)"},
  "youngs_modulus": 5.45e8,
  "cylinder": {"diameter": 0.25, "height": 0.9, "lift_speed": 0.01},
  "parameters": {"restitution": 0.72, "static_friction": 0.56, "rolling_friction": 0.27, "rolling_model": "cdt"}
})json";

enum class Mode { Together, Turns };

struct Options {
  std::optional<std::string> config_path;
  std::vector<long> seeds = {1, 2};
  std::optional<double> lift_speed;
  std::optional<std::vector<double>> parameters;
  Mode mode = Mode::Together;
  std::string work = "peer-work";
  std::string liggghts = "liggghts";
  bool run_ballast = true, run_liggghts = true;
  std::optional<std::string> csv;
  std::optional<std::string> summary;  ///< only summarise this CSV of runs, per condition
  std::string tangential_spring = "project";  ///< LIGGGHTS's; "rotate" is ballast's default elsewhere
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<double> number_list(const std::string& name, const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string cell; std::getline(in, cell, ',');) {
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !std::isfinite(v))
      throw UsageError(name + ": '" + cell + "' is not a number");
    values.push_back(v);
  }
  if (values.empty()) throw UsageError(name + " needs a value");
  return values;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string name = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) throw UsageError(name + " needs a value");
      return argv[++a];
    };
    if (name == "--config") {
      o.config_path = value();
    } else if (name == "--seeds") {
      o.seeds.clear();
      for (double s : number_list(name, value())) {
        if (s < 1 || s != std::floor(s)) throw UsageError("--seeds: seeds are whole numbers >= 1");
        o.seeds.push_back(static_cast<long>(s));
      }
    } else if (name == "--lift-speed") {
      o.lift_speed = number_list(name, value()).at(0);
      if (!(*o.lift_speed > 0.0)) throw UsageError("--lift-speed must be > 0 (m/s)");
    } else if (name == "--tangential-spring") {
      o.tangential_spring = value();
      if (!engine::tangential_spring_from_name(o.tangential_spring))
        throw UsageError("--tangential-spring: rotate or project, not '" + o.tangential_spring + "'");
    } else if (name == "--parameters") {
      o.parameters = number_list(name, value());
      if (o.parameters->size() != 3) throw UsageError("--parameters takes e,mu_s,mu_r");
    } else if (name == "--mode") {
      const std::string m = value();
      if (m != "together" && m != "turns") throw UsageError("--mode: together or turns, not '" + m + "'");
      o.mode = m == "together" ? Mode::Together : Mode::Turns;
    } else if (name == "--work") {
      o.work = value();
    } else if (name == "--liggghts") {
      o.liggghts = value();
    } else if (name == "--ballast-only") {
      o.run_liggghts = false;
    } else if (name == "--liggghts-only") {
      o.run_ballast = false;
    } else if (name == "--csv") {
      o.csv = value();
    } else if (name == "--summary") {
      o.summary = value();
    } else {
      throw UsageError("unknown option '" + name + "'");
    }
  }
  if (!o.run_ballast && !o.run_liggghts)
    throw UsageError("--ballast-only and --liggghts-only exclude each other");
  return o;
}

// ---- The case ----

/// The config as run for one seed: the file's (or the default) with the bench's overrides, and its test.
struct PeerCase {
  json doc;
  scene::ReposeConfig config;
  std::string base_dir;
};

json base_config(const Options& o, std::string& base_dir) {
  if (!o.config_path) return json::parse(kDefaultConfig);
  std::ifstream in(*o.config_path);
  if (!in) throw UsageError("--config: " + *o.config_path + " cannot be read");
  base_dir = fs::path(*o.config_path).parent_path().string();
  return json::parse(in);
}

/// LIGGGHTS-PUBLIC's rolling conventions (rolling_model_cdt.h, rolling_model_epsd*.h) on an interaction's
/// JSON, so that the config ballast runs says them and `ballast repose` on it runs the same test.
void use_liggghts_conventions(json& interaction) {
  interaction["rolling_lever"] = "effective";
  interaction["rolling_torque_cap"] = false;
  interaction["rolling_stiffness_basis"] = "secant";
  interaction["rolling_limit_force"] = "absolute";
}

bool has_discrete_sizes(const engine::Grading& g) {
  for (const auto& band : g.bands) {
    if (band.largest != band.smallest) return false;
  }
  return true;
}

PeerCase make_case(const Options& o, long seed) {
  PeerCase c;
  c.doc = base_config(o, c.base_dir);
  if (!c.doc.contains("shape")) c.doc["shape"] = "sphere";
  c.doc["seed"] = seed;
  c.doc["threads"] = 1;  // the per-core comparison: one ballast thread against one LIGGGHTS rank
  if (o.lift_speed) c.doc["cylinder"]["lift_speed"] = *o.lift_speed;
  if (o.parameters) {
    c.doc["parameters"]["restitution"] = (*o.parameters)[0];
    c.doc["parameters"]["static_friction"] = (*o.parameters)[1];
    c.doc["parameters"]["rolling_friction"] = (*o.parameters)[2];
  }
  use_liggghts_conventions(c.doc["parameters"]);
  if (c.doc.contains("interactions")) {
    for (json& pair : c.doc["interactions"]) use_liggghts_conventions(pair);
  }
  // LIGGGHTS projects the tangential spring onto the new contact plane; ballast's own default turns it
  // keeping its length, which left its heaps a degree steeper (docs/peer.md). The study of docs/peer.md
  // ran with "rotate" and says so.
  c.doc["parameters"]["tangential_spring"] = o.tangential_spring;
  if (c.doc.contains("interactions")) {
    for (json& pair : c.doc["interactions"]) pair["tangential_spring"] = o.tangential_spring;
  }
  const std::string base = c.base_dir.empty() ? "." : c.base_dir;
  c.config = scene::parse_repose_config(c.doc, base);
  // LIGGGHTS takes discrete size classes; a sieve curve becomes its bands' geometric means, for both codes.
  const engine::Grading& grading = c.config.test.grading;
  if (!has_discrete_sizes(grading)) {
    const bench::SizeClasses classes = bench::size_classes(grading);
    c.doc["grading"] = {{"sizes", classes.sizes},
                        {"mass_fractions", classes.mass_fractions},
                        {"source", "geometric means of the bands of " + grading.source}};
    c.config = scene::parse_repose_config(c.doc, base);
  }
  return c;
}

// ---- One run of one code ----

struct Run {
  std::string code;
  long seed = 0;
  int core = -1;
  std::string error;
  engine::HeapMeasurement heap;
  std::size_t particles = 0;  ///< after the strike-off
  std::size_t batches = 0;
  double inserted = 0.0;
  double wall_time = 0.0, sphere_steps = 0.0, simulated_time = 0.0, time_step = 0.0;
  bool static_reached = false;
  double engine_angle_deg = NAN;  ///< ballast: the angle its repose test measured itself
  std::vector<std::string> warnings;
  double speed() const { return wall_time > 0.0 ? sphere_steps / wall_time : 0.0; }
};

void pin_to_core(int core) {
  if (core < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(core, &set);
  sched_setaffinity(0, sizeof set, &set);  // 0: the calling thread (Linux), inherited by what it starts
}

/// The cylinder of the test, for measuring a heap.
scene::HeapPlacement placement_of(const engine::ReposeTest& t) {
  scene::HeapPlacement at;
  at.cylinder_radius = 0.5 * t.cylinder_diameter;
  return at;
}

/// The lone spheres still in a ballast run.
scene::SphereCloud remaining_spheres(const engine::ParticleArrays& bodies) {
  scene::SphereCloud cloud;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies.active[b]) continue;
    cloud.centres.push_back(bodies.position[b]);
    cloud.radii.push_back(bodies.radius[b]);
  }
  return cloud;
}

/// ballast's repose test in this process, on one thread pinned to `core`.
void run_ballast(const PeerCase& c, const fs::path& dir, Run& run) {
  pin_to_core(run.core);
  try {
    std::size_t last_count = 0;
    const engine::ReposeResult r =
        engine::run_repose_test(c.config.test, [&](engine::ReposePhase phase, const engine::Simulation& sim) {
          if (phase == engine::ReposePhase::Fill && sim.particles().size() > last_count) {
            ++run.batches;  // rain_fill reports once after each batch has fallen, and while it settles
            last_count = sim.particles().size();
          }
        });
    run.inserted = static_cast<double>(last_count);
    // Measured by the code that measures LIGGGHTS's heap, from the spheres left: the engine's own
    // measurement also counts the struck-off particles' sizes into the rule's mean size (a 0.05 deg
    // difference in the slope fit on the default case).
    const auto remaining = remaining_spheres(r.final_particles);
    run.heap = scene::measure_sphere_heap(remaining, placement_of(c.config.test), c.config.test.heap_rule);
    run.heap.stray_bodies += r.body_count - remaining.centres.size();  // lost ones
    run.engine_angle_deg = r.heap.angle_of_repose_deg;
    run.particles = r.body_count;
    run.wall_time = r.wall_time;
    run.sphere_steps = r.sphere_steps;
    run.simulated_time = r.simulated_time;
    run.time_step = r.time_step;
    run.static_reached = r.static_reached;
    run.warnings = r.warnings;
    const std::string bytes = c.doc.dump(2);
    scene::write_repose_result((dir / "ballast").string(), r, c.config, bytes, scene::sha256_hex(bytes));
  } catch (const std::exception& e) {
    run.error = e.what();
  }
}

/// Writes the deck and the tube for one seed into `dir`.
void write_liggghts_case(const PeerCase& c, const fs::path& dir, long seed) {
  fs::create_directories(dir);
  const engine::ReposeTest& t = c.config.test;
  bench::write_tube_stl((dir / "tube.stl").string(), 0.5 * t.cylinder_diameter, t.cylinder_height);
  bench::DeckSettings settings;
  settings.seed = static_cast<std::uint64_t>(seed);
  settings.batch_solid_fraction = bench::ballast_batch_solid_fraction(t);
  std::ofstream((dir / "deck.in").string()) << bench::liggghts_deck(t, settings);
}

/// Starts `liggghts -in deck.in` in `dir` on `core`, its screen output to screen.txt; returns its pid.
pid_t start_liggghts(const std::string& executable, const fs::path& dir, int core) {
  const std::string folder = fs::absolute(dir).string(), screen = fs::absolute(dir / "screen.txt").string();
  const char* argv[] = {executable.c_str(), "-in",   "deck.in", "-log",
                        "log.liggghts",     "-echo", "none",    nullptr};
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // The child: only system calls until exec. LIGGGHTS 3.8 writes its mesh report to the screen
  // unconditionally (-screen none crashes it in InputMeshTri), so the screen goes to a file.
  pin_to_core(core);
  if (chdir(folder.c_str()) != 0) _exit(126);
  const int fd = open(screen.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, 1);
    dup2(fd, 2);
  }
  execvp(argv[0], const_cast<char* const*>(argv));
  _exit(127);
}

/// Waits for the LIGGGHTS run and measures its final dump with ballast's rule.
void finish_liggghts(pid_t pid, const PeerCase& c, const fs::path& dir,
                     std::chrono::steady_clock::time_point start, Run& run) {
  int status = 0;
  waitpid(pid, &status, 0);
  run.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  try {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) throw std::runtime_error("could not start liggghts");
    const bench::LiggghtsLog log = bench::read_liggghts_log((dir / "log.liggghts").string());
    run.sphere_steps = log.sphere_steps;
    run.simulated_time = log.simulated_time;
    run.static_reached = log.static_reached;
    run.particles = log.filled_particles;
    run.batches = log.batches;
    run.inserted = log.inserted_particles;
    run.warnings = log.warnings;
    run.time_step = *engine::repose_scene(c.config.test).time.time_step;
    if (!log.errors.empty()) throw std::runtime_error(log.errors.front());
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw std::runtime_error("liggghts failed (see screen.txt)");
    const scene::SphereCloud final_spheres =
        scene::read_sphere_file((dir / "final.dump").string(), scene::ParticleFileFormat::LiggghtsDump);
    run.heap =
        scene::measure_sphere_heap(final_spheres, placement_of(c.config.test), c.config.test.heap_rule);
    // Atoms that left the box are gone from the dump; ballast counts its lost particles as strays too.
    run.heap.stray_bodies +=
        run.particles > final_spheres.centres.size() ? run.particles - final_spheres.centres.size() : 0;
  } catch (const std::exception& e) {
    run.error = e.what();
  }
}

// ---- Printing ----

void print_run(const Run& r) {
  std::printf("seed %-3ld %-8s ", r.seed, r.code.c_str());
  if (!r.error.empty()) {
    std::printf("error: %s\n", r.error.c_str());
    return;
  }
  if (r.heap.heap) {
    std::printf("angle %6.2f deg  slope fit %6.2f deg  H %.4f m  L", r.heap.angle_of_repose_deg,
                r.heap.slope_fit_angle_deg, r.heap.apex_height);
  } else {
    std::printf("no heap (%s)  H %.4f m  L", r.heap.reason.c_str(), r.heap.apex_height);
  }
  for (double l : r.heap.base_radii) std::printf(" %.4f", l);
  std::printf(" m  particles %zu  wall %.1f s  %.2f M sphere-steps/s  core %d\n", r.particles, r.wall_time,
              r.speed() / 1e6, r.core);
  std::printf(
      "         %-8s fill %zu batches (%.0f particles), dt %.4g s, %.2f s simulated, static %s, heap %zu, "
      "strays %zu",
      "", r.batches, r.inserted, r.time_step, r.simulated_time, r.static_reached ? "yes" : "no",
      r.heap.heap_bodies, r.heap.stray_bodies);
  if (std::isfinite(r.engine_angle_deg)) std::printf(", the engine's own angle %.2f deg", r.engine_angle_deg);
  std::printf("\n");
  for (const std::string& w : r.warnings) std::printf("         %-8s warning: %s\n", "", w.c_str());
  std::fflush(stdout);
}

bench::PeerRow row_of(const Run& r) {
  bench::PeerRow row;
  row.code = r.code;
  row.seed = r.seed;
  row.measured = r.error.empty() && r.heap.heap;
  row.angle_deg = r.heap.angle_of_repose_deg;
  row.slope_fit_deg = r.heap.slope_fit_angle_deg;
  row.apex_height = r.heap.apex_height;
  row.sphere_steps_per_s = r.error.empty() ? r.speed() : 0.0;
  return row;
}

/// The number-mean particle size of a grading of size classes (m), the heap rule's unit: H's margin.
double mean_particle_size(const engine::Grading& g) {
  double count = 0.0, sum = 0.0;
  for (const auto& band : g.bands) {
    const double d = std::sqrt(band.smallest * band.largest), n = band.mass_fraction / (d * d * d);
    count += n;
    sum += n * d;
  }
  return count > 0.0 ? sum / count : 0.0;
}

void append_csv(const std::string& path, const PeerCase& c, const Run& r) {
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  const engine::ReposeTest& t = c.config.test;
  const engine::Interaction& p = t.interactions.front();  // ballast-ballast (repose_config.cpp's order)
  if (fresh) {
    out << "code,seed,lift_speed,restitution,static_friction,rolling_friction,angle_of_repose_deg,"
           "slope_fit_angle_deg,apex_height";
    for (int i = 1; i <= t.heap_rule.directions; ++i) out << ",L" << i;
    out << ",particles,wall_time,sphere_steps_per_s\n";
  }
  auto cell = [](double v, bool known) {
    return known && std::isfinite(v) ? std::to_string(v) : std::string();
  };
  const bool ok = r.error.empty() && r.heap.heap;
  out << r.code << "," << r.seed << "," << t.lift_speed << "," << p.restitution << "," << p.static_friction
      << "," << p.rolling_friction << "," << cell(r.heap.angle_of_repose_deg, ok) << ","
      << cell(r.heap.slope_fit_angle_deg, ok) << "," << cell(r.heap.apex_height, ok);
  for (int i = 0; i < t.heap_rule.directions; ++i) {
    out << "," << cell(i < static_cast<int>(r.heap.base_radii.size()) ? r.heap.base_radii[i] : NAN, ok);
  }
  out << "," << r.particles << "," << r.wall_time << "," << r.speed() << "\n";
}

// ---- The seeds ----

std::vector<int> usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cores;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cores;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) cores.push_back(c);
  }
  return cores;
}

/// Runs one seed in the codes asked for; together on two cores, or one after the other on the first.
std::vector<Run> run_seed(const Options& o, long seed, std::size_t index, const std::vector<int>& cores) {
  const PeerCase c = make_case(o, seed);
  const fs::path dir = fs::path(o.work) / ("seed-" + std::to_string(seed));
  fs::create_directories(dir);
  Run ballast, liggghts;
  ballast.code = "ballast";
  liggghts.code = "liggghts";
  ballast.seed = liggghts.seed = seed;
  const bool together = o.mode == Mode::Together && o.run_ballast && o.run_liggghts && cores.size() >= 2;
  const int first = cores.empty() ? -1 : cores[0];
  liggghts.core = together ? cores[index % 2] : first;
  ballast.core = together ? cores[(index + 1) % 2] : first;
  std::optional<pid_t> child;
  auto started = std::chrono::steady_clock::now();
  if (o.run_liggghts) {
    try {
      write_liggghts_case(c, dir / "liggghts", seed);
      started = std::chrono::steady_clock::now();
      child = start_liggghts(o.liggghts, dir / "liggghts", liggghts.core);
    } catch (const std::exception& e) {
      liggghts.error = e.what();
    }
  }
  // Together, ballast runs on its own thread while this one waits for LIGGGHTS, so each wall time ends
  // when its own code does.
  std::thread worker;
  if (o.run_ballast) {
    if (together) {
      worker = std::thread([&] { run_ballast(c, dir, ballast); });
    } else if (child) {
      finish_liggghts(*child, c, dir / "liggghts", started, liggghts);
      child.reset();
    }
  }
  if (child) finish_liggghts(*child, c, dir / "liggghts", started, liggghts);
  if (o.run_ballast && !together) run_ballast(c, dir, ballast);
  if (worker.joinable()) worker.join();
  std::vector<Run> runs;
  if (o.run_ballast) runs.push_back(ballast);
  if (o.run_liggghts) runs.push_back(liggghts);
  for (const Run& r : runs) {
    print_run(r);
    if (o.csv) append_csv(*o.csv, c, r);
  }
  return runs;
}

void print_header(const Options& o) {
  const PeerCase c = make_case(o, o.seeds.front());
  const engine::ReposeTest& t = c.config.test;
  const engine::Interaction& p = t.interactions.front();
  std::printf("peer benchmark: repose test in ballast and LIGGGHTS, %s\n",
              o.mode == Mode::Together ? "together, one core each, cores swapped every seed" : "in turns");
  std::printf(
      "case: %.0f x %.0f mm tube lifted at %.4g m/s, E %.3g Pa, e %.3g, mu_s %.3g, mu_r %.3g %s, floor "
      "mu_s %.3g, sizes",
      t.cylinder_diameter * 1000, t.cylinder_height * 1000, t.lift_speed, t.materials[0].youngs_modulus,
      p.restitution, p.static_friction, p.rolling_friction, engine::rolling_model_name(p.rolling_model),
      t.interactions[1].static_friction);
  for (std::size_t k = 0; k < t.grading.bands.size(); ++k) {
    std::printf(" %.2f mm (%.3f)", t.grading.bands[k].smallest * 1000, t.grading.bands[k].mass_fraction);
  }
  std::printf(
      "\nballast: rolling_lever effective, rolling_torque_cap false (LIGGGHTS's conventions), tangential spring "
      "%s; time step %.4g s; LIGGGHTS batch solid fraction %.3f (ballast's rain-fill rule)\n",
      engine::tangential_spring_name(p.tangential_spring),
      *engine::repose_scene(t).time.time_step, bench::ballast_batch_solid_fraction(t));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--help") == 0 || std::strcmp(argv[a], "-h") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  try {
    const Options o = parse_options(argc, argv);
    const double size_margin = mean_particle_size(make_case(o, 1).config.test.grading);
    if (o.summary) {
      std::printf("peer study %s; H's margin %.4g m (the grading's mean particle size)\n", o.summary->c_str(),
                  size_margin);
      bench::print_study_summary(bench::read_peer_csv(*o.summary), size_margin);
      return 0;
    }
    print_header(o);
    const std::vector<int> cores = usable_cores();
    std::vector<Run> runs;
    bool failed = false;
    for (std::size_t k = 0; k < o.seeds.size(); ++k) {
      for (Run& r : run_seed(o, o.seeds[k], k, cores)) {
        failed = failed || !r.error.empty();
        runs.push_back(std::move(r));
      }
    }
    std::vector<bench::PeerRow> rows;
    for (const Run& r : runs) rows.push_back(row_of(r));
    std::printf("\nsummary (H's margin %.4g m, the grading's mean particle size)\n", size_margin);
    bench::print_peer_comparison(rows, size_margin);
    return failed ? 1 : 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
