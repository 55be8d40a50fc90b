#pragma once
/// Drawing spheres and walls into an offscreen picture.
#include <memory>
#include <vector>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/sphere_set.hpp"
#include "render/wall_mesh.hpp"

namespace ballast::render {

/// The largest picture side in pixels, well inside OSMesa's 16384 (OSMESA_MAX_WIDTH).
inline constexpr int kMaxPictureSide = 8192;

/// Colours of the parts of a picture that do not come from the data.
struct Palette {
  Rgb background{255, 255, 255};
  Rgb floor{170, 170, 170};
  Rgb see_through_wall{120, 150, 190};
  double see_through_opacity = 0.22;  ///< of tubes, side planes and meshes, 0..1
};

/// An OpenGL context and the compiled programs, reused for picture after picture. Not thread-safe: one
/// Renderer per thread (the OSMesa context is current on the thread that created it).
class Renderer {
 public:
  /// Creates the OSMesa context and compiles the shaders; throws RenderError when it cannot.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws opaque walls, then the spheres as impostors (colours[i] for sphere i), then the see-through walls
  /// back faces first, and reads the picture back. Throws std::invalid_argument for a size outside 1..8192 or
  /// colours that do not match the spheres.
  Image draw(const SphereSet& spheres, const std::vector<Rgb>& colors,
             const std::vector<WallTriangles>& walls, const Camera& camera, int width, int height,
             const Palette& palette = {});

  /// GL_VERSION and GL_RENDERER of the context.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ballast::render
