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
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/detail/world_detail.hpp"
#include "io/detail/yaml_fields.hpp"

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

/// Metres: no real map is larger (the Earth's circumference is 4e7 m); beyond this, cell
/// sizes and margins that follow the map make the geometry overflow (Boost.Geometry's integer
/// rescaling refuses offsets near 1e20 m).
constexpr double kMaxMapCoordinate = 1e9;
/// A pixel keeps at least 2^12 doubles' steps across at 2^40 pixels from (0, 0).
constexpr double kMaxPixelsFromZero = 1099511627776.0;

constexpr std::int8_t kOccupied = 100;
constexpr std::int8_t kUnknown = -1;

/// Nav2's cell value for one pixel (see the file comment).
std::int8_t cellValue(const MapImage& img, const std::uint8_t* px, const MapParams& p) {
  double sum = 0;
  int n = 3;
  int alpha = 255;
  switch (img.channels) {
    case 1: sum = 3.0 * px[0]; break;
    case 2: sum = 3.0 * px[0]; alpha = px[1]; break;
    case 3: sum = static_cast<double>(px[0] + px[1] + px[2]); break;
    default: sum = static_cast<double>(px[0] + px[1] + px[2]); alpha = px[3]; break;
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

/// Whether a pixel is an obstacle, by table: cellValue depends on the pixel only through its
/// channel sum (R + G + B, or 3 × grey) and its alpha, so the answer for every (sum, alpha)
/// pair, computed by cellValue itself, replaces its floating point in the per-pixel loops
/// (half the time of a 2^28-pixel map's reading went there).
class ObstacleTable {
 public:
  ObstacleTable(const MapImage& img, const MapParams& p, bool unknownIsObstacle)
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
        const std::int8_t v = cellValue(probe, px, p);
        table_[static_cast<std::size_t>(alpha) * kSums + sum] =
            v == kOccupied || (v == kUnknown && unknownIsObstacle);
      }
  }

  bool operator()(const std::uint8_t* px) const {
    int sum = 0, alpha = 255;
    switch (channels_) {
      case 1: sum = 3 * px[0]; break;
      case 2: sum = 3 * px[0]; alpha = px[1]; break;
      case 3: sum = px[0] + px[1] + px[2]; break;
      default: sum = px[0] + px[1] + px[2]; alpha = px[3]; break;
    }
    return table_[static_cast<std::size_t>(alpha) * kSums + sum] != 0;
  }

 private:
  static constexpr int kSums = 3 * 255 + 1;
  int channels_;
  std::vector<std::uint8_t> table_;
};

/// The world-coordinate corners of grid columns and rows (grid row 0 is the image's bottom
/// row); the rectangle of columns [x0, x1) and rows [j0, j1] goes to `out`.
class RectangleEmitter {
 public:
  RectangleEmitter(const MapParams& p, PolygonSet& out)
      : p_(p), out_(out), c_(std::cos(p.yaw)), s_(std::sin(p.yaw)) {}

  Point2 corner(int col, int row) const {
    // Same expression for every corner, so neighbouring rectangles share bit-identical
    // vertices.
    const double lx = col * p_.resolution, ly = row * p_.resolution;
    if (p_.yaw == 0) return {p_.originX + lx, p_.originY + ly};
    return {p_.originX + c_ * lx - s_ * ly, p_.originY + s_ * lx + c_ * ly};
  }

  void operator()(int x0, int x1, int j0, int j1) {
    Polygon poly;
    poly.outer = {corner(x0, j0), corner(x1, j0), corner(x1, j1 + 1), corner(x0, j1 + 1)};
    out_.push_back(std::move(poly));
  }

 private:
  const MapParams& p_;
  PolygonSet& out_;
  double c_, s_;
};

struct Run {
  int x0, x1;    // columns [x0, x1)
  int rowStart;  // first grid row of the open rectangle
};

/// Obstacle cells → disjoint rectangles, each handed to emit(x0, x1, j0, j1): horizontal runs
/// per row, and a run identical to one in the row below extends that rectangle upwards. Time
/// linear in the pixels, memory in the image's width only (the open runs), so a first call
/// can count the rectangles before a second one makes them; no polygon union is needed (or
/// affordable for tens of thousands of cells).
template <class Emit>
void forEachObstacleRectangle(const MapImage& img, const ObstacleTable& isObstacle, Emit&& emit) {
  std::vector<Run> open, next;
  std::vector<std::pair<int, int>> runs;
  const std::size_t stride = static_cast<std::size_t>(img.width) * img.channels;
  for (int j = 0; j < img.height; ++j) {
    const std::uint8_t* row = img.data.data() + static_cast<std::size_t>(img.height - 1 - j) * stride;
    runs.clear();
    int start = -1;
    for (int x = 0; x <= img.width; ++x) {
      const bool obstacle =
          x < img.width && isObstacle(row + static_cast<std::size_t>(x) * img.channels);
      if (obstacle && start < 0) start = x;
      if (!obstacle && start >= 0) {
        runs.emplace_back(start, x);
        start = -1;
      }
    }
    // Merge the sorted open rectangles with the sorted runs of this row.
    next.clear();
    std::size_t i = 0, k = 0;
    while (i < open.size() || k < runs.size()) {
      if (k == runs.size() || (i < open.size() && open[i].x0 < runs[k].first)) {
        emit(open[i].x0, open[i].x1, open[i].rowStart, j - 1);
        ++i;
      } else if (i == open.size() || open[i].x0 > runs[k].first) {
        next.push_back({runs[k].first, runs[k].second, j});
        ++k;
      } else if (open[i].x1 == runs[k].second) {
        next.push_back(open[i]);
        ++i, ++k;
      } else {
        emit(open[i].x0, open[i].x1, open[i].rowStart, j - 1);
        next.push_back({runs[k].first, runs[k].second, j});
        ++i, ++k;
      }
    }
    open.swap(next);
  }
  for (const Run& r : open) emit(r.x0, r.x1, r.rowStart, img.height - 1);
}

/// The obstacle rectangles, counted first without allocating them: a map that would make
/// more than kMaxMapRectangles is refused (world.hpp says why), so the memory they and the
/// geometry built from them take stays bounded; below it exactly `count` are allocated.
PolygonSet obstacleRectangles(const YamlFields& f, const YAML::Node& imageNode,
                              const MapImage& img, const MapParams& p, bool unknownIsObstacle) {
  const ObstacleTable isObstacle(img, p, unknownIsObstacle);
  std::uint64_t count = 0;
  forEachObstacleRectangle(img, isObstacle, [&count](int, int, int, int) { ++count; });
  if (count > kMaxMapRectangles)
    f.fail("image", imageNode,
           "the " + std::to_string(img.width) + " x " + std::to_string(img.height) +
               " pixel image's obstacle cells make " + std::to_string(count) +
               " rectangles, above the limit of " + std::to_string(kMaxMapRectangles) +
               " (planning needs about 10 KB for each); use a coarser map (resample the image "
               "to fewer pixels and raise 'resolution' to match), crop it to the area you plan "
               "in, or clear speckle");
  PolygonSet out;
  out.reserve(static_cast<std::size_t>(count));
  forEachObstacleRectangle(img, isObstacle, RectangleEmitter(p, out));
  return out;
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

/// Refuses a map whose extent the rest of the library cannot work with: non-finite or beyond
/// kMaxMapCoordinate (its extent, cell sizes and margins must stay finite and within what
/// Boost.Geometry's integer rescaling accepts), or so far from (0, 0) that doubles no longer
/// resolve its pixels (corners would snap to neighbouring values: silent wrong geometry).
/// The resolution is blamed when the map alone is too large, the origin otherwise.
void checkExtent(const YamlFields& f, const YAML::Node& root, const MapParams& p,
                 const MapImage& img, const Box2& extent) {
  const std::string pixels = std::to_string(img.width) + " x " + std::to_string(img.height);
  const double side = std::max(img.width, img.height) * p.resolution;
  if (!(side <= kMaxMapCoordinate))
    f.fail("resolution", root["resolution"],
           "expected a finite positive resolution whose map extent is finite (at most " +
               num(kMaxMapCoordinate) + " m per side), got " + num(p.resolution) +
               " m per pixel: the " + pixels + " pixel image spans " + num(side) + " m");
  const double reach = std::max({std::abs(extent.minX), std::abs(extent.maxX),
                                 std::abs(extent.minY), std::abs(extent.maxY)});
  const std::string origin = "[" + num(p.originX) + ", " + num(p.originY) + "]";
  if (!(reach <= kMaxMapCoordinate))
    f.fail("origin", root["origin"],
           "expected an origin whose map extent is finite (within +-" + num(kMaxMapCoordinate) +
               " m of (0, 0)), got " + origin + ": the map reaches " + num(reach) + " m");
  if (reach / p.resolution > kMaxPixelsFromZero)
    f.fail("origin", root["origin"],
           "expected an origin within 2^40 pixels of (0, 0), where doubles still resolve a " +
               num(p.resolution) + " m pixel; got " + origin + ", " + num(reach) + " m away");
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
    f.fail("occupied_thresh", occNode, "expected a number in [0, 1], got " + YamlFields::describe(occNode));
  if (p.freeThresh < 0 || p.freeThresh > 1)
    f.fail("free_thresh", freeNode, "expected a number in [0, 1], got " + YamlFields::describe(freeNode));
  if (p.freeThresh > p.occupiedThresh)
    f.fail("free_thresh", freeNode, "expected free_thresh <= occupied_thresh (" +
                                        std::to_string(p.occupiedThresh) + ")");
  if (f.has(root, "mode")) {
    const YAML::Node m = root["mode"];
    const std::string mode = f.text(m, "mode");
    if (mode == "trinary") p.mode = MapMode::Trinary;
    else if (mode == "scale") p.mode = MapMode::Scale;
    else if (mode == "raw") p.mode = MapMode::Raw;
    else f.fail("mode", m, "expected trinary, scale or raw, got '" + mode + "'");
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

  World world;
  world.source = path;
  // The image rectangle (its bounding box when the map is rotated), checked before any
  // geometry is made from it.
  PolygonSet frameOnly;
  RectangleEmitter frame(p, frameOnly);
  const Point2 corners[4] = {frame.corner(0, 0), frame.corner(img.width, 0),
                             frame.corner(img.width, img.height), frame.corner(0, img.height)};
  world.extent = {corners[0].x, corners[0].y, corners[0].x, corners[0].y};
  for (const Point2& c : corners) {
    world.extent.minX = std::min(world.extent.minX, c.x);
    world.extent.minY = std::min(world.extent.minY, c.y);
    world.extent.maxX = std::max(world.extent.maxX, c.x);
    world.extent.maxY = std::max(world.extent.maxY, c.y);
  }
  checkExtent(f, root, p, img, world.extent);
  world.obstacles = obstacleRectangles(f, imageNode, img, p, options.unknownIsObstacle);
  return world;
}

}  // namespace dmg::detail
