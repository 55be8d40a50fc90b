#include "render/shaders.hpp"

namespace ballast::render {

// Lighting for both programs: a key light from the upper left behind the viewer plus a weaker fill from the
// right, Lambert diffuse and a Blinn-Phong highlight (Blinn 1977), in view space.
#define BALLAST_LIGHTING                                                                \
  "const vec3 kKey = normalize(vec3(-0.4, 0.6, 0.7));\n"                                \
  "const vec3 kFill = normalize(vec3(0.6, -0.2, 0.5));\n"                               \
  "vec3 shade(vec3 base, vec3 n, vec3 to_eye) {\n"                                      \
  "  float diffuse = max(dot(n, kKey), 0.0) * 0.65 + max(dot(n, kFill), 0.0) * 0.2;\n"  \
  "  float highlight = pow(max(dot(n, normalize(kKey + to_eye)), 0.0), 40.0) * 0.25;\n" \
  "  return base * (0.28 + diffuse) + vec3(highlight);\n"                               \
  "}\n"

const char* const kSphereVertexShader = R"(#version 330 core
layout(location = 0) in vec4 sphere;  // world centre (m), radius (m)
layout(location = 1) in vec3 color;
uniform mat4 view;
uniform mat4 projection;
uniform bool orthographic;
out vec3 quad_point;  // view space
flat out vec3 centre;
flat out float radius;
flat out vec3 base_color;
const vec2 kCorners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
void main() {
  centre = (view * vec4(sphere.xyz, 1.0)).xyz;
  radius = sphere.w;
  base_color = color;
  vec2 k = kCorners[gl_VertexID];
  vec3 p;
  if (orthographic) {
    p = centre + vec3(k * radius, 0.0);
  } else {
    float d = length(centre);
    if (d <= radius * 1.001) {  // the eye inside the sphere: draw nothing
      gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
      quad_point = vec3(0.0);
      return;
    }
    vec3 w = -centre / d;
    vec3 u = normalize(abs(w.y) < 0.99 ? cross(vec3(0.0, 1.0, 0.0), w) : cross(vec3(1.0, 0.0, 0.0), w));
    vec3 v = cross(w, u);
    float s = radius * d / sqrt(d * d - radius * radius);
    p = centre + s * (k.x * u + k.y * v);
  }
  quad_point = p;
  gl_Position = projection * vec4(p, 1.0);
}
)";

const char* const kSphereFragmentShader = "#version 330 core\n" BALLAST_LIGHTING R"(
in vec3 quad_point;
flat in vec3 centre;
flat in float radius;
flat in vec3 base_color;
uniform mat4 projection;
uniform bool orthographic;
out vec4 frag_color;
void main() {
  vec3 origin = orthographic ? vec3(quad_point.xy, 0.0) : vec3(0.0);
  vec3 dir = orthographic ? vec3(0.0, 0.0, -1.0) : normalize(quad_point);
  vec3 oc = origin - centre;
  float b = dot(dir, oc);
  float h = b * b - (dot(oc, oc) - radius * radius);
  if (h < 0.0) discard;
  vec3 hit = origin + (-b - sqrt(h)) * dir;
  vec3 n = (hit - centre) / radius;
  vec4 clip = projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;  // window depth for the default glDepthRange(0, 1)
  frag_color = vec4(shade(base_color, n, -dir), 1.0);
}
)";

const char* const kWallVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view;
uniform mat4 projection;
out vec3 view_point;
out vec3 view_normal;
void main() {
  vec4 p = view * vec4(position, 1.0);
  view_point = p.xyz;
  view_normal = mat3(view) * normal;  // view is a rotation plus a translation
  gl_Position = projection * p;
}
)";

const char* const kWallFragmentShader = "#version 330 core\n" BALLAST_LIGHTING R"(
in vec3 view_point;
in vec3 view_normal;
uniform vec4 wall_color;
uniform bool orthographic;
out vec4 frag_color;
void main() {
  vec3 to_eye = orthographic ? vec3(0.0, 0.0, 1.0) : normalize(-view_point);
  vec3 n = normalize(view_normal);
  if (dot(n, to_eye) < 0.0) n = -n;  // lit from whichever side is seen
  frag_color = vec4(shade(wall_color.rgb, n, to_eye), wall_color.a);
}
)";

}  // namespace ballast::render
