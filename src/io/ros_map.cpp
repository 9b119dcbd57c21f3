// ROS map_server maps (YAML + image) with Nav2's map_io semantics, turned into exact
// obstacle geometry: the union of the obstacle cells, as disjoint rectangles.
//
// Per pixel, as Nav2's loadMapFromFile does:
//   shade = mean of R, G, B (grey: the grey value) / 255; in trinary mode an image with an
//           alpha channel averages the alpha in as a fourth channel;
//   occ   = negate ? shade : 1 − shade;
//   trinary: occ > occupied_thresh → 100 (occupied), occ < free_thresh → 0 (free), else −1;
//   scale:   alpha < 255 → −1; occ > occupied_thresh → 100; occ < free_thresh → 0; else
//            rint((occ − free) / (occupied − free) · 100);
//   raw:     v = round(shade · 255) (negate ignored); 0 ≤ v ≤ 100 → v, else −1.
// Our binary obstacle rule, the same in every mode: a cell whose Nav2 value is 100
// (OCC_GRID_OCCUPIED, the costmap's default lethal threshold) is an obstacle; a cell of
// value −1 (unknown) is an obstacle unless WorldOptions::unknownIsObstacle is false; every
// other value (0..99) is free, as Nav2's static costmap layer treats it with its default
// trinary_costmap.
// The image is decoded into those cell values (OccupancyGrid order: row 0 at the origin) and
// handed to occupancyGridWorld (src/scene/detail/scene_checks.hpp), the path of an in-memory
// grid too (dmg/scene/occupancy_grid.hpp): its limits, its rectangles, its errors, here named
// after this file's keys.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/scene/occupancy_grid.hpp"
#include "io/detail/world_detail.hpp"
#include "io/detail/yaml_fields.hpp"
#include "scene/detail/scene_checks.hpp"

namespace dmg::detail {

namespace {

enum class MapMode { Trinary, Scale, Raw };

struct MapParams {
  double resolution = 0;
  double originX = 0, originY = 0, yaw = 0;
  bool negate = false;
  double occupiedThresh = 0, freeThresh = 0;
  MapMode mode = MapMode::Trinary;
};

constexpr std::int8_t kOccupied = 100;
constexpr std::int8_t kUnknown = -1;

/// Nav2's cell value for one pixel (see the file comment).
std::int8_t cellValue(const MapImage& img, const std::uint8_t* px, const MapParams& p) {
  double sum = 0;
  int n = 3;
  int alpha = 255;
  switch (img.channels) {
    case 1: sum = 3.0 * px[0]; break;
    case 2:
      sum = 3.0 * px[0];
      alpha = px[1];
      break;
    case 3: sum = static_cast<double>(px[0] + px[1] + px[2]); break;
    default:
      sum = static_cast<double>(px[0] + px[1] + px[2]);
      alpha = px[3];
      break;
  }
  if (p.mode == MapMode::Trinary && img.hasAlpha()) {
    sum += alpha;
    n = 4;
  }
  const double shade = sum / n / 255.0;
  const double occ = p.negate ? shade : 1.0 - shade;
  switch (p.mode) {
    case MapMode::Trinary:
      if (p.occupiedThresh < occ) return kOccupied;
      if (occ < p.freeThresh) return 0;
      return kUnknown;
    case MapMode::Scale:
      if (alpha != 255) return kUnknown;
      if (p.occupiedThresh < occ) return kOccupied;
      if (occ < p.freeThresh) return 0;
      return static_cast<std::int8_t>(
          std::rint((occ - p.freeThresh) / (p.occupiedThresh - p.freeThresh) * 100.0));
    case MapMode::Raw: {
      const double v = std::round(shade * 255);
      if (0 <= v && v <= 100) return static_cast<std::int8_t>(v);
      return kUnknown;
    }
  }
  return kUnknown;
}

/// Each pixel's cell value, by table: cellValue depends on the pixel only through its
/// channel sum (R + G + B, or 3 × grey) and its alpha, so the value for every (sum, alpha)
/// pair, computed by cellValue itself, replaces its floating point in the per-pixel loop
/// (half the time of a 2^28-pixel map's reading went there).
class CellTable {
 public:
  CellTable(const MapImage& img, const MapParams& p)
      : channels_(img.channels), table_(kSums * 256) {
    MapImage probe;  // cellValue reads the image's channel layout only
    probe.channels = img.channels;
    const bool grey = img.channels <= 2;
    for (int alpha = 0; alpha < 256; ++alpha)
      for (int sum = 0; sum < kSums; ++sum) {
        if (grey && sum % 3 != 0) continue;  // unreachable: a grey pixel's sum is 3 × grey
        const std::uint8_t px[4] = {
            static_cast<std::uint8_t>(grey ? sum / 3 : std::min(sum, 255)),
            static_cast<std::uint8_t>(grey ? alpha : std::clamp(sum - 255, 0, 255)),
            static_cast<std::uint8_t>(std::max(sum - 510, 0)), static_cast<std::uint8_t>(alpha)};
        // As the byte occupancyGridWorld reads: -1 is 255.
        table_[static_cast<std::size_t>(alpha) * kSums + sum] =
            static_cast<std::uint8_t>(cellValue(probe, px, p));
      }
  }

  std::uint8_t operator()(const std::uint8_t* px) const {
    int sum = 0, alpha = 255;
    switch (channels_) {
      case 1: sum = 3 * px[0]; break;
      case 2:
        sum = 3 * px[0];
        alpha = px[1];
        break;
      case 3: sum = px[0] + px[1] + px[2]; break;
      default:
        sum = px[0] + px[1] + px[2];
        alpha = px[3];
        break;
    }
    return table_[static_cast<std::size_t>(alpha) * kSums + sum];
  }

 private:
  static constexpr int kSums = 3 * 255 + 1;
  int channels_;
  std::vector<std::uint8_t> table_;
};

/// The image turned, in its own buffer, into OccupancyGrid cells: one value per pixel, row 0
/// the image's bottom row (the grid's origin; an image's row 0 is its top). In place, so a
/// 2^28-pixel map needs no second buffer: pixel i's value goes to byte i, which its own
/// `channels` bytes (at i · channels >= i) have already been read from.
void decodeToCells(MapImage& img, const MapParams& p) {
  const CellTable value(img, p);
  const auto w = static_cast<std::size_t>(img.width), h = static_cast<std::size_t>(img.height);
  const auto ch = static_cast<std::size_t>(img.channels);
  std::uint8_t* d = img.data.data();
  for (std::size_t i = 0; i < w * h; ++i) d[i] = value(d + i * ch);
  for (std::size_t top = 0; top < h / 2; ++top)
    std::swap_ranges(d + top * w, d + (top + 1) * w, d + (h - 1 - top) * w);
  img.data.resize(w * h);  // no reallocation: the bytes stay where they are
  img.channels = 1;
}

}  // namespace

World loadRosMap(const std::string& path, const YAML::Node& root, const WorldOptions& options) {
  const YamlFields f(path);
  // Nav2's map_io and ROS 1's map_server read exactly these keys; any other is a typo that
  // would otherwise silently keep a default (`negat: 1` reading as negate 0).
  f.checkKeys(root, "",
              {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"},
              "a ROS map");
  MapParams p;
  const YAML::Node imageNode = f.require(root, "image", "the map image's file name");
  const std::string image = f.text(imageNode, "image");
  if (image.empty()) f.fail("image", imageNode, "expected a file name, got ''");
  p.resolution = f.positive(f.require(root, "resolution", "metres per pixel > 0"), "resolution");
  const YAML::Node origin = f.require(root, "origin", "[x, y, yaw]");
  if (!origin.IsSequence() || origin.size() != 3)
    f.fail("origin", origin, "expected [x, y, yaw], got " + YamlFields::describe(origin));
  p.originX = f.number(origin[0], "origin[0]");
  p.originY = f.number(origin[1], "origin[1]");
  p.yaw = f.number(origin[2], "origin[2]");
  // Nav2 requires negate; we default it to 0 (the common case) rather than refuse a map.
  if (f.has(root, "negate")) p.negate = f.flag(root["negate"], "negate");
  const YAML::Node occNode = f.require(root, "occupied_thresh", "a number in [0, 1]");
  const YAML::Node freeNode = f.require(root, "free_thresh", "a number in [0, 1]");
  p.occupiedThresh = f.number(occNode, "occupied_thresh");
  p.freeThresh = f.number(freeNode, "free_thresh");
  if (p.occupiedThresh < 0 || p.occupiedThresh > 1)
    f.fail("occupied_thresh", occNode,
           "expected a number in [0, 1], got " + YamlFields::describe(occNode));
  if (p.freeThresh < 0 || p.freeThresh > 1)
    f.fail("free_thresh", freeNode,
           "expected a number in [0, 1], got " + YamlFields::describe(freeNode));
  if (p.freeThresh > p.occupiedThresh)
    f.fail("free_thresh", freeNode,
           "expected free_thresh <= occupied_thresh (" + std::to_string(p.occupiedThresh) + ")");
  if (f.has(root, "mode")) {
    const YAML::Node m = root["mode"];
    const std::string mode = f.text(m, "mode");
    if (mode == "trinary")
      p.mode = MapMode::Trinary;
    else if (mode == "scale")
      p.mode = MapMode::Scale;
    else if (mode == "raw")
      p.mode = MapMode::Raw;
    else
      f.fail("mode", m, "expected trinary, scale or raw, got '" + mode + "'");
    if (p.mode == MapMode::Scale && !(p.freeThresh < p.occupiedThresh))
      f.fail("free_thresh", freeNode, "expected free_thresh < occupied_thresh in scale mode");
  }

  const std::string imagePath = resolveRelative(path, image);
  MapImage img;
  try {
    img = readMapImage(imagePath);
  } catch (const std::runtime_error& e) {
    f.fail("image", imageNode, e.what());
  }

  decodeToCells(img, p);
  OccupancyGridInfo grid;
  grid.width = img.width;
  grid.height = img.height;
  grid.resolution = p.resolution;
  grid.originX = p.originX;
  grid.originY = p.originY;
  grid.originYaw = p.yaw;
  OccupancyGridOptions rule(options);  // value 100 obstacle, -1 by the option (file comment)
  World world;
  try {
    world = occupancyGridWorld(img.data.data(), img.data.size(), grid, rule, kImageWords, true);
  } catch (const FieldError& e) {
    // The grid's fields are the file's: its cells are the image, its numbers the keys.
    if (e.field == "resolution") f.fail("resolution", root["resolution"], e.what());
    if (e.field.rfind("origin", 0) == 0) f.fail("origin", root["origin"], e.what());
    f.fail("image", imageNode, e.what());
  }
  world.source = path;
  return world;
}

}  // namespace dmg::detail
