#pragma once
/// Writing a run's result folder: result.json and a copy of the scene that produced it.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/simulation.hpp"

namespace ballast::scene {

/// The result of a run as the JSON document stored in result.json (see write_result for the fields).
nlohmann::json result_to_json(const engine::RunResult& result, const std::string& scene_sha256);

/// Creates `dir` if needed and writes DIR/result.json: engine_version, scene_sha256, steps, time_step,
/// simulated_time, wall_time, lost_particles, lost_particle_count, particles (active ones), wall_forces,
/// kinetic_energy and warnings. The file appears complete or not at all (written aside, then renamed).
/// Throws std::runtime_error when the folder or file cannot be written.
void write_result(const std::string& dir, const engine::RunResult& result, const std::string& scene_sha256);

/// Stores the scene file's bytes as DIR/scene.json (creating `dir`), so the inputs sit beside the result;
/// as complete-or-absent as write_result. Throws std::runtime_error when it cannot be written.
void write_scene_copy(const std::string& dir, const std::string& scene_bytes);

}  // namespace ballast::scene
