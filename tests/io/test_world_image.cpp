// WorldCanvas::fill (dmg/io/world_image.hpp) draws only the shape's box of the canvas; its
// pixels must be those of the whole-frame fill it replaced, byte for byte. The reference below
// is that fill, written out here: the area coverage of the WHOLE frame (rasterizeCoverage,
// itself tested against exact polygon clipping in tests/geometry/test_rasterize.cpp) blended
// into EVERY pixel. Exact equality, no tolerance: the claim is byte identity.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/world.hpp"
#include "dmg/io/world_image.hpp"
#include "support/maze_path.hpp"
#include "support/reference_canvas.hpp"

namespace {

using namespace dmg;
using Rgb = std::array<std::uint8_t, 3>;

using test::ReferenceCanvas;

/// Both canvases over `view`, filled with the same shapes in turn, compared after each fill.
class Pair {
 public:
  Pair(const Box2& view, int maxPixels) : canvas_(view, maxPixels), reference_(view, maxPixels) {
    EXPECT_EQ(canvas_.image().width, reference_.frame.nx);
    EXPECT_EQ(canvas_.image().height, reference_.frame.ny);
  }
  /// True when the pictures are still identical after filling `shape`.
  bool fill(const PolygonSet& shape, const Rgb& rgb, double opacity) {
    canvas_.fill(shape, rgb, opacity);
    reference_.fill(shape, rgb, opacity);
    return canvas_.image().rgb == reference_.image.rgb;
  }
  const RgbImage& image() const { return canvas_.image(); }

 private:
  WorldCanvas canvas_;
  ReferenceCanvas reference_;
};

Ring regularRing(double cx, double cy, double r, int n, double phase) {
  Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * M_PI * i / n;
    ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

/// Random shapes of every kind the picture code may meet, centred anywhere in and around
/// `view` (so many cross its sides or lie wholly outside it), at any size from a hundredth
/// of a pixel to twice the view.
class ShapeMaker {
 public:
  ShapeMaker(const Box2& view, double pixel, unsigned seed)
      : view_(view), pixel_(pixel), rng_(seed) {}

  PolygonSet next(int kind) {
    const double w = view_.maxX - view_.minX, h = view_.maxY - view_.minY;
    const double cx = uniform(view_.minX - 0.3 * w, view_.maxX + 0.3 * w);
    const double cy = uniform(view_.minY - 0.3 * h, view_.maxY + 0.3 * h);
    const double r = pixel_ * std::pow(10.0, uniform(-2, std::log10(2 * std::max(w, h) / pixel_)));
    const int n = 3 + static_cast<int>(uniform(0, 12));
    switch (kind) {
      case 0:  // convex
        return {Polygon{regularRing(cx, cy, r, n, uniform(0, 7)), {}}};
      case 1: {  // concave: a star, clockwise half of the time
        Ring ring;
        for (int i = 0; i < 2 * n; ++i) {
          const double a = 2 * M_PI * i / (2 * n), rr = (i % 2 ? 0.35 : 1.0) * r * uniform(0.5, 1);
          ring.push_back({cx + rr * std::cos(a), cy + rr * std::sin(a)});
        }
        if (uniform(0, 1) < 0.5) std::reverse(ring.begin(), ring.end());
        return {Polygon{ring, {}}};
      }
      case 2: {  // with holes (either orientation), and a second polygon beside it
        Polygon p{regularRing(cx, cy, r, n + 3, 0.1), {}};
        p.holes.push_back(regularRing(cx + 0.2 * r, cy, 0.3 * r, 5, 0.3));
        p.holes.push_back(regularRing(cx - 0.4 * r, cy - 0.1 * r, 0.2 * r, 4, 0.0));
        std::reverse(p.holes.back().begin(), p.holes.back().end());
        return {p, Polygon{regularRing(cx + 3 * r, cy, r, 4, 0.5), {}}};
      }
      case 3: {  // random vertices: self-intersecting, on pixel corners, repeated
        Ring ring;
        for (int i = 0; i < n; ++i) {
          double x = cx + uniform(-r, r), y = cy + uniform(-r, r);
          if (i % 3 == 0) x = view_.minX + std::round((x - view_.minX) / pixel_) * pixel_;
          if (i % 4 == 0) y = view_.minY + std::round((y - view_.minY) / pixel_) * pixel_;
          ring.push_back({x, y});
          if (i % 5 == 0) ring.push_back(ring.back());
        }
        return {Polygon{ring, {}}};
      }
      case 4:  // the car along a path: what a plan's picture fills most
        return transformed({Polygon{{{-0.5, -0.25}, {0.5, -0.25}, {0.5, 0.25}, {-0.5, 0.25}}, {}}},
                           Pose2{cx, cy, uniform(-4, 4)});
      default: {  // degenerate: collinear, two points, one point, empty ring, empty set
        const double dx = uniform(-r, r), dy = uniform(-r, r);
        switch (n % 5) {
          case 0: return {Polygon{{{cx, cy}, {cx + dx, cy + dy}, {cx + 2 * dx, cy + 2 * dy}}, {}}};
          case 1: return {Polygon{{{cx, cy}, {cx + dx, cy + dy}}, {}}};
          case 2: return {Polygon{{{cx, cy}}, {}}};
          case 3: return {Polygon{{}, {}}};
          default: return {};
        }
      }
    }
  }

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

 private:
  Box2 view_;
  double pixel_;
  std::mt19937 rng_;
};

TEST(WorldImage, FillEqualsTheWholeFrameFillOnRandomShapes) {
  // Views: square, wide, tall, off the origin, odd pixel sizes, a tiny canvas.
  const std::vector<std::pair<Box2, int>> views = {
      {{0, 0, 20, 20}, 120},  {{-3.3, 1.7, 14.1, 6.2}, 97},
      {{5, -40, 6, -10}, 83}, {{-1e3, -1e3, 1e3, 1e3}, 64},
      {{0, 0, 1, 1}, 2},      {{0.1, 0.2, 0.7, 0.5}, 31}};
  int fills = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const Box2& view = views[v].first;
    Pair pair(view, views[v].second);
    const double pixel = std::max(view.maxX - view.minX, view.maxY - view.minY) / views[v].second;
    ShapeMaker shapes(view, pixel, 1234u + static_cast<unsigned>(v));
    for (int i = 0; i < 600; ++i, ++fills) {
      const PolygonSet shape = shapes.next(i % 6);
      const Rgb rgb = {static_cast<std::uint8_t>(shapes.uniform(0, 256)),
                       static_cast<std::uint8_t>(shapes.uniform(0, 256)),
                       static_cast<std::uint8_t>(shapes.uniform(0, 256))};
      // Opacities past both ends too: blend clamps them.
      const double opacity = (i % 7 == 0) ? 1.0 : shapes.uniform(-0.2, 1.3);
      ASSERT_TRUE(pair.fill(shape, rgb, opacity))
          << "view " << v << ", shape " << i << " (kind " << i % 6 << ")";
    }
  }
  EXPECT_EQ(fills, 3600);
}

TEST(WorldImage, FillEqualsTheWholeFrameFillOnExtremeCoordinates) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  Pair pair({0, 0, 10, 10}, 50);
  // Covering the whole canvas, far off each side, huge, non-finite (the whole-frame fallback).
  const std::vector<PolygonSet> shapes = {
      {Polygon{{{-5, -5}, {15, -5}, {15, 15}, {-5, 15}}, {}}},
      {Polygon{{{-9, 2}, {-7, 2}, {-7, 4}}, {}}},
      {Polygon{{{12, 2}, {17, 2}, {17, 4}}, {}}},
      {Polygon{{{2, -9}, {4, -9}, {4, -7}}, {}}},
      {Polygon{{{2, 12}, {4, 12}, {4, 17}}, {}}},
      {Polygon{{{-1e300, 5}, {1e300, 5.5}, {3, 1e300}}, {}}},
      {Polygon{{{1, 1}, {8, 1}, {8, 1e20}}, {}}},
      {Polygon{{{1, 1}, {8, 1}, {inf, 6}}, {}}},
      {Polygon{{{1, 1}, {8, 1}, {nan, 6}}, {}}},
  };
  for (std::size_t i = 0; i < shapes.size(); ++i)
    ASSERT_TRUE(pair.fill(shapes[i], {10, 200, 90}, 0.6)) << "shape " << i;
}

TEST(WorldImage, FillRejectsANonFiniteOpacity) {
  WorldCanvas canvas({0, 0, 10, 10}, 20);
  const PolygonSet square = {Polygon{{{1, 1}, {2, 1}, {2, 2}, {1, 2}}, {}}};
  EXPECT_THROW(canvas.fill(square, {0, 0, 0}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(canvas.fill(square, {0, 0, 0}, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_TRUE(canvas.image().rgb == RgbImage(20, 20, 255).rgb) << "nothing drawn";
}

using test::mazePath;

// planPicture on the bundled maze at 900 px against the same picture drawn with the reference
// fill: planPicture's steps (obstacles, the robot about one radius apart, the path line, start
// and goal). The line is drawn opaque, so its pixels are taken from WorldCanvas::drawPolyline
// on a blank canvas (its colour is not white).
TEST(WorldImage, MazePlanPictureEqualsTheWholeFrameFill) {
  const Problem p = loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/worlds/maze.cfg");
  const std::vector<Pose2> dense = mazePath();
  const RgbImage picture = planPicture(p, dense, 900);

  ReferenceCanvas ref(p.bounds, 900);
  ref.fill(p.world.obstacles, {40, 70, 200}, 1.0);
  const double spacing = std::max(maxRadius(p.robot.shape), ref.frame.cell);
  double travelled = spacing;
  int robots = 0;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (i > 0) travelled += std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y);
    if (travelled >= spacing || i + 1 == dense.size()) {
      ref.fill(transformed(p.robot.shape, dense[i]), {250, 160, 30}, 0.45);
      travelled = 0;
      ++robots;
    }
  }
  EXPECT_GT(robots, 100);
  WorldCanvas line(p.bounds, 900);
  std::vector<Point2> points;
  for (const Pose2& g : dense) points.push_back({g.x, g.y});
  line.drawPolyline(points, {220, 30, 30}, 2);
  int linePixels = 0;
  for (std::size_t i = 0; i < ref.image.rgb.size(); i += 3)
    if (line.image().rgb[i] != 255 || line.image().rgb[i + 1] != 255 ||
        line.image().rgb[i + 2] != 255) {
      std::copy_n(line.image().rgb.begin() + static_cast<std::ptrdiff_t>(i), 3,
                  ref.image.rgb.begin() + static_cast<std::ptrdiff_t>(i));
      ++linePixels;
    }
  EXPECT_GT(linePixels, 1000);
  ref.fill(transformed(p.robot.shape, p.start), {30, 170, 60}, 0.9);
  ref.fill(transformed(p.robot.shape, p.goal), {220, 30, 30}, 0.9);

  ASSERT_EQ(picture.width, ref.image.width);
  ASSERT_EQ(picture.height, ref.image.height);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < picture.rgb.size(); ++i)
    differing += picture.rgb[i] != ref.image.rgb[i];
  EXPECT_EQ(differing, 0u) << "bytes of the maze picture that differ from the whole-frame fill's";
}

}  // namespace
