// A uniform grid over a planar obstacle set, built once and then only read: per cell, copies
// of the obstacle edges that meet it, a reference point whose inside/outside status is
// precomputed, and the obstacle polygons whose first vertex ("anchor") falls in it.
//
// It answers the three questions an exact 2-D collision check of two closed regions needs
// (planar_collision.hpp; fcl_world.hpp uses the first and the third):
//  * contains(p): is p in the obstacles (closed: a point on an edge is inside)? Parity of the
//    crossings of the segment from the cell's reference point to p, O(edges in one cell).
//  * the edges near a box (forEachCellIn): every edge that has a point in the box is listed in
//    some cell the box overlaps (a superset: an edge is listed in every cell its line may
//    meet, with a slack of 1e-9 cell), so a search over those cells misses no edge that meets
//    the box.
//  * the anchors of the polygons whose box may lie in a given box.
// Cell coordinates are computed as floor((x − origin)/cell) clamped to the grid; that map is
// monotonic in x even in floating point, so a point between two others lies in a cell between
// theirs, which is what the searches rely on. The obstacles lie inside the padded grid, so a
// point outside the grid is outside the obstacles.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace dmg::detail {

struct Segment {
  Point2 a, b;
};

inline double orient(Point2 a, Point2 b, Point2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// True when p lies on the closed segment ab (exactly collinear).
inline bool onSegment(const Segment& e, Point2 p) {
  return orient(e.a, e.b, p) == 0.0 && p.x >= std::min(e.a.x, e.b.x) &&
         p.x <= std::max(e.a.x, e.b.x) && p.y >= std::min(e.a.y, e.b.y) &&
         p.y <= std::max(e.a.y, e.b.y);
}

/// Does the segment r→p cross edge e? Half-open rule about the line rp (a point on that line
/// counts as being on its negative side), so that a polygon vertex lying on rp is counted once
/// by its two edges; r is never on an edge (the index makes sure), and callers check p on an
/// edge first. Crossing parity then equals inside(r) xor inside(p).
inline bool crosses(Point2 r, Point2 p, const Segment& e) {
  const bool sa = orient(r, p, e.a) > 0.0, sb = orient(r, p, e.b) > 0.0;
  if (sa == sb) return false;
  return (orient(e.a, e.b, r) > 0.0) != (orient(e.a, e.b, p) > 0.0);
}

/// Closed segments share a point: a proper crossing, an endpoint on the other segment, or a
/// collinear overlap. Orientation signs in doubles.
inline bool segmentsMeet(Point2 a, Point2 b, Point2 c, Point2 d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && onSegment({c, d}, a)) || (d2 == 0 && onSegment({c, d}, b)) ||
         (d3 == 0 && onSegment({a, b}, c)) || (d4 == 0 && onSegment({a, b}, d));
}

/// Squared distance from p to the closed segment ab.
inline double pointSegmentDistance2(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y;
  return ex * ex + ey * ey;
}

/// Squared distance between closed segments ab and cd (0 when they meet).
inline double segmentDistance2(Point2 a, Point2 b, Point2 c, Point2 d) {
  if (segmentsMeet(a, b, c, d)) return 0.0;
  return std::min(std::min(pointSegmentDistance2(a, c, d), pointSegmentDistance2(b, c, d)),
                  std::min(pointSegmentDistance2(c, a, b), pointSegmentDistance2(d, a, b)));
}

/// Even–odd point-in-ring; sets onBoundary when p lies on an edge (the closed set holds it).
bool ringContains(const Ring& ring, Point2 p, bool& onBoundary);
/// p in the closed region of a normalized set (holes subtracted, boundaries included).
bool setContains(const PolygonSet& set, Point2 p);

Box2 boxOf(const Ring& ring);
/// Throws std::invalid_argument(message) when a coordinate of the set is not finite.
void requireFinite(const PolygonSet& set, const char* message);

class ObstacleIndex {
 public:
  /// `targetCell` > 0 caps the cell side (0: about one cell per edge); at most 2^22 cells.
  void build(const PolygonSet& obstacles, double targetCell = 0);

  bool empty() const { return edges_.empty(); }
  double cell() const { return cell_; }
  std::size_t edgeCount() const { return edges_.size(); }

  /// The closed obstacles hold p.
  bool contains(Point2 p) const {
    int ix, iy;
    if (!cellOf(p, ix, iy)) return false;
    const long c = static_cast<long>(iy) * nx_ + ix;
    bool inside = refInside_[c] != 0;
    const Point2 r = ref_[c];
    for (std::uint32_t k = edgeStart_[c]; k < edgeStart_[c + 1]; ++k) {
      const Segment& e = cellEdges_[k];
      if (onSegment(e, p)) return true;
      inside ^= crosses(r, p, e);
    }
    return inside;
  }

  /// Cell index ranges [x0, x1] × [y0, y1] of the cells a box overlaps (empty: x0 > x1).
  void cellRange(const Box2& b, int& x0, int& x1, int& y0, int& y1) const {
    x0 = clampCell((b.minX - originX_) / cell_, nx_);
    x1 = clampCell((b.maxX - originX_) / cell_, nx_);
    y0 = clampCell((b.minY - originY_) / cell_, ny_);
    y1 = clampCell((b.maxY - originY_) / cell_, ny_);
    if (nx_ == 0 || !(b.maxX >= originX_ && b.minX <= originX_ + nx_ * cell_ &&
                      b.maxY >= originY_ && b.minY <= originY_ + ny_ * cell_))
      x0 = 1, x1 = 0;
  }

  /// Calls f(segment) for the edges listed in the cells of [x0, x1] × [y0, y1]; stops and
  /// returns true as soon as f returns true. An edge in several cells is seen several times.
  template <class F>
  bool anyEdgeIn(int x0, int x1, int y0, int y1, F&& f) const {
    for (int iy = y0; iy <= y1; ++iy) {
      const long row = static_cast<long>(iy) * nx_;
      const std::uint32_t end = edgeStart_[row + x1 + 1];
      for (std::uint32_t k = edgeStart_[row + x0]; k < end; ++k)
        if (f(cellEdges_[k])) return true;
    }
    return false;
  }

  /// Calls f(anchor) for the obstacle polygons whose anchor lies in the cells of the range and
  /// whose box lies in `inside`; stops and returns true when f does.
  template <class F>
  bool anyAnchorIn(int x0, int x1, int y0, int y1, const Box2& inside, F&& f) const {
    for (int iy = y0; iy <= y1; ++iy) {
      const long row = static_cast<long>(iy) * nx_;
      const std::uint32_t end = anchorStart_[row + x1 + 1];
      for (std::uint32_t k = anchorStart_[row + x0]; k < end; ++k) {
        const std::uint32_t poly = anchorList_[k];
        const Box2& b = box_[poly];
        if (b.minX < inside.minX || b.maxX > inside.maxX || b.minY < inside.minY ||
            b.maxY > inside.maxY)
          continue;
        if (f(anchor_[poly])) return true;
      }
    }
    return false;
  }

  /// The box of all obstacles (empty when there are none).
  const Box2& extent() const { return extent_; }

 private:
  static int clampCell(double f, int n) {
    if (!(f >= 0)) return 0;  // NaN too
    if (f >= n) return n - 1;
    return static_cast<int>(f);
  }
  bool cellOf(Point2 p, int& ix, int& iy) const {
    const double fx = (p.x - originX_) / cell_, fy = (p.y - originY_) / cell_;
    if (!(fx >= 0 && fy >= 0 && fx < nx_ && fy < ny_)) return false;
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
    return true;
  }
  bool crossingParity(Point2 r, Point2 p, long c1, long c2) const;
  bool refNearEdge(double tol) const;

  double originX_ = 0, originY_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  Box2 extent_{1, 1, 0, 0};
  std::vector<Segment> edges_;
  std::vector<std::uint32_t> edgeStart_, edgeList_;  // CSR: cell → edge indices (sorted)
  std::vector<Segment> cellEdges_;                   // the same lists as copies, for the queries
  std::vector<Point2> ref_;
  std::vector<std::uint8_t> refInside_;
  std::vector<Point2> anchor_;                           // per obstacle polygon
  std::vector<Box2> box_;                                // per obstacle polygon
  std::vector<std::uint32_t> anchorStart_, anchorList_;  // CSR: cell → polygons
};

}  // namespace dmg::detail
