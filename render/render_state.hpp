#pragma once
/// What the renderer reads: the engine's particle arrays, their clump templates and the walls where they
/// stand.
#include <vector>

#include "engine/particles.hpp"
#include "engine/scene.hpp"

namespace ballast::render {

/// A read-only particle state to draw. Of `particles` the renderer uses id, clump_template, scale, radius
/// (lone spheres), position (centre of mass), template_orientation(), velocity, angular_velocity and active
/// (empty: every body active); the other arrays may be empty. `walls` are drawn where their shapes say, so a
/// caller moves and turns them first (scene::read_state_file does, from a snapshot's wall poses).
struct ParticleState {
  engine::ParticleArrays particles;
  std::vector<engine::ClumpTemplate> templates;
  std::vector<engine::WallSpec> walls;
};

}  // namespace ballast::render
