#pragma once
/// An 8-bit RGBA picture in memory, top row first, and its PNG form (libpng).
#include <cstdint>
#include <string>
#include <vector>

namespace ballast::render {

/// 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// Width x height pixels, RGBA, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< 4 bytes per pixel

  /// The colour of pixel (x, y), x from the left, y from the top.
  Rgb at(int x, int y) const {
    const std::uint8_t* p = &rgba[4 * (static_cast<std::size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
  /// Sets pixel (x, y) to `c`, opaque; pixels outside the picture are ignored.
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::uint8_t* p = &rgba[4 * (static_cast<std::size_t>(y) * width + x)];
    p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 255;
  }
};

/// Writes `image` as an 8-bit RGB PNG. Throws std::runtime_error naming the path when it cannot.
void write_png(const std::string& path, const Image& image);
/// `image` as PNG bytes (for a caller that serves or caches them).
std::vector<std::uint8_t> encode_png(const Image& image);
/// Reads a PNG (any bit depth or colour type, converted to 8-bit RGBA). Throws std::runtime_error naming the
/// path.
Image read_png(const std::string& path);

}  // namespace ballast::render
