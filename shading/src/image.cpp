#include "normals/shading/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "normals/io/file_io.h"

namespace normals::shading {

Image make_image(int width, int height, std::uint32_t rgba) {
  Image image{width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 4)};
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    for (int c = 0; c < 4; ++c) image.rgba[i + c] = static_cast<std::uint8_t>(rgba >> (24 - 8 * c));
  return image;
}

std::uint8_t to_byte(double x) {
  return static_cast<std::uint8_t>(std::floor(std::clamp(x, 0.0, 1.0) * 255 + 0.5));
}

void write_png(const std::string& path, const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgba.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot encode PNG: " + png.message);
  io::write_file_atomically(path, [&](std::string& out) {
    out.resize(size);
    if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.rgba.data(), 0, nullptr))
      throw std::runtime_error(path + ": cannot encode PNG: " + png.message);
    out.resize(size);
  });
}

Image read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error(path + ": cannot read PNG: " + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image image{static_cast<int>(png.width), static_cast<int>(png.height),
              std::vector<std::uint8_t>(PNG_IMAGE_SIZE(png))};
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot read PNG: " + png.message);
  return image;
}

ImageDifference compare_images(const Image& a, const Image& b, int tolerance) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("compare_images: sizes differ");
  ImageDifference d;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int{a.rgba[i + c]} - int{b.rgba[i + c]}));
    d.max_channel = std::max(d.max_channel, worst);
    d.pixels_over += worst > tolerance;
  }
  return d;
}

}  // namespace normals::shading
