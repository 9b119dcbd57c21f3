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
//     POSITIVE rule: a point is covered when it lies in at least one piece. Before Clipper
//     sees them, the pieces' edges are summed line by line so that shared edges cancel
//     (cancelledEdges(): exact, no new points), and what is left is chained into closed paths.
//  4. Back to Point2: Clipper's output rings are split at repeated vertices (so that no ring
//     touches itself, what StrictlySimple guaranteed), outer rings are those of positive
//     area, and each hole goes to its innermost enclosing outer ring; islands in holes are
//     polygons of their own.
// Cost: O(n log n) in the pieces' vertices for steps 1, 3a and 4 (the hole placement adds
// O(holes · edges per band)); Clipper's sweep then works on the union's outline and the
// overlaps, not on a mesh's inner edges.
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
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

__extension__ typedef __int128 Int128;  // GCC and Clang: exact products of 53-bit integers

/// Twice the signed area of a ring, exactly (|coordinates| < 2^53: each product < 2^106, and
/// a sum of fewer than 2^20 of them stays far below 2^127).
Int128 area2(const cl::Path& ring) {
  Int128 s = 0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const cl::IntPoint& a = ring[i];
    const cl::IntPoint& b = ring[(i + 1) % n];
    s += static_cast<Int128>(a.X) * b.Y - static_cast<Int128>(b.X) * a.Y;
  }
  return s;
}

bool samePoint(const cl::IntPoint& a, const cl::IntPoint& b) { return a.X == b.X && a.Y == b.Y; }
bool lessPoint(const cl::IntPoint& a, const cl::IntPoint& b) {
  return a.X < b.X || (a.X == b.X && a.Y < b.Y);
}

// ---- Step 3a: cancelling the pieces' shared edges -----------------------------------------------
//
// The pieces' oriented boundaries, taken together as a 1-chain, wind around every point as
// many times as there are pieces covering it, so the union is where that winding is positive
// (POSITIVE rule). Any chain equal to it as a signed measure on segments has the same winding
// everywhere off the edges. On each supporting line, the edges' signed multiplicities are
// summed between consecutive end points, so that a face shared by two triangles, a
// duplicated cap and a T-junction (one long edge against two short ones) cancel exactly, with
// no new point: the break points are the edges' own integer end points. What is left is, for a
// mesh, the outline of its union plus whatever overlaps inside; Clipper's sweep then never sees
// the mesh's inner edges, which cost it time quadratic in the size of the rings it builds
// through them (its joins of common edges test containment point by point).

/// One end of an edge: the edge's direction (dx, dy), reduced to the half-plane dx > 0 or
/// (dx = 0, dy > 0) but not by its divisor, the end point, and +1 where the edge starts along
/// that direction, −1 where it ends (negated for an edge running against it).
struct EdgeEnd {
  cl::IntPoint d, p;
  int w;
};

Int128 cross(const cl::IntPoint& u, cl::cInt vx, cl::cInt vy) {
  return static_cast<Int128>(u.X) * vy - static_cast<Int128>(u.Y) * vx;
}

/// Orders edge ends by supporting line, then along it: directions by angle (all lie in one
/// half-plane, so the sign of a cross product orders them), parallel lines by the side of one
/// through the other, and the ends of one line lexicographically, which for such directions is
/// the order along the line. No divisions: |coordinates| < 2^53, so products stay below 2^107.
bool endBefore(const EdgeEnd& l, const EdgeEnd& r) {
  const Int128 turn = cross(l.d, r.d.X, r.d.Y);
  if (turn != 0) return turn > 0;
  const Int128 side = cross(l.d, r.p.X - l.p.X, r.p.Y - l.p.Y);
  if (side != 0) return side > 0;
  return lessPoint(l.p, r.p);
}

bool sameLine(const EdgeEnd& l, const EdgeEnd& r) {
  return cross(l.d, r.d.X, r.d.Y) == 0 && cross(l.d, r.p.X - l.p.X, r.p.Y - l.p.Y) == 0;
}

struct NetEdge {
  cl::IntPoint a, b;
  long multiplicity;  ///< > 0, copies of a → b
};

/// The pieces' edges, summed line by line (see above).
class EdgeSum {
 public:
  void reserve(std::size_t edges) { ends_.reserve(2 * edges); }
  void add(const cl::IntPoint& a, const cl::IntPoint& b) {
    if (samePoint(a, b)) return;
    cl::IntPoint d{b.X - a.X, b.Y - a.Y};
    const bool along = d.X > 0 || (d.X == 0 && d.Y > 0);
    if (!along) d = {-d.X, -d.Y};
    // Along the direction the edge runs from its start end (+1) to its stop end (−1).
    ends_.push_back({d, along ? a : b, 1});
    ends_.push_back({d, along ? b : a, -1});
    if (!along) std::swap(ends_[ends_.size() - 2].w, ends_.back().w);
  }
  void add(const cl::Paths& paths) {
    for (const cl::Path& path : paths)
      for (std::size_t i = 0, n = path.size(); i < n; ++i) add(path[i], path[(i + 1) % n]);
  }
  /// The net edges: on each line, between consecutive break points, the summed multiplicity
  /// as that many copies of one edge (none where it is 0). Consumes the ends.
  std::vector<NetEdge> net() {
    std::sort(ends_.begin(), ends_.end(), endBefore);
    std::vector<NetEdge> out;
    for (std::size_t i = 0; i < ends_.size();) {
      std::size_t j = i + 1;  // one line: [i, j)
      while (j < ends_.size() && sameLine(ends_[i], ends_[j])) ++j;
      long m = 0;  // net multiplicity along the direction, from the current break point on
      cl::IntPoint from{};
      for (std::size_t k = i; k < j;) {
        const cl::IntPoint p = ends_[k].p;
        long next = m;
        for (; k < j && samePoint(ends_[k].p, p); ++k) next += ends_[k].w;
        if (next == m) continue;  // the net edge runs on through p
        if (m > 0) out.push_back({from, p, m});
        if (m < 0) out.push_back({p, from, -m});
        m = next;
        from = p;
      }
      i = j;
    }
    std::vector<EdgeEnd>().swap(ends_);
    return out;
  }

 private:
  std::vector<EdgeEnd> ends_;
};

/// Step 2 for a polygon that is not a triangle: its region as Clipper's oriented paths.
cl::Paths polygonRegion(const Polygon& polygon, std::size_t index, const SnapGrid& grid) {
  cl::Paths outerRegion = nonZeroRegion({snapped(polygon.outer, grid)});
  if (polygon.holes.empty()) return outerRegion;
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
  return region;
}

bool isTriangle(const Polygon& polygon) {
  return polygon.holes.empty() && polygon.outer.size() == 3;
}

/// Step 2 for one polygon: its region's oriented edges, added to `out`.
void addPieceRegion(const Polygon& polygon, std::size_t index, const SnapGrid& grid, EdgeSum& out) {
  if (isTriangle(polygon)) {
    // A triangle is simple: orient it and pass it on (degenerate ones add no area), without
    // a path of its own (a mesh has millions).
    cl::IntPoint t[3] = {grid.snap(polygon.outer[0]), grid.snap(polygon.outer[1]),
                         grid.snap(polygon.outer[2])};
    const Int128 turn = static_cast<Int128>(t[1].X - t[0].X) * (t[2].Y - t[0].Y) -
                        static_cast<Int128>(t[1].Y - t[0].Y) * (t[2].X - t[0].X);
    if (turn < 0) std::swap(t[1], t[2]);
    for (int k = 0; k < 3; ++k) out.add(t[k], t[(k + 1) % 3]);
    return;
  }
  out.add(polygonRegion(polygon, index, grid));
}

/// Closed paths made of the net edges (each vertex has as many edges in as out, since the
/// chain has no boundary): walk unused edges until the walk is back at its start. The paths
/// may touch or repeat vertices; Clipper's winding rule does not mind. Multiplicities are
/// divided by their common divisor first (the region where the winding is positive stays the
/// same), so many copies of one piece cost one.
cl::Paths closedPaths(std::vector<NetEdge> edges) {
  long g = 0;
  for (const NetEdge& e : edges) g = std::gcd(g, e.multiplicity);
  std::vector<cl::IntPoint> points;
  points.reserve(edges.size());
  for (NetEdge& e : edges) {
    e.multiplicity /= g;
    points.push_back(e.a);
  }
  std::sort(points.begin(), points.end(), lessPoint);
  points.erase(std::unique(points.begin(), points.end(), samePoint), points.end());
  const auto id = [&](const cl::IntPoint& p) {
    return static_cast<std::size_t>(std::lower_bound(points.begin(), points.end(), p, lessPoint) -
                                    points.begin());
  };
  // Out-edges per vertex (CSR), each with its remaining copies.
  std::vector<std::size_t> start(points.size() + 1, 0), head(edges.size());
  std::vector<long> left(edges.size());
  for (const NetEdge& e : edges) ++start[id(e.a) + 1];
  for (std::size_t v = 0; v < points.size(); ++v) start[v + 1] += start[v];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1),
      cursor(start.begin(), start.end() - 1);
  for (const NetEdge& e : edges) {
    const std::size_t k = fill[id(e.a)]++;
    head[k] = id(e.b);
    left[k] = e.multiplicity;
  }
  cl::Paths out;
  const auto skipUsed = [&](std::size_t v) {
    while (cursor[v] < start[v + 1] && left[cursor[v]] == 0) ++cursor[v];
  };
  for (std::size_t v0 = 0; v0 < points.size(); ++v0) {
    for (skipUsed(v0); cursor[v0] < start[v0 + 1]; skipUsed(v0)) {
      cl::Path path;
      std::size_t v = v0;
      do {
        skipUsed(v);
        if (cursor[v] == start[v + 1]) {
          // Cannot happen for a chain without boundary; refuse rather than guess.
          throw std::logic_error("normalize: the pieces' edges do not close (internal error)");
        }
        const std::size_t k = cursor[v];
        --left[k];
        path.push_back(points[v]);
        v = head[k];
      } while (v != v0);
      out.push_back(std::move(path));
    }
  }
  return out;
}

// ---- Step 4: rings without self-touching vertices, holes under their outer rings ---------------

/// Splits a ring at its repeated vertices into loops that repeat none (what Clipper's
/// StrictlySimple does, without its pairwise vertex comparisons); loops of zero area are left
/// out. Each loop keeps the union on its left, so its area's sign tells an outer ring (> 0)
/// from a hole (< 0).
void splitAtRepeatedVertices(const cl::Path& ring, std::vector<cl::Path>& loops) {
  std::vector<std::size_t> order(ring.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return lessPoint(ring[a], ring[b]); });
  bool repeated = false;
  for (std::size_t i = 1; i < order.size() && !repeated; ++i)
    repeated = samePoint(ring[order[i - 1]], ring[order[i]]);
  if (!repeated) {
    if (area2(ring) != 0) loops.push_back(ring);
    return;
  }
  // Vertex classes (equal points share one), then a stack walk: a vertex already on the stack
  // closes the loop above it.
  std::vector<std::size_t> cls(ring.size());
  for (std::size_t i = 0, c = 0; i < order.size(); ++i) {
    if (i > 0 && !samePoint(ring[order[i - 1]], ring[order[i]])) ++c;
    cls[order[i]] = c;
  }
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> onStack(ring.size(), kNone), stack;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const std::size_t c = cls[i];
    if (onStack[c] != kNone) {
      cl::Path loop;
      for (std::size_t k = onStack[c]; k < stack.size(); ++k) loop.push_back(ring[stack[k]]);
      for (std::size_t k = onStack[c] + 1; k < stack.size(); ++k) onStack[cls[stack[k]]] = kNone;
      stack.resize(onStack[c] + 1);
      if (loop.size() >= 3 && area2(loop) != 0) loops.push_back(std::move(loop));
      continue;
    }
    onStack[c] = stack.size();
    stack.push_back(i);
  }
  cl::Path rest;
  for (std::size_t k : stack) rest.push_back(ring[k]);
  if (rest.size() >= 3 && area2(rest) != 0) loops.push_back(std::move(rest));
}

/// The outer rings' edges in horizontal bands, for "which outer rings wind around q".
/// Coordinates are doubled so that edge midpoints of the holes are integers too.
class OuterBands {
 public:
  explicit OuterBands(const std::vector<cl::Path>& outers) {
    std::size_t edges = 0;
    double sumSpan = 0;
    minY_ = std::numeric_limits<cl::cInt>::max();
    cl::cInt maxY = std::numeric_limits<cl::cInt>::min();
    for (const cl::Path& r : outers) {
      edges += r.size();
      for (std::size_t i = 0, n = r.size(); i < n; ++i) {
        minY_ = std::min(minY_, 2 * r[i].Y);
        maxY = std::max(maxY, 2 * r[i].Y);
        sumSpan += 2.0 * std::abs(static_cast<double>(r[(i + 1) % n].Y - r[i].Y));
      }
    }
    // About 4 edges per band, and at most ~16 band listings per edge (tall edges are listed
    // in every band they span): listings <= sumSpan · bands / height + 2 · edges.
    double b = static_cast<double>(edges) / 4;
    if (sumSpan > 0 && maxY > minY_)
      b = std::min(b,
                   14.0 * static_cast<double>(edges) * static_cast<double>(maxY - minY_) / sumSpan);
    const std::size_t bands = static_cast<std::size_t>(std::clamp(b, 1.0, 1048576.0));
    height_ = std::max<cl::cInt>((maxY - minY_) / static_cast<cl::cInt>(bands) + 1, 1);
    bands_.resize(bands);
    for (std::size_t r = 0; r < outers.size(); ++r)
      for (std::size_t i = 0, n = outers[r].size(); i < n; ++i) {
        const cl::IntPoint a{2 * outers[r][i].X, 2 * outers[r][i].Y};
        const cl::IntPoint b{2 * outers[r][(i + 1) % n].X, 2 * outers[r][(i + 1) % n].Y};
        const std::size_t lo = band(std::min(a.Y, b.Y)), hi = band(std::max(a.Y, b.Y));
        for (std::size_t k = lo; k <= hi; ++k) bands_[k].push_back({a, b, r});
      }
  }
  /// The outer rings an upward-half-open ray to the right of q (doubled coordinates) crosses an
  /// odd number of times; `onEdge` when q lies on an edge of one of them.
  std::vector<std::size_t> around(const cl::IntPoint& q, bool& onEdge) const {
    onEdge = false;
    std::vector<std::size_t> hits;
    if (q.Y < minY_) return hits;
    const std::size_t k = band(q.Y);
    if (k >= bands_.size()) return hits;
    for (const Edge& e : bands_[k]) {
      const Int128 side = static_cast<Int128>(e.b.X - e.a.X) * (q.Y - e.a.Y) -
                          static_cast<Int128>(q.X - e.a.X) * (e.b.Y - e.a.Y);
      if (side == 0 && q.X >= std::min(e.a.X, e.b.X) && q.X <= std::max(e.a.X, e.b.X) &&
          q.Y >= std::min(e.a.Y, e.b.Y) && q.Y <= std::max(e.a.Y, e.b.Y)) {
        onEdge = true;
        return {};
      }
      // Crossing of the ray to the right: the edge spans q.Y half-open, and q is left of it
      // seen upwards (side > 0 for an upward edge, < 0 for a downward one).
      const bool up = e.a.Y <= q.Y && e.b.Y > q.Y, down = e.b.Y <= q.Y && e.a.Y > q.Y;
      if ((up && side > 0) || (down && side < 0)) hits.push_back(e.ring);
    }
    std::sort(hits.begin(), hits.end());
    std::vector<std::size_t> odd;
    for (std::size_t i = 0; i < hits.size();) {
      std::size_t j = i;
      while (j < hits.size() && hits[j] == hits[i]) ++j;
      if ((j - i) % 2 == 1) odd.push_back(hits[i]);
      i = j;
    }
    return odd;
  }

 private:
  struct Edge {
    cl::IntPoint a, b;
    std::size_t ring;
  };
  std::size_t band(cl::cInt y) const {
    return std::min(static_cast<std::size_t>((y - minY_) / height_), bands_.size() - 1);
  }
  cl::cInt minY_ = 0, height_ = 1;
  std::vector<std::vector<Edge>> bands_;
};

/// The loops as polygons: every outer ring with the holes whose innermost enclosing outer ring
/// it is (outer rings nest, and none crosses another, so that is the containing one of least
/// area). A hole is located by one of its edge midpoints that lies on no outer edge.
PolygonSet assemble(const std::vector<cl::Path>& loops, const SnapGrid& grid) {
  std::vector<cl::Path> outers, holes;
  for (const cl::Path& l : loops) (area2(l) > 0 ? outers : holes).push_back(l);
  std::vector<std::vector<std::size_t>> holesOf(outers.size());
  if (!holes.empty()) {
    std::vector<Int128> outerArea(outers.size());
    for (std::size_t r = 0; r < outers.size(); ++r) outerArea[r] = area2(outers[r]);
    const OuterBands bands(outers);
    for (std::size_t h = 0; h < holes.size(); ++h) {
      const cl::Path& ring = holes[h];
      bool placed = false;
      for (std::size_t i = 0, n = ring.size(); i < n && !placed; ++i) {
        const cl::IntPoint q{ring[i].X + ring[(i + 1) % n].X, ring[i].Y + ring[(i + 1) % n].Y};
        bool onEdge = false;
        const std::vector<std::size_t> around = bands.around(q, onEdge);
        if (onEdge) continue;
        if (around.empty()) break;
        std::size_t best = around.front();
        for (std::size_t r : around)
          if (outerArea[r] < outerArea[best]) best = r;
        holesOf[best].push_back(h);
        placed = true;
      }
      if (!placed)
        throw std::logic_error(
            "normalize: a hole of the union lies in no outer ring (internal error)");
    }
  }
  const auto toRing = [&](const cl::Path& path) {
    Ring r;
    r.reserve(path.size());
    for (const cl::IntPoint& p : path) r.push_back(grid.unsnap(p));
    return r;
  };
  PolygonSet out;
  out.reserve(outers.size());
  for (std::size_t r = 0; r < outers.size(); ++r) {
    Polygon p;
    p.outer = toRing(outers[r]);
    for (std::size_t h : holesOf[r]) p.holes.push_back(toRing(holes[h]));
    out.push_back(std::move(p));
  }
  return out;
}

bool sameRing(const Ring& a, const Ring& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].x != b[k].x || a[k].y != b[k].y) return false;
  return true;
}

/// For every piece, whether an earlier piece is exactly the same (same rings, same vertex
/// order): YAML aliases repeat a polygon, and a repeat adds nothing to the union. Big pieces
/// only (more than 64 vertices), where a repeat costs a Clipper pass; triangles cancel anyway.
std::vector<bool> repeats(const PolygonSet& polygons) {
  std::vector<bool> out(polygons.size(), false);
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    if (polygons[i].outer.size() <= 64) continue;
    std::uint64_t h = polygons[i].holes.size();
    const auto mix = [&](const Ring& r) {
      for (const Point2& q : r) {
        std::uint64_t bits[2];
        std::memcpy(bits, &q, sizeof bits);
        h = (h ^ bits[0]) * 0x100000001b3ULL;
        h = (h ^ bits[1]) * 0x100000001b3ULL;
      }
    };
    mix(polygons[i].outer);
    for (const Ring& r : polygons[i].holes) mix(r);
    keyed.push_back({h, i});
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t a = 1; a < keyed.size(); ++a)
    for (std::size_t b = a; b-- > 0 && keyed[b].first == keyed[a].first;) {
      const Polygon &p = polygons[keyed[a].second], &q = polygons[keyed[b].second];
      bool same = sameRing(p.outer, q.outer) && p.holes.size() == q.holes.size();
      for (std::size_t k = 0; same && k < p.holes.size(); ++k)
        same = sameRing(p.holes[k], q.holes[k]);
      if (same) {
        out[keyed[a].second] = true;  // the later index of the two is the repeat
        break;
      }
    }
  return out;
}

/// Steps 2 and 3 for several pieces: the union's rings as Clipper gives them.
void unionOfPieces(const PolygonSet& polygons, const SnapGrid& grid, cl::Paths& rings) {
  EdgeSum edges;
  std::size_t vertices = 0;
  for (const Polygon& p : polygons) vertices += p.outer.size();  // holes: reserve() grows
  edges.reserve(vertices);
  const std::vector<bool> repeat = repeats(polygons);
  for (std::size_t i = 0; i < polygons.size(); ++i)
    if (!repeat[i]) addPieceRegion(polygons[i], i, grid, edges);
  // Step 3: shared edges cancelled (3a), then one union of what is left. Clipper's output
  // rings keep the union on their left; no PolyTree (its ring-containment fix-ups test point
  // by point) and no StrictlySimple (it compares every pair of a ring's vertices): step 4 does
  // both in O(n log n).
  cl::Clipper all;
  all.AddPaths(closedPaths(edges.net()), cl::ptSubject, true);
  all.Execute(cl::ctUnion, rings, cl::pftPositive, cl::pftPositive);
}

}  // namespace

PolygonSet normalize(const PolygonSet& polygons) {
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    checkRing(polygons[i].outer, i, 0);
    for (std::size_t h = 0; h < polygons[i].holes.size(); ++h)
      checkRing(polygons[i].holes[h], i, h + 1);
  }
  const SnapGrid grid = SnapGrid::covering(polygons);
  cl::Paths rings;
  if (polygons.size() == 1 && !isTriangle(polygons[0])) {
    // One polygon (a robot, a round obstacle): step 2's Clipper output is already its union.
    rings = polygonRegion(polygons[0], 0, grid);
  } else {
    unionOfPieces(polygons, grid, rings);
  }
  std::vector<cl::Path> loops;
  for (const cl::Path& r : rings) splitAtRepeatedVertices(r, loops);
  return assemble(loops, grid);
}

}  // namespace dmg
