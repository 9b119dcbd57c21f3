// Polygon operations of geometry.hpp: union/normalization, conservative margins (checked
// against exact point-to-polygon distances computed here), predicates and shape helpers.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace {

using namespace dmg;
constexpr double kPi = 3.14159265358979323846;

double signedArea(const Ring& r) {
  double s = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Point2& a = r[i];
    const Point2& b = r[(i + 1) % r.size()];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * s;
}

double segmentDistance(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/// Exact distance from p to the boundary (all rings) of the set.
double boundaryDistance(const PolygonSet& set, Point2 p) {
  double d = std::numeric_limits<double>::infinity();
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i)
      d = std::min(d, segmentDistance(p, r[i], r[(i + 1) % r.size()]));
  };
  for (const Polygon& poly : set) {
    ring(poly.outer);
    for (const Ring& h : poly.holes) ring(h);
  }
  return d;
}

/// Even-odd point-in-polygon over all rings (independent of the library).
bool inside(const PolygonSet& set, Point2 p) {
  bool in = false;
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
      if ((r[i].y > p.y) != (r[j].y > p.y) &&
          p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x)
        in = !in;
    }
  };
  for (const Polygon& poly : set) {
    ring(poly.outer);
    for (const Ring& h : poly.holes) ring(h);
  }
  return in;
}

double distanceToSet(const PolygonSet& set, Point2 p) {
  return inside(set, p) ? 0.0 : boundaryDistance(set, p);
}

void expectNormalized(const PolygonSet& set) {
  for (const Polygon& p : set) {
    ASSERT_GE(p.outer.size(), 3u);
    EXPECT_GT(signedArea(p.outer), 0.0);
    EXPECT_FALSE(p.outer.front().x == p.outer.back().x && p.outer.front().y == p.outer.back().y);
    for (const Ring& h : p.holes) {
      ASSERT_GE(h.size(), 3u);
      EXPECT_LT(signedArea(h), 0.0);
      EXPECT_FALSE(h.front().x == h.back().x && h.front().y == h.back().y);
    }
  }
}

Polygon square(double x0, double y0, double s) {
  return Polygon{{{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}}, {}};
}

const PolygonSet kSquare{square(0.0, 0.0, 4.0)};
const PolygonSet kL{Polygon{{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}}, {}}};
const PolygonSet kFrameWithHole{
    Polygon{{{0, 0}, {6, 0}, {6, 6}, {0, 6}}, {{{2, 2}, {2, 4}, {4, 4}, {4, 2}}}}};

TEST(GeometryNormalize, UnionOrientationAndClosure) {
  // Two overlapping squares, one given clockwise: union area 16 + 16 − 4.
  Polygon b = square(2.0, 2.0, 4.0);
  std::reverse(b.outer.begin(), b.outer.end());
  const PolygonSet u = normalize({square(0.0, 0.0, 4.0), b});
  ASSERT_EQ(u.size(), 1u);
  expectNormalized(u);
  EXPECT_NEAR(area(u), 28.0, 1e-12);
  // Holes survive and come out clockwise; a closed input ring is accepted.
  Polygon closed = kFrameWithHole[0];
  closed.outer.push_back(closed.outer.front());
  const PolygonSet h = normalize({closed});
  ASSERT_EQ(h.size(), 1u);
  ASSERT_EQ(h[0].holes.size(), 1u);
  expectNormalized(h);
  EXPECT_NEAR(area(h), 32.0, 1e-12);
  // Disjoint pieces stay separate; a zero-area polygon disappears.
  const PolygonSet d =
      normalize({square(0, 0, 1), square(5, 5, 1), Polygon{{{0, 0}, {1, 1}, {2, 2}}, {}}});
  EXPECT_EQ(d.size(), 2u);
  EXPECT_NEAR(area(d), 2.0, 1e-12);
  EXPECT_TRUE(normalize({}).empty());
  // Squares sharing an edge merge into one rectangle.
  const PolygonSet m = normalize({square(0, 0, 1), square(1, 0, 1)});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(area(m), 2.0, 1e-12);
}

TEST(GeometryNormalize, RejectsBadInputNamingThePolygon) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto message = [](const PolygonSet& s) {
    try {
      normalize(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message({square(0, 0, 1), Polygon{{{0, 0}, {nan, 0}, {1, 1}}, {}}})
                .find("polygon 1 outer ring"),
            std::string::npos);
  EXPECT_NE(message({Polygon{{{0, 0}, {inf, 0}, {1, 1}}, {}}}).find("not finite"),
            std::string::npos);
  EXPECT_NE(message({square(0, 0, 1), square(2, 2, 1), Polygon{{{0, 0}, {1, 0}}, {}}})
                .find("polygon 2 outer ring"),
            std::string::npos);
  Polygon badHole = square(0, 0, 4);
  badHole.holes.push_back({{1, 1}, {2, 2}});
  EXPECT_NE(message({badHole}).find("polygon 0 hole 0"), std::string::npos);
}

TEST(GeometryNormalize, FiveThousandTrianglesQuickly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> c(0.0, 100.0), d(-2.0, 2.0);
  PolygonSet tris;
  for (int k = 0; k < 5000; ++k) {
    const double x = c(rng), y = c(rng);
    tris.push_back(Polygon{
        {{x + d(rng), y + d(rng)}, {x + d(rng), y + d(rng)}, {x + d(rng), y + d(rng)}}, {}});
  }
  const auto t0 = std::chrono::steady_clock::now();
  const PolygonSet u = normalize(tris);
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("[ timing ] normalize 5000 random overlapping triangles -> %zu polygons: %.1f ms\n",
              u.size(), std::chrono::duration<double, std::milli>(t1 - t0).count());
  expectNormalized(u);
  double sum = 0.0;
  for (const Polygon& t : tris) sum += area(t);
  EXPECT_LT(area(u), sum);
  // Membership agrees with "in some triangle" at random points (away from edges).
  std::uniform_real_distribution<double> q(-2.0, 102.0);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const Point2 p{q(rng), q(rng)};
    bool inAny = false;
    double edge = std::numeric_limits<double>::infinity();
    for (const Polygon& t : tris) {
      inAny = inAny || inside({t}, p);
      edge = std::min(edge, boundaryDistance({t}, p));
    }
    if (edge < 1e-9) continue;
    ++checked;
    EXPECT_EQ(inside(u, p), inAny) << p.x << "," << p.y;
  }
  EXPECT_GT(checked, 2900);
}

/// Dilation: every point not in dilate(P, m) is farther than m from P; and it is tight:
/// points farther than m/cos(π/n) (plus rounding) are outside it.
void checkDilation(const PolygonSet& p, double m) {
  const PolygonSet d = dilate(p, m);
  expectNormalized(d);
  const Box2 b = bounds(d);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(b.minX - 0.5, b.maxX + 0.5),
      y(b.minY - 0.5, b.maxY + 0.5);
  const double outer = m / std::cos(kPi / kCircleVertices) * (1.0 + 1e-9);
  for (int k = 0; k < 40000; ++k) {
    const Point2 q{x(rng), y(rng)};
    const double dist = distanceToSet(p, q);
    if (!covers(d, q)) {
      EXPECT_GT(dist, m) << q.x << "," << q.y;
    }
    if (dist > outer) {
      EXPECT_FALSE(covers(d, q)) << q.x << "," << q.y;
    }
  }
  // Also points right at the true offset curve around the corners (the arc chords).
  for (const Polygon& poly : p) {
    for (const Point2& v : poly.outer) {
      for (int k = 0; k < 2000; ++k) {
        const double t = 2.0 * kPi * k / 2000.0;
        const Point2 q{v.x + m * std::cos(t), v.y + m * std::sin(t)};
        EXPECT_TRUE(covers(d, q) || distanceToSet(p, q) > m);
      }
    }
  }
}

/// Erosion: every point of erode(P, m) lies in P at least m from its boundary; and it is tight.
void checkErosion(const PolygonSet& p, double m) {
  const PolygonSet e = erode(p, m);
  expectNormalized(e);
  const Box2 b = bounds(p);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> x(b.minX - 0.5, b.maxX + 0.5),
      y(b.minY - 0.5, b.maxY + 0.5);
  const double outer = m / std::cos(kPi / kCircleVertices) * (1.0 + 1e-9);
  int in = 0;
  for (int k = 0; k < 40000; ++k) {
    const Point2 q{x(rng), y(rng)};
    const bool inP = inside(p, q);
    const double dist = boundaryDistance(p, q);
    if (covers(e, q)) {
      ++in;
      EXPECT_TRUE(inP) << q.x << "," << q.y;
      EXPECT_GE(dist, m) << q.x << "," << q.y;
    } else if (inP) {
      EXPECT_LE(dist, outer) << q.x << "," << q.y;
    }
  }
  EXPECT_GT(in, 0);
}

TEST(GeometryMargins, DilateContainsTheMinkowskiSum) {
  checkDilation(kSquare, 0.3);
  checkDilation(kSquare, 1.5);
  checkDilation(kL, 0.3);
  checkDilation(kL, 0.7);  // fills part of the inner corner
  checkDilation(kFrameWithHole, 0.4);
  // The square's dilation area s² + 4sm + πm², slightly more for the circumscribed arcs.
  const double m = 0.5, exact = 16.0 + 16.0 * m + kPi * m * m;
  const double a = area(dilate(kSquare, m));
  EXPECT_GT(a, exact);
  EXPECT_LT(a, exact * (1.0 + 1e-3));
}

TEST(GeometryMargins, ErodeLiesInsideTheErosion) {
  checkErosion(kSquare, 0.3);
  checkErosion(kL, 0.2);
  checkErosion(kL, 0.4);              // the reflex corner of the L gets a round arc
  checkErosion(kFrameWithHole, 0.5);  // the hole grows round corners
  // Straight sides move in by the circumscribed margin m/cos(π/n), slightly more than m.
  const double side = 4.0 - 2.0 * 0.5 / std::cos(kPi / kCircleVertices);
  // (Boost's overlay moves corners by ~1e-7 here: its rescaling to an integer grid.)
  EXPECT_NEAR(area(erode(kSquare, 0.5)), side * side, 1e-5);
  EXPECT_LT(area(erode(kSquare, 0.5)), 9.0);
  EXPECT_TRUE(erode(kSquare, 2.5).empty());
  EXPECT_TRUE(erode(kL, 0.6).empty());  // the arms are 1 wide
}

TEST(GeometryMargins, ZeroAndInvalidMargins) {
  EXPECT_NEAR(area(dilate(kL, 0.0)), area(kL), 1e-12);
  EXPECT_NEAR(area(erode(kL, 0.0)), area(kL), 1e-12);
  EXPECT_THROW(dilate(kL, -1.0), std::invalid_argument);
  EXPECT_THROW(erode(kL, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_TRUE(dilate({}, 1.0).empty());
}

TEST(GeometryPredicates, CoversIntersectsAndIntersectionArea) {
  EXPECT_TRUE(covers(kSquare, {2.0, 2.0}));
  EXPECT_TRUE(covers(kSquare, {4.0, 2.0}));  // boundary included
  EXPECT_TRUE(covers(kSquare, {4.0, 4.0}));
  EXPECT_FALSE(covers(kSquare, {4.0 + 1e-9, 2.0}));
  EXPECT_FALSE(covers(kFrameWithHole, {3.0, 3.0}));  // in the hole
  EXPECT_TRUE(covers(kFrameWithHole, {2.0, 3.0}));   // on the hole's edge
  EXPECT_NEAR(intersectionArea(kSquare, {square(3.0, 3.0, 2.0)}), 1.0, 1e-12);
  EXPECT_NEAR(intersectionArea(kFrameWithHole, {square(1.0, 1.0, 4.0)}), 12.0, 1e-12);
  EXPECT_NEAR(intersectionArea(kL, {square(2.0, 2.0, 1.0)}), 0.0, 1e-12);
  EXPECT_TRUE(intersects(kSquare, {square(4.0, 4.0, 1.0)}));  // touching at a corner
  EXPECT_FALSE(intersects(kSquare, {square(4.0 + 1e-9, 0.0, 1.0)}));
  EXPECT_FALSE(intersects(kL, {square(2.0, 2.0, 1.0)}));                      // in the L's notch
  EXPECT_TRUE(intersects(kFrameWithHole, {square(2.5, 2.5, 1.0)}) == false);  // inside the hole
}

TEST(GeometryShapes, CircleAndEllipseContainTheTrueCurve) {
  const Polygon c = circlePolygon(1.0, -2.0, 3.0);
  ASSERT_EQ(c.outer.size(), static_cast<std::size_t>(kCircleVertices));
  EXPECT_GT(signedArea(c.outer), 0.0);
  EXPECT_GT(area(c), kPi * 9.0);
  EXPECT_LT(area(c), kPi * 9.0 * (1.0 + 1e-3));
  for (int k = 0; k < 10000; ++k) {  // the true circle, densely: inside, at least touching
    const double t = 2.0 * kPi * k / 10000.0;
    const Point2 q{1.0 + 3.0 * std::cos(t), -2.0 + 3.0 * std::sin(t)};
    EXPECT_TRUE(inside({c}, q)) << t;
  }
  const Polygon e = ellipsePolygon(4.0, 1.5);
  EXPECT_GT(area(e), kPi * 6.0);
  EXPECT_LT(area(e), kPi * 6.0 * (1.0 + 1e-3));
  for (int k = 0; k < 10000; ++k) {
    const double t = 2.0 * kPi * k / 10000.0;
    EXPECT_TRUE(inside({e}, {4.0 * std::cos(t), 1.5 * std::sin(t)})) << t;
  }
  EXPECT_THROW(circlePolygon(0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(ellipsePolygon(1.0, -1.0), std::invalid_argument);
}

TEST(GeometryShapes, TransformsBoundsAreaAndRadius) {
  EXPECT_NEAR(area(kFrameWithHole), 32.0, 1e-12);
  EXPECT_NEAR(area(kL), 7.0, 1e-12);
  const Box2 b = bounds(kL);
  EXPECT_EQ(b.minX, 0.0);
  EXPECT_EQ(b.maxX, 4.0);
  EXPECT_EQ(b.maxY, 4.0);
  EXPECT_TRUE(bounds({}).empty());
  EXPECT_NEAR(maxRadius(kSquare), std::sqrt(32.0), 1e-12);
  // Rotate by 90° then translate: (4, 0) → (0, 4) → (10, 5).
  const PolygonSet t = transformed(kSquare, Pose2{10.0, 1.0, kPi / 2});
  EXPECT_NEAR(t[0].outer[1].x, 10.0, 1e-12);
  EXPECT_NEAR(t[0].outer[1].y, 5.0, 1e-12);
  EXPECT_NEAR(area(t), 16.0, 1e-12);
  EXPECT_GT(signedArea(t[0].outer), 0.0);
  const PolygonSet s = scaled(kL, 0.5);
  EXPECT_NEAR(area(s), 7.0 / 4.0, 1e-12);
  EXPECT_NEAR(maxRadius(s), std::sqrt(4.0 + 0.25), 1e-12);
}

}  // namespace

namespace {

// Area of the triangles of `mesh` lying in the plane z = `z` (the cap), and whether every
// such triangle's centroid lies in `set`.
double capArea(const TriangleMesh& mesh, double z, const PolygonSet& set, bool& centroidsInside) {
  double sum = 0;
  centroidsInside = true;
  for (const auto& t : mesh.triangles) {
    const auto &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    if (a[2] != z || b[2] != z || c[2] != z) continue;
    sum += 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    centroidsInside =
        centroidsInside && covers(set, {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3});
  }
  return sum;
}

}  // namespace

TEST(GeometryExtrude, CapsCoverThePolygonsHolesIncludedAndWallsFollowEveryEdge) {
  // A square with a rectangular hole, and a non-convex L with a slanted edge beside it.
  Polygon square;
  square.outer = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  square.holes = {{{1, 1}, {1, 3}, {2, 3}, {2, 1}}};
  Polygon ell;
  ell.outer = {{5, 0}, {9, 0}, {9, 1}, {6, 1.5}, {6, 4}, {5, 4}};
  const PolygonSet set = normalize({square, ell});
  const double expected = (16 - 2) + (4 * 1 + 1 * 3 + 0.5 * 3 * 0.5);  // by hand: bar, post, wedge
  ASSERT_NEAR(area(set), expected, 1e-12);

  const TriangleMesh mesh = extrude(set, 0.0, 1.0, true);
  bool inside0 = false, inside1 = false;
  EXPECT_NEAR(capArea(mesh, 0.0, set, inside0), expected, 1e-9);
  EXPECT_NEAR(capArea(mesh, 1.0, set, inside1), expected, 1e-9);
  EXPECT_TRUE(inside0);  // the hole stays open
  EXPECT_TRUE(inside1);

  std::size_t edges = 0;
  for (const Polygon& p : set) {
    edges += p.outer.size();
    for (const Ring& h : p.holes) edges += h.size();
  }
  const TriangleMesh walls = extrude(set, -1.0, 2.0, false);
  EXPECT_EQ(walls.triangles.size(), 2 * edges);
  for (const auto& v : walls.vertices) EXPECT_TRUE(v[2] == -1.0 || v[2] == 2.0);
  EXPECT_TRUE(extrude({}, 0.0, 1.0, true).triangles.empty());
}
