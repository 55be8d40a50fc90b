#include "scene/result_writer.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <variant>

#include "scene/json_fields.hpp"

namespace ballast::scene {

using nlohmann::json;

json vec3_json(const engine::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

namespace {

json vec3_list(const std::vector<engine::Vec3>& vectors) {
  json out = json::array();
  for (const engine::Vec3& v : vectors) out.push_back(vec3_json(v));
  return out;
}


}  // namespace

// Through a temporary file in the same folder: rename within one file system is atomic, so a crash or
// full disk leaves either the old file, no file, or the whole new one.
void write_file_atomically(const std::string& dir, const std::string& name, const std::string& bytes) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error("cannot create the folder " + dir + ": " + error.message());
  const fs::path target = fs::path(dir) / name;
  const fs::path temporary = fs::path(dir) / ("." + name + ".partial");
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(temporary, error);
      throw std::runtime_error("cannot write " + target.string());
    }
  }
  fs::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + target.string() + ": " + error.message());
  }
}

json lost_particles_json(const std::vector<engine::LostParticle>& lost_particles) {
  json lost = json::array();
  for (const engine::LostParticle& particle : lost_particles) {
    lost.push_back(
        {{"id", particle.id}, {"time", particle.time}, {"position", vec3_json(particle.position)}});
  }
  return lost;
}

json particles_json(const engine::ParticleArrays& particles, const std::vector<engine::ClumpTemplate>& templates) {
  json active = json::array();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (!particles.active[i]) continue;
    json particle = {{"id", particles.id[i]},
                     {"position", vec3_json(particles.position[i])},
                     {"velocity", vec3_json(particles.velocity[i])},
                     {"angular_velocity", vec3_json(particles.angular_velocity[i])}};
    const std::int32_t t = particles.clump_template[i];
    if (t == engine::kLoneSphere) {
      particle["radius"] = particles.radius[i];
    } else {
      // The engine's body frame is the template's principal frame; report the template frame's orientation,
      // the quantity the scene file gives, so a result can seed a new scene.
      const Eigen::Quaterniond q = particles.template_orientation(i);
      particle["orientation"] = {q.w(), q.x(), q.y(), q.z()};
      particle["scale"] = particles.scale[i];
      if (static_cast<std::size_t>(t) < templates.size()) particle["template"] = templates[static_cast<std::size_t>(t)].name;
    }
    active.push_back(std::move(particle));
  }
  return active;
}

json templates_json(const std::vector<engine::ClumpTemplate>& templates) {
  json out = json::object();
  for (const engine::ClumpTemplate& t : templates) {
    json spheres = json::array();
    for (const engine::TemplateSphere& s : t.spheres) spheres.push_back({{"centre", vec3_json(s.centre)}, {"radius", s.radius}});
    out[t.name] = {{"spheres", std::move(spheres)}};
  }
  return out;
}

json walls_json(const std::vector<engine::WallSpec>& walls, const engine::ParticleSnapshot& at) {
  json out = json::array();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const engine::Vec3 moved = w < at.wall_displacements.size() ? at.wall_displacements[w] : engine::Vec3::Zero();
    json wall = {{"material", walls[w].material}};
    if (const auto* plane = std::get_if<engine::PlaneShape>(&walls[w].shape)) {
      wall.update({{"type", "plane"}, {"point", vec3_json(plane->point + moved)}, {"normal", vec3_json(plane->normal)}});
    } else if (const auto* tube = std::get_if<engine::CylinderShape>(&walls[w].shape)) {
      wall.update({{"type", "cylinder"},
                   {"base", vec3_json(tube->base + moved)},
                   {"axis", vec3_json(tube->axis)},
                   {"radius", tube->radius},
                   {"height", tube->height}});
    } else {
      const auto& mesh = std::get<engine::MeshShape>(walls[w].shape);
      wall.update({{"type", "mesh"}, {"displacement", vec3_json(moved)}});
      if (w < at.wall_turns.size() && at.wall_turns[w].coeffs() != Eigen::Quaterniond::Identity().coeffs()) {
        const Eigen::Quaterniond& q = at.wall_turns[w];
        wall["turn"] = {q.w(), q.x(), q.y(), q.z()};
        wall["turn_centre"] = vec3_json(at.wall_turn_centres.at(w));
      }
      if (!mesh.source.empty()) {
        wall["stl"] = mesh.source;
      } else {
        // A mesh made in code (a sleeper prism) has no file to name: it travels with the state.
        json vertices = json::array(), triangles = json::array();
        for (const engine::Vec3& v : mesh.mesh.vertices) vertices.push_back(vec3_json(v));
        for (const auto& t : mesh.mesh.triangles) triangles.push_back({t[0], t[1], t[2]});
        wall["vertices"] = std::move(vertices);
        wall["triangles"] = std::move(triangles);
      }
    }
    out.push_back(std::move(wall));
  }
  return out;
}

json state_json(const engine::ParticleSnapshot& snapshot, const std::vector<engine::ClumpTemplate>& templates,
                const std::vector<engine::WallSpec>& walls) {
  return {{"format", "ballast-state-1"},
          {"label", snapshot.label},
          {"time", snapshot.time},
          {"templates", templates_json(templates)},
          {"walls", walls_json(walls, snapshot)},
          {"particles", particles_json(snapshot.particles, templates)}};
}

json materials_json(const std::vector<engine::Material>& materials) {
  json out = json::object();
  for (const engine::Material& m : materials) {
    out[m.name] = {{"density", m.density}, {"youngs_modulus", m.youngs_modulus}, {"poisson_ratio", m.poisson_ratio}};
  }
  return out;
}

json interactions_json(const std::vector<engine::Interaction>& interactions, const std::vector<engine::Material>& materials) {
  json out = json::array();
  for (const engine::Interaction& i : interactions) {
    json item = {{"materials", {materials.at(i.material_a).name, materials.at(i.material_b).name}},
                 {"restitution", i.restitution},
                 {"static_friction", i.static_friction},
                 {"rolling_friction", i.rolling_friction}};
    item.update(rolling_conventions_json(i));
    out.push_back(std::move(item));
  }
  return out;
}

json parameters_json(const engine::Interaction& ballast) {
  json out = {{"restitution", ballast.restitution},
              {"static_friction", ballast.static_friction},
              {"rolling_friction", ballast.rolling_friction}};
  out.update(rolling_conventions_json(ballast));
  return out;
}

json fill_json(const engine::FillResult& f) {
  return {{"particles", f.particles},
          {"spilled", f.spilled},
          {"mass", f.mass},
          {"fill_height", f.fill_height},
          {"bulk_density", f.bulk_density},
          {"settled_at", f.settled_at},
          {"kinetic_energy_per_mass", f.kinetic_energy_per_mass},
          {"settle_kinetic_energy", f.settle_kinetic_energy},
          {"grading", {{"sieve_sizes", f.sieve_sizes},
                       {"target_passing_pct", f.target_passing_pct},
                       {"realised_passing_pct", f.realised_passing_pct}}}};
}

json result_to_json(const engine::RunResult& result, const std::string& scene_sha256,
                    const std::vector<engine::ClumpTemplate>& templates) {
  json lost = lost_particles_json(result.lost_particles);
  json active = particles_json(result.final_particles, templates);

  json wall_forces = json::array();
  for (std::size_t wall = 0; wall < result.wall_loads.size(); ++wall) {
    const engine::WallLoadSeries& series = result.wall_loads[wall];
    wall_forces.push_back({{"wall", wall},
                           {"time", series.time},
                           {"force", vec3_list(series.force)},
                           {"torque", vec3_list(series.torque)},
                           {"displacement", vec3_list(series.displacement)}});
  }

  json out = {{"engine_version", engine::engine_version()},
          {"scene_sha256", scene_sha256},
          {"steps", result.steps},
          {"time_step", result.time_step},
          {"simulated_time", result.simulated_time},
          {"wall_time", result.wall_time},
          {"lost_particles", std::move(lost)},
          {"lost_particle_count", result.lost_particles.size()},
          {"particles", std::move(active)},
          {"wall_forces", std::move(wall_forces)},
          {"kinetic_energy", {{"time", result.kinetic_energy_time}, {"value", result.kinetic_energy}}},
          {"warnings", result.warnings}};
  if (result.fill) out["fill"] = fill_json(*result.fill);
  return out;
}

void write_json_file(const std::string& dir, const std::string& name, const json& doc) {
  // Compact, because a result holds every particle; invalid UTF-8 in a warning is replaced rather than
  // failing the whole result.
  write_file_atomically(dir, name, doc.dump(-1, ' ', false, json::error_handler_t::replace) + "\n");
}

void write_result(const std::string& dir, const engine::RunResult& result, const std::string& scene_sha256,
                  const std::vector<engine::ClumpTemplate>& templates) {
  write_json_file(dir, "result.json", result_to_json(result, scene_sha256, templates));
}

void write_scene_copy(const std::string& dir, const std::string& scene_bytes) {
  write_file_atomically(dir, "scene.json", scene_bytes);
}

std::string snapshot_file(const engine::ParticleSnapshot& snapshot) {
  std::string name;
  for (char c : snapshot.label) name += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return "snapshots/" + name + ".json";
}

void write_snapshots(const std::string& dir, const std::vector<engine::ParticleSnapshot>& snapshots,
                     const std::vector<engine::ClumpTemplate>& templates, const std::vector<engine::WallSpec>& walls) {
  for (const engine::ParticleSnapshot& snapshot : snapshots) {
    const std::filesystem::path file = std::filesystem::path(dir) / snapshot_file(snapshot);
    write_json_file(file.parent_path().string(), file.filename().string(), state_json(snapshot, templates, walls));
  }
}

}  // namespace ballast::scene
