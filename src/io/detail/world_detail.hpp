// Private seams between the world readers (src/io/world.cpp dispatches to them), exposed to the
// tests too so that each format can be exercised on its own.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dmg/io/world.hpp"
#include "io/detail/text_file.hpp"

namespace YAML {
class Node;
}

namespace dmg::detail {

/// Refuse images above this many pixels before allocating (2^28: 256 Mi cells, ~1 GiB RGBA).
constexpr std::uint64_t kMaxMapPixels = std::uint64_t{1} << 28;

/// A decoded map image, 8 bits per channel, row 0 at the top.
struct MapImage {
  int width = 0;
  int height = 0;
  int channels = 0;                ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  std::vector<std::uint8_t> data;  ///< row-major, `channels` bytes per pixel
  bool hasAlpha() const { return channels == 2 || channels == 4; }
};

/// PGM (P2/P5) and PPM (P3/P6), maxval 1..65535 scaled to 0..255 (rounded).
MapImage readPnm(const std::string& path);
/// PNG through libpng, grey or RGB(A) as stored; 16-bit scaled to 8-bit, no gamma change.
MapImage readMapPng(const std::string& path);
/// By the file's magic bytes: PNM or PNG.
MapImage readMapImage(const std::string& path);

/// Each format's reader; `root` is the already parsed YAML document of `path`.
World loadRosMap(const std::string& path, const YAML::Node& root, const WorldOptions& options);
World loadPolygonWorld(const std::string& path, const YAML::Node& root);
Robot loadRobotYaml(const std::string& path, const YAML::Node& root);
/// The planar projection (X, Y of Assimp's world-space vertices) of a COLLADA mesh, as the
/// union of its non-degenerate triangles. `referencePoint` (may be null) receives the mean of
/// the imported vertices (OMPL.app's robot reference point).
PolygonSet loadColladaOutline(const std::string& path, Point2* referencePoint);

/// Parses a YAML file, turning syntax errors into "<path>: YAML syntax error at line L ...".
YAML::Node loadYamlFile(const std::string& path);
/// The folder part of a path ("" for a bare file name), and `relative` resolved against it
/// (an absolute `relative` is kept).
std::string resolveRelative(const std::string& baseFile, const std::string& relative);
/// Lower-case extension without the dot ("" when none).
std::string extensionOf(const std::string& path);

}  // namespace dmg::detail
