#include "render/sphere_set.hpp"

#include <stdexcept>
#include <string>

#include "engine/clump_template.hpp"

namespace ballast::render {

namespace {

/// What a template contributes to every clump of it: its centre of mass and its sieve size (unit scale).
struct TemplateFacts {
  engine::Vec3 centre_of_mass;
  double sieve_size;
};

std::vector<TemplateFacts> template_facts(const std::vector<engine::ClumpTemplate>& templates) {
  std::vector<TemplateFacts> facts;
  facts.reserve(templates.size());
  for (const engine::ClumpTemplate& t : templates) {
    const engine::MassProperties mass = engine::union_mass_properties(t.spheres);
    facts.push_back({mass.centre_of_mass, engine::sieve_size(t.spheres, mass)});
  }
  return facts;
}

}  // namespace

SphereSet expand_spheres(const ParticleState& state) {
  const engine::ParticleArrays& p = state.particles;
  const std::vector<TemplateFacts> facts = template_facts(state.templates);
  SphereSet out;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!p.active.empty() && !p.active[b]) continue;
    const std::uint32_t id = b < p.id.size() ? p.id[b] : static_cast<std::uint32_t>(b);
    const engine::Vec3 v = b < p.velocity.size() ? p.velocity[b] : engine::Vec3::Zero();
    const engine::Vec3 w = b < p.angular_velocity.size() ? p.angular_velocity[b] : engine::Vec3::Zero();
    const std::int32_t t = p.clump_template[b];
    if (t == engine::kLoneSphere) {
      out.centre.push_back(p.position[b]);
      out.radius.push_back(p.radius[b]);
      out.body_id.push_back(id);
      out.velocity.push_back(v);
      out.size.push_back(2.0 * p.radius[b]);
      continue;
    }
    if (t < 0 || static_cast<std::size_t>(t) >= state.templates.size()) {
      throw std::invalid_argument("particle " + std::to_string(id) + ": template index " + std::to_string(t) +
                                  " outside the " + std::to_string(state.templates.size()) + " templates");
    }
    const engine::ClumpTemplate& tmpl = state.templates[static_cast<std::size_t>(t)];
    const TemplateFacts& f = facts[static_cast<std::size_t>(t)];
    const Eigen::Matrix3d rotation = p.template_orientation(b).toRotationMatrix();
    for (const engine::TemplateSphere& s : tmpl.spheres) {
      const engine::Vec3 arm = rotation * (s.centre - f.centre_of_mass) * p.scale[b];
      out.centre.push_back(p.position[b] + arm);
      out.radius.push_back(s.radius * p.scale[b]);
      out.body_id.push_back(id);
      out.velocity.push_back(v + w.cross(arm));
      out.size.push_back(f.sieve_size * p.scale[b]);
    }
  }
  return out;
}

Bounds sphere_bounds(const SphereSet& spheres) {
  if (spheres.centre.empty()) throw std::invalid_argument("no spheres to bound");
  Bounds b{engine::Vec3::Constant(1e300), engine::Vec3::Constant(-1e300)};
  for (std::size_t i = 0; i < spheres.centre.size(); ++i) {
    b.min = b.min.cwiseMin(spheres.centre[i] - engine::Vec3::Constant(spheres.radius[i]));
    b.max = b.max.cwiseMax(spheres.centre[i] + engine::Vec3::Constant(spheres.radius[i]));
  }
  return b;
}

}  // namespace ballast::render
