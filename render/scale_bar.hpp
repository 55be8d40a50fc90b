#pragma once
/// A scale bar in metres, drawn onto a finished picture.
#include <string>

#include "render/image.hpp"

namespace ballast::render {

/// The bar's length: the largest 1, 2 or 5 x 10^k metres that is at most a quarter of the picture's width.
double scale_bar_length(double pixels_per_metre, int width);

/// Its label: "0.05 m", "0.2 m", "1 m" (shortest decimal form).
std::string scale_bar_label(double metres);

/// Draws the bar (with end ticks) and its label in the bottom-left corner, in `ink`. `pixels_per_metre` is
/// the scale at the view's target (pixels_per_metre_at_target). Does nothing for a non-positive scale.
void draw_scale_bar(Image& image, double pixels_per_metre, Rgb ink);

}  // namespace ballast::render
