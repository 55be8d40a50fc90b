#pragma once
/// The reading side of the "ballast-state-1" particle state (result_writer.hpp writes it): a snapshot file,
/// or a result.json that carries particles, templates and walls, back into the engine's plain types, so a
/// heap can be drawn or inspected after the run.
#include <string>
#include <vector>

#include "engine/particles.hpp"
#include "engine/scene.hpp"

namespace ballast::scene {

/// A particle state as read back: bodies, their clump templates and the walls where the state left them.
struct ParticleStateFile {
  engine::ParticleArrays particles;  ///< id, position, velocity, angular_velocity, orientation, template, scale, radius
  std::vector<engine::ClumpTemplate> templates;
  std::vector<engine::WallSpec> walls;  ///< already moved by each wall's recorded displacement
  std::vector<std::string> warnings;    ///< parts left out, such as a mesh wall whose STL file is gone
};

/// Reads the state at `path`. A mesh wall's STL path may be relative to the state file's folder. Throws
/// SceneFileError naming the JSON pointer; its what() is prefixed with nothing, so callers add the path.
ParticleStateFile read_state_file(const std::string& path);

}  // namespace ballast::scene
