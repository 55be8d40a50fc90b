#define GL_GLEXT_PROTOTYPES 1
#include "render/renderer.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include <cstring>
#include <stdexcept>

#include "render/gl_context.hpp"
#include "render/shaders.hpp"

namespace ballast::render {

namespace {

void set_matrix(GLuint program, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as OpenGL expects with transpose = GL_FALSE
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
}

}  // namespace

struct Renderer::Impl {
  GlContext context;
  GLuint sphere_program = 0, wall_program = 0;
  GLuint vao = 0, sphere_buffer = 0, color_buffer = 0, wall_buffer = 0;
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  Impl& g = *impl_;
  g.sphere_program = compile_program(kSphereVertexShader, kSphereFragmentShader);
  g.wall_program = compile_program(kWallVertexShader, kWallFragmentShader);
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.sphere_buffer);
  glGenBuffers(1, &g.color_buffer);
  glGenBuffers(1, &g.wall_buffer);
}

Renderer::~Renderer() {
  Impl& g = *impl_;
  glDeleteBuffers(1, &g.sphere_buffer);
  glDeleteBuffers(1, &g.color_buffer);
  glDeleteBuffers(1, &g.wall_buffer);
  glDeleteVertexArrays(1, &g.vao);
  glDeleteProgram(g.sphere_program);
  glDeleteProgram(g.wall_program);
}

std::string Renderer::description() const { return impl_->context.description(); }

namespace {

void draw_walls(GLuint program, GLuint vao, GLuint buffer, const std::vector<WallTriangles>& walls,
                bool translucent, const Palette& palette) {
  glUseProgram(program);
  glBindVertexArray(vao);
  const Rgb c = translucent ? palette.see_through_wall : palette.floor;
  glUniform4f(glGetUniformLocation(program, "wall_color"), c.r / 255.0f, c.g / 255.0f, c.b / 255.0f,
              translucent ? static_cast<float>(palette.see_through_opacity) : 1.0f);
  for (const WallTriangles& wall : walls) {
    if (wall.translucent != translucent || wall.positions.empty()) continue;
    const std::size_t n = wall.positions.size();
    std::vector<float> interleaved(2 * n);
    for (std::size_t v = 0; v < n / 3; ++v) {
      std::memcpy(&interleaved[6 * v], &wall.positions[3 * v], 3 * sizeof(float));
      std::memcpy(&interleaved[6 * v + 3], &wall.normals[3 * v], 3 * sizeof(float));
    }
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                 interleaved.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glVertexAttribDivisor(0, 0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glVertexAttribDivisor(1, 0);
    if (translucent) {
      // Back faces, then front faces: the far side of a tube blends first, as order-dependent blending needs.
      glEnable(GL_CULL_FACE);
      for (const GLenum face : {GL_FRONT, GL_BACK}) {
        glCullFace(face);
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(n / 3));
      }
      glDisable(GL_CULL_FACE);
    } else {
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(n / 3));
    }
  }
}

}  // namespace

Image Renderer::draw(const SphereSet& spheres, const std::vector<Rgb>& colors,
                     const std::vector<WallTriangles>& walls, const Camera& camera, int width, int height,
                     const Palette& palette) {
  if (width < 1 || height < 1 || width > kMaxPictureSide || height > kMaxPictureSide) {
    throw std::invalid_argument("picture size " + std::to_string(width) + "x" + std::to_string(height) +
                                " outside 1x1..8192x8192");
  }
  if (colors.size() != spheres.count()) throw std::invalid_argument("one colour per sphere is needed");
  Impl& g = *impl_;
  g.context.bind(width, height);
  const double aspect = static_cast<double>(width) / height;
  const Eigen::Matrix4d view = view_matrix(camera), projection = projection_matrix(camera, aspect);

  glViewport(0, 0, width, height);
  glClearColor(palette.background.r / 255.0f, palette.background.g / 255.0f, palette.background.b / 255.0f,
               1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);

  for (const GLuint program : {g.wall_program, g.sphere_program}) {
    glUseProgram(program);
    set_matrix(program, "view", view);
    set_matrix(program, "projection", projection);
    glUniform1i(glGetUniformLocation(program, "orthographic"), camera.orthographic ? 1 : 0);
  }
  draw_walls(g.wall_program, g.vao, g.wall_buffer, walls, false, palette);

  if (spheres.count() > 0) {
    std::vector<float> packed(4 * spheres.count());
    std::vector<std::uint8_t> rgb(3 * spheres.count());
    for (std::size_t i = 0; i < spheres.count(); ++i) {
      for (int k = 0; k < 3; ++k) packed[4 * i + k] = static_cast<float>(spheres.centre[i][k]);
      packed[4 * i + 3] = static_cast<float>(spheres.radius[i]);
      rgb[3 * i] = colors[i].r, rgb[3 * i + 1] = colors[i].g, rgb[3 * i + 2] = colors[i].b;
    }
    glUseProgram(g.sphere_program);
    glBindVertexArray(g.vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.sphere_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(packed.size() * sizeof(float)), packed.data(),
                 GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(0, 1);
    glBindBuffer(GL_ARRAY_BUFFER, g.color_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(rgb.size()), rgb.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
    glVertexAttribDivisor(1, 1);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(spheres.count()));
    glVertexAttribDivisor(0, 0);
    glVertexAttribDivisor(1, 0);
  }

  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  draw_walls(g.wall_program, g.vao, g.wall_buffer, walls, true, palette);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);

  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  std::vector<std::uint8_t> bottom_up(image.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    throw RenderError("OpenGL error " + std::to_string(error) + " while drawing");
  }
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y) {
    std::memcpy(&image.rgba[row * y], &bottom_up[row * (height - 1 - y)], row);
  }
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  return image;
}

}  // namespace ballast::render
