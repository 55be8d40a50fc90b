#include "scene/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <system_error>
#include <utility>

#include "engine/ballast_shapes.hpp"
#include "engine/errors.hpp"
#include "engine/grading.hpp"
#include "scene/schemas.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

const SchemaValidator& scene_validator() {
  static const SchemaValidator validator(scene_schema_text());
  return validator;
}

std::vector<engine::Material> read_materials(const json& materials) {
  std::vector<engine::Material> out;
  for (const auto& [name, item] : materials.items()) {
    engine::Material material;
    material.name = name;
    material.density = item.at("density").get<double>();
    material.youngs_modulus = item.at("youngs_modulus").get<double>();
    material.poisson_ratio = item.at("poisson_ratio").get<double>();
    out.push_back(std::move(material));
  }
  return out;
}

std::vector<engine::ParticleSpec> read_particles(const json& particles, const MaterialTable& materials,
                                                 const std::vector<engine::ClumpTemplate>& templates) {
  std::vector<engine::ParticleSpec> out;
  out.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const json& item = particles[i];
    const std::string pointer = child_pointer("/particles", i);
    engine::ParticleSpec particle;
    particle.material = materials.index_of(item.at("material"), pointer + "/material");
    const bool has_radius = item.contains("radius"), has_template = item.contains("template");
    if (has_radius == has_template) {
      throw SceneFileError(pointer, has_radius ? "give either 'radius' (a sphere) or 'template' (a clump), not both"
                                               : "needs 'radius' (a sphere) or 'template' (a clump)");
    }
    if (has_radius) {
      for (const char* clump_only : {"orientation", "scale"}) {
        if (item.contains(clump_only)) {
          throw SceneFileError(pointer + "/" + clump_only, "applies to clumps only; this particle is a sphere");
        }
      }
      particle.radius = item.at("radius").get<double>();
    } else {
      particle.clump_template = template_index(item.at("template"), templates, pointer + "/template");
      read_optional(item, "scale", particle.scale);
      if (const auto it = item.find("orientation"); it != item.end()) {
        const Eigen::Quaterniond q((*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>(),
                                   (*it)[3].get<double>());
        if (!(q.norm() > 0.0)) throw SceneFileError(pointer + "/orientation", "must be a non-zero quaternion");
        particle.orientation = q.normalized();
      }
    }
    particle.position = vec3(item.at("position"));
    read_optional(item, "velocity", particle.velocity);
    read_optional(item, "angular_velocity", particle.angular_velocity);
    particle.fixed = item.value("fixed", false);
    if (particle.fixed) {
      for (const char* motion : {"velocity", "angular_velocity"}) {
        if (item.contains(motion) && !vec3(item.at(motion)).isZero(0.0))
          throw SceneFileError(pointer + "/" + motion, "a fixed particle does not move: give it no velocity");
      }
    }
    out.push_back(particle);
  }
  return out;
}

engine::MeshShape read_mesh(const json& item, const std::string& pointer, const std::string& base_dir) {
  std::filesystem::path stl = item.at("stl").get<std::string>();
  if (stl.is_relative()) stl = std::filesystem::path(base_dir) / stl;
  double scale = 1.0;
  read_optional(item, "scale", scale);
  engine::MeshShape shape;
  shape.source = stl.string();
  try {
    shape.mesh = engine::read_stl(shape.source, scale);
  } catch (const engine::SceneError& error) {
    throw SceneFileError(pointer + "/stl", error.what());
  }
  return shape;
}

std::vector<engine::WallSpec> read_walls(const json& walls, const MaterialTable& materials,
                                         const std::string& base_dir) {
  std::vector<engine::WallSpec> out;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const json& item = walls[i];
    const std::string pointer = child_pointer("/walls", i);
    engine::WallSpec wall;
    wall.material = materials.index_of(item.at("material"), pointer + "/material");
    read_optional(item, "velocity", wall.velocity);
    read_optional(item, "torque_point", wall.torque_point);
    const std::string type = item.at("type").get<std::string>();
    if (const auto it = item.find("body"); it != item.end()) {
      engine::WallBody body;
      body.mass = it->at("mass").get<double>();
      for (const json& axis : it->at("free")) body.free_axes[static_cast<std::size_t>(axis.get<std::string>()[0] - 'x')] = true;
      read_optional(*it, "load", body.load);
      body.free_rotation = it->value("free_rotation", false);
      read_optional(*it, "angular_velocity", body.angular_velocity);
      if (body.free_rotation && type != "mesh")
        throw SceneFileError(pointer + "/body/free_rotation", "only a mesh wall can turn");
      wall.body = body;
    }
    if (type == "plane") {
      engine::PlaneShape plane;
      plane.point = vec3(item.at("point"));
      plane.normal = unit_vector(item.at("normal"), pointer + "/normal");
      wall.shape = plane;
    } else if (type == "cylinder") {
      engine::CylinderShape cylinder;
      cylinder.base = vec3(item.at("base"));
      cylinder.axis = unit_vector(item.at("axis"), pointer + "/axis");
      cylinder.radius = item.at("radius").get<double>();
      cylinder.height = item.at("height").get<double>();
      wall.shape = cylinder;
    } else {  // "mesh", the only type left by the schema's enum
      wall.shape = read_mesh(item, pointer, base_dir);
    }
    out.push_back(std::move(wall));
  }
  return out;
}

engine::FillSpec read_fill(const json& item, const MaterialTable& materials,
                           const std::vector<engine::ClumpTemplate>& templates, const engine::Grading& grading) {
  engine::FillSpec fill;
  fill.grading = grading;
  fill.material = materials.index_of(item.at("material"), "/fill/material");
  if (const auto it = item.find("template"); it != item.end()) {
    fill.clump_template = template_index(*it, templates, "/fill/template");
  }
  const json& region = item.at("region");
  if (region.at("type") == "cylinder") {
    fill.region.shape = engine::FillRegion::Shape::Cylinder;
    if (!region.contains("base_centre") || !region.contains("radius"))
      throw SceneFileError("/fill/region", "a cylinder region needs base_centre and radius");
    fill.region.base_centre = vec3(region.at("base_centre"));
    fill.region.radius = region.at("radius").get<double>();
  } else {
    fill.region.shape = engine::FillRegion::Shape::Box;
    if (!region.contains("min") || !region.contains("max"))
      throw SceneFileError("/fill/region", "a box region needs min and max");
    fill.region.box_min = vec3(region.at("min"));
    fill.region.box_max = vec3(region.at("max"));
    if (!((fill.region.box_max - fill.region.box_min).array() > 0.0).all())
      throw SceneFileError("/fill/region/max", "must exceed min in every component");
  }
  const bool by_mass = item.contains("target_mass"), by_height = item.contains("target_height");
  if (by_mass == by_height) throw SceneFileError("/fill", "give exactly one of target_mass and target_height");
  read_optional(item, "target_mass", fill.target_mass);
  read_optional(item, "target_height", fill.target_height);
  if (const auto it = item.find("seed"); it != item.end()) fill.seed = it->get<std::uint64_t>();
  read_optional(item, "settle_kinetic_energy", fill.settle_kinetic_energy);
  read_optional(item, "max_duration", fill.max_duration);
  read_optional(item, "drop_speed", fill.drop_speed);
  return fill;
}

engine::Domain read_domain(const json& item) {
  engine::Domain domain;
  domain.min = vec3(item.at("min"));
  domain.max = vec3(item.at("max"));
  if (!(domain.min.array() < domain.max.array()).all()) {
    throw SceneFileError("/domain/max", "must exceed /domain/min in every component");
  }
  read_optional(item, "max_lost_fraction", domain.max_lost_fraction);
  if (item.contains("periodic")) domain.periodic_axis = item.at("periodic").get<std::string>().at(0) - 'x';
  return domain;
}

engine::TimeSettings read_time(const json& item) {
  engine::TimeSettings time;
  time.duration = item.at("duration").get<double>();
  if (const auto it = item.find("time_step"); it != item.end() && it->is_number()) {
    time.time_step = it->get<double>();
  }
  read_optional(item, "rayleigh_fraction", time.rayleigh_fraction);
  read_optional(item, "output_interval", time.output_interval);
  return time;
}

}  // namespace

engine::Scene parse_scene_text(const std::string& text, const std::string& base_dir) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& error) {
    throw SceneFileError("", std::string("not valid JSON: ") + error.what());
  }
  return parse_scene(doc, base_dir);
}

engine::Scene parse_scene(const json& doc, const std::string& base_dir) {
  scene_validator().validate(doc);

  engine::Scene scene;
  if (const auto it = doc.find("seed"); it != doc.end()) scene.seed = it->get<std::uint64_t>();
  read_optional(doc, "gravity", scene.gravity);
  scene.materials = read_materials(doc.at("materials"));
  const MaterialTable materials(scene.materials);
  scene.interactions = read_interactions(doc.at("interactions"), materials);
  if (const auto it = doc.find("templates"); it != doc.end()) scene.templates = read_templates(*it, base_dir);
  if (const auto it = doc.find("particles"); it != doc.end()) {
    scene.particles = read_particles(*it, materials, scene.templates);
  }
  if (const auto it = doc.find("fill"); it != doc.end()) {
    const engine::Grading grading =
        doc.contains("grading") ? read_grading(doc.at("grading")) : engine::special_grade_ballast();
    scene.fill = read_fill(*it, materials, scene.templates, grading);
  } else if (doc.contains("grading")) {
    throw SceneFileError("/grading", "a grading is used by 'fill', and this scene has none");
  }
  if (const auto it = doc.find("walls"); it != doc.end()) scene.walls = read_walls(*it, materials, base_dir);
  scene.domain = read_domain(doc.at("domain"));
  scene.time = read_time(doc.at("time"));
  if (const auto it = doc.find("neighbor"); it != doc.end()) {
    read_optional(*it, "skin_fraction", scene.neighbor.skin_fraction);
  }
  if (const auto it = doc.find("guards"); it != doc.end()) {
    read_optional(*it, "max_overlap_fraction", scene.guards.max_overlap_fraction);
  }
  if (const auto it = doc.find("threads"); it != doc.end()) scene.threads = it->get<int>();
  return scene;
}

SceneFile read_scene_file(const std::string& path) {
  SceneFile file;
  file.bytes = read_bytes(path);
  file.scene = parse_scene_text(file.bytes, std::filesystem::path(path).parent_path().string());
  return file;
}

engine::Scene load_scene_file(const std::string& path) { return read_scene_file(path).scene; }

}  // namespace ballast::scene
