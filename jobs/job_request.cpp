#include "jobs/job_request.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "jobs/data_folder.hpp"
#include "jobs/errors.hpp"
#include "loop/candidates.hpp"
#include "loop/predictions.hpp"
#include "scene/measured_data.hpp"
#include "scene/json_fields.hpp"
#include "scene/lateral_config.hpp"
#include "scene/repose_config.hpp"
#include "stats/errors.hpp"
#include "stats/lab_repose.hpp"

namespace ballast::jobs {

using nlohmann::json;

namespace {

// The seed paper's optimum: the parameters a repose or verification job runs with when given none.
const json kDefaultParameters = {{"restitution", 0.72}, {"static_friction", 0.56}, {"rolling_friction", 0.27}};

// Table 1 of the seed paper: the factor limits of the calibration.
const json kDefaultFactors = json::array({
    {{"letter", "A"}, {"parameter", "restitution"}, {"low", 0.5}, {"high", 1.0}},
    {{"letter", "B"}, {"parameter", "static_friction"}, {"low", 0.5}, {"high", 1.0}},
    {{"letter", "C"}, {"parameter", "rolling_friction"}, {"low", 0.0}, {"high", 0.3}},
});

json with_defaults(const json& given, const json& defaults) {
  json out = defaults;
  if (given.is_object()) {
    for (const auto& [key, value] : given.items()) out[key] = value;
  }
  return out;
}

/// The lab data set summarised (Eqs. 2-7): the target is its mean within its standard error.
TargetSpec lab_target(const json& lab) {
  const std::string units = lab.at("units").get<std::string>();
  const double metres = units == "mm" ? 0.001 : units == "cm" ? 0.01 : 1.0;
  std::vector<stats::ReposeHeap> heaps;
  for (const json& test : lab.at("tests")) {
    stats::ReposeHeap heap;
    heap.height_m = test.at("H").get<double>() * metres;
    for (const json& l : test.at("L")) heap.radii_m.push_back(l.get<double>() * metres);
    heaps.push_back(heap);
  }
  try {
    const stats::ReposeSummary s = stats::summarise_repose_tests(heaps, 0.005 * metres + 1e-12);
    TargetSpec target;
    target.mean_deg = s.mean_deg;
    target.tolerance_deg = s.se_deg;
    target.lab_angles_deg = s.alpha_deg;
    target.lab_sd_deg = s.sd_deg;
    target.source = "lab";
    if (!(s.sd_deg > 0.0)) throw RequestError("/lab/tests", "the lab angles are all equal: no spread to test against");
    return target;
  } catch (const stats::InputError& error) {
    throw RequestError("/lab", error.what());
  }
}

/// Builds the whole test (materials, shapes, grading) once at submission, so that a bad config is a 400 now
/// rather than fifteen failed runs later; STL names are looked up in `stl_dir`.
void build_repose(const json& repose, const std::filesystem::path& stl_dir) {
  try {
    (void)scene::parse_repose_config(repose, stl_dir.string());
  } catch (const scene::SceneFileError& error) {
    throw RequestError("/repose" + error.pointer(), error.reason());
  } catch (const std::exception& error) {
    throw RequestError("/repose", error.what());
  }
}

/// Measured lateral rounds checked whole at submission, as `ballast lateral --measured` reads them.
void build_measured_rounds(const json& measured, const std::filesystem::path& stl_dir) {
  try {
    (void)scene::parse_measured_rounds(measured, stl_dir.string());
  } catch (const scene::SceneFileError& error) {
    throw RequestError("/measured" + error.pointer(), error.reason());
  }
}

/// A lateral config built whole at submission, as build_repose does for a repose config.
void build_lateral(const json& lateral, const std::filesystem::path& stl_dir) {
  try {
    (void)scene::parse_lateral_config(lateral, stl_dir.string());
  } catch (const scene::SceneFileError& error) {
    throw RequestError("/lateral" + error.pointer(), error.reason());
  } catch (const std::exception& error) {
    throw RequestError("/lateral", error.what());
  }
}

void check_repose(const json& repose) {
  check_file_names(repose, "/repose");
  // A config that names files is built by check_request_files, which knows the server's STL folder; opening
  // them here, relative to the working folder, would let a request read any file on the machine.
  if (scene::repose_config_files(repose).empty()) build_repose(repose, std::filesystem::path());
}

json parameters_of(const json& doc) {
  json parameters = kDefaultParameters;
  if (doc.contains("repose") && doc["repose"].contains("parameters")) {
    parameters = with_defaults(doc["repose"]["parameters"], parameters);
  }
  if (doc.contains("lateral") && doc["lateral"].contains("parameters")) {
    parameters = with_defaults(doc["lateral"]["parameters"], parameters);
  }
  if (doc.contains("parameters")) parameters = with_defaults(doc["parameters"], parameters);
  return parameters;
}

// The parts of a measured data set that hold config fields (repose or lateral), with their pointers in the
// request, whose field `at` holds the set ("/data", "/measured").
std::vector<std::pair<json, std::string>> data_set_configs(const json& data, const std::string& at) {
  std::vector<std::pair<json, std::string>> parts;
  if (data.contains("declared")) parts.emplace_back(data["declared"], at + "/declared");
  // Read before the data set's schema is checked (build_data_set): 'tests' may be anything here, and
  // operator[] on a number or a string would throw json's type_error, a 500.
  const json tests = data.value("tests", json::array());
  if (!tests.is_array()) return parts;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    if (tests[i].contains("conditions"))
      parts.emplace_back(tests[i]["conditions"], at + "/tests/" + std::to_string(i) + "/conditions");
  }
  return parts;
}

// Checks the STL names of a data set's configs for form; whether any names a file, so that the set is built
// by check_request_files, which knows the server's STL folder (opening them from the working folder could
// read any file).
bool checked_file_names(const json& data, const std::string& at) {
  bool names_files = false;
  for (const auto& [config, pointer] : data_set_configs(data, at)) {
    check_file_names(config, pointer);
    names_files = names_files || !scene::repose_config_files(config).empty();
  }
  return names_files;
}

void build_data_set(const json& data, const std::filesystem::path& stl_dir) {
  try {
    // Parsed, and every test readable as the loop reads it (a round covers its readings' stretches).
    (void)loop::loop_input(scene::parse_measured_data(data, stl_dir.string()), {});
  } catch (const scene::SceneFileError& error) {
    throw RequestError("/data" + error.pointer(), error.reason());
  }
}

// A loop's own fields, checked as `ballast loop` checks its options: the data set parsed, the knobs read.
void normalise_loop(const json& doc, JobRequest& r, json& full) {
  if (doc.contains("calibration_job") && (doc.contains("parameters") || doc.contains("repose"))) {
    throw RequestError("/calibration_job", "give either a calibration job, whose optimum and repose config are the "
                                           "model, or 'parameters' and 'repose', not both");
  }
  if (doc.contains("calibration_job")) full["calibration_job"] = doc["calibration_job"];  // resolved at submission
  if (doc.contains("calibration")) full["calibration"] = doc["calibration"];  // where a resolved model came from
  // A resolved calibration's surface gradient (with_calibration_model), read back from the stored request.
  if (doc.contains("free_surface")) {
    const json& gradient = doc["free_surface"].is_object() ? doc["free_surface"].value("gradient", json()) : json();
    if (!gradient.is_object()) throw RequestError("/free_surface/gradient", "must be an object of numbers by pointer");
    for (const auto& [pointer, value] : gradient.items()) {
      if (!value.is_number() || !std::isfinite(value.get<double>()))
        throw RequestError("/free_surface/gradient" + scene::child_pointer("", pointer), "must be a finite number");
    }
    full["free_surface"] = doc["free_surface"];
  }
  const json data = doc.at("data");
  if (!checked_file_names(data, "/data")) build_data_set(data, "");
  const auto knob_list = [&](const char* field) {
    json list = doc.value(field, json::array());
    for (std::size_t i = 0; i < list.size(); ++i) {
      try {
        (void)loop::parse_knob(list[i].get<std::string>());
      } catch (const stats::InputError& error) {
        throw RequestError(std::string("/") + field + "/" + std::to_string(i), error.what());
      }
    }
    return list;
  };
  full["parameters"] = r.parameters;
  full["data"] = data;
  if (doc.contains("lateral")) full["lateral"] = r.lateral;  // the model's own lateral fields, for lateral data
  full["seeds"] = doc.value("seeds", 6);
  full["first_seed"] = doc.value("first_seed", 1);
  full["alpha"] = doc.value("alpha", 0.05);
  full["catalogue"] = doc.value("catalogue", true);
  full["model_candidates"] = doc.value("model_candidates", false);
  full["knobs"] = knob_list("knobs");
  full["free"] = knob_list("free");
}

}  // namespace

JobRequest normalise_request(const json& doc) {
  JobRequest r;
  const auto kind = parse_kind(doc.at("kind").get<std::string>());
  if (!kind) throw RequestError("/kind", "unknown job kind");
  r.kind = *kind;
  r.name = doc.value("name", std::string(kind_name(r.kind)));
  r.priority = doc.value("priority", std::int64_t{0});
  r.repose = doc.value("repose", json::object());
  r.parameters = parameters_of(doc);
  // The runs' parameters live in "parameters"; the shared repose config keeps the rest.
  r.repose.erase("parameters");
  r.lateral = doc.value("lateral", json::object());
  r.lateral.erase("parameters");
  check_repose(run_config(r, r.parameters, base_seed(r)));

  json full = {{"kind", kind_name(r.kind)}, {"name", r.name}, {"priority", r.priority}, {"repose", r.repose}};
  if (r.kind == JobKind::Repose) {
    full["parameters"] = r.parameters;
  }
  if (r.kind == JobKind::Lateral || (r.kind == JobKind::Calibration && doc.contains("lateral"))) {
    const json config = lateral_run_config(r, r.parameters, base_seed(r));
    check_file_names(config, "/lateral");
    // As for a repose config: one that names files is built against the server's STL folder.
    if (scene::repose_config_files(config).empty()) build_lateral(config, std::filesystem::path());
    full["lateral"] = r.lateral;
    if (doc.contains("measured")) {
      r.measured = doc.at("measured");
      if (!checked_file_names(r.measured, "/measured")) build_measured_rounds(r.measured, std::filesystem::path());
      full["measured"] = r.measured;
    }
  } else if (doc.contains("measured")) {
    throw RequestError("/measured", "measured lateral rounds need a lateral test to compare with ('lateral')");
  }
  if (r.kind == JobKind::Lateral) {
    full.erase("repose");
    full["parameters"] = r.parameters;
  }
  if (r.kind == JobKind::Verification || r.kind == JobKind::Calibration) {
    if (doc.contains("lab") && doc.contains("target")) {
      throw RequestError("/target", "give either 'target' or 'lab', not both");
    }
    if (doc.contains("lab")) {
      r.target = lab_target(doc["lab"]);
      full["lab"] = doc["lab"];
    } else {
      const json target = doc.value("target", json::object());
      r.target.mean_deg = target.value("mean_deg", 39.78);
      r.target.tolerance_deg = target.value("tolerance_deg", 1.27);
      r.target.source = "target";
    }
    full["target"] = {{"mean_deg", r.target.mean_deg}, {"tolerance_deg", r.target.tolerance_deg},
                      {"source", r.target.source}};
    const json v = r.kind == JobKind::Verification ? doc : doc.value("verification", json::object());
    const std::string prefix = r.kind == JobKind::Verification ? "" : "/verification";
    r.verification.repeats = v.value("repeats", 3);
    // Equivalence within the lab's own scatter is the question a calibration can answer with three runs;
    // without raw lab data the band's half-width is the margin on offer.
    r.verification.margin_deg = v.value("equivalence_margin_deg", r.target.lab_sd_deg.value_or(r.target.tolerance_deg));
    r.verification.alpha = v.value("alpha", 0.05);
    r.verification.confidence = v.value("confidence", 0.95);
    if (!(r.verification.margin_deg > 0.0))
      throw RequestError(prefix + "/equivalence_margin_deg", "must be greater than 0");
    const json vjson = {{"repeats", r.verification.repeats},
                        {"equivalence_margin_deg", r.verification.margin_deg},
                        {"alpha", r.verification.alpha},
                        {"confidence", r.verification.confidence}};
    if (r.kind == JobKind::Verification) {
      if (r.verification.repeats < 2) throw RequestError("/repeats", "a t test needs at least 2 runs");
      full["parameters"] = r.parameters;
      for (const auto& [key, value] : vjson.items()) full[key] = value;
    } else {
      full["verification"] = vjson;
      if (r.verification.repeats == 1) throw RequestError("/verification/repeats", "a t test needs at least 2 runs (or 0 for none)");
    }
  }
  if (r.kind == JobKind::Loop) normalise_loop(doc, r, full);
  if (r.kind == JobKind::Calibration) {
    const json factors = doc.value("factors", kDefaultFactors);
    std::set<std::string> seen;
    for (std::size_t i = 0; i < factors.size(); ++i) {
      const std::string p = "/factors/" + std::to_string(i);
      FactorSpec f;
      f.letter = factors[i].value("letter", std::string(1, static_cast<char>('A' + i)));
      if (f.letter != std::string(1, static_cast<char>('A' + i)))
        throw RequestError(p + "/letter", "factors are lettered A, B, C, ... in order: expected '" +
                                              std::string(1, static_cast<char>('A' + i)) + "'");
      f.parameter = factors[i].at("parameter").get<std::string>();
      f.low = factors[i].at("low").get<double>();
      f.high = factors[i].at("high").get<double>();
      if (!seen.insert(f.parameter).second) throw RequestError(p + "/parameter", "'" + f.parameter + "' is a factor twice");
      if (!(f.low < f.high)) throw RequestError(p + "/high", "must be greater than low");
      if (f.parameter == "restitution" && !(f.low > 0.0 && f.high <= 1.0))
        throw RequestError(p, "restitution limits must lie in (0, 1]");
      r.factors.push_back(f);
    }
    json design = with_defaults(doc.value("design", json::object()),
                                {{"type", "bbd"}, {"center_points", 3}, {"replicates", 1}, {"seed", 1}});
    const std::string type = design["type"].get<std::string>();
    if (type == "bbd" && (r.factors.size() < 3 || r.factors.size() > 7))
      throw RequestError("/design/type", "a Box-Behnken design needs 3 to 7 factors, not " + std::to_string(r.factors.size()));
    if (type == "ccd" && !design.contains("ccd")) design["ccd"] = "face-centred";
    if (type == "factorial" && !design.contains("levels")) design["levels"] = 3;
    json selection = with_defaults(doc.value("selection", json::object()),
                                   {{"method", "backward"}, {"alpha", 0.1}, {"candidates", "quadratic"}, {"hierarchy", true}});
    json factor_json = json::array();
    for (const FactorSpec& f : r.factors)
      factor_json.push_back({{"letter", f.letter}, {"parameter", f.parameter}, {"low", f.low}, {"high", f.high}});
    full["factors"] = factor_json;
    full["design"] = design;
    full["selection"] = selection;
    // Parameters not among the factors are held at these values in every run.
    full["parameters"] = r.parameters;
  }
  r.full = full;
  return r;
}

void check_request_files(const JobRequest& request, const std::filesystem::path& stl_dir) {
  // A data set's configs' files must be in DATA/stl/; whether any names one, so the set is built against it.
  const auto files_in_stl = [&](const json& data, const std::string& at) {
    bool names_files = false;
    for (const auto& [config, pointer] : data_set_configs(data, at)) {
      check_files_in(config, stl_dir, pointer);
      names_files = names_files || !scene::repose_config_files(config).empty();
    }
    return names_files;
  };
  if (request.kind == JobKind::Loop && files_in_stl(request.full.at("data"), "/data"))
    build_data_set(request.full.at("data"), stl_dir);
  if (request.full.contains("lateral")) {
    const json lateral = lateral_run_config(request, request.parameters, base_seed(request));
    if (!scene::repose_config_files(lateral).empty()) {
      check_files_in(lateral, stl_dir, "/lateral");
      build_lateral(lateral, stl_dir);
    }
  }
  if (!request.measured.is_null() && files_in_stl(request.measured, "/measured"))
    build_measured_rounds(request.measured, stl_dir);
  if (request.kind == JobKind::Lateral) return;
  const json config = run_config(request, request.parameters, base_seed(request));
  if (scene::repose_config_files(config).empty()) return;
  check_files_in(config, stl_dir, "/repose");
  build_repose(config, stl_dir);
}

JobRequest stored_request(const std::string& full_json) {
  json doc = json::parse(full_json);
  // The stored form has the target computed from the lab data beside the data themselves.
  if (doc.contains("lab")) doc.erase("target");
  return normalise_request(doc);
}

json run_config(const JobRequest& request, const json& parameters, std::int64_t seed) {
  json config = request.repose;
  config["parameters"] = parameters;
  config["seed"] = seed;
  return config;
}

json lateral_run_config(const JobRequest& request, const json& parameters, std::int64_t seed) {
  json config = request.lateral;
  config["parameters"] = parameters;
  config["seed"] = seed;
  return config;
}

std::int64_t base_seed(const JobRequest& request) {
  const json& config = request.kind == JobKind::Lateral ? request.lateral : request.repose;
  return config.value("seed", std::int64_t{1});
}

bool ends_with_lateral(const JobRequest& request) {
  return request.kind == JobKind::Calibration && request.full.contains("lateral");
}

}  // namespace ballast::jobs
