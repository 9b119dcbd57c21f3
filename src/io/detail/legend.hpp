// A legend under a picture, private header: a strip added below the image (the picture itself
// is never covered), a colour swatch and a label per entry, laid out in rows.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dmg/io/png_image.hpp"
#include "io/detail/tiny_font.hpp"

namespace dmg::detail {

using Colour = std::array<std::uint8_t, 3>;

struct LegendEntry {
  Colour colour;
  std::string label;
};

/// `picture` with a white strip below it: a one-pixel black line, then the entries left to
/// right (wrapping to new rows), each a swatch of exactly `colour` (7×7 pixels inside a black
/// one-pixel frame, times 2 on pictures 600 pixels wide or more) and its label in black. The
/// picture keeps its pixels at the same coordinates; the image grows wider only when one
/// entry would not fit, the new columns white.
inline RgbImage withLegend(const RgbImage& picture, const std::vector<LegendEntry>& entries) {
  const int s = picture.width >= 600 ? 2 : 1;  // legible on large pictures
  const int swatch = 7 * s + 2, pad = 4 * s, gap = 3 * s, spacing = 8 * s;
  auto entryWidth = [&](const LegendEntry& e) { return swatch + gap + textWidth(e.label, s); };
  int width = picture.width;
  for (const LegendEntry& e : entries) width = std::max(width, pad + entryWidth(e) + pad);
  // Rows: the x of each entry and its row.
  std::vector<std::array<int, 2>> at;
  int x = pad, row = 0;
  for (const LegendEntry& e : entries) {
    if (x > pad && x + entryWidth(e) > width - pad) x = pad, ++row;
    at.push_back({x, row});
    x += entryWidth(e) + spacing;
  }
  const int rows = entries.empty() ? 0 : row + 1;
  const int top = picture.height + 1 + pad, rowHeight = swatch + pad;
  RgbImage image(width, top + rows * rowHeight);
  for (int y = 0; y < picture.height; ++y)
    std::copy_n(picture.rgb.data() + 3 * static_cast<std::size_t>(y) * picture.width,
                3 * static_cast<std::size_t>(picture.width), image.pixel(0, y));
  for (int px = 0; px < width; ++px) image.set(px, picture.height, 0, 0, 0);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const int x0 = at[k][0], y0 = top + at[k][1] * rowHeight;
    for (int dy = 0; dy < swatch; ++dy)
      for (int dx = 0; dx < swatch; ++dx) {
        const bool frame = dx == 0 || dy == 0 || dx == swatch - 1 || dy == swatch - 1;
        const Colour c = frame ? Colour{0, 0, 0} : entries[k].colour;
        image.set(x0 + dx, y0 + dy, c[0], c[1], c[2]);
      }
    drawText(image, x0 + swatch + gap, y0 + (swatch - kGlyphHeight * s) / 2, entries[k].label, s,
             {0, 0, 0});
  }
  return image;
}

}  // namespace dmg::detail
