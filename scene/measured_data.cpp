#include "scene/measured_data.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "scene/json_fields.hpp"
#include "scene/lateral_config.hpp"
#include "scene/repose_config.hpp"
#include "scene/schemas.hpp"
#include "stats/lab_repose.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

double unit_metres(const std::string& units) {
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  return 1.0;
}

void collect_numbers(const json& value, const std::string& pointer,
                     std::vector<std::pair<std::string, double>>& out) {
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) collect_numbers(item, child_pointer(pointer, key), out);
  } else if (value.is_array()) {
    for (std::size_t k = 0; k < value.size(); ++k) collect_numbers(value[k], child_pointer(pointer, k), out);
  } else if (value.is_number()) {
    out.emplace_back(pointer, value.get<double>());
  }
}

// What sets a condition apart from the others: the fields whose values differ between conditions, with this
// condition's values ("cylinder/lift_speed = 0.1"), or "as declared" when all agree.
std::string difference_name(const json& config, const std::vector<json>& all) {
  const json flat = config.flatten();
  std::map<std::string, std::set<std::string>> values;
  for (const json& other : all) {
    const json f = other.flatten();
    for (const auto& [pointer, value] : f.items()) values[pointer].insert(value.dump());
    for (const auto& [pointer, value] : flat.items()) {
      if (!f.contains(pointer)) values[pointer].insert("(not given)");
    }
  }
  std::ostringstream name;
  for (const auto& [pointer, seen] : values) {
    if (seen.size() < 2 || !flat.contains(pointer)) continue;
    if (name.tellp() > 0) name << ", ";
    name << pointer.substr(1) << " = " << flat.at(pointer).dump();
  }
  return name.tellp() > 0 ? name.str() : "as declared";
}

// A condition's config refused by the repose schema or the engine: the pointer into the test's own
// conditions when it names a field there, else into `declared`.
[[noreturn]] void refuse_condition(const SceneFileError& error, const json& doc, std::size_t entry) {
  const json::json_pointer at(error.pointer());
  const json& patch = doc.at("tests").at(entry).value("conditions", json::object());
  if (!error.pointer().empty() && patch.contains(at)) {
    throw SceneFileError("/tests/" + std::to_string(entry) + "/conditions" + error.pointer(), error.reason());
  }
  throw SceneFileError("/declared" + error.pointer(),
                       error.reason() + " (the condition of test entry " + std::to_string(entry) + ")");
}

// The file's force unit in newtons; lateral rounds need one.
double force_newtons(const json& doc, std::string& force_units) {
  if (!doc.contains("force_units")) throw SceneFileError("/force_units", "required for lateral rounds (N or kN)");
  force_units = doc.at("force_units").get<std::string>();
  return force_units == "kN" ? 1000.0 : 1.0;
}

// A heap in metres; the model measures as many directions as the laboratory did, unless the condition
// says otherwise (`config` gains them). A printed L_bar beyond rounding is a warning of a misprint.
MeasuredHeap read_heap(const json& test, std::size_t entry, double metres, MeasuredDataSet& set, json& config) {
  MeasuredHeap heap;
  heap.entry = entry;
  heap.label = test.value("test", static_cast<int>(entry) + 1);
  heap.height_m = test.at("H").get<double>() * metres;
  for (const json& l : test.at("L")) heap.radii_m.push_back(l.get<double>() * metres);
  const std::size_t directions = heap.radii_m.size();
  if (!config.contains("directions")) config["directions"] = directions;
  if (config.at("directions") != directions) {
    throw SceneFileError("/tests/" + std::to_string(entry) + "/L",
                         std::to_string(directions) + " distances, but the condition measures " +
                             config.at("directions").dump() + " directions");
  }
  if (test.contains("L_bar")) {
    // Printed to two decimals of the file's unit: a difference beyond rounding is a misprint.
    if (auto warning = stats::printed_mean_mismatch(heap.label, test.at("L_bar").get<double>() * metres,
                                                    heap.radii_m, 0.005 * metres, {set.units, metres}))
      set.warnings.push_back(std::move(*warning));
  }
  return heap;
}

// A test's conditions as a whole config: `declared` with its own `conditions` merged over it.
json merged_conditions(const json& declared, const json& test) {
  json config = declared;
  if (test.contains("conditions")) config.merge_patch(test.at("conditions"));
  return config;
}

// A round in metres and newtons, its displacements rising and as many forces; `config` its merged conditions.
MeasuredRound read_round(const json& test, std::size_t entry, json config, double metres, double newtons) {
  const std::string at = "/tests/" + std::to_string(entry);
  MeasuredRound round;
  round.entry = entry;
  round.label = test.value("test", static_cast<int>(entry) + 1);
  round.condition = test.value("condition", "");
  round.notes = test.value("notes", "");
  round.config = std::move(config);
  for (const json& d : test.at("displacement")) round.displacement_m.push_back(d.get<double>() * metres);
  for (const json& f : test.at("force")) round.force_n.push_back(f.get<double>() * newtons);
  if (round.force_n.size() != round.displacement_m.size()) {
    throw SceneFileError(at + "/force", std::to_string(round.force_n.size()) + " forces for " +
                                            std::to_string(round.displacement_m.size()) + " displacements");
  }
  for (std::size_t k = 1; k < round.displacement_m.size(); ++k) {
    if (!(round.displacement_m[k] > round.displacement_m[k - 1]))
      throw SceneFileError(at + "/displacement/" + std::to_string(k), "must exceed the one before (rising)");
  }
  return round;
}

}  // namespace

std::vector<std::pair<std::string, double>> numeric_fields(const json& config) {
  std::vector<std::pair<std::string, double>> out;
  collect_numbers(config, "", out);
  return out;
}

std::string measured_data_kind(const json& doc) {
  const json& tests = doc.at("tests");
  return tests.empty() || !tests.at(0).is_object() ? "repose" : tests.at(0).value("kind", "repose");
}

MeasuredDataSet parse_measured_data(const json& doc, const std::string& base_dir) {
  static const SchemaValidator validator(measured_data_schema_text());
  validator.validate(doc);
  MeasuredDataSet set;
  set.source = doc.value("source", "");
  set.units = doc.at("units").get<std::string>();
  set.synthetic = doc.value("synthetic", json());
  const double metres = unit_metres(set.units);
  const json declared = doc.value("declared", json::object());
  const json& tests = doc.at("tests");
  set.kind = measured_data_kind(doc);
  const bool lateral = set.kind == "lateral";
  double newtons = 1.0;
  if (lateral) newtons = force_newtons(doc, set.force_units);

  std::map<std::string, std::size_t> by_config;  // the merged config's text -> its condition
  for (std::size_t entry = 0; entry < tests.size(); ++entry) {
    const json& test = tests[entry];
    const std::string at = "/tests/" + std::to_string(entry);
    if (test.value("kind", "repose") != set.kind) {
      throw SceneFileError(at + "/kind", "a " + test.value("kind", std::string("repose")) + " test in a data set of " +
                                             set.kind + " tests (the first test's kind): a data set holds one kind");
    }
    json config = merged_conditions(declared, test);
    MeasuredHeap heap;
    MeasuredRound round;
    if (lateral) {
      round = read_round(test, entry, config, metres, newtons);
    } else {
      heap = read_heap(test, entry, metres, set, config);
    }
    const std::string key = config.dump();
    auto found = by_config.find(key);
    if (found == by_config.end()) {
      MeasuredCondition condition;
      try {
        if (lateral) {
          condition.push = parse_lateral_config(config, base_dir).test.push;
        } else {
          parse_repose_config(config, base_dir);
        }
      } catch (const SceneFileError& error) {
        refuse_condition(error, doc, entry);
      }
      found = by_config.emplace(key, set.conditions.size()).first;
      condition.kind = set.kind;
      condition.config = config;
      condition.name = test.value("condition", "");
      set.conditions.push_back(std::move(condition));
    }
    MeasuredCondition& condition = set.conditions[found->second];
    if (lateral) {
      condition.rounds.push_back(std::move(round));
    } else {
      condition.heaps.push_back(std::move(heap));
    }
  }
  std::vector<json> configs;
  for (const MeasuredCondition& c : set.conditions) configs.push_back(c.config);
  for (MeasuredCondition& c : set.conditions) {
    if (c.name.empty()) c.name = difference_name(c.config, configs);
    if (c.test_count() < 2) {
      set.warnings.push_back("condition '" + c.name +
                             "' has a single test: its own scatter is unknown, and the " +
                             "residual's noise is taken from the other conditions' pooled scatter");
    }
  }
  return set;
}

MeasuredDataSet read_measured_data(const std::string& path) {
  return parse_measured_data(parse_json_bytes(read_bytes(path)), std::filesystem::path(path).parent_path().string());
}

MeasuredRounds parse_measured_rounds(const json& doc, const std::string& base_dir) {
  static const SchemaValidator validator(measured_data_schema_text());
  validator.validate(doc);
  MeasuredRounds set;
  set.source = doc.value("source", "");
  set.units = doc.at("units").get<std::string>();
  const double metres = unit_metres(set.units), newtons = force_newtons(doc, set.force_units);
  const json declared = doc.value("declared", json::object());
  const json& tests = doc.at("tests");
  for (std::size_t entry = 0; entry < tests.size(); ++entry) {
    const json& test = tests[entry];
    if (test.value("kind", "repose") != "lateral") {
      throw SceneFileError("/tests/" + std::to_string(entry) + "/kind",
                           "a repose test: only lateral rounds are compared with a lateral curve");
    }
    MeasuredRound round = read_round(test, entry, merged_conditions(declared, test), metres, newtons);
    try {
      (void)parse_lateral_config(round.config, base_dir);
    } catch (const SceneFileError& error) {
      refuse_condition(error, doc, entry);
    }
    set.rounds.push_back(std::move(round));
  }
  return set;
}

MeasuredRounds read_measured_rounds(const std::string& path) {
  return parse_measured_rounds(parse_json_bytes(read_bytes(path)), std::filesystem::path(path).parent_path().string());
}

}  // namespace ballast::scene
