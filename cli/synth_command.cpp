// `ballast synth`: a measured data set made by the engine (heaps, or lateral rounds), with fields set away
// from what it declares, read as a laboratory reads its tests: for testing the loop and planning a
// laboratory's tests.
#include <cmath>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/local_runs.hpp"
#include "engine/simulation.hpp"
#include "loop/lateral_rounds.hpp"
#include "loop/observables.hpp"

namespace ballast::cli {

using nlohmann::json;

namespace {

// What synth writes and how it reads each run as a laboratory would.
struct SynthOptions {
  std::string test = "repose";  ///< or "lateral"
  std::string units = "cm", force_units = "N";
  double rounding = 0.5;        ///< of a length (repose) or a force (lateral), in the file's unit; 0: none
  double read_every = 0.5;      ///< lateral: a reading every this many `units` of displacement
  bool units_given = false;
};

double unit_metres(const std::string& units) { return units == "cm" ? 0.01 : units == "mm" ? 0.001 : 1.0; }

// v to the nearest multiple of `to`; for a step of 1/n (0.1, 0.5) as v n rounded over n, so that 27.2 is
// written 27.2 and not 27.200000000000003.
double rounded(double v, double to) {
  if (!(to > 0.0)) return v;
  const double per_unit = std::round(1.0 / to);
  if (per_unit >= 1.0 && std::abs(per_unit * to - 1.0) < 1e-12) return std::round(v * per_unit) / per_unit;
  return std::round(v / to) * to;
}

// One heap's test entry, its readings rounded.
json heap_test(const LocalHeap& heap, const SynthOptions& o) {
  const double metres = unit_metres(o.units);
  json l = json::array();
  for (double r : heap.radii_m) l.push_back(rounded(r / metres, o.rounding));
  return {{"H", rounded(heap.height_m / metres, o.rounding)}, {"L", l}};
}

// One push's round: the curve read every `read_every` of displacement over the span it covers (interpolated
// between the samples), forces rounded.
json round_test(const LocalPush& push, const SynthOptions& o) {
  const std::vector<engine::LateralSample> curve = loop::push_curve(push.displacement_m, push.force_n);
  const double metres = unit_metres(o.units), newtons = o.force_units == "kN" ? 1000.0 : 1.0;
  json d = json::array(), f = json::array();
  for (int k = 1; !curve.empty() && k * o.read_every * metres <= curve.back().displacement; ++k) {
    const double at = k * o.read_every;
    const std::optional<double> force = loop::curve_force_at(curve, at * metres);
    if (!force) continue;  // before the first sample
    d.push_back(at);
    f.push_back(rounded(*force / newtons, o.rounding));
  }
  return {{"kind", "lateral"}, {"displacement", d}, {"force", f}};
}

}  // namespace

int synth_command(const std::vector<std::string>& args) {
  std::optional<std::string> out_path;
  json declared = json::object(), actual = json::object(), model = json::object();
  std::vector<json> conditions;
  int replicates = 5, first_seed = 1001, jobs = default_jobs();
  SynthOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 == args.size()) throw UsageError("synth: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--declared") {
      declared = json_argument(value(), "--declared");
    } else if (a == "--condition") {
      conditions.push_back(json_argument(value(), "--condition"));
    } else if (a == "--actual") {
      actual = json_argument(value(), "--actual");
    } else if (a == "--model") {
      model = json_argument(value(), "--model");
    } else if (a == "--test") {
      o.test = value();
      if (o.test != "repose" && o.test != "lateral") throw UsageError("synth: --test is repose or lateral");
    } else if (a == "--replicates") {
      replicates = parse_whole("--replicates", value(), 1, 1000000);
    } else if (a == "--first-seed") {
      first_seed = parse_whole("--first-seed", value(), 0, 1000000);
    } else if (a == "--units") {
      o.units = value();
      o.units_given = true;
      if (o.units != "m" && o.units != "cm" && o.units != "mm") throw UsageError("synth: --units is m, cm or mm");
    } else if (a == "--force-units") {
      o.force_units = value();
      if (o.force_units != "N" && o.force_units != "kN") throw UsageError("synth: --force-units is N or kN");
    } else if (a == "--round") {
      o.rounding = parse_number("--round", value());
      if (o.rounding < 0.0) throw UsageError("synth: --round must be >= 0");
    } else if (a == "--read-every") {
      o.read_every = parse_number("--read-every", value());
      if (!(o.read_every > 0.0)) throw UsageError("synth: --read-every must be > 0");
    } else if (a == "--jobs") {
      jobs = parse_whole("--jobs", value(), 1, 1000000);
    } else if (a == "--out") {
      out_path = value();
    } else {
      throw UsageError("synth: unknown option '" + a + "'");
    }
  }
  if (!out_path) throw UsageError("synth needs --out DATA.json");
  const bool lateral = o.test == "lateral";
  if (lateral && !o.units_given) o.units = "mm";  // a round's displacements, as field crews read them
  if (conditions.empty()) conditions.push_back(json::object());

  // The runs: the model, the declared conditions, each condition, then what the laboratory did not
  // declare, then the seed.
  std::vector<json> configs;
  std::vector<std::size_t> condition_of;
  std::vector<std::uint64_t> seeds;
  for (std::size_t c = 0; c < conditions.size(); ++c) {
    for (int k = 0; k < replicates; ++k) {
      json config = model;
      config.merge_patch(declared);
      config.merge_patch(conditions[c]);
      config.merge_patch(actual);
      const std::uint64_t seed = static_cast<std::uint64_t>(first_seed) + configs.size();
      config["seed"] = seed;
      configs.push_back(config);
      condition_of.push_back(c);
      seeds.push_back(seed);
    }
  }
  std::cerr << "synth: " << conditions.size() << " condition(s) x " << replicates
            << " replicates = " << configs.size() << " " << o.test << " runs on " << jobs << " thread(s)\n";
  json tests = json::array();
  std::size_t without = 0;
  const auto add = [&](std::size_t k, json test) {
    test["test"] = tests.size() + 1;
    if (!conditions[condition_of[k]].empty()) test["conditions"] = conditions[condition_of[k]];
    tests.push_back(std::move(test));
  };
  if (lateral) {
    const std::vector<LocalPush> pushes = run_lateral_configs(configs, ".", jobs);
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      if (pushes[k].pushed) {
        add(k, round_test(pushes[k], o));
      } else {
        ++without;
      }
    }
  } else {
    const std::vector<LocalHeap> heaps = run_repose_configs(configs, ".", jobs);
    for (std::size_t k = 0; k < heaps.size(); ++k) {
      if (heaps[k].heap) {
        add(k, heap_test(heaps[k], o));
      } else {
        ++without;
      }
    }
  }
  if (tests.empty()) throw SceneInputError(lateral ? "synth: no run finished its push" : "synth: no run made a heap");
  json synthetic = {{"model", model},
                    {"actual", actual},
                    {"seeds", seeds},
                    {"rounding", o.rounding},
                    {lateral ? "runs_without_push" : "runs_without_heap", without},
                    {"engine_version", engine::engine_version()}};
  if (lateral) synthetic["read_every"] = o.read_every;
  json doc = {{"units", o.units},
              {"source", "ballast synth: engine-made " + std::string(lateral ? "lateral rounds" : "heaps") + " (" +
                             std::string(engine::engine_version()) + ")"},
              {"declared", declared},
              {"tests", tests},
              {"synthetic", synthetic}};
  if (lateral) doc["force_units"] = o.force_units;
  write_json(*out_path, doc);
  std::cout << *out_path << "\n";
  return kExitOk;
}

}  // namespace ballast::cli
