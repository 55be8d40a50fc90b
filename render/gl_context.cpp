#define GL_GLEXT_PROTOTYPES 1
#include "render/gl_context.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdio>

namespace ballast::render {

namespace {

OSMesaContext create_context() {
  // OSMesaCreateContextAttribs (Mesa 11.2+) is the way to a core profile; see GL/osmesa.h.
  for (const int major_minor : {45, 33}) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           major_minor / 10,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           major_minor % 10,
                           0};
    if (OSMesaContext c = OSMesaCreateContextAttribs(attribs, nullptr)) return c;
  }
  return OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
}

std::string shader_log(GLuint object, bool program) {
  GLint length = 0;
  program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length)
          : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  program ? glGetProgramInfoLog(object, length, nullptr, log.data())
          : glGetShaderInfoLog(object, length, nullptr, log.data());
  return log;
}

GLuint compile_shader(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = shader_log(shader, false);
    glDeleteShader(shader);
    throw RenderError(std::string(kind == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log);
  }
  return shader;
}

}  // namespace

GlContext::GlContext() {
  OSMesaContext c = create_context();
  if (!c) throw RenderError("OSMesa: cannot create an OpenGL context");
  context_ = c;
  bind(16, 16);
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  int major = 0, minor = 0;
  if (!version || std::sscanf(version, "%d.%d", &major, &minor) != 2 || major * 10 + minor < 33) {
    OSMesaDestroyContext(c);
    context_ = nullptr;
    throw RenderError(std::string("OSMesa gives OpenGL ") + (version ? version : "(none)") +
                      "; 3.3 is needed");
  }
}

GlContext::~GlContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void GlContext::bind(int width, int height) {
  if (width != width_ || height != height_) {
    buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    width_ = width;
    height_ = height;
  }
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE, width,
                         height)) {
    throw RenderError("OSMesa: cannot make the context current at " + std::to_string(width) + "x" +
                      std::to_string(height));
  }
}

std::string GlContext::description() const {
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + ", " + (renderer ? renderer : "?");
}

unsigned compile_program(const char* vertex_source, const char* fragment_source) {
  const GLuint vs = compile_shader(GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = compile_shader(GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = shader_log(program, true);
    glDeleteProgram(program);
    throw RenderError("shader program: " + log);
  }
  return program;
}

}  // namespace ballast::render
