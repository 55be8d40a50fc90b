#include "scene/particle_shape.hpp"

#include <algorithm>
#include <filesystem>

#include "engine/ballast_shapes.hpp"
#include "engine/errors.hpp"
#include "scene/json_fields.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

/// A stone's fill unless the config says otherwise: 10 spheres, none smaller than 0.7 of the largest that
/// fits. For ballast_blocky that raises the smallest sphere from 0.20 to 0.30 of the sieve size (a 1.5 times
/// larger time step) for the same volume error, -21% (`ballast shapes --spheres 10 --min-radius-ratio 0.7`).
constexpr int kDefaultShapeSpheres = 10;
constexpr double kDefaultMinRadiusRatio = 0.7;

void add_filled(ParticleShape& out, engine::FilledShape filled) {
  out.stone_volume_ratio = filled.clump_volume > 0.0 ? filled.mesh_volume / filled.clump_volume : 1.0;
  out.templates.push_back(std::move(filled.clump));
}

}  // namespace

ParticleShape read_particle_shape(const json& doc, const std::string& base_dir) {
  ParticleShape out;
  if (const auto it = doc.find("templates"); it != doc.end()) out.templates = read_templates(*it, base_dir);
  const json shape = doc.value("shape", json("ballast_blocky"));
  try {
    if (shape.is_string()) {
      out.name = shape.get<std::string>();
      if (out.name == "sphere") return out;
      const auto known = std::find_if(out.templates.begin(), out.templates.end(),
                                      [&](const engine::ClumpTemplate& c) { return c.name == out.name; });
      if (known != out.templates.end()) {
        out.clump_template = static_cast<std::int32_t>(known - out.templates.begin());
        return out;
      }
      engine::ShapeFillSettings settings{kDefaultShapeSpheres};
      settings.min_radius_ratio = kDefaultMinRadiusRatio;
      add_filled(out, engine::builtin_shape(out.name, settings));
    } else {
      const bool builtin = shape.contains("builtin"), stl = shape.contains("stl");
      if (builtin == stl) throw SceneFileError("/shape", "give exactly one of 'builtin' and 'stl'");
      if (builtin && shape.contains("scale")) throw SceneFileError("/shape/scale", "applies to 'stl' only");
      engine::ShapeFillSettings settings{shape.value("spheres", kDefaultShapeSpheres)};
      settings.min_radius_ratio = shape.value("min_radius_ratio", kDefaultMinRadiusRatio);
      if (builtin) {
        out.name = shape.at("builtin").get<std::string>();
        add_filled(out, engine::builtin_shape(out.name, settings));
      } else {
        std::filesystem::path path = shape.at("stl").get<std::string>();
        if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
        out.name = path.stem().string();
        add_filled(out, engine::fill_with_spheres(engine::read_stl(path.string(), shape.value("scale", 1.0)), out.name,
                                                  settings));
      }
    }
  } catch (const engine::SceneError& error) {
    throw SceneFileError("/shape", error.what());
  }
  out.templates.back().name = out.name;
  out.clump_template = static_cast<std::int32_t>(out.templates.size() - 1);
  return out;
}

}  // namespace ballast::scene
