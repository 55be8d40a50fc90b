#pragma once
/// The particles' shape of a test config ('shape' and 'templates', shared by the repose and lateral tests):
/// lone spheres, a template given by name, or a built-in or STL stone filled with spheres.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene.hpp"

namespace ballast::scene {

struct ParticleShape {
  std::vector<engine::ClumpTemplate> templates;  ///< the config's 'templates', then the stone filled here
  std::int32_t clump_template = engine::kLoneSphere;
  std::string name;  ///< "sphere", or the template's name
  /// The stone's volume over its clump's (>= 1) for a built-in or STL stone; 1 for spheres and 'templates',
  /// whose stone is not known.
  double stone_volume_ratio = 1.0;
};

/// Reads 'templates' and 'shape' (default 'ballast_blocky' of 10 spheres, none under 0.7 of the largest);
/// STL paths are relative to `base_dir`. Throws SceneFileError at "/shape" or inside "/templates".
ParticleShape read_particle_shape(const nlohmann::json& doc, const std::string& base_dir);

}  // namespace ballast::scene
