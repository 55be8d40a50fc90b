#pragma once
/// Writing a run's result folder: result.json and a copy of the scene that produced it.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/simulation.hpp"

namespace ballast::scene {

/// [x, y, z].
nlohmann::json vec3_json(const engine::Vec3& v);
/// The active bodies' final state, enough to render them or seed a new scene: id, position, velocity,
/// angular_velocity, and radius (lone spheres) or template name, scale and orientation [w, x, y, z] (clumps).
nlohmann::json particles_json(const engine::ParticleArrays& particles,
                              const std::vector<engine::ClumpTemplate>& templates);
/// Templates by name: {"name": {"spheres": [{"centre": [x, y, z], "radius": r}, ...]}} (template frame, m).
nlohmann::json templates_json(const std::vector<engine::ClumpTemplate>& templates);
/// Walls as a scene file gives them (type, material index, shape fields), where `at` has them (its
/// displacements and, for a mesh that turns, its turn about its centre: "turn" [w, x, y, z] and
/// "turn_centre"; walls beyond its lists stand where the scene put them). A mesh wall gives its STL path
/// and pose instead of its triangles.
nlohmann::json walls_json(const std::vector<engine::WallSpec>& walls, const engine::ParticleSnapshot& at);
/// A particle state a renderer or a new scene can read: {"format": "ballast-state-1", "label", "time",
/// "templates", "walls", "particles"} (see particles_json, templates_json, walls_json).
nlohmann::json state_json(const engine::ParticleSnapshot& snapshot, const std::vector<engine::ClumpTemplate>& templates,
                          const std::vector<engine::WallSpec>& walls);
/// Particles that left the domain: id, time, position.
nlohmann::json lost_particles_json(const std::vector<engine::LostParticle>& lost);
/// What a rain fill produced, with its target and realised grading.
/// Materials by name: density, Young's modulus, Poisson's ratio.
nlohmann::json materials_json(const std::vector<engine::Material>& materials);
/// Each interaction with its materials' names, its coefficients and the rolling conventions it ran under.
nlohmann::json interactions_json(const std::vector<engine::Interaction>& interactions,
                                 const std::vector<engine::Material>& materials);
/// The ballast-ballast coefficients and their rolling conventions.
nlohmann::json parameters_json(const engine::Interaction& ballast);
nlohmann::json fill_json(const engine::FillResult& fill);

/// The result of a run as the JSON document stored in result.json (see write_result for the fields).
nlohmann::json result_to_json(const engine::RunResult& result, const std::string& scene_sha256,
                              const std::vector<engine::ClumpTemplate>& templates = {});

/// Creates `dir` if needed and writes DIR/result.json: engine_version, scene_sha256, steps, time_step,
/// simulated_time, wall_time, lost_particles, lost_particle_count, particles (active ones), wall_forces,
/// kinetic_energy and warnings. The file appears complete or not at all (written aside, then renamed).
/// Throws std::runtime_error when the folder or file cannot be written.
void write_result(const std::string& dir, const engine::RunResult& result, const std::string& scene_sha256,
                  const std::vector<engine::ClumpTemplate>& templates = {});

/// Writes `bytes` as DIR/NAME (creating `dir`), complete or not at all. Throws std::runtime_error.
/// Where a snapshot's state goes in the result folder: "snapshots/<label>.json".
std::string snapshot_file(const engine::ParticleSnapshot& snapshot);
/// Writes each snapshot to DIR/snapshots/<label>.json as a state_json (the walls where it stood).
void write_snapshots(const std::string& dir, const std::vector<engine::ParticleSnapshot>& snapshots,
                     const std::vector<engine::ClumpTemplate>& templates, const std::vector<engine::WallSpec>& walls);
void write_file_atomically(const std::string& dir, const std::string& name, const std::string& bytes);
/// Writes `doc` compactly as DIR/NAME (creating `dir`), complete or not at all. Throws std::runtime_error.
void write_json_file(const std::string& dir, const std::string& name, const nlohmann::json& doc);

/// Stores the scene file's bytes as DIR/scene.json (creating `dir`), so the inputs sit beside the result;
/// as complete-or-absent as write_result. Throws std::runtime_error when it cannot be written.
void write_scene_copy(const std::string& dir, const std::string& scene_bytes);

}  // namespace ballast::scene
