#include "engine/walls.hpp"

#include <algorithm>
#include <cmath>

namespace ballast::engine {

WallPoint closest_point(const PlaneShape& plane, const Vec3& offset, const Vec3& centre) {
  const double signed_distance = plane.normal.dot(centre - (plane.point + offset));
  return {centre - plane.normal * signed_distance, plane.normal, signed_distance};
}

WallPoint closest_point(const CylinderShape& cylinder, const Vec3& offset, const Vec3& centre) {
  const Vec3 base = cylinder.base + offset;
  const Vec3 relative = centre - base;
  const double axial = cylinder.axis.dot(relative);
  Vec3 radial = relative - cylinder.axis * axial;
  const double radial_length = radial.norm();
  // On the axis every mantle point is equally near; any perpendicular direction will do.
  const Vec3 radial_unit = radial_length > 0.0 ? Vec3(radial / radial_length)
                                               : Vec3(cylinder.axis.unitOrthogonal());
  const double clamped_axial = std::clamp(axial, 0.0, cylinder.height);
  const Vec3 point = base + cylinder.axis * clamped_axial + radial_unit * cylinder.radius;
  Vec3 to_centre = centre - point;
  const double distance = to_centre.norm();
  Vec3 normal;
  if (distance > 0.0) {
    normal = to_centre / distance;
  } else {
    normal = -radial_unit;  // centre on the surface: take the inward side, where the sample sits
  }
  return {point, normal, distance};
}

}  // namespace ballast::engine
