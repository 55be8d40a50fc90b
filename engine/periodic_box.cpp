// A domain periodic along one axis: the checks that make the minimum image the only image a contact can
// see, and the wrap that brings bodies back into the box at each neighbour-list rebuild.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/simulation_impl.hpp"

namespace ballast::engine {
namespace {

const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

}  // namespace

void Simulation::Impl::setup_periodic() {
  keep_low = domain.min;
  keep_high = domain.max;
  if (!domain.periodic()) return;
  const int a = domain.periodic_axis;
  if (a < 0 || a > 2) throw SceneError("domain/periodic: the axis must be x, y or z");
  keep_low[a] = -std::numeric_limits<double>::infinity();
  keep_high[a] = std::numeric_limits<double>::infinity();
  periodic = PeriodicAxis{a, domain.min[a], domain.period()};
  mesh_extent.assign(walls.size(), {0.0, 0.0});
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const auto* mesh = std::get_if<MeshShape>(&walls[w].shape);
    if (!mesh) continue;
    double low = std::numeric_limits<double>::max(), high = std::numeric_limits<double>::lowest();
    for (const Vec3& v : mesh->mesh.vertices) {
      low = std::min(low, v[a]);
      high = std::max(high, v[a]);
    }
    mesh_extent[w] = {low, high};
  }
  const std::string problem = periodic_box_problem(largest_body_diameter());
  if (!problem.empty()) throw SceneError(problem);
}

double Simulation::Impl::largest_body_diameter() const {
  double largest = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (bodies.active[b]) largest = std::max(largest, 2.0 * bodies.radius[b]);
  }
  return largest;
}

// A contact sees one image of its partner only if the period exceeds twice the reach of any pair, and a wall
// touches the bodies beside it, not their images, only if it keeps that reach from the periodic faces (or is
// a plane along the axis, the same in every image). The reach is a body's diameter plus the skin.
std::string Simulation::Impl::periodic_box_problem(double largest_diameter) const {
  if (!periodic) return "";
  const int a = periodic->axis;
  const double reach = largest_diameter + skin, low = domain.min[a], high = domain.max[a];
  std::ostringstream s;
  if (!(periodic->length >= 2.0 * reach)) {
    s << "domain/periodic: the period along " << axis_name(a) << ", " << periodic->length
      << " m, is shorter than two particle sizes plus the skin (2 x " << reach
      << " m), so a particle could touch two images of another";
    return s.str();
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const WallSpec& wall = walls[w];
    const Vec3& offset = wall_offsets[w];
    double from = 0.0, to = 0.0;
    if (const auto* plane = std::get_if<PlaneShape>(&wall.shape)) {
      if (std::abs(plane->normal[a]) <= 1e-12 * plane->normal.norm()) continue;
      s << "walls/" << w << ": a plane across the periodic axis " << axis_name(a)
        << " would cut the endless cell; only planes along it (normal[" << a << "] = 0) are allowed";
      return s.str();
    } else if (const auto* cylinder = std::get_if<CylinderShape>(&wall.shape)) {
      const Vec3 axis = cylinder->axis.normalized();
      const double across = cylinder->radius * std::sqrt(std::max(0.0, 1.0 - axis[a] * axis[a]));
      const double end0 = cylinder->base[a] + offset[a], end1 = end0 + axis[a] * cylinder->height;
      from = std::min(end0, end1) - across;
      to = std::max(end0, end1) + across;
    } else if (turns(w)) {
      // Where its vertices are now: a long sleeper's reach would overstate a small tilt's sweep.
      const WallTurn& t = wall_turns[w];
      from = std::numeric_limits<double>::max();
      to = std::numeric_limits<double>::lowest();
      for (const Vec3& v : std::get<MeshShape>(wall.shape).mesh.vertices) {
        const double at = t.centre0[a] + offset[a] + t.turn.row(a).dot(v - t.centre0);
        from = std::min(from, at);
        to = std::max(to, at);
      }
    } else {
      from = mesh_extent[w][0] + offset[a];
      to = mesh_extent[w][1] + offset[a];
    }
    if (from < low + reach || to > high - reach) {
      s << "walls/" << w << ": spans " << axis_name(a) << " = [" << from << ", " << to
        << "] m, within a particle size plus the skin (" << reach << " m) of the periodic faces at " << low
        << " and " << high << " m; a wall must keep clear of them or lie along the axis";
      return s.str();
    }
  }
  return "";
}

// Bodies whose centres have left the box along the periodic axis come back through the opposite face; their
// spheres follow (a clump may then straddle the face). Done only at a rebuild, so between rebuilds every
// pair's image stays the one the neighbour search chose.
void Simulation::Impl::wrap_into_period() {
  if (!periodic) return;
  const int a = periodic->axis;
  const double low = domain.min[a], length = periodic->length;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies.active[b]) continue;
    const double x = bodies.position[b][a];
    if (x >= low && x < low + length) continue;
    bodies.position[b][a] = x - length * std::floor((x - low) / length);
    if (bodies.position[b][a] >= low + length) bodies.position[b][a] = low;  // x just below low rounds up to it
    place_spheres(b);
  }
}

}  // namespace ballast::engine
