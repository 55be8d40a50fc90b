// Lateral resistance benchmark: the same bed at several sizes (every length of the bed and the sleeper
// multiplied by a scale, the stones unchanged, so the particle count grows about as the scale cubed), each
// run whole in a child process so that its peak memory is its own. Prints the time to prepare each bed, to
// let it settle and to push it, the wall time per millimetre of push, the sphere-steps per second of the
// push, its cost per sphere-step against the smallest bed's (1.00 when the cost does not grow with the bed),
// and the peak resident memory.
//
//   ballast_bench_lateral [--config FILE] [--scales 1,1.5,2] [--threads N]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "engine/lateral_test.hpp"
#include "scene/lateral_config.hpp"

using namespace ballast;

namespace {

struct Options {
  std::string config = std::string(BALLAST_SOURCE_DIR) + "/examples/lateral_small.json";
  std::vector<double> scales{1.0, 1.5, 2.0};
  int threads = 2;
};

struct Figures {
  double clumps = 0, spheres = 0, prepare = 0, settle = 0, push = 0, push_mm = 0, push_rate = 0, plateau = 0;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--config" && has_value) {
      o.config = argv[++i];
    } else if (a == "--threads" && has_value) {
      o.threads = std::atoi(argv[++i]);
    } else if (a == "--scales" && has_value) {
      o.scales.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) o.scales.push_back(std::atof(item.c_str()));
    } else {
      std::fprintf(stderr, "usage: ballast_bench_lateral [--config FILE] [--scales 1,1.5,2] [--threads N]\n");
      std::exit(a == "--help" ? 0 : 2);
    }
  }
  return o;
}

// The bed and sleeper of `test` grown by `s` (the sleeper's mass as its volume).
void scale_bed(engine::LateralTest& t, double s) {
  t.sleeper.length *= s, t.sleeper.base_width *= s, t.sleeper.top_width *= s, t.sleeper.height *= s;
  t.sleeper.mass *= s * s * s;
  t.bed.sleeper_spacing *= s, t.bed.depth_under_sleeper *= s, t.bed.shoulder_width *= s;
  t.bed.shoulder_height *= s;
  t.max_particles = 1e7;
}

Figures run_one(const Options& o, double scale) {
  scene::LateralConfigFile file = scene::read_lateral_config(o.config);
  engine::LateralTest& t = file.config.test;
  scale_bed(t, scale);
  t.threads = o.threads;
  const engine::LateralResult r = engine::run_lateral_test(t);
  Figures f;
  f.clumps = static_cast<double>(r.body_count);
  f.spheres = static_cast<double>(r.sphere_count);
  f.prepare = r.fill_wall_time, f.settle = r.settle_wall_time, f.push = r.push_wall_time;
  f.push_mm = r.push_wall_time / (t.push.distance * 1000.0);
  const double push_steps = (r.simulated_time - r.push_start_time) / r.time_step;
  f.push_rate = push_steps * f.spheres / r.push_wall_time;
  f.plateau = r.plateau;
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::printf("lateral bench: %s, %d thread(s)\n", o.config.c_str(), o.threads);
  std::printf("%6s %8s %9s %10s %9s %9s %9s %12s %14s %9s %8s\n", "scale", "clumps", "spheres", "prepare_s",
              "settle_s", "push_s", "s_per_mm", "Msph-step/s", "cost_vs_first", "peak_MB", "plateau_N");
  double first_cost = 0.0;
  for (double scale : o.scales) {
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) return 1;
    const pid_t child = fork();
    if (child == 0) {
      close(pipe_fd[0]);
      const Figures f = run_one(o, scale);
      if (write(pipe_fd[1], &f, sizeof f) != static_cast<ssize_t>(sizeof f)) _exit(1);
      _exit(0);
    }
    close(pipe_fd[1]);
    Figures f;
    const bool read_all = read(pipe_fd[0], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
    close(pipe_fd[0]);
    int status = 0;
    struct rusage usage {};
    wait4(child, &status, 0, &usage);
    if (!read_all || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::printf("%6.2f  the run failed (status %d)\n", scale, status);
      continue;
    }
    const double cost = 1.0 / f.push_rate;  // s per sphere-step
    if (first_cost == 0.0) first_cost = cost;
    std::printf("%6.2f %8.0f %9.0f %10.1f %9.1f %9.1f %9.2f %12.2f %14.2f %9.1f %8.1f\n", scale, f.clumps, f.spheres,
                f.prepare, f.settle, f.push, f.push_mm, f.push_rate / 1e6, cost / first_cost,
                static_cast<double>(usage.ru_maxrss) / 1024.0, f.plateau);
    std::fflush(stdout);
  }
  return 0;
}
