// Composing images into a labelled sheet: cells, text in a 5x7 bitmap font, a colour bar.
#pragma once

#include <array>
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

}  // namespace normals::shading
