// RGBA8 images, top row first, and PNG output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace normals::shading {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top
  std::uint8_t* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
  const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
};

Image make_image(int width, int height, std::uint32_t rgba = 0x000000ffu);

// Writes a PNG (8-bit RGBA) through a temporary file renamed into place. Throws std::runtime_error.
void write_png(const std::string& path, const Image& image);
// Reads an 8-bit PNG written by write_png (or any RGB/RGBA 8-bit PNG). Throws std::runtime_error.
Image read_png(const std::string& path);

struct ImageDifference {
  int max_channel = 0;          // largest |a - b| over all channels, in levels of 255
  std::size_t pixels_over = 0;  // pixels with some channel differing by more than the tolerance
};
// Precondition: equal sizes (std::invalid_argument otherwise).
ImageDifference compare_images(const Image& a, const Image& b, int tolerance);

// The value of a colour channel in [0, 1] as GL stores it in an 8-bit buffer: floor(x * 255 + 0.5).
std::uint8_t to_byte(double x);

}  // namespace normals::shading
