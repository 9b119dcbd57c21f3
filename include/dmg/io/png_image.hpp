// PNG images of fields, for people who would rather look than read (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dmg/core/grid.hpp"

namespace dmg {

/// 8-bit RGB raster, row 0 at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel, row-major

  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t grey = 255);
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);
  std::uint8_t* pixel(int x, int y) {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
  }
};

/// Throws std::runtime_error naming the file when it cannot be written (and
/// std::invalid_argument for an empty image or one whose rgb size is not 3·width·height).
void writePng(const std::string& path, const RgbImage& image);

/// Reads any PNG as 8-bit RGB (grey, palette and 16-bit are converted, transparency is
/// composited onto white). Throws std::runtime_error naming the file when it cannot be read.
RgbImage readPng(const std::string& path);

enum class GreyScale { Linear, Log };

/// One orientation slice as grey levels, white = 0, black = `maxValue` (the slice's maximum
/// when maxValue <= 0). Log scale maps [maxValue·1e-6, maxValue] logarithmically. y points
/// up: the top image row is the largest iy. Each cell becomes `zoom`×`zoom` pixels.
template <class T>
RgbImage sliceImage(const Field<T>& field, int j, GreyScale scale = GreyScale::Linear,
                    double maxValue = 0, int zoom = 1);

/// Lays images out left to right, top to bottom, `columns` per row, with a 2-pixel gutter.
RgbImage tileImages(const std::vector<RgbImage>& images, int columns);

}  // namespace dmg
