// The union (normalize) and its load-time check (checkUnion) on large generated inputs, against
// references that share nothing with the library's union:
//  * a circle polygon of 1e5 vertices is its own union: the shoelace area of the input ring;
//  * a subdivided square and a mesh-export soup (duplicates, reversed copies, T-junctions,
//    overlapping triangles, slivers) both cover exactly [0, 10]²: area 100, and at random
//    points membership by brute force over the raw input triangles;
//  * a square with a ring of square holes, cut into triangles around them: each hole must come
//    back as a hole of the one outer ring.
// The sizes keep the runtime at a few seconds (the 1e6-triangle case is bench/bench_union).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "geometry/detail/obstacle_index.hpp"
#include "geometry/union_inputs.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

double shoelace(const Ring& r) {
  double s = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Point2 a = r[i], b = r[(i + 1) % r.size()];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * s;
}

/// Inside a raw triangle, with a margin (so that the library's rounding, ~1e-15 of the extent,
/// cannot decide it).
bool inTriangle(const Polygon& t, Point2 p, double margin) {
  const Ring& r = t.outer;
  const double a2 = shoelace(r) * 2;
  if (a2 == 0) return false;
  for (int k = 0; k < 3; ++k) {
    const Point2 a = r[k], b = r[(k + 1) % 3];
    const double side =
        ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) / std::hypot(b.x - a.x, b.y - a.y);
    if ((a2 > 0 ? side : -side) < margin) return false;
  }
  return true;
}

bool nearTriangleBoundary(const Polygon& t, Point2 p, double margin) {
  for (int k = 0; k < 3; ++k) {
    const Point2 a = t.outer[k], b = t.outer[(k + 1) % 3];
    if (std::sqrt(detail::pointSegmentDistance2(p, a, b)) < margin) return true;
  }
  return false;
}

/// Random points: covered by the union exactly when some raw triangle holds them (points
/// within `margin` of a triangle's edge are skipped, unless another triangle holds them well).
void expectMembershipAsTriangles(const PolygonSet& triangles, const PolygonSet& result,
                                 unsigned seed, int minInside) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 11.0);
  const double margin = 1e-9;
  int tested = 0, inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Point2 p{u(rng), u(rng)};
    bool in = false, near = false;
    for (const Polygon& t : triangles) {
      in = in || inTriangle(t, p, margin);
      near = near || nearTriangleBoundary(t, p, margin);
    }
    if (!in && near) continue;
    ++tested;
    inside += in;
    ASSERT_EQ(detail::setContains(result, p), in) << "at (" << p.x << ", " << p.y << ")";
  }
  EXPECT_GT(tested, 1900);
  EXPECT_GT(inside, minInside);
}

TEST(UnionScale, CirclePolygonOf1e5VerticesIsItself) {
  const Polygon circle = test::circleOf(100000, 20, 20, 10);
  const PolygonSet result = verifiedUnion({circle});
  ASSERT_EQ(result.size(), 1u);
  EXPECT_TRUE(result[0].holes.empty());
  // Collinear-free input: every vertex survives (the union only rounds to 2^-51 of the extent).
  EXPECT_EQ(result[0].outer.size(), circle.outer.size());
  EXPECT_GT(shoelace(result[0].outer), 0.0);  // counter-clockwise
  EXPECT_NEAR(area(result), shoelace(circle.outer), 1e-12 * shoelace(circle.outer));
}

TEST(UnionScale, ManyCopiesOfOneBigPolygonAreOnePolygon) {
  // What YAML aliases of one polygon give: the same piece many times.
  const Polygon circle = test::circleOf(20000, 0, 0, 5);
  const PolygonSet copies(50, circle);
  const PolygonSet result = verifiedUnion(copies);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_NEAR(area(result), shoelace(circle.outer), 1e-12 * shoelace(circle.outer));
}

TEST(UnionScale, YamlAliasesOfOnePolygonAreReadAsCopies) {
  // A 300-vertex polygon anchored once and named 40 times, beside a triangle: the world is the
  // same as with the polygon written once.
  std::ostringstream points;
  points.precision(17);
  const Polygon circle = test::circleOf(300, 5, 5, 4);
  for (const Point2& q : circle.outer)
    points << (&q == &circle.outer[0] ? "" : ", ") << "[" << q.x << ", " << q.y << "]";
  std::string aliased = "polygons:\n  - &c {outer: [" + points.str() + "]}\n";
  for (int k = 0; k < 40; ++k) aliased += "  - *c\n";
  aliased += "  - {outer: [[20, 0], [21, 0], [20, 1]]}\n";
  const std::string once =
      "polygons:\n  - {outer: [" + points.str() + "]}\n  - {outer: [[20, 0], [21, 0], [20, 1]]}\n";
  const std::string dir = test::scratchDir();
  const World a = loadWorld(test::writeFile(dir, "aliased.yaml", aliased));
  const World b = loadWorld(test::writeFile(dir, "once.yaml", once));
  ASSERT_EQ(a.obstacles.size(), 2u);
  ASSERT_EQ(b.obstacles.size(), 2u);
  EXPECT_NEAR(area(a.obstacles), shoelace(circle.outer) + 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(area(a.obstacles), area(b.obstacles));
}

TEST(UnionScale, SubdividedSquareIsTheSquare) {
  const PolygonSet triangles = test::subdividedSquare(200, 10);  // 80 000 triangles
  const PolygonSet result = verifiedUnion(triangles);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_TRUE(result[0].holes.empty());
  EXPECT_EQ(result[0].outer.size(), 4u);  // collinear vertices of the outline are dropped
  EXPECT_NEAR(area(result), 100.0, 1e-12);
  expectMembershipAsTriangles(test::subdividedSquare(20, 10),
                              normalize(test::subdividedSquare(20, 10)), 1,
                              1200);  // (10/12)² of 2000: 1389
}

TEST(UnionScale, MeshSoupWithDuplicatesAndTJunctionsIsTheSquare) {
  const PolygonSet soup = test::meshSoup(130, 10, 7);  // ~1e5 triangles
  ASSERT_GT(soup.size(), 100000u);
  const PolygonSet result = verifiedUnion(soup);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_TRUE(result[0].holes.empty());
  EXPECT_NEAR(area(result), 100.0, 1e-12);
  // Membership against the raw triangles, on a soup small enough for brute force.
  const PolygonSet small = test::meshSoup(12, 10, 3);
  expectMembershipAsTriangles(small, verifiedUnion(small), 2, 1200);
}

TEST(UnionScale, OverlappingRandomTrianglesMatchBruteForce) {
  // No shared structure at all: 400 random triangles, many crossings.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  PolygonSet triangles;
  for (int k = 0; k < 400; ++k)
    triangles.push_back(test::triangle({u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}));
  expectMembershipAsTriangles(triangles, verifiedUnion(triangles), 3, 200);
}

TEST(UnionScale, HolesLeftBetweenTrianglesGoToTheirOuterRing) {
  // [0, 10]² in 1 × 1 cells, each cut into two triangles, leaving out the cells (2i+1, 2j+1)
  // for i, j in 0..3: 16 square holes one cell apart, each a hole of its own in one outer ring.
  PolygonSet triangles;
  int holes = 0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      if (i % 2 == 1 && j % 2 == 1 && i < 9 && j < 9) {
        ++holes;
        continue;
      }
      const Point2 a{1.0 * i, 1.0 * j}, b{i + 1.0, 1.0 * j}, c{i + 1.0, j + 1.0},
          d{1.0 * i, j + 1.0};
      triangles.push_back(test::triangle(a, b, c));
      triangles.push_back(test::triangle(c, d, a));
    }
  const PolygonSet result = verifiedUnion(triangles);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(static_cast<int>(result[0].holes.size()), holes);
  for (const Ring& h : result[0].holes) {
    EXPECT_EQ(h.size(), 4u);
    EXPECT_NEAR(shoelace(h), -1.0, 1e-12);  // clockwise, one cell
  }
  EXPECT_NEAR(area(result), 100.0 - holes, 1e-12);
  // Centres of the holes are outside, centres of kept cells inside (closed set).
  EXPECT_FALSE(detail::setContains(result, {1.5, 1.5}));
  EXPECT_TRUE(detail::setContains(result, {0.5, 0.5}));
}

TEST(UnionScale, RingsTouchingThemselvesAreSplit) {
  // Two squares meeting at one corner, and a square frame whose hole touches the outer ring at
  // a vertex (a notch cut to the corner): no output ring may repeat a vertex.
  const PolygonSet pieces = {
      test::triangle({0, 0}, {1, 0}, {1, 1}),
      test::triangle({0, 0}, {1, 1}, {0, 1}),
      test::triangle({1, 1}, {2, 1}, {2, 2}),
      test::triangle({1, 1}, {2, 2}, {1, 2}),
      Polygon{{{5, 0}, {9, 0}, {9, 4}, {5, 4}}, {{{6, 1}, {8, 1}, {9, 4}, {6, 3}}}},
  };
  const PolygonSet result = verifiedUnion(pieces);
  for (const Polygon& p : result) {
    std::vector<const Ring*> rings{&p.outer};
    for (const Ring& h : p.holes) rings.push_back(&h);
    for (const Ring* r : rings)
      for (std::size_t i = 0; i < r->size(); ++i)
        for (std::size_t j = i + 1; j < r->size(); ++j)
          EXPECT_FALSE((*r)[i].x == (*r)[j].x && (*r)[i].y == (*r)[j].y)
              << "repeated vertex " << (*r)[i].x << ", " << (*r)[i].y;
  }
  EXPECT_NEAR(area(result), 2.0 + 16.0 - 6.0, 1e-12);  // the hole's shoelace area is 6
}

}  // namespace
}  // namespace dmg
