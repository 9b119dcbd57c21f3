// rasterizeCoverage() against independent references for each pixel's coverage:
//  * the exact clip of every ring against the pixel box (Sutherland–Hodgman: for a convex clip
//    window the clipped ring may have degenerate edges along the window, but its signed area
//    is exactly the area of the intersection), and
//  * Boost.Geometry's intersection of the pixel box with the shape.
//
// Tolerance 1e-9 per pixel against the clip: both sides are double computations of O(100)
// operations on coordinates of order 1–100 (a pixel's coverage is a prefix sum of at most nx
// differences plus interpolated crossings), so each carries ~1e-13 of rounding; 1e-9 leaves
// room while still catching any real geometric mistake (a missed sliver is > 1e-6 here).
// Tolerance 3e-5 against Boost: Boost 1.74 rescales coordinates to an integer grid for
// robustness, which moves its intersection points by ~1e-8 of the extent (measured: up to 6e-6
// of a pixel, also on exactly representable inputs where our result is the exact rational).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

// GCC 12 reports -Wmaybe-uninitialized false positives inside Boost.Geometry 1.74 (buffer
// joins, rescale policy, envelopes); silence them for Boost's own lines only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#pragma GCC diagnostic pop

#include "dmg/geometry/geometry.hpp"

namespace {

using namespace dmg;
namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, false, true>;
using BMulti = bg::model::multi_polygon<BPolygon>;
using BBox = bg::model::box<BPoint>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-9;
constexpr double kBoostTol = 3e-5;

BMulti toBoost(const PolygonSet& set) {
  BMulti m;
  for (const Polygon& p : set) {
    BPolygon b;
    for (const Point2& q : p.outer) b.outer().emplace_back(q.x, q.y);
    for (const Ring& h : p.holes) {
      b.inners().emplace_back();
      for (const Point2& q : h) b.inners().back().emplace_back(q.x, q.y);
    }
    bg::correct(b);  // closes the rings too
    m.push_back(b);
  }
  return m;
}

BBox pixelBox(const PixelFrame& f, int ix, int iy) {
  const double x = f.originX + ix * f.cell, y = f.originY + iy * f.cell;
  return BBox(BPoint(x - 0.5 * f.cell, y - 0.5 * f.cell),
              BPoint(x + 0.5 * f.cell, y + 0.5 * f.cell));
}

double clippedArea(const BMulti& shape, const BBox& box) {
  BPolygon boxPolygon;
  bg::convert(box, boxPolygon);
  BMulti out;
  bg::intersection(shape, boxPolygon, out);
  return bg::area(out);
}

/// Signed area of the ring clipped to the box, by Sutherland–Hodgman against its four sides.
double clippedRingArea(const Ring& ring, double x0, double y0, double x1, double y1) {
  Ring cur = ring;
  // Side k keeps the points with s·(coordinate) <= s·limit; crossings interpolate along the edge.
  const auto clip = [&cur](bool useX, double limit, double s) {
    Ring next;
    const std::size_t n = cur.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2 a = cur[i], b = cur[(i + 1) % n];
      const double ca = s * ((useX ? a.x : a.y) - limit), cb = s * ((useX ? b.x : b.y) - limit);
      if (ca <= 0.0) next.push_back(a);
      if ((ca < 0.0 && cb > 0.0) || (ca > 0.0 && cb < 0.0)) {
        const double t = ca / (ca - cb);
        Point2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        (useX ? p.x : p.y) = limit;  // exactly on the side
        next.push_back(p);
      }
    }
    cur = std::move(next);
  };
  clip(true, x1, 1.0);
  clip(true, x0, -1.0);
  clip(false, y1, 1.0);
  clip(false, y0, -1.0);
  double a = 0.0;
  for (std::size_t i = 0; i < cur.size(); ++i) {
    const Point2& p = cur[i];
    const Point2& q = cur[(i + 1) % cur.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

/// Area of (normalized) shape ∩ box: outer rings counter-clockwise add, holes clockwise subtract.
double clippedArea(const PolygonSet& shape, const BBox& box) {
  double a = 0.0;
  for (const Polygon& p : shape) {
    a += clippedRingArea(p.outer, box.min_corner().x(), box.min_corner().y(), box.max_corner().x(),
                         box.max_corner().y());
    for (const Ring& h : p.holes)
      a += clippedRingArea(h, box.min_corner().x(), box.min_corner().y(), box.max_corner().x(),
                           box.max_corner().y());
  }
  return a;
}

/// Compares every pixel with both references and the total with the in-frame area.
void expectMatchesReference(const PolygonSet& raw, const PixelFrame& f) {
  const PolygonSet shape = normalize(raw);
  const BMulti b = toBoost(shape);
  const std::vector<double> cov = rasterizeCoverage(shape, f);
  ASSERT_EQ(cov.size(), static_cast<std::size_t>(f.nx) * f.ny);
  double maxErr = 0.0, maxBoostErr = 0.0, sum = 0.0;
  for (int iy = 0; iy < f.ny; ++iy) {
    for (int ix = 0; ix < f.nx; ++ix) {
      const double c = cov[static_cast<std::size_t>(iy) * f.nx + ix];
      ASSERT_GE(c, 0.0);
      ASSERT_LE(c, 1.0);
      const double ref = clippedArea(shape, pixelBox(f, ix, iy)) / (f.cell * f.cell);
      const double boostRef = clippedArea(b, pixelBox(f, ix, iy)) / (f.cell * f.cell);
      maxErr = std::max(maxErr, std::abs(c - ref));
      maxBoostErr = std::max(maxBoostErr, std::abs(c - boostRef));
      EXPECT_NEAR(c, ref, kTol) << "pixel " << ix << "," << iy;
      EXPECT_NEAR(c, boostRef, kBoostTol) << "pixel " << ix << "," << iy;
      sum += c * f.cell * f.cell;
    }
  }
  const BBox frameBox(BPoint(f.originX - 0.5 * f.cell, f.originY - 0.5 * f.cell),
                      BPoint(f.originX + (f.nx - 0.5) * f.cell, f.originY + (f.ny - 0.5) * f.cell));
  EXPECT_NEAR(sum, clippedArea(shape, frameBox), 1e-9 * std::max(1.0, sum));
  EXPECT_NEAR(sum, clippedArea(b, frameBox), 1e-5 * std::max(1.0, sum));
  EXPECT_LT(maxErr, kTol);
  std::printf("[ error  ] max |coverage - clip| = %.2e, max |coverage - Boost| = %.2e\n", maxErr,
              maxBoostErr);
}

Polygon randomStar(std::mt19937& rng, double cx, double cy, double rMin, double rMax, int n) {
  std::uniform_real_distribution<double> radius(rMin, rMax), jitter(-0.4, 0.4);
  Polygon p;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * (k + jitter(rng)) / n;
    const double r = radius(rng);
    p.outer.push_back({cx + r * std::cos(t), cy + r * std::sin(t)});
  }
  return p;
}

Polygon rotatedRect(double cx, double cy, double w, double h, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Polygon p;
  for (const auto& [u, v] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}})
    p.outer.push_back({cx + c * u * w - s * v * h, cy + s * u * w + c * v * h});
  return p;
}

const PixelFrame kFrame{40, 30, 0.5, 0.3, -0.2};  // covers x ∈ [0.05, 20.05], y ∈ [-0.45, 14.55]

TEST(GeometryRasterize, RandomStarPolygons) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 8; ++trial) {
    std::uniform_real_distribution<double> cx(2.0, 18.0), cy(2.0, 12.0);
    expectMatchesReference({randomStar(rng, cx(rng), cy(rng), 1.0, 6.0, 5 + 4 * trial)}, kFrame);
  }
}

TEST(GeometryRasterize, PolygonsWithHoles) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 4; ++trial) {
    Polygon outer = randomStar(rng, 10.0, 7.0, 5.0, 7.0, 24);
    Polygon hole = randomStar(rng, 10.0 + 0.3 * trial, 7.0, 1.0, 3.5, 12);
    std::reverse(hole.outer.begin(), hole.outer.end());
    outer.holes.push_back(hole.outer);
    expectMatchesReference({outer}, kFrame);
  }
}

TEST(GeometryRasterize, RotatedRectanglesAndSeveralPieces) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-2.0, 22.0), y(-2.0, 16.0), s(0.2, 5.0), t(0.0, kPi);
  PolygonSet set;
  for (int k = 0; k < 25; ++k) set.push_back(rotatedRect(x(rng), y(rng), s(rng), s(rng), t(rng)));
  expectMatchesReference(set, kFrame);
}

TEST(GeometryRasterize, VerticesOnPixelCornersAndEdges) {
  // cell 0.25 with origin 0.125: pixel corners are the multiples of 0.25, exactly representable.
  const PixelFrame f{24, 20, 0.25, 0.125, 0.125};
  // Triangles with every vertex on a corner, edges along pixel boundaries and diagonals.
  expectMatchesReference({Polygon{{{0.5, 0.5}, {3.0, 0.5}, {0.5, 4.0}}, {}}}, f);
  expectMatchesReference({Polygon{{{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}}, {}}}, f);
  expectMatchesReference({Polygon{{{0.0, 0.0}, {6.0, 0.0}, {3.0, 5.0}}, {}}},
                         f);  // on the frame corner
  // Vertices in the middle of pixel edges, and an axis-aligned square on pixel boundaries.
  expectMatchesReference({Polygon{{{0.625, 0.25}, {4.125, 1.0}, {2.0, 3.875}}, {}}}, f);
  expectMatchesReference({Polygon{{{1.0, 1.0}, {3.0, 1.0}, {3.0, 2.5}, {1.0, 2.5}}, {}}}, f);
  // A square with a hole, both on pixel boundaries.
  expectMatchesReference({Polygon{{{0.5, 0.5}, {5.0, 0.5}, {5.0, 4.5}, {0.5, 4.5}},
                                  {{{1.0, 1.0}, {1.0, 2.0}, {2.0, 2.0}, {2.0, 1.0}}}}},
                         f);
}

TEST(GeometryRasterize, ShapesCrossingTheFrameBorder) {
  std::mt19937 rng(4);
  // Centres on and beyond every side: coverage of in-frame pixels must stay exact.
  const double cxs[] = {0.0, 20.0, 10.0, 10.0, -3.0, 23.0, 0.0, 20.0};
  const double cys[] = {7.0, 7.0, -0.5, 14.5, 7.0, 7.0, -0.5, 14.5};
  for (int k = 0; k < 8; ++k)
    expectMatchesReference({randomStar(rng, cxs[k], cys[k], 2.0, 6.0, 17)}, kFrame);
  // Long thin slivers sweeping across the whole frame and beyond.
  expectMatchesReference({rotatedRect(10.0, 7.0, 60.0, 0.3, 0.2)}, kFrame);
  expectMatchesReference({rotatedRect(10.0, 7.0, 0.7, 80.0, -0.05)}, kFrame);
}

TEST(GeometryRasterize, WhollyOutsideAndContainingTheFrame) {
  const auto all = [](const std::vector<double>& v, double x) {
    return std::all_of(v.begin(), v.end(), [x](double c) { return std::abs(c - x) < 1e-12; });
  };
  // Left, right, below, above: nothing in frame (the left one still runs the accumulation).
  for (const Polygon& p :
       {rotatedRect(-10.0, 7.0, 4.0, 30.0, 0.1), rotatedRect(30.0, 7.0, 4.0, 30.0, 0.1),
        rotatedRect(10.0, -10.0, 40.0, 4.0, 0.1), rotatedRect(10.0, 30.0, 40.0, 4.0, 0.1)})
    EXPECT_TRUE(all(rasterizeCoverage({p}, kFrame), 0.0));
  EXPECT_TRUE(all(rasterizeCoverage({rotatedRect(10.0, 7.0, 100.0, 100.0, 0.3)}, kFrame), 1.0));
  // Wide hole containing the frame inside a larger square: zero everywhere.
  Polygon ring = rotatedRect(10.0, 7.0, 200.0, 200.0, 0.0);
  Polygon hole = rotatedRect(10.0, 7.0, 100.0, 100.0, 0.0);
  std::reverse(hole.outer.begin(), hole.outer.end());
  ring.holes.push_back(hole.outer);
  EXPECT_TRUE(all(rasterizeCoverage({ring}, kFrame), 0.0));
}

TEST(GeometryRasterize, OrientationDoesNotMatter) {
  std::mt19937 rng(5);
  Polygon p = randomStar(rng, 10.0, 7.0, 2.0, 6.0, 20);
  Polygon q = p;
  std::reverse(q.outer.begin(), q.outer.end());
  const auto a = rasterizeCoverage({p}, kFrame), b = rasterizeCoverage({q}, kFrame);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12);
}

TEST(GeometryRasterize, EmptyInputsAndBadFrames) {
  EXPECT_TRUE(rasterizeCoverage({}, PixelFrame{0, 0, 1.0, 0.0, 0.0}).empty());
  const auto v = rasterizeCoverage({}, kFrame);
  EXPECT_EQ(v.size(), 1200u);
  EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double c) { return c == 0.0; }));
  EXPECT_THROW(rasterizeCoverage({}, PixelFrame{4, 4, 0.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(rasterizeCoverage({}, PixelFrame{-1, 4, 1.0, 0.0, 0.0}), std::invalid_argument);
}

TEST(GeometryRasterize, LargeFrameSpeed) {
  // 2048² pixels, 2000 random rectangles (not asserted: a printout for the record).
  std::mt19937 rng(6);
  const PixelFrame f{2048, 2048, 0.05, 0.0, 0.0};
  std::uniform_real_distribution<double> x(-5.0, 107.0), s(0.1, 6.0), t(0.0, kPi);
  PolygonSet set;
  for (int k = 0; k < 2000; ++k) set.push_back(rotatedRect(x(rng), x(rng), s(rng), s(rng), t(rng)));
  const PolygonSet shape = normalize(set);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> cov = rasterizeCoverage(shape, f);
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<double> none = rasterizeCoverage({}, f);  // the O(pixels) part alone
  const auto t2 = std::chrono::steady_clock::now();
  std::printf(
      "[ timing ] rasterizeCoverage 2048x2048, no polygons (allocation + prefix sums): %.1f ms\n",
      std::chrono::duration<double, std::milli>(t2 - t1).count());
  double sum = 0.0;
  for (double c : cov) sum += c;
  std::printf(
      "[ timing ] rasterizeCoverage 2048x2048, 2000 rectangles (%zu polygons after union): %.1f "
      "ms\n",
      shape.size(), std::chrono::duration<double, std::milli>(t1 - t0).count());
  // The whole union's area minus what falls outside the frame, from Boost.
  const BBox frameBox(BPoint(-0.025, -0.025), BPoint(2047.5 * 0.05, 2047.5 * 0.05));
  EXPECT_NEAR(sum * f.cell * f.cell, clippedArea(shape, frameBox), 1e-8);
  EXPECT_NEAR(sum * f.cell * f.cell, clippedArea(toBoost(shape), frameBox), 1e-3);  // rescaling
}

}  // namespace
