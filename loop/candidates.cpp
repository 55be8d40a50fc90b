#include "loop/candidates.hpp"

#include <cmath>
#include <sstream>

#include "loop/observables.hpp"
#include "stats/errors.hpp"

namespace ballast::loop {

using nlohmann::json;

std::vector<Knob> repose_catalogue() {
  // Declared values are the repose schema's defaults; ranges are what a laboratory floor, tube or elevator
  // plausibly gives (a steel or painted floor 0.2-0.8, a dusty PVC tube up to 0.6, an elevator off by half
  // or twice its setting).
  return {
      {"floor friction", "/floor/static_friction", false, 0.52, "", 0.15, 0.9,
       "the heap's foot: H down and L up together"},
      {"tube wall friction", "/cylinder/static_friction", false, 0.0, "", 0.0, 0.6,
       "how the lift drags the pile: a flatter angle against lift speed"},
      {"floor restitution", "/floor/restitution", false, 0.72, "/parameters/restitution", 0.2, 0.95,
       "bouncing at the foot: small at 10 mm/s"},
      {"lift speed factor", "/cylinder/lift_speed", true, 0.01, "", 0.5, 2.0,
       "the actual lift over the declared one: grows with the declared speed"},
  };
}

std::vector<Knob> lateral_catalogue() {
  // Declared values are the lateral schema's defaults. A concrete sleeper's grip on granite lies between a
  // smooth and a rough face; a bed rained in at 0 packs densest and at the ballast's own friction loosest;
  // a jack or actuator off by half or twice its setting. In a small bed the resistance rose 18% from 1 to
  // 2 mm/s (docs/lateral.md), so the speed is a candidate, not a detail.
  return {
      {"sleeper friction", "/sleeper/static_friction", false, 0.56, "/parameters/static_friction", 0.2, 0.9,
       "the sleeper's grip on the stones: the base and crib shares, at 2 mm and on the plateau"},
      {"bed compaction", "/compaction/fill_static_friction", false, 0.1, "", 0.0, 0.56,
       "the friction the bed was rained in at: its density, and the resistance with it"},
      {"push speed factor", "/push/speed", true, 0.001, "", 0.5, 2.0,
       "the actual push over the declared one: the resistance rises with the speed"},
  };
}

std::vector<Knob> model_catalogue(const json& model) {
  std::vector<Knob> out;
  const auto alternative = [&](std::string name, json patch, std::string moves) {
    Knob k;
    k.name = std::move(name);
    k.low = 0.0;
    k.high = 1.0;
    k.alternative = std::move(patch);
    k.moves = std::move(moves);
    out.push_back(std::move(k));
  };
  // The schemas' defaults: ballast_blocky stones, the contact lever, 5.45e8 Pa.
  if (model.value("shape", json("ballast_blocky")) == "sphere") {
    alternative("stone shape: clumps", {{"shape", "ballast_blocky"}},
                "interlocking stones in place of spheres: a steeper heap, a stiffer bed");
  }
  const json parameters = model.value("parameters", json::object());
  const std::string lever = parameters.value("rolling_lever", "contact");
  alternative(std::string("rolling lever: ") + (lever == "contact" ? "effective" : "contact"),
              {{"parameters", {{"rolling_lever", lever == "contact" ? "effective" : "contact"}}}},
              "the rolling torque's lever (LIGGGHTS's effective radius, or EDEM's contact distance): the "
              "rolling friction's reach");
  Knob stiffness{"Young's modulus factor", "/youngs_modulus", true, 5.45e8, "", 0.5, 2.0,
                 "the contacts' overlap under load: small in a heap, large under a sleeper"};
  out.push_back(stiffness);
  return out;
}

std::optional<Knob> jack_loading_knob(const std::vector<double>& plateaus_n, const std::vector<json>& configs) {
  double plateau = 0.0, duration = 0.0;
  for (double p : plateaus_n) plateau += p / static_cast<double>(plateaus_n.size());
  for (const json& config : configs) {
    const json push = config.value("push", json::object());
    if (push.value("control", "displacement") != "displacement") return std::nullopt;
    duration += push.value("distance", 0.01) / push.value("speed", 0.001) / static_cast<double>(configs.size());
  }
  if (!(plateau > 0.0) || !(duration > 0.0)) return std::nullopt;
  const double step = kJackStepFraction * plateau;
  json steps = json::array();
  for (double load = step; load <= 3.0 * plateau * (1.0 + 1e-9); load += step) steps.push_back(load);
  Knob k;
  k.name = "jack loading";
  k.pointer = "/push/control";
  k.moves = "load steps held where a constant speed is declared: the sleeper creeps under each step, then runs away";
  k.low = 0.0;
  k.high = 1.0;
  k.alternative = {{"push", {{"control", "force"}, {"load_steps", steps}, {"step_hold", kJackStepFraction * duration}}}};
  return k;
}

std::vector<Knob> catalogue_of(const scene::MeasuredDataSet& data) {
  if (data.kind != "lateral") return repose_catalogue();
  std::vector<Knob> out = lateral_catalogue();
  std::vector<double> plateaus;
  std::vector<json> configs;
  for (const scene::MeasuredCondition& c : data.conditions) {
    configs.push_back(c.config);
    for (const scene::MeasuredRound& r : c.rounds) {
      try {
        plateaus.push_back(observe_push_curve(r.displacement_m, r.force_n, c.push)[kPlateau]);
      } catch (const stats::InputError&) {
        // A round that cannot be read is refused where the loop reads the data set.
      }
    }
  }
  if (std::optional<Knob> jack = jack_loading_knob(plateaus, configs)) out.push_back(*jack);
  return out;
}

std::vector<Knob> loop_knobs(const scene::MeasuredDataSet& data, const json& model, bool catalogue,
                             bool model_candidates, const std::vector<Knob>& own) {
  std::vector<Knob> out = catalogue ? catalogue_of(data) : std::vector<Knob>{};
  if (model_candidates) {
    const std::vector<Knob> mine = model_catalogue(model);
    out.insert(out.end(), mine.begin(), mine.end());
  }
  out.insert(out.end(), own.begin(), own.end());
  return out;
}

namespace {

// "NAME={PATCH}": a discrete alternative.
Knob parse_alternative(const std::string& text, std::size_t equals) {
  Knob k;
  k.name = text.substr(0, equals);
  try {
    k.alternative = json::parse(text.substr(equals + 1));
  } catch (const json::exception& e) {
    throw stats::InputError("knob '" + k.name + "': the alternative is not JSON (" + e.what() + ")");
  }
  if (!k.alternative.is_object() || k.alternative.empty())
    throw stats::InputError("knob '" + k.name + "': the alternative must be a JSON object, a patch of the config");
  k.low = 0.0;
  k.high = 1.0;
  k.moves = "a user's alternative";
  return k;
}

}  // namespace

Knob parse_knob(const std::string& text) {
  const auto equals = text.find('=');
  if (equals != std::string::npos && equals > 0 && text[0] != '/' && text.compare(equals + 1, 1, "{") == 0)
    return parse_alternative(text, equals);
  if (equals == std::string::npos || equals == 0 || text[0] != '/')
    throw stats::InputError("knob '" + text +
                            "': give POINTER=LOW:HIGH[:DECLARED] (POINTER*= for a factor) or NAME={PATCH}");
  Knob k;
  k.pointer = text.substr(0, equals);
  if (k.pointer.back() == '*') {
    k.scale = true;
    k.pointer.pop_back();
  }
  k.name = k.pointer.substr(1);
  std::vector<double> numbers;
  std::stringstream rest(text.substr(equals + 1));
  for (std::string part; std::getline(rest, part, ':');) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(v))
      throw stats::InputError("knob '" + text + "': '" + part + "' is not a number");
    numbers.push_back(v);
  }
  if (numbers.size() < 2 || numbers.size() > 3 || !(numbers[0] < numbers[1]))
    throw stats::InputError("knob '" + text + "': give LOW:HIGH with LOW < HIGH, and optionally :DECLARED");
  k.low = numbers[0];
  k.high = numbers[1];
  k.declared = k.scale ? 1.0 : numbers.size() == 3 ? numbers[2] : 0.5 * (k.low + k.high);
  k.moves = "a user's knob";
  if (k.scale && k.low <= 0.0) throw stats::InputError("knob '" + text + "': a factor's range must be > 0");
  return k;
}

double declared_value(const Knob& knob, const json& config) {
  if (knob.discrete()) return 0.0;
  if (knob.scale) return 1.0;
  for (const std::string& pointer : {knob.pointer, knob.declared_from}) {
    if (pointer.empty()) continue;
    const json::json_pointer at(pointer);
    if (config.contains(at) && config.at(at).is_number()) return config.at(at).get<double>();
  }
  return knob.declared;
}

json with_knob(const json& config, const Knob& knob, double value) {
  json out = config;
  if (knob.discrete()) {
    if (value != 0.0 && value != 1.0)
      throw stats::InputError("knob " + knob.name + ": an alternative is taken whole (0 or 1), not at " +
                              std::to_string(value));
    if (value == 1.0) out.merge_patch(knob.alternative);
    return out;
  }
  const json::json_pointer at(knob.pointer);
  if (knob.scale) {
    const double base = out.contains(at) && out.at(at).is_number() ? out.at(at).get<double>() : knob.declared;
    out[at] = base * value;
  } else {
    out[at] = value;
  }
  return out;
}

}  // namespace ballast::loop
