#pragma once
/// Cameras: named views framed on a state's bounds, and the OpenGL view and projection matrices.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "engine/vec.hpp"
#include "render/sphere_set.hpp"

namespace ballast::render {

/// A pinhole (perspective) or parallel (orthographic) camera, world frame, m.
struct Camera {
  engine::Vec3 eye = engine::Vec3(0.0, -1.0, 0.0);
  engine::Vec3 target = engine::Vec3::Zero();
  engine::Vec3 up =
      engine::Vec3::UnitZ();       ///< the picture's up direction (need not be orthogonal to the view)
  double vertical_fov_deg = 30.0;  ///< perspective: full vertical field of view, degrees
  bool orthographic = false;
  double ortho_half_height = 0.5;  ///< orthographic: half the picture's height in the world, m
  double near_distance = 0.01;     ///< m, along the view direction
  double far_distance = 100.0;     ///< m
};

/// The named views: front looks along +y (x to the right, z up), top looks down -z (x right, y up), iso looks
/// from (+x, -y, +z) toward the centre.
enum class NamedView { Front, Top, Iso };

/// "front", "top" or "iso".
const char* named_view_name(NamedView view);

/// Parses "front", "top" or "iso"; empty for anything else.
std::optional<NamedView> parse_named_view(const std::string& name);

/// A camera looking along the named view at `bounds`, placed so that every corner of the box lies inside the
/// picture with a 5% margin (each corner's distance need along the right and up axes solved exactly, not
/// through a bounding sphere, so a flat heap fills a front view). `aspect` is width / height.
Camera framed_camera(NamedView view, const Bounds& bounds, double aspect, bool orthographic);

/// A camera from `eye` to `target`; up is +z unless the view is nearly vertical (then +y). Orthographic
/// cameras get the half height that frames `bounds`; near and far planes enclose `bounds`.
Camera look_at_camera(const engine::Vec3& eye, const engine::Vec3& target, const Bounds& bounds,
                      double aspect, bool orthographic);

/// World to view (camera at the origin looking down -z, y up), as gluLookAt builds it (OpenGL 2.1 reference
/// pages, gluLookAt). Throws std::invalid_argument if eye == target or up is parallel to the view.
Eigen::Matrix4d view_matrix(const Camera& camera);

/// View to clip space: gluPerspective's matrix (cot(fovy/2)/aspect, cot(fovy/2), ...) or glOrtho's, with
/// depth mapped from [near, far] to [-1, 1] (OpenGL 2.1 reference pages, gluPerspective and glOrtho).
Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect);

/// Pixels per metre at the target's distance (exact everywhere for an orthographic camera), for `height`
/// pixels: perspective (height / 2) / tan(fovy / 2) / |target - eye|, orthographic (height / 2) / half
/// height.
double pixels_per_metre_at_target(const Camera& camera, int height);

}  // namespace ballast::render
