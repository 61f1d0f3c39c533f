#include "normals/shading/sheet.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

namespace normals::shading {
namespace {

// 7 rows of 5 bits, the top row first, the leftmost pixel in bit 4.
const std::map<char, std::array<std::uint8_t, 7>>& font() {
  static const std::map<char, std::array<std::uint8_t, 7>> glyphs = {
      {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}}, {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
      {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
      {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}},
      {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}}, {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}},
      {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}}, {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}},
      {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}}, {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}},
      {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}}, {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}},
      {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}}, {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}},
      {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}}, {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}},
      {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}}, {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}},
      {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}}, {'A', {0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}},
      {'B', {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}}, {'C', {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}},
      {'D', {0x1e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1e}}, {'E', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}},
      {'F', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}}, {'G', {0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}},
      {'H', {0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}}, {'I', {0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}},
      {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c}}, {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
      {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}}, {'M', {0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}},
      {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}}, {'O', {0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
      {'P', {0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}}, {'Q', {0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}},
      {'R', {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}}, {'S', {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}},
      {'T', {0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}}, {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
      {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}}, {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}},
      {'X', {0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}}, {'Y', {0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04}},
      {'Z', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f}}, {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
  };
  return glyphs;
}

}  // namespace

Image downsample(const Image& image, int factor) {
  Image out = make_image(image.width / factor, image.height / factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 4; ++c) {
        int sum = 0;
        for (int j = 0; j < factor; ++j)
          for (int i = 0; i < factor; ++i) sum += image.pixel(x * factor + i, y * factor + j)[c];
        out.pixel(x, y)[c] = static_cast<std::uint8_t>((sum + factor * factor / 2) / (factor * factor));
      }
  return out;
}

void paste(Image& target, const Image& source, int x, int y) {
  for (int j = 0; j < source.height; ++j)
    for (int i = 0; i < source.width; ++i) {
      const int tx = x + i, ty = y + j;
      if (tx < 0 || ty < 0 || tx >= target.width || ty >= target.height) continue;
      std::copy_n(source.pixel(i, j), 4, target.pixel(tx, ty));
    }
}

int text_width(const std::string& text, int scale) {
  return static_cast<int>(text.size()) * 6 * scale;
}

int draw_text(Image& image, const std::string& text, int x, int y, int scale, std::uint32_t rgba) {
  int pen = x;
  for (const char raw : text) {
    const auto it = font().find(static_cast<char>(std::toupper(static_cast<unsigned char>(raw))));
    if (it != font().end())
      for (int row = 0; row < 7; ++row)
        for (int column = 0; column < 5; ++column) {
          if (!(it->second[row] >> (4 - column) & 1)) continue;
          for (int j = 0; j < scale; ++j)
            for (int i = 0; i < scale; ++i) {
              const int px = pen + column * scale + i, py = y + row * scale + j;
              if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
              for (int c = 0; c < 4; ++c) image.pixel(px, py)[c] = static_cast<std::uint8_t>(rgba >> (24 - 8 * c));
            }
        }
    pen += 6 * scale;
  }
  return pen - x;
}

std::array<double, 3> error_color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // Piecewise linear through dark blue, teal, green, yellow, red.
  constexpr std::array<std::array<double, 3>, 5> stops{
      {{0.1, 0.1, 0.5}, {0.0, 0.5, 0.7}, {0.2, 0.8, 0.3}, {0.95, 0.9, 0.1}, {0.9, 0.15, 0.1}}};
  const double s = t * 4;
  const int i = std::min(3, static_cast<int>(s));
  const double f = s - i;
  std::array<double, 3> c;
  for (int k = 0; k < 3; ++k) c[k] = stops[i][k] * (1 - f) + stops[i + 1][k] * f;
  return c;
}

int text_scale(const Image& image) {
  return std::max(1, std::min(image.width, image.height) / 256);
}

void draw_colour_bar(Image& image, const std::string& top_label, std::uint32_t text_rgba) {
  const int size = std::min(image.width, image.height);
  const int bar_x = image.width - size / 12, bar_top = image.height / 8, bar_bottom = image.height - image.height / 8;
  const int bar_width = std::max(2, size / 40);
  for (int y = bar_top; y < bar_bottom; ++y) {
    const auto c = error_color(1 - static_cast<double>(y - bar_top) / (bar_bottom - bar_top));
    for (int x = bar_x; x < bar_x + bar_width && x < image.width; ++x)
      for (int k = 0; k < 3; ++k) image.pixel(x, y)[k] = to_byte(c[static_cast<std::size_t>(k)]);
  }
  const int scale = text_scale(image);
  // The top label centred over the bar but kept inside the image.
  const int label_x = std::min(bar_x - text_width(top_label, scale) / 2, image.width - text_width(top_label, scale));
  draw_text(image, top_label, std::max(0, label_x), bar_top - 10 * scale, scale, text_rgba);
  draw_text(image, "0", bar_x, bar_bottom + 3 * scale, scale, text_rgba);
}

void draw_legend(Image& image, std::span<const LegendEntry> entries, std::uint32_t text_rgba) {
  const int scale = text_scale(image);
  const int line = 10 * scale, square = 7 * scale;
  int y = image.height - 4 * scale - line * static_cast<int>(entries.size());
  for (const LegendEntry& entry : entries) {
    for (int j = 0; j < square; ++j)
      for (int i = 0; i < square; ++i) {
        const int px = 4 * scale + i, py = y + j;
        if (px >= image.width || py < 0 || py >= image.height) continue;
        for (int k = 0; k < 3; ++k) image.pixel(px, py)[k] = to_byte(entry.color[static_cast<std::size_t>(k)]);
        image.pixel(px, py)[3] = 255;
      }
    draw_text(image, entry.text, 4 * scale + square + 3 * scale, y, scale, text_rgba);
    y += line;
  }
}

}  // namespace normals::shading
