#pragma once
/// The fields spheres are coloured by, and the colour maps that turn a value into a colour.
#include <optional>
#include <string>
#include <vector>

#include "render/image.hpp"
#include "render/sphere_set.hpp"

namespace ballast::render {

/// What a sphere's colour shows.
enum class ColorField { Size, Speed, Height, Clump };

/// "size", "speed", "height" or "clump".
const char* color_field_name(ColorField field);

/// Parses "size", "speed", "height" or "clump"; empty for anything else.
std::optional<ColorField> parse_color_field(const std::string& name);

/// Each sphere's value of `field`: sieve size (m), speed of its centre (m/s), centre height z (m), body id.
std::vector<double> field_values(const SphereSet& spheres, ColorField field);

/// Viridis at t in [0, 1] (clamped): perceptually uniform and readable by colour-blind viewers (van der Walt
/// and Smith, matplotlib's default map since 2.0), linearly interpolated between 9 of its samples.
Rgb viridis(double t);

/// A colour for category `id`: hues spaced by the golden angle, so neighbouring ids differ clearly.
Rgb category_color(std::uint32_t id);

/// Colours for every sphere: Clump by category_color of the body id, the others by viridis over the
/// values' range (the middle colour when all values are equal).
std::vector<Rgb> sphere_colors(const SphereSet& spheres, ColorField field);

}  // namespace ballast::render
