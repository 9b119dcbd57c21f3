// normalize(): the exact union of a world's polygons, computed by Clipper 6 on integer
// coordinates (geometry.hpp says why).
//
// Steps:
//  1. Snap: every coordinate is mapped to an integer on a power-of-two grid whose step is
//     2^-kSnapBits of the input's largest offset from its centre (so ~2e-16 relative: the
//     snap moves nothing that double arithmetic would keep). The offset is itself a multiple
//     of the step, so converting back is exact.
//  2. Fill rule per piece: each ring's region is what it encloses under the NON-ZERO winding
//     rule (a bow-tie is its two lobes), and a polygon is its outer region minus its holes'
//     regions; a polygon whose holes leave nothing of it is refused (it would vanish without
//     a word). Triangles, the bulk of a mesh export, cannot self-intersect and skip this step.
//  3. One union of all the pieces' regions, oriented (outer CCW, holes CW), under the
//     POSITIVE rule: a point is covered when it lies in at least one piece.
//  4. Back to Point2 through a PolyTree, outer rings with their holes, islands in holes as
//     polygons of their own; StrictlySimple output so that no ring touches itself.
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace dmg {
namespace {

namespace cl = ClipperLib;

/// Integer coordinates stay below 2^kSnapBits in magnitude: inside Clipper's 62-bit range,
/// and exact in a double (2^53).
constexpr int kSnapBits = 52;
constexpr double kMaxCoordinate = 1e9;

std::string ringName(std::size_t polygon, std::size_t ring) {
  std::string s = "polygon " + std::to_string(polygon);
  s += (ring == 0) ? " outer ring" : " hole " + std::to_string(ring - 1);
  return s;
}

/// Finite coordinates and at least 3 distinct vertices (a repeated closing vertex tolerated).
void checkRing(const Ring& ring, std::size_t polygon, std::size_t ringIndex) {
  for (std::size_t v = 0; v < ring.size(); ++v) {
    if (!std::isfinite(ring[v].x) || !std::isfinite(ring[v].y))
      throw std::invalid_argument("geometry: " + ringName(polygon, ringIndex) + " vertex " +
                                  std::to_string(v) + " is not finite");
    // The same bound as the ROS map reader's: beyond it the extent of a world (and the snap
    // grid, and every raster of it) stops being a sensible finite number.
    if (std::abs(ring[v].x) > kMaxCoordinate || std::abs(ring[v].y) > kMaxCoordinate)
      throw std::invalid_argument("geometry: " + ringName(polygon, ringIndex) + " vertex " +
                                  std::to_string(v) + ": expected coordinates within +-1e9 m");
  }
  std::size_t n = ring.size();
  if (n >= 2 && ring.front().x == ring.back().x && ring.front().y == ring.back().y) --n;
  if (n < 3)
    throw std::invalid_argument("geometry: " + ringName(polygon, ringIndex) + " has " +
                                std::to_string(n) + " distinct vertices (need >= 3)");
}

/// The snap grid: value = offset + integer · step, step a power of two.
struct SnapGrid {
  double offsetX = 0.0, offsetY = 0.0;
  double step = 1.0;

  static SnapGrid covering(const PolygonSet& polygons) {
    double minX = std::numeric_limits<double>::infinity(), maxX = -minX, minY = minX, maxY = maxX;
    for (const Polygon& p : polygons) {
      const auto take = [&](const Ring& r) {
        for (const Point2& q : r) {
          minX = std::min(minX, q.x);
          maxX = std::max(maxX, q.x);
          minY = std::min(minY, q.y);
          maxY = std::max(maxY, q.y);
        }
      };
      take(p.outer);
      for (const Ring& h : p.holes) take(h);
    }
    SnapGrid g;
    if (!(maxX >= minX)) return g;  // no vertices
    // The largest offset from the centre decides the step; the centre is rounded to a
    // multiple of 2^exponent(extent), which keeps every offset below 2 · halfExtent.
    const double halfExtent = std::max({maxX - minX, maxY - minY, 1e-300}) * 0.5;
    int e = 0;
    std::frexp(halfExtent, &e);  // halfExtent < 2^e
    const double coarse = std::ldexp(1.0, e);
    g.offsetX = std::round(0.5 * (minX + maxX) / coarse) * coarse;
    g.offsetY = std::round(0.5 * (minY + maxY) / coarse) * coarse;
    // |value − offset| < halfExtent + coarse / 2 < 2^(e + 1): integers below 2^kSnapBits.
    g.step = std::ldexp(1.0, e + 1 - kSnapBits);
    return g;
  }
  cl::IntPoint snap(Point2 p) const {
    return {static_cast<cl::cInt>(std::llround((p.x - offsetX) / step)),
            static_cast<cl::cInt>(std::llround((p.y - offsetY) / step))};
  }
  Point2 unsnap(const cl::IntPoint& p) const {
    return {offsetX + static_cast<double>(p.X) * step, offsetY + static_cast<double>(p.Y) * step};
  }
};

cl::Path snapped(const Ring& ring, const SnapGrid& grid) {
  cl::Path path;
  path.reserve(ring.size());
  for (const Point2& p : ring) path.push_back(grid.snap(p));
  return path;
}

/// The region a set of rings encloses under the non-zero rule, as oriented paths.
cl::Paths nonZeroRegion(const cl::Paths& rings) {
  cl::Clipper c;
  c.AddPaths(rings, cl::ptSubject, true);
  cl::Paths out;
  c.Execute(cl::ctUnion, out, cl::pftNonZero, cl::pftNonZero);
  return out;
}

double pathsArea(const cl::Paths& paths) {
  double a = 0.0;
  for (const cl::Path& p : paths) a += cl::Area(p);
  return a;
}

/// Step 2 for one polygon: its region as oriented paths, appended to `out`.
void appendPieceRegion(const Polygon& polygon, std::size_t index, const SnapGrid& grid,
                       cl::Paths& out) {
  cl::Path outer = snapped(polygon.outer, grid);
  if (polygon.holes.empty() && polygon.outer.size() == 3) {
    // A triangle is simple: orient it and pass it on (degenerate ones add no area).
    if (!cl::Orientation(outer)) cl::ReversePath(outer);
    out.push_back(std::move(outer));
    return;
  }
  const cl::Paths outerRegion = nonZeroRegion({outer});
  if (polygon.holes.empty()) {
    out.insert(out.end(), outerRegion.begin(), outerRegion.end());
    return;
  }
  cl::Paths holeRings;
  for (const Ring& h : polygon.holes) holeRings.push_back(snapped(h, grid));
  cl::Clipper cut;
  cut.AddPaths(outerRegion, cl::ptSubject, true);
  cut.AddPaths(nonZeroRegion(holeRings), cl::ptClip, true);
  cl::Paths region;
  cut.Execute(cl::ctDifference, region, cl::pftNonZero, cl::pftNonZero);
  // An obstacle must never vanish without a word: holes that cover all of the outer ring
  // are a data error (a hole that only pokes out of its ring just clips it, as the rule says).
  if (pathsArea(region) <= 0.0 && pathsArea(outerRegion) > 0.0)
    throw std::invalid_argument("geometry: polygon " + std::to_string(index) +
                                ": its holes cover all of its outer ring (expected holes "
                                "inside the outer ring, leaving an obstacle of positive area)");
  out.insert(out.end(), region.begin(), region.end());
}

Ring toRing(const cl::Path& path, const SnapGrid& grid, bool counterClockwise) {
  Ring r;
  r.reserve(path.size());
  for (const cl::IntPoint& p : path) r.push_back(grid.unsnap(p));
  // Clipper's Orientation() is the sign of the shoelace area in these same coordinates.
  if (cl::Orientation(path) != counterClockwise) std::reverse(r.begin(), r.end());
  return r;
}

/// Step 4: each outer node with its holes; islands inside holes recursively.
void collect(const cl::PolyNode& node, const SnapGrid& grid, PolygonSet& out) {
  for (const cl::PolyNode* outer : node.Childs) {
    if (outer->Contour.size() < 3 || cl::Area(outer->Contour) == 0.0) continue;
    Polygon p;
    p.outer = toRing(outer->Contour, grid, true);
    for (const cl::PolyNode* hole : outer->Childs) {
      if (hole->Contour.size() >= 3 && cl::Area(hole->Contour) != 0.0)
        p.holes.push_back(toRing(hole->Contour, grid, false));
      collect(*hole, grid, out);
    }
    out.push_back(std::move(p));
  }
}

}  // namespace

PolygonSet normalize(const PolygonSet& polygons) {
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    checkRing(polygons[i].outer, i, 0);
    for (std::size_t h = 0; h < polygons[i].holes.size(); ++h)
      checkRing(polygons[i].holes[h], i, h + 1);
  }
  const SnapGrid grid = SnapGrid::covering(polygons);
  cl::Paths regions;
  regions.reserve(polygons.size());
  for (std::size_t i = 0; i < polygons.size(); ++i)
    appendPieceRegion(polygons[i], i, grid, regions);
  cl::Clipper all;
  all.StrictlySimple(true);
  all.AddPaths(regions, cl::ptSubject, true);
  cl::PolyTree tree;
  all.Execute(cl::ctUnion, tree, cl::pftPositive, cl::pftPositive);
  PolygonSet out;
  collect(tree, grid, out);
  return out;
}

}  // namespace dmg
