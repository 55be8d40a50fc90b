#pragma once
// Small scenes shared by the engine tests.
#include "engine/scene.hpp"

namespace ballast::test {

/// Granite-like ballast material of the seed paper (Section 4.1): 2600 kg/m^3, E = 5.45e10 Pa, nu = 0.24.
inline engine::Material paper_ballast() { return {"ballast", 2600.0, 5.45e10, 0.24}; }

/// A scene with one material ("ballast", index 0), no gravity, one interaction ballast-ballast.
inline engine::Scene one_material_scene(double restitution, double static_friction, double rolling_friction,
                                        engine::RollingModel model = engine::RollingModel::ConstantTorque) {
  engine::Scene s;
  s.gravity = engine::Vec3::Zero();
  s.materials = {paper_ballast()};
  engine::Interaction i;
  i.material_a = 0;
  i.material_b = 0;
  i.restitution = restitution;
  i.static_friction = static_friction;
  i.rolling_friction = rolling_friction;
  i.rolling_model = model;
  s.interactions = {i};
  s.domain.min = engine::Vec3::Constant(-10.0);
  s.domain.max = engine::Vec3::Constant(10.0);
  return s;
}

inline engine::ParticleSpec sphere(const engine::Vec3& position, double radius,
                                 const engine::Vec3& velocity = engine::Vec3::Zero()) {
  engine::ParticleSpec p;
  p.radius = radius;
  p.position = position;
  p.velocity = velocity;
  return p;
}

/// A clump of template `template_index` with its centre of mass at `position`.
inline engine::ParticleSpec clump(std::int32_t template_index, const engine::Vec3& position,
                                  const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  engine::ParticleSpec p;
  p.clump_template = template_index;
  p.position = position;
  p.orientation = orientation;
  return p;
}

/// A floor plane z = 0 of the scene's first material (ballast on ballast, the same interaction).
inline engine::WallSpec floor_plane() {
  engine::WallSpec w;
  w.shape = engine::PlaneShape{engine::Vec3::Zero(), engine::Vec3::UnitZ()};
  return w;
}

}  // namespace ballast::test
