// A plain raster collision check, the baseline "what a user writes in an afternoon" for a ROS
// map: the robot cut into convex pieces, each piece tested by separating axes (SAT) against
// every occupied pixel square of the map's occupancy raster inside the placed robot's bounding
// box. A benchmark baseline only (bench/bench_validity.cpp, tests/bench/test_raster_sat.cpp);
// the library never uses it.
//
//  * The raster: the library's World obstacles of a ROS map, rasterized exactly at the map's
//    resolution and origin (read from the map's YAML). The reader's obstacles are unions of
//    whole pixels (src/io/ros_map.cpp: occupied cells, and unknown ones unless told otherwise,
//    merged into rectangles), so every pixel's exact coverage is 0 or 1; anything else is
//    refused. The occupancy rule (trinary / scale / raw thresholds, unknown as obstacle) is
//    therefore the library's, not a second copy of it. Pixel (i, j) (j = 0 the image's bottom
//    row) is the closed square [ox + i·res, ox + (i + 1)·res] × [oy + j·res, oy + (j + 1)·res],
//    its corners computed by the same expressions as the reader's, so the squares are
//    bit-identical to the obstacle geometry the library's FCL check sees.
//  * The pieces: ear clipping of each robot polygon (no holes), then Hertel–Mehlhorn (remove a
//    diagonal whenever the two pieces it separates stay convex): at most 4× the minimum number
//    of convex pieces; a rectangle is one piece, an L two.
//  * The test: per state, each piece is placed and its edge normals and projection intervals
//    are computed once; per occupied pixel in the robot's box, per piece, the pixel's x and y
//    axes (the piece's box) and then the piece's edge normals; the first pair with no
//    separating axis is a collision. Closed sets: touching is a collision, up to rounding
//    (poses within about 1e-9 m of touching may be answered either way, as with FCL).
//  * separation(): for checking the check, a signed measure of the state: minus the largest
//    penetration depth over (piece, pixel) pairs that overlap, else the exact Euclidean
//    distance to the nearest occupied pixel within one pixel of the robot's box (+infinity
//    when there is none).
// Thread safety: const methods only read; any number of threads may share a checker.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"

namespace dmg::bench {

/// A convex polygon, counter-clockwise, no repeated or collinear vertices.
using ConvexPiece = std::vector<Point2>;

namespace detail {

inline double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

inline double signedArea(const std::vector<Point2>& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Point2 &p = r[i], &q = r[(i + 1) % r.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

/// True when p lies in the closed triangle (a, b, c), counter-clockwise.
inline bool inTriangle(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

/// The ring without repeated and collinear vertices, counter-clockwise. `scale` sets what
/// counts as collinear (|cross| <= 1e-14 · scale²).
inline std::vector<Point2> cleanRing(std::vector<Point2> r, double scale) {
  if (signedArea(r) < 0) std::reverse(r.begin(), r.end());
  const double tol = 1e-14 * scale * scale;
  bool changed = true;
  while (changed && r.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
      const Point2& p = r[(i + r.size() - 1) % r.size()];
      const Point2& q = r[(i + 1) % r.size()];
      const bool same = r[i].x == p.x && r[i].y == p.y;
      if (same || std::abs(cross(p, r[i], q)) <= tol) {
        r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return r;
}

inline bool isConvex(const std::vector<Point2>& r, double tol) {
  for (std::size_t i = 0; i < r.size(); ++i)
    if (cross(r[i], r[(i + 1) % r.size()], r[(i + 2) % r.size()]) < -tol) return false;
  return true;
}

}  // namespace detail

/// The robot's polygons cut into convex pieces (ear clipping, then Hertel–Mehlhorn). Throws
/// std::invalid_argument for a polygon with holes or one ear clipping cannot cut (a ring that
/// is not simple).
inline std::vector<ConvexPiece> convexPieces(const PolygonSet& shape) {
  using detail::cross;
  std::vector<ConvexPiece> out;
  const Box2 box = bounds(shape);
  const double scale = std::max({box.maxX - box.minX, box.maxY - box.minY, 1e-300});
  const double tol = 1e-14 * scale * scale;
  for (const Polygon& poly : shape) {
    if (!poly.holes.empty())
      throw std::invalid_argument("raster SAT: robot polygons with holes are not supported");
    const std::vector<Point2> ring = detail::cleanRing(poly.outer, scale);
    if (ring.size() < 3) continue;
    // Ear clipping on indices into `ring`.
    std::vector<std::size_t> idx(ring.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::vector<std::vector<std::size_t>> pieces;
    while (idx.size() > 3) {
      bool cut = false;
      for (std::size_t k = 0; k < idx.size() && !cut; ++k) {
        const std::size_t a = idx[(k + idx.size() - 1) % idx.size()], b = idx[k],
                          c = idx[(k + 1) % idx.size()];
        if (cross(ring[a], ring[b], ring[c]) <= tol) continue;  // reflex or flat: not an ear
        bool empty = true;
        for (std::size_t m : idx) {
          if (m == a || m == b || m == c) continue;
          const Point2& p = ring[m];
          const bool coincident =
              (p.x == ring[a].x && p.y == ring[a].y) || (p.x == ring[c].x && p.y == ring[c].y);
          if (!coincident && detail::inTriangle(p, ring[a], ring[b], ring[c])) {
            empty = false;
            break;
          }
        }
        if (!empty) continue;
        pieces.push_back({a, b, c});
        idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
        cut = true;
      }
      if (!cut)
        throw std::invalid_argument(
            "raster SAT: ear clipping found no ear (is the robot's outline simple?)");
    }
    pieces.push_back(idx);
    // Hertel–Mehlhorn: merge two pieces across their shared diagonal while the union is convex.
    auto points = [&](const std::vector<std::size_t>& p) {
      std::vector<Point2> v;
      for (std::size_t i : p) v.push_back(ring[i]);
      return v;
    };
    bool merged = true;
    while (merged) {
      merged = false;
      for (std::size_t s = 0; s < pieces.size() && !merged; ++s)
        for (std::size_t t = s + 1; t < pieces.size() && !merged; ++t) {
          const auto &A = pieces[s], &B = pieces[t];
          for (std::size_t i = 0; i < A.size() && !merged; ++i) {
            const std::size_t u = A[i], v = A[(i + 1) % A.size()];
            for (std::size_t j = 0; j < B.size(); ++j) {
              if (B[j] != v || B[(j + 1) % B.size()] != u) continue;
              // A: ... u v ...; B: ... v u ...; the union runs A from v round to u, then B
              // from after u round to before v.
              std::vector<std::size_t> m;
              for (std::size_t k = 0; k < A.size(); ++k)
                m.push_back(A[(i + 1 + k) % A.size()]);  // v ... u
              for (std::size_t k = 2; k < B.size(); ++k)
                m.push_back(B[(j + k) % B.size()]);  // after u .. before v
              if (detail::isConvex(points(m), tol)) {
                pieces[s] = m;
                pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(t));
                merged = true;
              }
              break;
            }
          }
        }
    }
    for (const auto& p : pieces) {
      ConvexPiece c = detail::cleanRing(points(p), scale);
      if (c.size() >= 3) out.push_back(std::move(c));
    }
  }
  if (out.empty()) throw std::invalid_argument("raster SAT: the robot has no area");
  return out;
}

/// A ROS map's occupancy as whole pixels: occupied(i, j), j = 0 the image's bottom row.
struct OccupancyRaster {
  int width = 0, height = 0;
  double resolution = 0, originX = 0, originY = 0;
  std::vector<std::uint8_t> cells;  ///< row-major from the bottom row, 1 = obstacle
  bool occupied(int i, int j) const { return cells[static_cast<std::size_t>(j) * width + i] != 0; }
  /// Pixel edges: the same expressions as the map reader's rectangle corners.
  double x(int i) const { return originX + i * resolution; }
  double y(int j) const { return originY + j * resolution; }
  std::size_t occupiedCount() const {
    return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), std::uint8_t{1}));
  }
};

/// The raster of a problem whose world is a ROS map (a YAML file with `image`), nullopt for
/// other worlds (polygon YAML, COLLADA). Throws std::runtime_error for a rotated map or
/// obstacles that do not cover whole pixels.
inline std::optional<OccupancyRaster> loadOccupancyRaster(const World& world) {
  const std::string& src = world.source;
  const auto dot = src.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : src.substr(dot + 1);
  if (ext != "yaml" && ext != "yml") return std::nullopt;
  const YAML::Node root = YAML::LoadFile(src);
  if (!root.IsMap() || !root["image"]) return std::nullopt;
  OccupancyRaster r;
  r.resolution = root["resolution"].as<double>();
  r.originX = root["origin"][0].as<double>();
  r.originY = root["origin"][1].as<double>();
  if (root["origin"][2].as<double>() != 0)
    throw std::runtime_error(src +
                             ": raster SAT: a rotated map (origin yaw != 0) is not supported");
  const double w = (world.extent.maxX - world.extent.minX) / r.resolution;
  const double h = (world.extent.maxY - world.extent.minY) / r.resolution;
  r.width = static_cast<int>(std::lround(w));
  r.height = static_cast<int>(std::lround(h));
  if (std::abs(w - r.width) > 1e-6 || std::abs(h - r.height) > 1e-6 || r.width < 1 || r.height < 1)
    throw std::runtime_error(src +
                             ": raster SAT: the map's extent is not a whole number of pixels");
  PixelFrame frame;
  frame.nx = r.width;
  frame.ny = r.height;
  frame.cell = r.resolution;
  frame.originX = r.originX + 0.5 * r.resolution;  // PixelFrame origins are pixel centres
  frame.originY = r.originY + 0.5 * r.resolution;
  const std::vector<double> coverage = rasterizeCoverage(world.obstacles, frame);
  r.cells.resize(coverage.size());
  for (std::size_t k = 0; k < coverage.size(); ++k) {
    const double c = coverage[k];
    if (std::abs(c) > 1e-6 && std::abs(c - 1) > 1e-6)
      throw std::runtime_error(src + ": raster SAT: an obstacle covers part of pixel " +
                               std::to_string(k % r.width) + ", " + std::to_string(k / r.width) +
                               " (coverage " + std::to_string(c) + ")");
    r.cells[k] = c > 0.5;
  }
  return r;
}

class RasterSatChecker {
 public:
  RasterSatChecker(OccupancyRaster raster, const PolygonSet& robot)
      : raster_(std::move(raster)), pieces_(convexPieces(robot)) {
    for (const ConvexPiece& p : pieces_) {
      std::vector<Point2> normals;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Point2 &a = p[i], &b = p[(i + 1) % p.size()];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        normals.push_back({(b.y - a.y) / len, -(b.x - a.x) / len});  // outward for CCW
      }
      normals_.push_back(std::move(normals));
    }
  }

  bool inCollision(double x, double y, double theta) const {
    thread_local Placed pl;  // reused: no allocation per check once warm
    place(x, y, theta, pl);
    int i0, i1, j0, j1;
    if (!pixelRange(pl, 0, i0, i1, j0, j1)) return false;
    const double h = 0.5 * raster_.resolution;
    for (int j = j0; j <= j1; ++j) {
      const double Y0 = raster_.y(j), Y1 = raster_.y(j + 1);
      for (int i = i0; i <= i1; ++i) {
        if (!raster_.occupied(i, j)) continue;
        const double X0 = raster_.x(i), X1 = raster_.x(i + 1);
        const double cx = 0.5 * (X0 + X1), cy = 0.5 * (Y0 + Y1);
        for (const PlacedPiece& p : pl.pieces) {
          if (p.maxX < X0 || p.minX > X1 || p.maxY < Y0 || p.minY > Y1)
            continue;  // the pixel's axes
          bool separated = false;
          for (const Axis& a : p.axes) {
            const double c = a.nx * cx + a.ny * cy, r = h * (std::abs(a.nx) + std::abs(a.ny));
            if (c - r > a.hi || c + r < a.lo) {
              separated = true;
              break;
            }
          }
          if (!separated) return true;
        }
      }
    }
    return false;
  }

  /// See the header comment: < 0 in collision (minus the penetration depth), > 0 the distance.
  double separation(double x, double y, double theta) const {
    Placed pl;
    place(x, y, theta, pl);
    int i0, i1, j0, j1;
    double best = std::numeric_limits<double>::infinity(), depth = 0;
    if (!pixelRange(pl, 1, i0, i1, j0, j1)) return best;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        if (!raster_.occupied(i, j)) continue;
        const double X0 = raster_.x(i), X1 = raster_.x(i + 1), Y0 = raster_.y(j),
                     Y1 = raster_.y(j + 1);
        const Point2 sq[4] = {{X0, Y0}, {X1, Y0}, {X1, Y1}, {X0, Y1}};
        for (const PlacedPiece& p : pl.pieces) {
          // Overlap along every axis (the square's and the piece's normals): the smallest is
          // the penetration depth when all are positive.
          double overlap = std::min({p.maxX - X0, X1 - p.minX, p.maxY - Y0, Y1 - p.minY});
          for (const Axis& a : p.axes) {
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (const Point2& q : sq) {
              const double d = a.nx * q.x + a.ny * q.y;
              lo = std::min(lo, d);
              hi = std::max(hi, d);
            }
            overlap = std::min({overlap, a.hi - lo, hi - a.lo});
          }
          if (overlap >= 0) {
            depth = std::max(depth, overlap);
          } else {
            best = std::min(best, convexDistance(p.v, sq));
          }
        }
      }
    return depth > 0 ? -depth : best;
  }

  const std::vector<ConvexPiece>& pieces() const { return pieces_; }
  const OccupancyRaster& raster() const { return raster_; }

 private:
  struct Axis {
    double nx, ny, lo, hi;
  };
  struct PlacedPiece {
    std::vector<Point2> v;
    std::vector<Axis> axes;
    double minX, minY, maxX, maxY;
  };
  struct Placed {
    std::vector<PlacedPiece> pieces;
    double minX, minY, maxX, maxY;
  };

  void place(double x, double y, double theta, Placed& pl) const {
    const double c = std::cos(theta), s = std::sin(theta);
    pl.minX = pl.minY = std::numeric_limits<double>::infinity();
    pl.maxX = pl.maxY = -pl.minX;
    pl.pieces.resize(pieces_.size());
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      PlacedPiece& p = pl.pieces[k];
      p.minX = p.minY = std::numeric_limits<double>::infinity();
      p.maxX = p.maxY = -p.minX;
      p.v.clear();
      p.axes.clear();
      for (const Point2& b : pieces_[k]) {
        const Point2 w{x + c * b.x - s * b.y, y + s * b.x + c * b.y};
        p.v.push_back(w);
        p.minX = std::min(p.minX, w.x), p.maxX = std::max(p.maxX, w.x);
        p.minY = std::min(p.minY, w.y), p.maxY = std::max(p.maxY, w.y);
      }
      for (const Point2& n : normals_[k]) {
        Axis a{c * n.x - s * n.y, s * n.x + c * n.y, std::numeric_limits<double>::infinity(), 0};
        a.hi = -a.lo;
        for (const Point2& w : p.v) {
          const double d = a.nx * w.x + a.ny * w.y;
          a.lo = std::min(a.lo, d), a.hi = std::max(a.hi, d);
        }
        p.axes.push_back(a);
      }
      pl.minX = std::min(pl.minX, p.minX), pl.maxX = std::max(pl.maxX, p.maxX);
      pl.minY = std::min(pl.minY, p.minY), pl.maxY = std::max(pl.maxY, p.maxY);
    }
  }

  /// The pixels under the placed robot's box, grown by `grow` pixels; false when none.
  bool pixelRange(const Placed& pl, int grow, int& i0, int& i1, int& j0, int& j1) const {
    const double res = raster_.resolution;
    const double fi0 = std::floor((pl.minX - raster_.originX) / res) - grow;
    const double fi1 = std::floor((pl.maxX - raster_.originX) / res) + grow;
    const double fj0 = std::floor((pl.minY - raster_.originY) / res) - grow;
    const double fj1 = std::floor((pl.maxY - raster_.originY) / res) + grow;
    if (fi1 < 0 || fj1 < 0 || fi0 >= raster_.width || fj0 >= raster_.height) return false;
    i0 = static_cast<int>(std::max(fi0, 0.0));
    j0 = static_cast<int>(std::max(fj0, 0.0));
    i1 = static_cast<int>(std::min(fi1, raster_.width - 1.0));
    j1 = static_cast<int>(std::min(fj1, raster_.height - 1.0));
    return true;
  }

  static double pointSegment(const Point2& p, const Point2& a, const Point2& b) {
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t =
        l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
  }

  /// The distance between two disjoint convex polygons: the nearest pair has a vertex of one.
  template <class A, class B>
  static double convexDistance(const A& a, const B& b) {
    double d = std::numeric_limits<double>::infinity();
    const std::size_t na = std::size(a), nb = std::size(b);
    for (std::size_t i = 0; i < na; ++i)
      for (std::size_t j = 0; j < nb; ++j) {
        d = std::min(d, pointSegment(a[i], b[j], b[(j + 1) % nb]));
        d = std::min(d, pointSegment(b[j], a[i], a[(i + 1) % na]));
      }
    return d;
  }

  OccupancyRaster raster_;
  std::vector<ConvexPiece> pieces_;
  std::vector<std::vector<Point2>> normals_;  // per piece, per edge, body frame
};

}  // namespace dmg::bench
