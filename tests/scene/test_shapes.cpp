// Polygon worlds and robots made in memory (dmg/scene/shapes.hpp): areas against the shoelace
// formula on hand-written shapes, the same result as the polygon-world and robot files, the
// user's clockwise and self-overlapping outlines, and every malformed input refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "dmg/scene/shapes.hpp"
#include "support/expect_invalid.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectInvalid;
using test::scratchDir;
using test::writeFile;

/// The error text of `f` after its "<who>: " or "<who> '<field>': " prefix.
template <class F>
std::string messageAfter(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    const auto at = msg.find(prefix);
    return at == std::string::npos ? "(no '" + prefix + "' in) " + msg
                                   : msg.substr(at + prefix.size());
  }
  return "(no error)";
}

/// The shoelace formula, written out here: the signed area (counter-clockwise positive).
double shoelace(const Ring& r) {
  double s = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Point2 a = r[i], b = r[(i + 1) % r.size()];
    s += a.x * b.y - b.x * a.y;
  }
  return s / 2;
}

std::string yamlPoints(const Ring& r) {
  std::string s = "[";
  for (std::size_t i = 0; i < r.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", i ? ", " : "", r[i].x, r[i].y);
    s += buf;
  }
  return s + "]";
}

Ring reversed(Ring r) { return Ring(r.rbegin(), r.rend()); }

// Areas are sums of a few products of short decimals: 1e-12 is ~1e4 roundings of 1e-16.
constexpr double kAreaTol = 1e-12;

// ---- polygon worlds ------------------------------------------------------------------------

TEST(SceneShapes, PolygonWorldIsTheUnionAsTheFileReadsIt) {
  const Ring a = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Ring b = reversed({{1, 1}, {3, 1}, {3, 3}, {1, 3}});  // clockwise, overlaps a by 1
  const Ring outer = {{10, 0}, {14, 0}, {14, 4}, {10, 4}};
  const Ring hole = {{11, 1}, {13, 1}, {13, 3}, {11, 3}};
  ASSERT_LT(shoelace(b), 0);
  const PolygonSet rings = {{a, {}}, {b, {}}, {outer, {hole}}};
  const World w = worldFromPolygons(rings);
  const double truth = shoelace(a) + std::abs(shoelace(b)) - 1.0 + shoelace(outer) - shoelace(hole);
  EXPECT_NEAR(area(w.obstacles), truth, kAreaTol);
  EXPECT_EQ(w.obstacles.size(), 2u);
  EXPECT_FALSE(covers(w.obstacles, {12, 2}));  // in the hole
  EXPECT_DOUBLE_EQ(w.extent.maxX, 14);
  EXPECT_EQ(w.source, "polygons");

  const std::string dir = scratchDir();
  const World file = loadWorld(writeFile(
      dir, "w.yaml",
      "polygons:\n  - outer: " + yamlPoints(a) + "\n  - outer: " + yamlPoints(b) +
          "\n  - outer: " + yamlPoints(outer) + "\n    holes: [" + yamlPoints(hole) + "]\n"));
  EXPECT_EQ(geometryDigest(file.obstacles), geometryDigest(w.obstacles));

  const World boxed = worldFromPolygons({{a, {}}}, Box2{-5, -6, 20, 21});
  EXPECT_DOUBLE_EQ(boxed.extent.minY, -6);
  EXPECT_DOUBLE_EQ(boxed.extent.maxX, 20);
  EXPECT_TRUE(worldFromPolygons({}, Box2{0, 0, 1, 1}).obstacles.empty());
}

TEST(SceneShapesErrors, PolygonWorlds) {
  const Ring tri = {{0, 0}, {1, 0}, {0, 1}};
  expectInvalid([&] { worldFromPolygons({}); },
                {"polygon world 'bounds'", "missing", "no obstacles"});
  expectInvalid(
      [&] {
        worldFromPolygons({{tri, {}}}, Box2{0, 0, -1, 1});
      },
      {"polygon world 'bounds'", "min_x < max_x"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(
      [&] {
        worldFromPolygons({{tri, {}}}, Box2{0, 0, std::numeric_limits<double>::infinity(), 1});
      },
      {"'bounds'", "finite"});
  expectInvalid(
      [&] {
        worldFromPolygons({{tri, {}}, {{{0, 0}, {1, 0}}, {}}});
      },
      {"polygon world 'polygons[1].outer'", "at least 3 points", "got a list of 2"});
  expectInvalid(
      [&] {
        worldFromPolygons({{tri, {Ring{}}}});
      },
      {"'polygons[0].holes[0]'", "at least 3"});
  expectInvalid(
      [&] {
        worldFromPolygons({{{{0, 0}, {1, 0}, {1, nan}}, {}}});
      },
      {"polygon world 'polygons[0].outer[2][1]'", "finite number", "nan"});
  expectInvalid(
      [&] {
        worldFromPolygons({{{{0, 0}, {1e300, 0}, {0, 1}}, {}}});
      },
      {"polygon world 'polygons'", "invalid polygons", "polygon 0 outer ring vertex 1", "1e9"});
  // A hole covering its outer ring: the same refusal as the file's.
  const Ring square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  expectInvalid(
      [&] {
        worldFromPolygons({{square, {Ring{{-1, -1}, {2, -1}, {2, 2}, {-1, 2}}}}});
      },
      {"'polygons'", "invalid polygons", "holes cover all of its outer ring"});
}

// ---- robots --------------------------------------------------------------------------------

// The user's robot: 0.8 m x 0.72 m, area 0.576 m^2.
const Ring kBody = {{-0.4, -0.36}, {0.4, -0.36}, {0.4, 0.36}, {-0.4, 0.36}};

TEST(SceneShapes, AClockwiseOutlineIsNormalisedToTheRightArea) {
  const Ring clockwise = reversed(kBody);
  ASSERT_NEAR(shoelace(clockwise), -0.576, kAreaTol);
  const Robot r = robotFromPoints(clockwise, "cart");
  EXPECT_NEAR(area(r.shape), 0.576, kAreaTol);
  EXPECT_EQ(r.name, "cart");
  EXPECT_EQ(r.source, "points");
  ASSERT_EQ(r.shape.size(), 1u);
  EXPECT_GT(shoelace(r.shape[0].outer), 0);  // counter-clockwise after normalize()
  // The exact coverage on 0.01 m cells sums to the area (to the coverage's ~1e-12 a cell).
  const PixelFrame frame{100, 100, 0.01, -0.495, -0.495};
  double covered = 0;
  for (double c : rasterizeCoverage(r.shape, frame)) covered += c;
  EXPECT_NEAR(covered * 1e-4, 0.576, 1e-9);
  // Repeated points and a zero-area spike are normalised away, as the file reader does.
  Ring spiky = {{-0.4, -0.36}, {0.4, -0.36}, {0.4, -0.36}, {0.4, 0.0},
                {0.6, 0.0},    {0.4, 0.0},   {0.4, 0.36},  {-0.4, 0.36}};
  EXPECT_NEAR(area(robotFromPoints(spiky).shape), 0.576, kAreaTol);
  Ring closed = kBody;  // the first point repeated at the end, as some tools write rings
  closed.push_back(kBody.front());
  EXPECT_NEAR(area(robotFromPoints(closed).shape), 0.576, kAreaTol);
  // The outline traced twice encloses the body twice: refused, not halved or doubled.
  Ring twice = kBody;
  twice.insert(twice.end(), kBody.begin(), kBody.end());
  expectInvalid([&] { robotFromPoints(twice); }, {"robot 'points'", "edges do not cross"});
}

TEST(SceneShapes, ASelfOverlappingOutlineIsRefusedAsTheFileRefusesIt) {
  // The body, then a loop inside it around a 0.1 x 0.06 patch: the shoelace counts the patch
  // twice (0.582), the region it encloses is the body (0.576). The robot file refuses such an
  // outline (its union would be a shape the user did not mean), and so does robotFromPoints.
  const Ring overlapping = {{-0.4, -0.36}, {0.4, -0.36},  {0.4, 0.36},   {-0.4, 0.36},
                            {-0.4, -0.36}, {-0.3, -0.30}, {-0.2, -0.30}, {-0.2, -0.24},
                            {-0.3, -0.24}, {-0.3, -0.30}};
  ASSERT_NEAR(shoelace(overlapping), 0.582, kAreaTol);
  EXPECT_NEAR(area(Polygon{overlapping, {}}), 0.582, kAreaTol);  // the wrong area of the report
  const auto memory = [&] { robotFromPoints(overlapping); };
  expectInvalid(memory, {"robot 'points'", "expected a simple polygon whose edges do not cross"});
  const std::string dir = scratchDir();
  const std::string path =
      writeFile(dir, "r.yaml", "type: polygon\npoints: " + yamlPoints(overlapping) + "\n");
  EXPECT_EQ(messageAfter("robot 'points': ", memory),
            messageAfter("field 'points' (line 2): ", [&] { loadRobot(path); }));
  // A bow-tie likewise, naming the crossing edges.
  const Ring bow = {{-1, -1}, {1, 1}, {1, -1}, {-1, 1}};
  expectInvalid([&] { robotFromPoints(bow); }, {"robot 'points'", "edges 0 and 2 cross"});
}

TEST(SceneShapes, PointsGiveTheFileReadersRobot) {
  const Ring ell = {{-0.5, -0.3},   {0.5, -0.3},  {0.5, -0.05},
                    {-0.25, -0.05}, {-0.25, 0.3}, {-0.5, 0.3}};
  const std::string dir = scratchDir();
  for (const Ring& r : {ell, reversed(ell)}) {
    const Robot m = robotFromPoints(r);
    EXPECT_NEAR(area(m.shape), std::abs(shoelace(ell)), kAreaTol);
    EXPECT_NEAR(area(m.shape), 1.0 * 0.25 + 0.25 * 0.35, kAreaTol);
    const Robot f =
        loadRobot(writeFile(dir, "l.yaml", "type: polygon\npoints: " + yamlPoints(r) + "\n"));
    EXPECT_EQ(geometryDigest(f.shape), geometryDigest(m.shape));
  }
}

TEST(SceneShapes, Nav2FootprintStrings) {
  // Nav2's own example footprint, clockwise: 1.0 x 0.6.
  const std::string nav2 = "[[0.5, 0.3], [0.5, -0.3], [-0.5, -0.3], [-0.5, 0.3]]";
  const Ring pts = parseFootprint(nav2);
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[1].x, 0.5);
  EXPECT_EQ(pts[1].y, -0.3);  // the double the text means (Nav2 keeps a float)
  const Robot r = robotFromFootprint(nav2, "base");
  EXPECT_NEAR(area(r.shape), 0.6, kAreaTol);
  EXPECT_EQ(r.name, "base");
  EXPECT_EQ(r.source, "footprint");
  EXPECT_EQ(geometryDigest(r.shape), geometryDigest(robotFromPoints(pts).shape));
  // Spacing and line breaks between tokens, a '+' sign, exponents.
  const Ring same =
      parseFootprint(" [ [ +5e-1 ,0.3 ],\n\t[0.5,-3E-1],[-0.5,-0.3] , [-0.5, .3] ] \n");
  ASSERT_EQ(same.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(same[i].x, pts[i].x);
    EXPECT_EQ(same[i].y, pts[i].y);
  }
  // A self-crossing footprint is refused as a point list is.
  expectInvalid([&] { robotFromFootprint("[[-1, -1], [1, 1], [1, -1], [-1, 1]]"); },
                {"robot 'footprint'", "edges 0 and 2 cross"});
}

TEST(SceneShapesErrors, RobotPoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectInvalid([] { robotFromPoints({}); },
                {"robot 'points'", "at least 3 points", "got a list of 0"});
  expectInvalid([] { robotFromPoints({{0, 0}, {1, 1}}); }, {"robot 'points'", "got a list of 2"});
  expectInvalid(
      [] {
        robotFromPoints({{0, 0}, {1, 0}, {2, 0}});
      },
      {"robot 'points'", "positive area"});
  expectInvalid([] { robotFromPoints({{0, 0}, {0, 0}, {0, 0}}); }, {"robot 'points'"});
  expectInvalid(
      [&] {
        robotFromPoints({{0, 0}, {nan, 0}, {0, 1}});
      },
      {"robot 'points[1][0]'", "finite number", "nan"});
  expectInvalid(
      [&] {
        robotFromPoints({{0, 0}, {1, 0}, {0, -inf}});
      },
      {"robot 'points[2][1]'", "inf"});
  expectInvalid(
      [] {
        robotFromPoints({{0, 0}, {1e10, 0}, {0, 1}});
      },
      {"robot 'points'", "invalid shape", "1e9"});
}

TEST(SceneShapesErrors, MalformedFootprints) {
  const auto bad = [](const std::string& text, const std::vector<std::string>& parts) {
    std::vector<std::string> all = parts;
    all.insert(all.begin(), "footprint: ");
    expectInvalid([&] { parseFootprint(text); }, all);
    expectInvalid([&] { robotFromFootprint(text); }, {"robot 'footprint': "});
  };
  bad("", {"character 1", "expected '['", "the end of the text"});
  bad("   ", {"character 4", "expected '['"});
  bad("[]", {"at least 3 points", "got 0"});
  bad("[[1, 2], [3, 4]]", {"at least 3 points", "got 2"});
  bad("[[1, 2], [3, 4], [5, 6]", {"expected ',' or ']' after point 2", "the end of the text"});
  bad("[[1, 2], [3, 4], [5, 6]]x",
      {"character 25", "end of the text after the closing ']'", "'x'"});
  bad("[[1, 2], [3, 4], [5, 6]], [[7, 8]]", {"end of the text after the closing ']'"});
  bad("[[1, 2, 3], [3, 4], [5, 6]]", {"character 7", "']' closing point 0", "exactly [x, y]"});
  bad("[[1], [3, 4], [5, 6]]", {"',' between point 0's x and y"});
  bad("[[1 2], [3 4], [5 6]]", {"',' between point 0's x and y", "'2]"});
  bad("[[1, 2] [3, 4], [5, 6]]", {"',' or ']' after point 0"});
  bad("[[[1, 2]], [3, 4], [5, 6]]", {"a number for point 0's x", "'[1, 2]]"});
  bad("[[a, 2], [3, 4], [5, 6]]", {"a number for point 0's x", "'a, 2]"});
  bad("[[1.2.3, 2], [3, 4], [5, 6]]", {"a number for point 0's x"});
  bad("[[1e999, 2], [3, 4], [5, 6]]", {"within double's range"});
  bad("[[inf, 2], [3, 4], [5, 6]]", {"a number for point 0's x"});
  bad("[[nan, 2], [3, 4], [5, 6]]", {"a number for point 0's x"});
  bad("[[1, -], [3, 4], [5, 6]]", {"a number for point 0's y"});
  bad("[[1, 2], [3, 4], [5, 6]]]", {"end of the text"});
  expectInvalid([] { robotFromFootprint("[[0, 0], [1, 0], [2, 0]]"); },
                {"robot 'footprint'", "positive area"});
  // Long hostile texts: one pass, no recursion, the echo cut to 16 characters.
  const std::string deep(1 << 20, '[');
  bad(deep, {"a number for point 0's x", "'[[[[[[[[[[[[[[[[...'"});
  std::string many = "[";
  for (int i = 0; i < 5000; ++i) many += "[" + std::to_string(i) + ", 0], ";
  many += "[0, 1]]";  // 5001 points (beyond the 4096 of the crossing search), a thin triangle
  EXPECT_NEAR(area(robotFromFootprint(many).shape), 4999.0 / 2, 1e-9);
}

}  // namespace
}  // namespace dmg
