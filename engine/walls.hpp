#pragma once
/// Sphere contact geometry of the analytic walls (plane, finite cylinder).
#include "engine/scene.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// Where a sphere touches a wall: the wall's surface point, the unit normal from it to the sphere's centre,
/// and the distance between them (contact when distance < radius).
struct WallPoint {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double distance = 0.0;  ///< m
};

/// Closest point of a plane (shifted by `offset`) to `centre`. Only the side the normal points to is solid
/// ground: a centre behind the plane gets a negative distance, i.e. a deep overlap.
WallPoint closest_point(const PlaneShape& plane, const Vec3& offset, const Vec3& centre);

/// Closest point of an open tube of zero thickness (shifted by `offset`) to `centre`: on its mantle when the
/// centre lies between the end circles, on a rim circle otherwise; the normal points from the surface to the
/// centre, so the tube holds particles inside and pushes away those outside.
WallPoint closest_point(const CylinderShape& cylinder, const Vec3& offset, const Vec3& centre);

}  // namespace ballast::engine
