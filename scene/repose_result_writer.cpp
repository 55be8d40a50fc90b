#include "scene/repose_result_writer.hpp"

#include <cmath>
#include <filesystem>

#include "scene/json_fields.hpp"
#include "scene/result_writer.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

// An angle, or null where it could not be measured (no heap, a direction without surface points).
json angle_or_null(double value, bool measured = true) { return measured && std::isfinite(value) ? json(value) : json(); }

json angles_or_null(const std::vector<double>& values, bool measured) {
  json out = json::array();
  for (double v : values) out.push_back(angle_or_null(v, measured));
  return out;
}

}  // namespace


json repose_result_to_json(const engine::ReposeResult& r, const ReposeConfig& config, const std::string& config_sha256) {
  const engine::ReposeTest& t = config.test;
  const engine::HeapMeasurement& h = r.heap;
  const engine::Interaction& ballast = t.interactions.at(0);

  json out = {
      {"angle_of_repose_deg", angle_or_null(h.angle_of_repose_deg, h.heap)},
      {"slope_fit_angle_deg", angle_or_null(h.slope_fit_angle_deg, h.heap)},
      {"direction_angles_deg", angles_or_null(h.direction_angles_deg, h.heap)},
      {"slope_fit_angles_deg", angles_or_null(h.slope_fit_angles_deg, h.heap)},
      {"apex_height", h.apex_height},
      {"base_radii", h.base_radii},
      {"heap", h.heap},
      {"heap_particles", h.heap_bodies},
      {"stray_particles", h.stray_bodies},
      {"mean_particle_size", h.mean_size},
      {"heap_rule",
       {{"directions", t.heap_rule.directions},
        {"gap_diameters", t.heap_rule.gap_diameters},
        {"strip_half_width_diameters", t.heap_rule.strip_half_width_diameters},
        {"min_height_diameters", t.heap_rule.min_height_diameters},
        {"min_heap_fraction", t.heap_rule.min_heap_fraction}}},
      {"parameters", parameters_json(ballast)},
      {"youngs_modulus", t.materials.at(engine::kReposeBallast).youngs_modulus},
      {"materials", materials_json(t.materials)},
      {"interactions", interactions_json(t.interactions, t.materials)},
      {"shape", config.shape},
      {"cylinder", {{"diameter", t.cylinder_diameter}, {"height", t.cylinder_height}, {"lift_speed", t.lift_speed}}},
      {"seed", t.seed},
      {"particle_count", r.sphere_count},
      {"clump_count", r.body_count},
      {"struck_off", r.struck_off},
      {"lost_particles", r.lost_particles.size()},
      {"lost", lost_particles_json(r.lost_particles)},
      {"mass", r.mass},
      {"grading",
       {{"sieve_sizes", r.fill.sieve_sizes},
        {"target_passing_pct", r.fill.target_passing_pct},
        {"realised_passing_pct", r.fill.realised_passing_pct},
        {"source", t.grading.source}}},
      {"fill", fill_json(r.fill)},
      {"static", r.static_reached},
      {"static_kinetic_energy", t.static_kinetic_energy},
      {"final_kinetic_energy_per_mass", r.final_kinetic_energy_per_mass},
      {"phases",
       {{"fill_end_time", r.fill_end_time},
        {"lift_start_time", r.lift_start_time},
        {"cylinder_clear_time", r.cylinder_clear_time},
        {"fill_wall_time", r.fill_wall_time},
        {"lift_wall_time", r.lift_wall_time},
        {"settle_wall_time", r.settle_wall_time}}},
      {"time_step", r.time_step},
      {"steps", r.steps},
      {"sphere_steps", r.sphere_steps},
      {"simulated_time", r.simulated_time},
      {"wall_time", r.wall_time},
      {"checkpoint_resumes", r.checkpoint_resumes},
      {"threads", t.threads},
      {"engine_version", engine::engine_version()},
      {"config_sha256", config_sha256},
      {"warnings", r.warnings},
      {"particles", particles_json(r.final_particles, t.templates)},
      {"templates", templates_json(t.templates)},
  };
  // The walls where they stand at the end (the cylinder lifted clear), so result.json renders as a state.
  const std::vector<engine::WallSpec> walls = engine::repose_scene(t).walls;
  if (!r.snapshots.empty()) out["walls"] = walls_json(walls, r.snapshots.back());
  json snapshots = json::array();
  for (const engine::ParticleSnapshot& snapshot : r.snapshots) {
    snapshots.push_back({{"label", snapshot.label}, {"time", snapshot.time}, {"file", snapshot_file(snapshot)}});
  }
  out["snapshots"] = std::move(snapshots);
  if (!h.heap) out["heap_reason"] = h.reason;
  return out;
}

void write_repose_result(const std::string& dir, const engine::ReposeResult& result, const ReposeConfig& config,
                         const std::string& config_bytes, const std::string& config_sha256) {
  // result.json goes last: once it exists, the folder is complete.
  write_file_atomically(dir, "config.json", config_bytes);
  write_snapshots(dir, result.snapshots, config.test.templates, engine::repose_scene(config.test).walls);
  write_json_file(dir, "result.json", repose_result_to_json(result, config, config_sha256));
}

}  // namespace ballast::scene
