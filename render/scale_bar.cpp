#include "render/scale_bar.hpp"

#include <array>
#include <cmath>
#include <cstdio>

namespace ballast::render {

namespace {

/// A 5 x 7 bitmap font of the characters a label needs; each row's 5 low bits, high bit on the left.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x15, 0x15}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
};

void fill_rect(Image& image, int x0, int y0, int w, int h, Rgb ink) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) image.set(x, y, ink);
}

/// Draws `text` with its top-left corner at (x, y), each font pixel `zoom` pixels wide.
void draw_text(Image& image, const std::string& text, int x, int y, int zoom, Rgb ink) {
  for (const char c : text) {
    for (const Glyph& g : kFont) {
      if (g.c != c) continue;
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (g.rows[row] & (0x10 >> col)) fill_rect(image, x + col * zoom, y + row * zoom, zoom, zoom, ink);
    }
    x += 6 * zoom;  // unknown characters (the space) leave a gap
  }
}

}  // namespace

double scale_bar_length(double pixels_per_metre, int width) {
  const double most = 0.25 * width / pixels_per_metre;  // m
  const double decade = std::pow(10.0, std::floor(std::log10(most)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * decade <= most) return step * decade;
  }
  return decade;
}

std::string scale_bar_label(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g m", metres);
  return text;
}

void draw_scale_bar(Image& image, double pixels_per_metre, Rgb ink) {
  if (!(pixels_per_metre > 0.0) || image.width < 40 || image.height < 40) return;
  const double metres = scale_bar_length(pixels_per_metre, image.width);
  const int length = static_cast<int>(std::lround(metres * pixels_per_metre));
  const int zoom = image.height >= 600 ? 3 : (image.height >= 300 ? 2 : 1);
  const int x0 = 8 * zoom, y0 = image.height - 8 * zoom, thick = zoom + 1;
  fill_rect(image, x0, y0 - thick, length, thick, ink);
  fill_rect(image, x0, y0 - 4 * zoom, thick, 4 * zoom, ink);
  fill_rect(image, x0 + length - thick, y0 - 4 * zoom, thick, 4 * zoom, ink);
  draw_text(image, scale_bar_label(metres), x0, y0 - 4 * zoom - 9 * zoom, zoom, ink);
}

}  // namespace ballast::render
