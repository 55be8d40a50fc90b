// PNG through libpng's simplified API (png.h, "simplified API", libpng 1.6), which handles every colour
// type on reading and needs no setjmp in the caller.
#include <png.h>

#include <cstring>
#include <stdexcept>

#include "render/image.hpp"

namespace ballast::render {

namespace {

png_image rgb_header(const Image& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  return png;
}

/// RGB copy: the pictures are opaque, and an alpha channel would only make viewers draw a checkerboard.
std::vector<std::uint8_t> rgb_pixels(const Image& image) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
  for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) std::memcpy(&rgb[3 * i], &image.rgba[4 * i], 3);
  return rgb;
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  png_image png = rgb_header(image);
  png.format = PNG_FORMAT_RGB;
  const std::vector<std::uint8_t> rgb = rgb_pixels(image);
  if (!png_image_write_to_file(&png, path.c_str(), 0, rgb.data(), 0, nullptr)) {
    throw std::runtime_error("cannot write PNG " + path + ": " + png.message);
  }
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  png_image png = rgb_header(image);
  png.format = PNG_FORMAT_RGB;
  const std::vector<std::uint8_t> rgb = rgb_pixels(image);
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, rgb.data(), 0, nullptr)) {
    throw std::runtime_error(std::string("cannot encode PNG: ") + png.message);
  }
  std::vector<std::uint8_t> bytes(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, rgb.data(), 0, nullptr)) {
    throw std::runtime_error(std::string("cannot encode PNG: ") + png.message);
  }
  bytes.resize(size);
  return bytes;
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    throw std::runtime_error("cannot read PNG " + path + ": " + png.message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    throw std::runtime_error("cannot read PNG " + path + ": " + png.message);
  }
  return image;
}

}  // namespace ballast::render
