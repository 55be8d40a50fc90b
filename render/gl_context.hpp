#pragma once
/// An offscreen OpenGL context through OSMesa (Mesa's llvmpipe on the CPU: no display, no GPU).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ballast::render {

/// The renderer could not get or use OpenGL; the message says which step failed.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An OSMesa context with an RGBA colour buffer and a 24-bit depth buffer, current on the creating thread.
/// Asks for an OpenGL 4.5 core profile, then 3.3 core, then whatever compatibility context OSMesa gives (it
/// must still reach OpenGL 3.3, which the shaders need). One context per thread; not copyable.
class GlContext {
 public:
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes the context current, drawing into a width x height buffer (reallocated when the size changes).
  void bind(int width, int height);
  /// GL_VERSION and GL_RENDERER, e.g. "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string description() const;
  int width() const { return width_; }    ///< pixels of the bound buffer
  int height() const { return height_; }  ///< pixels of the bound buffer

 private:
  void* context_ = nullptr;  // OSMesaContext, kept opaque so that users need not include osmesa.h
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

/// Compiles and links a vertex and a fragment shader; throws RenderError with the driver's log.
unsigned compile_program(const char* vertex_source, const char* fragment_source);

}  // namespace ballast::render
