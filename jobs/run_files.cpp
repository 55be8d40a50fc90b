#include "jobs/run_files.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <iterator>
#include <stdexcept>

#include "jobs/data_folder.hpp"
#include "scene/result_writer.hpp"

namespace ballast::jobs {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path run_input_file(const fs::path& data_dir, std::int64_t run_id) {
  return run_folder(data_dir, run_id) / "input.json";
}
fs::path run_progress_file(const fs::path& data_dir, std::int64_t run_id) {
  return run_folder(data_dir, run_id) / "progress.json";
}
fs::path run_outcome_file(const fs::path& data_dir, std::int64_t run_id) {
  return run_folder(data_dir, run_id) / "outcome.json";
}

namespace {

json optional_number(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

// JSON has no NaN: a direction that measured nothing (NaN in the engine, NULL in the store) travels as null.
json finite_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }
json finite_or_null(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(finite_or_null(v));
  return out;
}

const json& field(const json& object, const char* name) {
  if (!object.contains(name)) throw std::invalid_argument(std::string("/") + name + ": missing");
  return object.at(name);
}

double number_or_nan(const json& value, const std::string& where) {
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number()) throw std::invalid_argument(where + ": must be a number or null");
  return value.get<double>();
}

double number(const json& object, const char* name) {
  return number_or_nan(field(object, name), std::string("/") + name);
}

std::optional<double> number_or_null(const json& value, const std::string& where) {
  if (value.is_null()) return std::nullopt;
  if (!value.is_number()) throw std::invalid_argument(where + ": must be a number or null");
  return value.get<double>();
}

std::vector<double> numbers(const json& object, const char* name) {
  const json& value = field(object, name);
  if (!value.is_array()) throw std::invalid_argument(std::string("/") + name + ": must be an array of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(number_or_nan(value[i], std::string("/") + name + "/" + std::to_string(i)));
  }
  return out;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

json outcome_json(const RunOutcome& o, const std::string& engine_version) {
  json slopes = json::array();
  for (const auto& a : o.slope_fit_angles_deg) slopes.push_back(optional_number(a));
  return {{"state", state_name(o.state)},
          {"error", o.error},
          {"wall_time", finite_or_null(o.wall_time)},
          {"heap", o.heap},
          {"angle_of_repose_deg", optional_number(o.angle_deg)},
          {"slope_fit_angle_deg", optional_number(o.slope_fit_angle_deg)},
          {"apex_height", finite_or_null(o.apex_height)},
          {"base_radii", finite_or_null(o.base_radii)},
          {"direction_angles_deg", finite_or_null(o.direction_angles_deg)},
          {"slope_fit_angles_deg", slopes},
          {"result", o.result.empty() ? json(nullptr) : json::parse(o.result)},
          {"engine_version", engine_version}};
}

std::pair<RunOutcome, std::string> parse_outcome_json(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("(the document): must be an object");
  RunOutcome o;
  const json& state = field(j, "state");
  const auto parsed = state.is_string() ? parse_run_state(state.get<std::string>()) : std::nullopt;
  if (!parsed || (*parsed != RunState::Succeeded && *parsed != RunState::Failed)) {
    throw std::invalid_argument("/state: must be \"succeeded\" or \"failed\"");
  }
  o.state = *parsed;
  if (!field(j, "error").is_string()) throw std::invalid_argument("/error: must be a string");
  o.error = j.at("error").get<std::string>();
  o.wall_time = number(j, "wall_time");
  if (!field(j, "heap").is_boolean()) throw std::invalid_argument("/heap: must be true or false");
  o.heap = j.at("heap").get<bool>();
  o.angle_deg = number_or_null(field(j, "angle_of_repose_deg"), "/angle_of_repose_deg");
  o.slope_fit_angle_deg = number_or_null(field(j, "slope_fit_angle_deg"), "/slope_fit_angle_deg");
  o.apex_height = number(j, "apex_height");
  o.base_radii = numbers(j, "base_radii");
  o.direction_angles_deg = numbers(j, "direction_angles_deg");
  const json& slopes = field(j, "slope_fit_angles_deg");
  if (!slopes.is_array()) throw std::invalid_argument("/slope_fit_angles_deg: must be an array");
  for (std::size_t i = 0; i < slopes.size(); ++i) {
    o.slope_fit_angles_deg.push_back(number_or_null(slopes[i], "/slope_fit_angles_deg/" + std::to_string(i)));
  }
  const json& result = field(j, "result");
  if (o.state == RunState::Succeeded && !result.is_object()) {
    throw std::invalid_argument("/result: a succeeded run's result must be an object");
  }
  if (result.is_object()) o.result = result.dump();
  const json& version = field(j, "engine_version");
  if (!version.is_string() || version.get<std::string>().empty())
    throw std::invalid_argument("/engine_version: must be a non-empty string");
  return {o, version.get<std::string>()};
}

void write_json_file_atomically(const fs::path& path, const json& value) {
  scene::write_file_atomically(path.parent_path().string(), path.filename().string(), value.dump() + "\n");
}

void write_run_outcome(const fs::path& data_dir, std::int64_t run_id, const RunOutcome& outcome,
                       const std::string& engine_version) {
  write_json_file_atomically(run_outcome_file(data_dir, run_id), outcome_json(outcome, engine_version));
}

std::optional<std::pair<RunOutcome, std::string>> read_run_outcome(const fs::path& data_dir, std::int64_t run_id) {
  const fs::path file = run_outcome_file(data_dir, run_id);
  std::error_code error;
  if (!fs::exists(file, error)) return std::nullopt;
  const std::string text = read_text(file);  // an I/O error is std::runtime_error: not damage, try again
  try {
    return parse_outcome_json(json::parse(text));
  } catch (const json::exception& e) {
    throw std::invalid_argument(file.string() + ": not JSON: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
}

void write_run_progress(const fs::path& data_dir, std::int64_t run_id, const TaskProgress& p) {
  write_json_file_atomically(run_progress_file(data_dir, run_id),
                             {{"phase", p.progress.phase},
                              {"simulated_time", p.progress.simulated_time},
                              {"fraction", p.progress.fraction},
                              {"host", p.host},
                              {"updated_at", p.updated_at}});
}

std::optional<TaskProgress> read_run_progress(const fs::path& data_dir, std::int64_t run_id) {
  try {
    const json j = json::parse(read_text(run_progress_file(data_dir, run_id)));
    TaskProgress p;
    p.progress.phase = j.at("phase").get<std::string>();
    p.progress.simulated_time = j.at("simulated_time").get<double>();
    p.progress.fraction = j.at("fraction").get<double>();
    p.host = j.at("host").get<std::string>();
    p.updated_at = j.at("updated_at").get<std::string>();
    return p;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace ballast::jobs
