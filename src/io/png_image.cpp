// PNG files through libpng, and grey-level renderings of field slices.
#include "dmg/io/png_image.hpp"

#include <png.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/detail/input_file.hpp"
#include "core/detail/output_file.hpp"

namespace dmg {

RgbImage::RgbImage(int w, int h, std::uint8_t grey) : width(w), height(h) {
  if (w < 0 || h < 0)
    throw std::invalid_argument("RgbImage: expected non-negative size, got " + std::to_string(w) +
                                "x" + std::to_string(h));
  rgb.assign(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h), grey);
}

void RgbImage::set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw std::out_of_range("RgbImage::set: pixel (" + std::to_string(x) + ", " +
                            std::to_string(y) + ") outside " + std::to_string(width) + "x" +
                            std::to_string(height));
  std::uint8_t* p = pixel(x, y);
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

// libpng reports errors by longjmp-ing out of an error callback, and a longjmp across C++
// frames that own objects is undefined behaviour. libpng's "simplified" png_image API does
// the setjmp internally and just returns 0 with a message, so nothing of ours is ever
// jumped over and nothing leaks, even on an unwritable path.
namespace {

/// Frees libpng's state on every path out, including a throwing allocation.
struct PngImageGuard {
  png_image image;
  PngImageGuard() {
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
  }
  ~PngImageGuard() { png_image_free(&image); }
  PngImageGuard(const PngImageGuard&) = delete;
  PngImageGuard& operator=(const PngImageGuard&) = delete;
};

}  // namespace

void writePng(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height)
    throw std::invalid_argument(path + ": expected a non-empty image with 3 bytes per pixel, " +
                                "got " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " with " +
                                std::to_string(image.rgb.size()) + " bytes");
  PngImageGuard png;
  png.image.width = static_cast<png_uint_32>(image.width);
  png.image.height = static_cast<png_uint_32>(image.height);
  png.image.format = PNG_FORMAT_RGB;
  // Encoded in memory, then written by the output rule (core/detail/output_file.hpp): an
  // existing PNG is replaced whole or not at all, never deleted, and no other file is touched.
  png_alloc_size_t bytes = 0;
  if (!png_image_write_to_memory(&png.image, nullptr, &bytes, 0, image.rgb.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot write PNG: " + png.image.message);
  std::vector<unsigned char> encoded(bytes);
  if (!png_image_write_to_memory(&png.image, encoded.data(), &bytes, 0, image.rgb.data(), 0,
                                 nullptr))
    throw std::runtime_error(path + ": cannot write PNG: " + png.image.message);
  detail::writeOutput(path, detail::OutputKind::Png, "", [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(encoded.data()), static_cast<std::streamsize>(bytes));
  });
}

RgbImage readPng(const std::string& path) {
  // Only a regular file, opened without blocking on a FIFO (core/detail/input_file.hpp).
  detail::InputFile file(path, "PNG image");
  PngImageGuard png;  // freed before `file` closes the stream libpng reads
  if (!png_image_begin_read_from_stdio(&png.image, file.stdio()))
    throw std::runtime_error(path + ": cannot read PNG: " + png.image.message);
  png.image.format = PNG_FORMAT_RGB;  // libpng converts grey, palette, 16-bit; drops alpha
  // The header alone sets the allocation, so bound it (libpng allows 10^6 × 10^6 pixels).
  if (PNG_IMAGE_SIZE(png.image) > (std::size_t{1} << 31))
    throw std::runtime_error(path + ": expected at most 2^31 bytes of pixels, got " +
                             std::to_string(png.image.width) + "x" +
                             std::to_string(png.image.height));
  RgbImage out(static_cast<int>(png.image.width), static_cast<int>(png.image.height));
  const png_color white = {255, 255, 255};  // composite any transparency onto white
  if (!png_image_finish_read(&png.image, &white, out.rgb.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot read PNG: " + png.image.message);
  return out;
}

template <class T>
RgbImage sliceImage(const Field<T>& field, int j, GreyScale scale, double maxValue, int zoom) {
  const GridSpec& g = field.spec();
  if (j < 0 || j >= g.orientations)
    throw std::out_of_range("sliceImage: orientation " + std::to_string(j) + " outside [0, " +
                            std::to_string(g.orientations) + ")");
  if (field.size() == 0 || field.size() != g.size())
    throw std::invalid_argument("sliceImage: expected a field with values");
  if (zoom < 1 || g.nx > INT_MAX / zoom || g.ny > INT_MAX / zoom)
    throw std::invalid_argument(
        "sliceImage: expected zoom >= 1 keeping the image size in int, "
        "got " +
        std::to_string(zoom));
  const T* s = field.slice(j);
  if (!(maxValue > 0)) {  // also catches NaN
    maxValue = 0;
    for (std::size_t i = 0; i < g.sliceSize(); ++i)
      if (s[i] > maxValue) maxValue = s[i];
  }
  // Darkness in [0, 1]; anything not positive (including NaN) is white.
  auto darkness = [&](double v) -> double {
    if (!(v > 0) || !(maxValue > 0)) return 0;
    const double t = scale == GreyScale::Linear ? v / maxValue : 1 + std::log10(v / maxValue) / 6;
    return std::clamp(t, 0.0, 1.0);
  };
  RgbImage image(g.nx * zoom, g.ny * zoom);
  for (int iy = 0; iy < g.ny; ++iy) {
    const int top = (g.ny - 1 - iy) * zoom;  // y up: the largest iy is the top row
    for (int ix = 0; ix < g.nx; ++ix) {
      const auto grey = static_cast<std::uint8_t>(
          std::lround(255 * (1 - darkness(s[static_cast<std::size_t>(iy) * g.nx + ix]))));
      for (int dy = 0; dy < zoom; ++dy)
        for (int dx = 0; dx < zoom; ++dx) {
          std::uint8_t* p = image.pixel(ix * zoom + dx, top + dy);
          p[0] = p[1] = p[2] = grey;
        }
    }
  }
  return image;
}

RgbImage tileImages(const std::vector<RgbImage>& images, int columns) {
  constexpr int kGutter = 2;
  if (columns < 1)
    throw std::invalid_argument("tileImages: expected columns >= 1, got " +
                                std::to_string(columns));
  if (images.empty()) return RgbImage();
  // Every image gets a cell as large as the largest one, placed at its top-left corner.
  int cellW = 0, cellH = 0;
  for (const RgbImage& im : images) {
    if (im.width < 0 || im.height < 0 ||
        im.rgb.size() != 3 * static_cast<std::size_t>(im.width) * im.height)
      throw std::invalid_argument("tileImages: expected 3 bytes per pixel, got " +
                                  std::to_string(im.rgb.size()) + " for " +
                                  std::to_string(im.width) + "x" + std::to_string(im.height));
    cellW = std::max(cellW, im.width);
    cellH = std::max(cellH, im.height);
  }
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + columns - 1) / columns;
  RgbImage out(cols * cellW + (cols - 1) * kGutter, rows * cellH + (rows - 1) * kGutter);
  for (int k = 0; k < n; ++k) {
    const RgbImage& im = images[k];
    const int x0 = (k % columns) * (cellW + kGutter), y0 = (k / columns) * (cellH + kGutter);
    for (int y = 0; y < im.height; ++y)
      std::copy_n(im.rgb.data() + 3 * static_cast<std::size_t>(y) * im.width, 3 * im.width,
                  out.pixel(x0, y0 + y));
  }
  return out;
}

template RgbImage sliceImage<float>(const Field<float>&, int, GreyScale, double, int);
template RgbImage sliceImage<double>(const Field<double>&, int, GreyScale, double, int);

}  // namespace dmg
