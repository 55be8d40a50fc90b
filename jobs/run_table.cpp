#include "jobs/run_table.hpp"

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

namespace ballast::jobs {

using nlohmann::json;

namespace {

// The shortest text that reads back as the same double, so a table carries the stored bits and 0.15 stays
// 0.15.
std::string number(double value) {
  char text[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::string number_or_empty(const json& value) {
  return value.is_number() ? number(value.get<double>()) : "";
}

// The factors of a calibration's request, for the letter columns (empty for other kinds).
json factors_of(const JobRow& job) {
  const json request = json::parse(job.request, nullptr, false);
  if (!request.is_object() || !request.contains("factors")) return json::array();
  return request["factors"];
}

// Cells never hold a comma or a quote: every text here is a name, a state or a version.
std::string cell(std::string text) {
  for (char& c : text) {
    if (c == ',' || c == '"' || c == '\n') c = ' ';
  }
  return text;
}

std::size_t directions_of(const std::vector<std::string>& results) {
  std::size_t most = 0;
  for (const std::string& text : results) {
    const json r = json::parse(text, nullptr, false);
    if (r.is_object() && r.contains("base_radii")) most = std::max(most, r["base_radii"].size());
  }
  return most;
}

}  // namespace

std::string run_table_csv(const JobRow& job, const std::vector<RunRow>& runs,
                          const std::vector<std::string>& results) {
  const json factors = factors_of(job);
  const std::size_t directions = directions_of(results);
  std::ostringstream out;
  out << "run_id,stage,design_run,std_order,point_type,replicate,seed,state";
  for (const json& f : factors) out << "," << f.value("letter", "");
  for (const json& f : factors) out << ",coded_" << f.value("letter", "");
  out << ",restitution,static_friction,rolling_friction,angle_of_repose_deg,slope_fit_angle_deg,apex_height_"
         "m";
  for (std::size_t d = 0; d < directions; ++d) out << ",L" << d + 1 << "_m";
  out << ",heap,heap_particles,stray_particles,clump_count,sphere_count,mass_kg,time_step_s,simulated_time_s"
         ",wall_time_s,attempts,engine_version\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunRow& run = runs[k];
    const json parameters = json::parse(run.parameters, nullptr, false);
    const json point = json::parse(run.point, nullptr, false);
    const json result = k < results.size() ? json::parse(results[k], nullptr, false) : json();
    const json r = result.is_object() ? result : json::object();
    const json p = point.is_object() ? point : json::object();
    out << run.id << "," << run.stage << "," << number_or_empty(p.value("design_run", json())) << ","
        << number_or_empty(p.value("std_order", json())) << "," << cell(p.value("point_type", std::string()))
        << "," << number_or_empty(p.value("replicate", json())) << "," << run.seed << ","
        << state_name(run.state);
    for (const json& f : factors)
      out << "," << number_or_empty(parameters.value(f.value("parameter", ""), json()));
    for (const json& f : factors) {
      const json coded = p.value("coded", json::object());
      out << "," << number_or_empty(coded.value(f.value("letter", ""), json()));
    }
    for (const char* name : {"restitution", "static_friction", "rolling_friction"}) {
      out << "," << number_or_empty(parameters.value(name, json()));
    }
    out << "," << (run.angle_deg ? number(*run.angle_deg) : "") << ","
        << (run.slope_fit_angle_deg ? number(*run.slope_fit_angle_deg) : "") << ","
        << number_or_empty(r.value("apex_height", json()));
    const json radii = r.value("base_radii", json::array());
    for (std::size_t d = 0; d < directions; ++d)
      out << "," << (d < radii.size() ? number_or_empty(radii[d]) : "");
    out << "," << (run.state == RunState::Succeeded ? (run.heap ? "1" : "0") : "") << ","
        << number_or_empty(r.value("heap_particles", json())) << ","
        << number_or_empty(r.value("stray_particles", json())) << ","
        << number_or_empty(r.value("clump_count", json())) << ","
        << number_or_empty(r.value("particle_count", json())) << ","
        << number_or_empty(r.value("mass", json())) << "," << number_or_empty(r.value("time_step", json()))
        << "," << number_or_empty(r.value("simulated_time", json())) << ","
        << (run.wall_time ? number(*run.wall_time) : "") << "," << run.attempts << ","
        << cell(run.engine_version) << "\n";
  }
  return out.str();
}

}  // namespace ballast::jobs
