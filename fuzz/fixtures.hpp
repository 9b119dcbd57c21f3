// Small fixed files the harnesses put beside a fuzzed input: the images a fuzzed map YAML
// may name, the map YAML beside a fuzzed image, and the robot and world beside a fuzzed
// problem. They are also what make_seeds writes, so seeds and fixtures agree.
#pragma once

#include <cstdint>
#include <string>

#include "dmg/io/png_image.hpp"
#include "fuzz_support.hpp"
#include "image_seeds.hpp"

namespace dmg::fuzz {

/// A 4 x 3 binary PGM with free, occupied and unknown pixels.
inline std::string pgmFixture() {
  std::string s = "P5\n4 3\n255\n";
  const unsigned char px[12] = {255, 0, 255, 128, 0, 0, 255, 255, 205, 255, 0, 255};
  s.append(reinterpret_cast<const char*>(px), sizeof px);
  return s;
}

/// A 2 x 2 plain PPM.
inline std::string ppmFixture() {
  return "P3\n2 2\n255\n0 0 0 255 255 255\n128 128 128 10 20 30\n";
}

/// A 3 x 3 RGB PNG, written with the library's own PNG writer.
inline void writePngFixture(const std::string& path) {
  RgbImage img(3, 3);
  img.set(0, 0, 0, 0, 0);
  img.set(1, 1, 0, 0, 0);
  img.set(2, 0, 128, 128, 128);
  writePng(path, img);
}

/// The map YAML beside a fuzzed image (named `image`).
inline std::string mapYamlFixture(const std::string& image) {
  return "image: " + image +
         "\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

/// The robot and world beside a fuzzed problem file.
inline std::string robotFixture() {
  return "type: polygon\npoints: [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]\n";
}
inline std::string worldFixture() {
  return "bounds: [0, 0, 10, 10]\npolygons:\n  - outer: [[4, 4], [6, 4], [6, 6], [4, 6]]\n";
}

/// Writes the map images once per process: the small ones and the big-but-cheap ones of
/// image_seeds.hpp (a few seconds, once).
inline void writeMapImages() {
  static const bool written = [] {
    const ScratchDir& dir = ScratchDir::get();
    dir.write("map.pgm", pgmFixture());
    dir.write("map.ppm", ppmFixture());
    writePngFixture(dir.path() + "/map.png");
    for (const auto& [name, bytes] : bigMapImages()) dir.write(name, bytes);
    return true;
  }();
  (void)written;
}

}  // namespace dmg::fuzz
