#pragma once
/// GLSL 3.30 sources of the renderer's two programs: sphere impostors and lit wall triangles.

namespace ballast::render {

/// Sphere impostors (one instanced quad per sphere). The vertex shader places a quad that covers the sphere's
/// silhouette: orthographic, the square of half size r facing the screen; perspective, a square facing the
/// eye through the centre with half size r D / sqrt(D^2 - r^2), the radius of the tangent cone's
/// cross-section there (D: eye to centre), so every ray that meets the sphere crosses the quad. The fragment
/// shader intersects its pixel's ray with the sphere, discards misses, writes the hit's depth and shades the
/// hit.
extern const char* const kSphereVertexShader;
extern const char* const kSphereFragmentShader;

/// Wall triangles, lit from both sides, with a uniform colour and opacity.
extern const char* const kWallVertexShader;
extern const char* const kWallFragmentShader;

}  // namespace ballast::render
