// Composing images into a labelled sheet: cells, text in a 5x7 bitmap font, a colour bar.
#pragma once

#include <array>
#include <span>
#include <string>

#include "normals/shading/image.h"

namespace normals::shading {

// Averages factor x factor blocks (a box filter): a 1024-pixel render shown in a 256-pixel cell.
Image downsample(const Image& image, int factor);
// Copies `source` into `target` with its top-left corner at (x, y), clipped.
void paste(Image& target, const Image& source, int x, int y);
// Draws `text` (upper case, digits, " .,:=-+()/%|"; other characters as blanks) with its top-left corner at
// (x, y), each font pixel `scale` image pixels; returns the width drawn.
int draw_text(Image& image, const std::string& text, int x, int y, int scale, std::uint32_t rgba);
int text_width(const std::string& text, int scale);
// The colour map of the normal-error view: 0 -> dark blue, 0.5 -> green, 1 -> yellow-red (perceptually ordered).
std::array<double, 3> error_color(double t);

// error_color from 0 (bottom) to 1 (top) as a bar near the image's right edge, its top labelled `top_label`
// and its bottom "0", in `text_rgba`.
void draw_colour_bar(Image& image, const std::string& top_label, std::uint32_t text_rgba);

// Coloured squares with their labels, one a line, from the image's bottom-left corner upwards.
struct LegendEntry {
  std::array<float, 4> color;
  std::string text;
};
void draw_legend(Image& image, std::span<const LegendEntry> entries, std::uint32_t text_rgba);

// The text scale that suits an image: 1 up to 255 pixels high, then one more per 256.
int text_scale(const Image& image);

}  // namespace normals::shading
