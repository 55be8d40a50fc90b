#pragma once
/// A cut through a scene: the slab of it to draw alone, so that a bed's inside shows (the ballast under and
/// beside a sleeper, seen along the track), as a section drawing does.
#include <optional>
#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "render/sphere_set.hpp"

namespace ballast::render {

/// The slab |x[axis] - position| <= thickness / 2.
struct Cut {
  int axis = 1;            ///< 0, 1, 2: x, y, z
  double position = 0.0;   ///< m
  double thickness = 0.0;  ///< m, > 0
};

/// How a cut is written, for error messages.
inline constexpr const char* kCutRule =
    "expected AXIS:POSITION:THICKNESS, AXIS x, y or z, POSITION and THICKNESS in m, THICKNESS > 0 (e.g. y:0:0.3)";

/// "AXIS:POSITION:THICKNESS" as a Cut; nullopt for anything else.
std::optional<Cut> parse_cut(const std::string& text);

/// The cut as parse_cut reads it ("y:0:0.3"), for cache names and captions.
std::string cut_text(const Cut& cut);

/// The spheres whose centres lie in the slab.
SphereSet spheres_in_cut(const SphereSet& spheres, const Cut& cut);

/// The walls that belong in a picture of the slab: meshes with a vertex in it (a sleeper cut through), planes
/// and tubes that lie along the cut (a floor, a side mould); planes across it (end walls, which would cover
/// the view) and meshes wholly outside it (the other sleepers) are left out.
std::vector<engine::WallSpec> walls_in_cut(const std::vector<engine::WallSpec>& walls, const Cut& cut);

}  // namespace ballast::render
