#include "render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace ballast::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMargin = 1.05;  // 5% border around the framed box

/// Right, up and backward (toward the eye) unit vectors of a camera looking along `forward`.
struct Basis {
  engine::Vec3 right, up, back;
};

Basis basis(const engine::Vec3& forward, const engine::Vec3& up_hint) {
  const engine::Vec3 f = forward.normalized();
  const engine::Vec3 s = f.cross(up_hint);
  if (s.norm() < 1e-9 * up_hint.norm())
    throw std::invalid_argument("camera up direction is parallel to the view");
  const engine::Vec3 right = s.normalized();
  return {right, right.cross(f), -f};
}

engine::Vec3 default_up(const engine::Vec3& forward) {
  const engine::Vec3 f = forward.normalized();
  return std::abs(f.z()) > 0.999 ? engine::Vec3::UnitY() : engine::Vec3::UnitZ();
}

/// The 8 corners of the box relative to its centre.
std::array<engine::Vec3, 8> corners(const Bounds& b) {
  std::array<engine::Vec3, 8> out;
  const engine::Vec3 h = 0.5 * (b.max - b.min);
  for (int i = 0; i < 8; ++i) {
    out[i] = engine::Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  return out;
}

/// Half height that frames the box orthographically, and the box's depth half-extent along the view.
void ortho_extent(const Basis& e, const Bounds& b, double aspect, double& half_height, double& depth) {
  half_height = 0.0;
  depth = 0.0;
  for (const engine::Vec3& c : corners(b)) {
    half_height = std::max({half_height, std::abs(c.dot(e.up)), std::abs(c.dot(e.right)) / aspect});
    depth = std::max(depth, std::abs(c.dot(e.back)));
  }
  half_height = std::max(half_height * kMargin, 1e-6);
}

void set_clip_planes(Camera& camera, const Bounds& b) {
  const double radius = 0.5 * (b.max - b.min).norm();
  const double distance = (b.centre() - camera.eye).norm();
  // Walls (the floor quad, a lifted tube) reach beyond the particles' box: leave room behind it.
  camera.far_distance = distance + 4.0 * radius + 1e-3;
  camera.near_distance = std::max(distance - 1.5 * radius, 1e-4 * camera.far_distance);
}

}  // namespace

const char* named_view_name(NamedView view) {
  switch (view) {
    case NamedView::Front: return "front";
    case NamedView::Top: return "top";
    case NamedView::Iso: return "iso";
  }
  return "front";
}

std::optional<NamedView> parse_named_view(const std::string& name) {
  for (NamedView view : {NamedView::Front, NamedView::Top, NamedView::Iso})
    if (name == named_view_name(view)) return view;
  return std::nullopt;
}

Camera framed_camera(NamedView view, const Bounds& bounds, double aspect, bool orthographic) {
  engine::Vec3 forward = engine::Vec3::UnitY(), up = engine::Vec3::UnitZ();
  switch (view) {
    case NamedView::Front:
      forward = engine::Vec3::UnitY();
      up = engine::Vec3::UnitZ();
      break;
    case NamedView::Top:
      forward = -engine::Vec3::UnitZ();
      up = engine::Vec3::UnitY();
      break;
    case NamedView::Iso:
      forward = engine::Vec3(-1.0, 1.0, -1.0).normalized();
      up = engine::Vec3::UnitZ();
      break;
  }
  const Basis e = basis(forward, up);
  Camera camera;
  camera.target = bounds.centre();
  camera.up = up;
  camera.orthographic = orthographic;
  double distance = 0.0;
  if (orthographic) {
    double depth = 0.0;
    ortho_extent(e, bounds, aspect, camera.ortho_half_height, depth);
    distance = 2.0 * depth + 1.0 * (bounds.max - bounds.min).norm() + 1e-3;
  } else {
    // A corner at (x, y) across and z toward the eye is inside the picture when |y| <= (d - z) tan(fovy/2)
    // and |x| <= (d - z) tan(fovy/2) aspect; the distance is the largest d those need.
    const double t = std::tan(0.5 * camera.vertical_fov_deg * kPi / 180.0);
    for (const engine::Vec3& c : corners(bounds)) {
      const double across = std::max(std::abs(c.dot(e.up)), std::abs(c.dot(e.right)) / aspect) * kMargin;
      distance = std::max(distance, c.dot(e.back) + across / t);
    }
  }
  camera.eye = camera.target + distance * e.back;
  set_clip_planes(camera, bounds);
  return camera;
}

Camera look_at_camera(const engine::Vec3& eye, const engine::Vec3& target, const Bounds& bounds,
                      double aspect, bool orthographic) {
  if ((target - eye).norm() <= 0.0) throw std::invalid_argument("camera eye and target are the same point");
  Camera camera;
  camera.eye = eye;
  camera.target = target;
  camera.up = default_up(target - eye);
  camera.orthographic = orthographic;
  if (orthographic) {
    double depth = 0.0;
    ortho_extent(basis(target - eye, camera.up), bounds, aspect, camera.ortho_half_height, depth);
  }
  set_clip_planes(camera, bounds);
  // A given eye may sit anywhere: keep the far plane behind the box seen from there.
  camera.far_distance = std::max(camera.far_distance, (bounds.centre() - eye).norm() * 2.0 + 1e-3);
  return camera;
}

Eigen::Matrix4d view_matrix(const Camera& camera) {
  const engine::Vec3 forward = camera.target - camera.eye;
  if (forward.norm() <= 0.0) throw std::invalid_argument("camera eye and target are the same point");
  const Basis e = basis(forward, camera.up);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = e.right.transpose();
  m.block<1, 3>(1, 0) = e.up.transpose();
  m.block<1, 3>(2, 0) = e.back.transpose();
  m(0, 3) = -e.right.dot(camera.eye);
  m(1, 3) = -e.up.dot(camera.eye);
  m(2, 3) = -e.back.dot(camera.eye);
  return m;
}

Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect) {
  const double n = camera.near_distance, f = camera.far_distance;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  if (camera.orthographic) {
    const double h = camera.ortho_half_height, w = h * aspect;
    m(0, 0) = 1.0 / w;
    m(1, 1) = 1.0 / h;
    m(2, 2) = -2.0 / (f - n);
    m(2, 3) = -(f + n) / (f - n);
    m(3, 3) = 1.0;
  } else {
    const double cot = 1.0 / std::tan(0.5 * camera.vertical_fov_deg * kPi / 180.0);
    m(0, 0) = cot / aspect;
    m(1, 1) = cot;
    m(2, 2) = (f + n) / (n - f);
    m(2, 3) = 2.0 * f * n / (n - f);
    m(3, 2) = -1.0;
  }
  return m;
}

double pixels_per_metre_at_target(const Camera& camera, int height) {
  if (camera.orthographic) return 0.5 * height / camera.ortho_half_height;
  const double t = std::tan(0.5 * camera.vertical_fov_deg * kPi / 180.0);
  return 0.5 * height / t / (camera.target - camera.eye).norm();
}

}  // namespace ballast::render
