#include "render/color_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ballast::render {

const char* color_field_name(ColorField field) {
  switch (field) {
    case ColorField::Size: return "size";
    case ColorField::Speed: return "speed";
    case ColorField::Height: return "height";
    case ColorField::Clump: return "clump";
  }
  return "size";
}

std::optional<ColorField> parse_color_field(const std::string& name) {
  for (ColorField field : {ColorField::Size, ColorField::Speed, ColorField::Height, ColorField::Clump})
    if (name == color_field_name(field)) return field;
  return std::nullopt;
}

std::vector<double> field_values(const SphereSet& spheres, ColorField field) {
  std::vector<double> values(spheres.count());
  for (std::size_t i = 0; i < values.size(); ++i) {
    switch (field) {
      case ColorField::Size:
        values[i] = spheres.size[i];
        break;
      case ColorField::Speed:
        values[i] = spheres.velocity[i].norm();
        break;
      case ColorField::Height:
        values[i] = spheres.centre[i].z();
        break;
      case ColorField::Clump:
        values[i] = spheres.body_id[i];
        break;
    }
  }
  return values;
}

Rgb viridis(double t) {
  // matplotlib's _viridis_data at indices 0, 32, ..., 224, 255 (of 256), as 8-bit RGB.
  static constexpr std::array<std::array<int, 3>, 9> kSamples{{{68, 1, 84},
                                                               {71, 44, 122},
                                                               {59, 81, 139},
                                                               {44, 113, 142},
                                                               {33, 144, 141},
                                                               {39, 173, 129},
                                                               {92, 200, 99},
                                                               {170, 220, 50},
                                                               {253, 231, 37}}};
  const double x = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (kSamples.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), kSamples.size() - 2);
  const double f = x - static_cast<double>(i);
  auto mix = [&](int c) {
    return static_cast<std::uint8_t>(std::lround(kSamples[i][c] + f * (kSamples[i + 1][c] - kSamples[i][c])));
  };
  return {mix(0), mix(1), mix(2)};
}

Rgb category_color(std::uint32_t id) {
  // HSV with the hue stepped by the golden angle (137.5 deg), saturation 0.65, value 0.9.
  const double hue = std::fmod(id * 137.50776405003785, 360.0) / 60.0;
  const double v = 0.9, s = 0.65, c = v * s;
  const double x = c * (1.0 - std::abs(std::fmod(hue, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  const double m = v - c;
  auto byte = [](double u) { return static_cast<std::uint8_t>(std::lround(255.0 * u)); };
  return {byte(r + m), byte(g + m), byte(b + m)};
}

std::vector<Rgb> sphere_colors(const SphereSet& spheres, ColorField field) {
  std::vector<Rgb> colors(spheres.count());
  if (field == ColorField::Clump) {
    for (std::size_t i = 0; i < colors.size(); ++i) colors[i] = category_color(spheres.body_id[i]);
    return colors;
  }
  const std::vector<double> values = field_values(spheres, field);
  if (values.empty()) return colors;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double range = *hi - *lo;
  for (std::size_t i = 0; i < colors.size(); ++i) {
    colors[i] = viridis(range > 0.0 ? (values[i] - *lo) / range : 0.5);
  }
  return colors;
}

}  // namespace ballast::render
