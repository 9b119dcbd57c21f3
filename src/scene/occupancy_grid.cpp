// Occupancy grid cells → a World of disjoint obstacle rectangles: the one path of the ROS map
// reader (src/io/ros_map.cpp) and of worldFromOccupancyGrid (dmg/scene/occupancy_grid.hpp).
#include "dmg/scene/occupancy_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scene/detail/scene_checks.hpp"

namespace dmg {
namespace detail {

namespace {

/// Metres: no real map is larger (the Earth's circumference is 4e7 m); beyond this, cell
/// sizes and margins that follow the map make the geometry overflow (Boost.Geometry's integer
/// rescaling refuses offsets near 1e20 m).
constexpr double kMaxMapCoordinate = 1e9;
/// A cell keeps at least 2^12 doubles' steps across at 2^40 cells from (0, 0).
constexpr double kMaxCellsFromZero = 1099511627776.0;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

/// Per byte: free, obstacle, or not a cell value (outside -1..100).
enum : std::uint8_t { kFree = 0, kObstacle = 1, kInvalid = 2 };

std::array<std::uint8_t, 256> classTable(const OccupancyGridOptions& o) {
  std::array<std::uint8_t, 256> t{};
  for (int b = 0; b < 256; ++b) {
    const int v = b == 255 ? -1 : b;
    if (v > 100)
      t[b] = kInvalid;
    else if (v == -1)
      t[b] = o.unknownIsObstacle ? kObstacle : kFree;
    else
      t[b] = v >= o.occupiedThreshold ? kObstacle : kFree;
  }
  return t;
}

/// The world-coordinate corners of grid columns and rows (row 0 at the origin).
class Corners {
 public:
  explicit Corners(const OccupancyGridInfo& g)
      : g_(g), c_(std::cos(g.originYaw)), s_(std::sin(g.originYaw)) {}

  Point2 operator()(std::int64_t col, std::int64_t row) const {
    // Same expression for every corner, so neighbouring rectangles share bit-identical
    // vertices.
    const double lx = static_cast<double>(col) * g_.resolution;
    const double ly = static_cast<double>(row) * g_.resolution;
    if (g_.originYaw == 0) return {g_.originX + lx, g_.originY + ly};
    return {g_.originX + c_ * lx - s_ * ly, g_.originY + s_ * lx + c_ * ly};
  }

 private:
  const OccupancyGridInfo& g_;
  double c_, s_;
};

struct Run {
  std::int64_t x0, x1;    // columns [x0, x1)
  std::int64_t rowStart;  // first row of the open rectangle
};

/// Obstacle cells → disjoint rectangles, each handed to emit(x0, x1, j0, j1) (columns
/// [x0, x1), rows [j0, j1]): horizontal runs per row, and a run identical to one in the row
/// below extends that rectangle upwards. Time linear in the cells; memory the open
/// rectangles, each of which is emitted, so at most the count (countObstacleRectangles, made
/// first). No polygon union is needed (or affordable for tens of thousands of cells).
template <class Emit>
void forEachObstacleRectangle(const std::uint8_t* cells, std::int64_t width, std::int64_t height,
                              const std::array<std::uint8_t, 256>& cls, Emit&& emit) {
  std::vector<Run> open, next;
  std::vector<std::pair<std::int64_t, std::int64_t>> runs;
  for (std::int64_t j = 0; j < height; ++j) {
    const std::uint8_t* row = cells + static_cast<std::size_t>(j) * static_cast<std::size_t>(width);
    runs.clear();
    std::int64_t start = -1;
    for (std::int64_t x = 0; x <= width; ++x) {
      const bool obstacle = x < width && cls[row[x]] == kObstacle;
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
  for (const Run& r : open) emit(r.x0, r.x1, r.rowStart, height - 1);
}

/// Whether the row below holds exactly the run [a, b): the rectangle of a run of the row
/// above goes on upwards (forEachObstacleRectangle) exactly then.
bool sameRunBelow(const std::uint8_t* below, std::int64_t a, std::int64_t b, std::int64_t width,
                  const std::array<std::uint8_t, 256>& cls) {
  const auto obstacle = [&](std::int64_t x) { return cls[below[x]] == kObstacle; };
  if ((a > 0 && obstacle(a - 1)) || (b < width && obstacle(b))) return false;
  for (std::int64_t x = a; x < b; ++x)
    if (!obstacle(x)) return false;
  return true;
}

/// The number of rectangles forEachObstacleRectangle makes, in constant memory: each one
/// starts at a run not identical to a run of the row below (the open rectangles after a row
/// are that row's runs). Every byte is checked to be a cell value (onInvalid(index) if not),
/// so nothing is made from a bad grid, and a 2^28-cell row of a checkerboard is refused
/// without holding its 2^27 runs (gigabytes).
template <class OnInvalid>
std::uint64_t countObstacleRectangles(const std::uint8_t* cells, std::int64_t width,
                                      std::int64_t height, const std::array<std::uint8_t, 256>& cls,
                                      OnInvalid&& onInvalid) {
  std::uint64_t count = 0;
  const auto w = static_cast<std::size_t>(width);
  for (std::int64_t j = 0; j < height; ++j) {
    const std::uint8_t* row = cells + static_cast<std::size_t>(j) * w;
    const std::uint8_t* below = j > 0 ? row - w : nullptr;
    std::int64_t start = -1;
    for (std::int64_t x = 0; x <= width; ++x) {
      bool obstacle = false;
      if (x < width) {
        const std::uint8_t c = cls[row[x]];
        if (c == kInvalid) onInvalid(static_cast<std::size_t>(j) * w + static_cast<std::size_t>(x));
        obstacle = c == kObstacle;
      }
      if (obstacle && start < 0) start = x;
      if (!obstacle && start >= 0) {
        if (!below || !sameRunBelow(below, start, x, width, cls)) ++count;
        start = -1;
      }
    }
  }
  return count;
}

void checkSizes(std::size_t size, const OccupancyGridInfo& g, const GridWords& words) {
  if (g.width < 1)
    throw FieldError("width", "expected at least 1 " + std::string(words.cell) + " per row, got " +
                                  std::to_string(g.width));
  if (g.height < 1)
    throw FieldError("height", "expected at least 1 row, got " + std::to_string(g.height));
  const auto w = static_cast<std::uint64_t>(g.width), h = static_cast<std::uint64_t>(g.height);
  const std::string dims = std::to_string(g.width) + " x " + std::to_string(g.height);
  if (w > std::numeric_limits<std::size_t>::max() / h)
    throw FieldError("data", "width x height = " + dims + " overflows the " +
                                 std::to_string(8 * sizeof(std::size_t)) +
                                 "-bit size of an array; expected a grid that fits in memory");
  if (w * h != size)
    throw FieldError("data", "expected width x height = " + dims + " = " + std::to_string(w * h) +
                                 " cell values, got " + std::to_string(size));
}

void checkNumbers(const OccupancyGridInfo& g, const OccupancyGridOptions& o) {
  if (!(std::isfinite(g.resolution) && g.resolution > 0))
    throw FieldError("resolution", "expected a finite number > 0, got " + num(g.resolution));
  const std::pair<const char*, double> origin[] = {
      {"origin.x", g.originX}, {"origin.y", g.originY}, {"origin.yaw", g.originYaw}};
  for (const auto& [name, v] : origin)
    if (!std::isfinite(v)) throw FieldError(name, "expected a finite number, got " + num(v));
  if (o.occupiedThreshold < 1 || o.occupiedThreshold > kOccupiedCellValue)
    throw FieldError("occupiedThreshold",
                     "expected a cell value in 1..100 (values >= it are "
                     "obstacles), got " +
                         std::to_string(o.occupiedThreshold));
}

/// The grid rectangle's box (rotated: its bounding box).
Box2 gridExtent(const OccupancyGridInfo& g) {
  const Corners corner(g);
  const Point2 c[4] = {corner(0, 0), corner(g.width, 0), corner(g.width, g.height),
                       corner(0, g.height)};
  Box2 e{c[0].x, c[0].y, c[0].x, c[0].y};
  for (const Point2& p : c) {
    e.minX = std::min(e.minX, p.x);
    e.minY = std::min(e.minY, p.y);
    e.maxX = std::max(e.maxX, p.x);
    e.maxY = std::max(e.maxY, p.y);
  }
  return e;
}

/// Refuses a map whose extent the rest of the library cannot work with: non-finite or beyond
/// kMaxMapCoordinate (its extent, cell sizes and margins must stay finite and within what
/// Boost.Geometry's integer rescaling accepts), or so far from (0, 0) that doubles no longer
/// resolve its cells (corners would snap to neighbouring values: silent wrong geometry).
/// The resolution is blamed when the map alone is too large, the origin otherwise.
void checkExtent(const OccupancyGridInfo& g, const Box2& extent, const GridWords& words) {
  const std::string dims = std::to_string(g.width) + " x " + std::to_string(g.height);
  const double side = static_cast<double>(std::max(g.width, g.height)) * g.resolution;
  if (!(side <= kMaxMapCoordinate))
    throw FieldError("resolution",
                     "expected a finite positive resolution whose map extent is finite (at most " +
                         num(kMaxMapCoordinate) + " m per side), got " + num(g.resolution) +
                         " m per " + words.cell + ": the " + dims + " " + words.grid + " spans " +
                         num(side) + " m");
  const double reach = std::max(
      {std::abs(extent.minX), std::abs(extent.maxX), std::abs(extent.minY), std::abs(extent.maxY)});
  const std::string origin = "[" + num(g.originX) + ", " + num(g.originY) + "]";
  if (!(reach <= kMaxMapCoordinate))
    throw FieldError("origin", "expected an origin whose map extent is finite (within +-" +
                                   num(kMaxMapCoordinate) + " m of (0, 0)), got " + origin +
                                   ": the map reaches " + num(reach) + " m");
  if (reach / g.resolution > kMaxCellsFromZero)
    throw FieldError("origin", "expected an origin within 2^40 " + std::string(words.cells) +
                                   " of (0, 0), where doubles still resolve a " +
                                   num(g.resolution) + " m " + words.cell + "; got " + origin +
                                   ", " + num(reach) + " m away");
}

}  // namespace

void throwNamed(const std::string& owner, const FieldError& e) {
  throw std::invalid_argument(owner + " '" + e.field + "': " + e.what());
}

World occupancyGridWorld(const std::uint8_t* cells, std::size_t size, const OccupancyGridInfo& g,
                         const OccupancyGridOptions& options, const GridWords& words,
                         bool signedValues) {
  checkSizes(size, g, words);
  checkNumbers(g, options);
  World world;
  world.extent = gridExtent(g);
  checkExtent(g, world.extent, words);

  // The rectangles counted first without allocating them (and every value checked): a grid
  // that would make more than kMaxMapRectangles is refused (world.hpp says why), so the
  // memory they and the geometry built from them take stays bounded; below it exactly
  // `count` are allocated.
  const auto cls = classTable(options);
  const std::uint64_t count =
      countObstacleRectangles(cells, g.width, g.height, cls, [&](std::size_t i) {
        const std::uint8_t b = cells[i];
        const std::string value =
            signedValues ? std::to_string(static_cast<std::int8_t>(b)) : std::to_string(b);
        const auto w = static_cast<std::size_t>(g.width);
        throw FieldError("data", "cell " + std::to_string(i) + " (column " + std::to_string(i % w) +
                                     ", row " + std::to_string(i / w) + ") holds " + value +
                                     "; expected -1 (unknown" +
                                     (signedValues ? "" : ", 255 as uint8") + ") or 0..100");
      });
  if (count > kMaxMapRectangles)
    throw FieldError(
        "data", "the " + std::to_string(g.width) + " x " + std::to_string(g.height) + " " +
                    words.grid + "'s obstacle cells make " + std::to_string(count) +
                    " rectangles, above the limit of " + std::to_string(kMaxMapRectangles) +
                    " (planning needs about 10 KB for each); use a coarser map (resample the " +
                    words.thing + " to fewer " + words.cells +
                    " and raise 'resolution' to match), crop it to the area "
                    "you plan in, or clear speckle");
  world.obstacles.reserve(static_cast<std::size_t>(count));
  const Corners corner(g);
  forEachObstacleRectangle(
      cells, g.width, g.height, cls,
      [&](std::int64_t x0, std::int64_t x1, std::int64_t j0, std::int64_t j1) {
        Polygon poly;
        poly.outer = {corner(x0, j0), corner(x1, j0), corner(x1, j1 + 1), corner(x0, j1 + 1)};
        world.obstacles.push_back(std::move(poly));
      });
  return world;
}

}  // namespace detail

namespace {

World named(const std::uint8_t* data, std::size_t size, const OccupancyGridInfo& info,
            const OccupancyGridOptions& options, bool signedValues) {
  try {
    World w =
        detail::occupancyGridWorld(data, size, info, options, detail::kGridWords, signedValues);
    w.source = "occupancy grid";
    return w;
  } catch (const detail::FieldError& e) {
    detail::throwNamed("occupancy grid", e);
  }
}

}  // namespace

World worldFromOccupancyGrid(const std::int8_t* data, std::size_t size,
                             const OccupancyGridInfo& info, const OccupancyGridOptions& options) {
  // int8 and uint8 are the same bytes (-1 is 255); signed char may alias unsigned char.
  return named(reinterpret_cast<const std::uint8_t*>(data), size, info, options, true);
}

World worldFromOccupancyGrid(const std::uint8_t* data, std::size_t size,
                             const OccupancyGridInfo& info, const OccupancyGridOptions& options) {
  return named(data, size, info, options, false);
}

}  // namespace dmg
