// The geometry digest that ties a grid file to the exact inputs it was built from.
#include "dmg/scene/world.hpp"

#include <cstdio>
#include <cstring>

namespace dmg {

// FNV-1a over little-endian 64-bit words: the same value on every platform and run for the
// same coordinates, bit for bit (so -0.0 and 0.0 differ, as they would in a file).
std::uint64_t geometryDigest(const PolygonSet& polygons) {
  std::uint64_t h = 14695981039346656037ull;
  const auto word = [&h](std::uint64_t w) {
    for (int i = 0; i < 8; ++i) {
      h ^= (w >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  const auto real = [&word](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    word(bits);
  };
  const auto ring = [&](const Ring& r) {
    word(r.size());
    for (const Point2& p : r) {
      real(p.x);
      real(p.y);
    }
  };
  word(polygons.size());
  for (const Polygon& poly : polygons) {
    word(poly.holes.size());
    ring(poly.outer);
    for (const Ring& hole : poly.holes) ring(hole);
  }
  return h;
}

std::string digestText(std::uint64_t digest) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(digest));
  return text;
}

}  // namespace dmg
