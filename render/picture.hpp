#pragma once
/// From a particle state and a request to a finished picture: spheres, colours, walls, camera, scale bar.
#include <optional>
#include <string>
#include <utility>

#include <stdexcept>

#include "render/camera.hpp"
#include "render/color_map.hpp"
#include "render/cut.hpp"
#include "render/renderer.hpp"

namespace ballast::render {

/// What picture to make of a state.
struct PictureRequest {
  int width = 1024, height = 768;  ///< pixels
  NamedView view = NamedView::Front;
  std::optional<engine::Vec3> eye, target;  ///< both given: look from eye to target instead of the named view
  bool orthographic = false;
  ColorField color = ColorField::Size;
  bool scale_bar = true;
  Palette palette;
  std::optional<Cut> cut;  ///< draw only this slab (framed on its spheres)
};

/// A cut that holds no particle's centre: nothing to draw, and the caller's cut is what to change.
class EmptyCut : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// How a picture size is written, for error messages.
inline constexpr const char* kPictureSizeRule = "expected WIDTHxHEIGHT, 1..8192 pixels each, e.g. 1024x768";

/// "WIDTHxHEIGHT" as (width, height), each 1..kMaxPictureSide; nullopt for anything else.
std::optional<std::pair<int, int>> parse_picture_size(const std::string& text);

/// The camera `request` asks for, framed on `spheres`.
Camera request_camera(const PictureRequest& request, const SphereSet& spheres);

/// Draws `state` as `request` says. Throws std::invalid_argument for a state without spheres or a bad size,
/// EmptyCut for a cut without spheres.
Image render_picture(Renderer& renderer, const ParticleState& state, const PictureRequest& request);

}  // namespace ballast::render
