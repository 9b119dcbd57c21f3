// The union of a world's polygons (normalize, checkUnion) on what mesh exports really hold:
// every face several times, float32-rounded vertices, shared edges and T-junctions. Every
// reference here is computed without the library's union:
//  * tests/data/union/walls-*.yaml (maze walls as triangle soups): the exact area of the union
//    of their triangles by vertical slabs;
//  * random box soups on a 1/4 lattice: the exact area counts covered lattice cells;
//  * a soundness check whose truth is the raw triangles themselves (separating axes between
//    the placed robot and each raw triangle, parsed from the file by this test).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectErrorNaming;
using test::scratchDir;
using test::writeFile;

constexpr double kPi = 3.14159265358979323846;

std::string dataFile(const std::string& name) {
  return std::string(DMG_SOURCE_DIR) + "/tests/data/" + name;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The area a repro file states on its second line.
double statedArea(const std::string& path) {
  const std::string text = readText(path);
  std::smatch m;
  const std::regex re(R"(union \(the walls\): ([0-9.]+) m\^2)");
  if (!std::regex_search(text, m, re)) throw std::runtime_error(path + ": no stated area");
  return std::stod(m[1]);
}

/// The raw triangles of a repro file, parsed here (not by the library's reader).
std::vector<std::array<Point2, 3>> rawTriangles(const std::string& path) {
  const std::string text = readText(path);
  const std::regex line(
      R"(outer: \[\[([-0-9.e]+), ([-0-9.e]+)\], \[([-0-9.e]+), ([-0-9.e]+)\], \[([-0-9.e]+), ([-0-9.e]+)\]\])");
  std::vector<std::array<Point2, 3>> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it) {
    const std::smatch& m = *it;
    out.push_back({Point2{std::stod(m[1]), std::stod(m[2])},
                   Point2{std::stod(m[3]), std::stod(m[4])},
                   Point2{std::stod(m[5]), std::stod(m[6])}});
  }
  return out;
}

// ---- the repro worlds --------------------------------------------------------------------------

/// The exact area of a union of triangles by vertical slabs, sharing nothing with Clipper:
/// between consecutive critical abscissae (vertices and pairwise edge crossings) every
/// triangle's vertical section is an interval whose ends move linearly and never cross, so the
/// length of the union of the sections is linear in x and its midpoint value times the slab
/// width is the slab's exact area.
double slabUnionArea(std::vector<std::array<Point2, 3>> tris) {
  std::sort(tris.begin(), tris.end(), [](const auto& a, const auto& b) {
    return std::tie(a[0].x, a[0].y, a[1].x, a[1].y, a[2].x, a[2].y) <
           std::tie(b[0].x, b[0].y, b[1].x, b[1].y, b[2].x, b[2].y);
  });
  tris.erase(std::unique(tris.begin(), tris.end(),
                         [](const auto& a, const auto& b) {
                           for (int i = 0; i < 3; ++i)
                             if (a[i].x != b[i].x || a[i].y != b[i].y) return false;
                           return true;
                         }),
             tris.end());
  std::vector<std::pair<Point2, Point2>> edges;
  std::vector<double> xs;
  for (const auto& t : tris)
    for (int i = 0; i < 3; ++i) {
      edges.push_back({t[i], t[(i + 1) % 3]});
      xs.push_back(t[i].x);
    }
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const Point2 p = edges[i].first, r{edges[i].second.x - p.x, edges[i].second.y - p.y};
      const Point2 q = edges[j].first, s{edges[j].second.x - q.x, edges[j].second.y - q.y};
      const double den = r.x * s.y - r.y * s.x;
      if (den == 0.0) continue;
      const double t = ((q.x - p.x) * s.y - (q.y - p.y) * s.x) / den;
      const double u = ((q.x - p.x) * r.y - (q.y - p.y) * r.x) / den;
      if (t > 0 && t < 1 && u > 0 && u < 1) xs.push_back(p.x + t * r.x);
    }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  double total = 0.0;
  std::vector<std::pair<double, double>> sections;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double xm = 0.5 * (xs[k] + xs[k + 1]);
    sections.clear();
    for (const auto& t : tris) {
      double lo = 1e300, hi = -1e300;
      for (int i = 0; i < 3; ++i) {
        const Point2 a = t[i], b = t[(i + 1) % 3];
        if ((a.x - xm) * (b.x - xm) > 0 || a.x == b.x) continue;  // the edge does not span xm
        const double y = a.y + (xm - a.x) / (b.x - a.x) * (b.y - a.y);
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
      if (hi > lo) sections.push_back({lo, hi});
    }
    std::sort(sections.begin(), sections.end());
    double length = 0.0, end = -1e300;
    for (const auto& [lo, hi] : sections) {
      if (hi <= end) continue;
      length += hi - std::max(lo, end);
      end = hi;
    }
    total += length * (xs[k + 1] - xs[k]);
  }
  return total;
}

// The union of each file's own triangles, to 1e-9 relative (the snap grid is 2^-51 of the
// extent; the slab sum rounds at ~1e-13). Boost.Geometry's union, used before, lost 7–41% of
// these walls. The area that line 2 of each file states is printed beside it: it is NOT the
// union of the triangles the file holds (a 1 cm lattice count of the triangles agrees with
// the slab area, not with line 2), so it cannot be the reference.
TEST(UnionRepro, WallSoupsReadToTheExactUnionOfTheirTriangles) {
  for (int k = 0; k < 8; ++k) {
    const std::string path = dataFile("union/walls-" + std::to_string(k) + ".yaml");
    const World w = loadWorld(path);
    const std::vector<std::array<Point2, 3>> tris = rawTriangles(path);
    ASSERT_GT(tris.size(), 500u) << path;
    const double exact = slabUnionArea(tris);
    EXPECT_NEAR(area(w.obstacles), exact, 1e-9 * exact) << path;
    std::printf(
        "walls-%d: %zu raw triangles -> %zu polygons, area %.6f, slab area %.6f (rel. %.1e); line "
        "2 states %.6f\n",
        k, tris.size(), w.obstacles.size(), area(w.obstacles), exact,
        std::abs(area(w.obstacles) - exact) / exact, statedArea(path));
  }
}

// ---- random soups against lattice counting ------------------------------------------------------

struct Box {
  int x0, y0, x1, y1;  // in quarter units, x0 < x1, y0 < y1
};

/// Triangles of a box the way exporters cut faces: a fan from a point on one edge (a
/// T-junction for the neighbour sharing that edge), each triangle `copies` times in both
/// windings, coordinates rounded to float32 after an offset that makes rounding bite.
void appendSoup(const Box& b, double offset, int copies, std::mt19937_64& rng, PolygonSet& out) {
  const auto f = [&](double quarters) {
    return static_cast<double>(static_cast<float>(offset + 0.25 * quarters));
  };
  const double x0 = f(b.x0), x1 = f(b.x1), y0 = f(b.y0), y1 = f(b.y1);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  const double t = u(rng);
  const Point2 m{static_cast<double>(static_cast<float>(x0 + t * (x1 - x0))),
                 y0};  // on the bottom edge
  const std::vector<std::array<Point2, 3>> tris = {{Point2{x0, y0}, m, Point2{x0, y1}},
                                                   {m, Point2{x1, y1}, Point2{x0, y1}},
                                                   {m, Point2{x1, y0}, Point2{x1, y1}}};
  for (int c = 0; c < copies; ++c)
    for (const auto& t3 : tris) {
      Polygon p;
      p.outer = (c % 2 == 0) ? Ring{t3[0], t3[1], t3[2]} : Ring{t3[0], t3[2], t3[1]};
      out.push_back(std::move(p));
    }
}

// Lattice counting is exact; float32 rounding at |offset| ≤ 64 moves edges by ≤ 4e-6, so the
// areas (tens of m²) agree to ~1e-6 relative, while a lost or invented box is ≥ 1/16 m².
TEST(UnionSoup, RandomBoxSoupsMatchLatticeCounts) {
  std::mt19937_64 rng(20261217);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_int_distribution<int> pos(0, 120), len(1, 40), thick(1, 4), axis(0, 1);
    std::vector<Box> boxes;
    for (int i = 0; i < 40; ++i) {
      const int x = pos(rng), y = pos(rng), l = len(rng), w = thick(rng);
      boxes.push_back(axis(rng) ? Box{x, y, x + l, y + w} : Box{x, y, x + w, y + l});
    }
    std::set<std::pair<int, int>> cells;
    for (const Box& b : boxes)
      for (int x = b.x0; x < b.x1; ++x)
        for (int y = b.y0; y < b.y1; ++y) cells.insert({x, y});
    const double exact = 0.0625 * static_cast<double>(cells.size());
    const double offset = -37.3 + trial;
    PolygonSet soup;
    for (const Box& b : boxes) appendSoup(b, offset, 1 + trial % 4, rng, soup);
    const PolygonSet u = verifiedUnion(soup);
    EXPECT_NEAR(area(u), exact, 2e-6 * exact) << "trial " << trial;
  }
}

// ---- the load-time check can fail -----------------------------------------------------------

PolygonSet squares(std::initializer_list<std::array<double, 3>> xys) {
  PolygonSet s;
  for (const auto& [x, y, side] : xys)
    s.push_back(Polygon{{{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}}, {}});
  return s;
}

TEST(UnionCheck, RefusesLostInventedAndHollowedArea) {
  std::mt19937_64 rng(7);
  PolygonSet soup;
  for (const Box& b :
       {Box{0, 0, 40, 2}, Box{38, 0, 40, 40}, Box{10, 20, 30, 22}, Box{60, 60, 64, 64}})
    appendSoup(b, 3.0, 2, rng, soup);
  const PolygonSet good = normalize(soup);
  ASSERT_EQ(good.size(), 3u);
  EXPECT_NO_THROW(checkUnion(soup, good));

  PolygonSet lost = good;  // a whole wall missing: the interior points see it
  lost.erase(lost.begin());
  expectErrorNaming([&] { checkUnion(soup, lost); }, {"union check failed", "is not covered"});

  PolygonSet invented = good;  // a square that no piece has: the area/coverage bounds see it
  invented.push_back(squares({{50.0, 50.0, 1.0}}).front());
  expectErrorNaming([&] { checkUnion(soup, invented); }, {"union check failed"});

  // A 2 cm hole in the 1 m box at (18, 18), near its right edge between the heights of the
  // fan's interior test points (y ≈ 18.08, 18.33, 18.83): only the coverage raster sees it.
  PolygonSet hollowed = good;
  for (Polygon& p : hollowed)
    if (bounds({p}).minX > 17.9)
      p.holes.push_back({{18.97, 18.45}, {18.97, 18.47}, {18.99, 18.47}, {18.99, 18.45}});
  expectErrorNaming([&] { checkUnion(soup, hollowed); }, {"union check failed", "pixel"});
}

// ---- the fill rule: bow-ties, holes, robots -------------------------------------------------

TEST(UnionFillRule, BowTieObstaclesAreTheirTwoLobes) {
  // Non-zero rule: the bow-tie (1,1)-(3,3)-(3,1)-(1,3) is two triangles of area 1 each,
  // while its shoelace area is 0 (the old reading: no obstacle at all).
  const World bow = loadWorld(dataFile("hostile/world-bowtie.yaml"));
  EXPECT_NEAR(area(bow.obstacles), 2.0, 1e-12);
  EXPECT_TRUE(covers(bow.obstacles, {2.8, 2.0}));
  EXPECT_TRUE(covers(bow.obstacles, {1.2, 2.0}));
  EXPECT_FALSE(covers(bow.obstacles, {2.0, 2.8}));
  const World plus = loadWorld(dataFile("hostile/world-bowtie-plus-square.yaml"));
  EXPECT_NEAR(area(plus.obstacles), 6.0, 1e-12);
}

TEST(UnionFillRule, PolygonWhoseHolesCoverItIsRefused) {
  const std::string path = dataFile("hostile/world-hole-encloses-outer.yaml");
  expectErrorNaming([&] { loadWorld(path); },
                    {path, "polygons", "polygon 0", "holes cover all of its outer ring"});
  // A hole that only pokes out of its ring clips it: 4 × 4 minus the 1 × 1 part inside.
  const PolygonSet clipped =
      normalize({Polygon{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{3, 1}, {3, 2}, {5, 2}, {5, 1}}}}});
  EXPECT_NEAR(area(clipped), 15.0, 1e-12);
}

TEST(UnionFillRule, AbsurdCoordinatesAreRefused) {
  const std::string dir = scratchDir();
  const std::string far =
      writeFile(dir, "far.yaml", "polygons:\n  - outer: [[0, 0], [1e300, 0], [0, 1]]\n");
  expectErrorNaming([&] { loadWorld(far); },
                    {far, "polygons", "polygon 0 outer ring vertex 1", "1e9"});
  const std::string wide =
      writeFile(dir, "wide.yaml", "polygons:\n  - outer: [[-1e308, 0], [1e308, 0], [0, 1]]\n");
  expectErrorNaming([&] { loadWorld(wide); }, {wide, "polygon 0 outer ring vertex 0", "1e9"});
}

TEST(UnionFillRule, SelfCrossingRobotsAreRefused) {
  const std::string path = dataFile("hostile/robot-self-intersecting.yaml");
  expectErrorNaming([&] { loadRobot(path); },
                    {path, "points", "simple polygon", "edges 0 and 2 cross"});
  const std::string dir = scratchDir();
  const std::string bow =
      writeFile(dir, "bow.yaml", "type: polygon\npoints: [[-1, -1], [1, 1], [1, -1], [-1, 1]]\n");
  expectErrorNaming([&] { loadRobot(bow); },
                    {bow, "points", "simple polygon", "edges 0 and 2 cross"});
  const std::string ok = writeFile(
      dir, "l.yaml", "type: polygon\npoints: [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]\n");
  EXPECT_NEAR(area(loadRobot(ok).shape), 3.0, 1e-12);
}

// ---- COLLADA of the same shape, written here ------------------------------------------------

/// Maze walls as a SketchUp export: boxes in the file's x–z plane, extruded along y, each box
/// face as two triangles, top and bottom caps in both windings, split over two <triangles>
/// elements with different materials, one node <matrix> (scale and translation).
std::string wallsDae(const std::vector<Box>& boxes, double scale, double tx, double tz) {
  std::ostringstream pos, p1, p2;
  std::size_t vertices = 0, t1 = 0, t2 = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    const float x0 = 0.25f * static_cast<float>(b.x0), x1 = 0.25f * static_cast<float>(b.x1);
    const float z0 = 0.25f * static_cast<float>(b.y0), z1 = 0.25f * static_cast<float>(b.y1);
    for (float y : {0.0f, 7.874f})
      for (const auto& [x, z] : {std::pair{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}})
        pos << x << ' ' << y << ' ' << z << ' ';
    const std::size_t v = vertices;
    vertices += 8;
    std::ostringstream& p = (i % 2 == 0) ? p1 : p2;
    std::size_t& t = (i % 2 == 0) ? t1 : t2;
    for (std::size_t cap : {v, v + 4}) {
      for (const auto& tri :
           {std::array<std::size_t, 3>{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}}) {
        for (std::size_t k : tri) p << cap + k << ' ';
        ++t;
      }
    }
  }
  std::ostringstream s;
  s.precision(9);
  s << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
       "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
       "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
       "<library_materials><material id=\"m1\"/><material id=\"m2\"/></library_materials>\n"
       "<library_geometries><geometry id=\"g\"><mesh>\n"
       "<source id=\"pos\"><float_array id=\"pa\" count=\""
    << 3 * vertices << "\">" << pos.str()
    << "</float_array><technique_common><accessor source=\"#pa\" count=\"" << vertices
    << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
       "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
       "<triangles count=\""
    << t1 << "\" material=\"m1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>"
    << p1.str()
    << "</p></triangles>\n"
       "<triangles count=\""
    << t2 << "\" material=\"m2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>"
    << p2.str()
    << "</p></triangles>\n"
       "</mesh></geometry></library_geometries>\n"
       "<library_visual_scenes><visual_scene id=\"scene\"><node id=\"walls\"><matrix>"
    << scale << " 0 0 " << tx << " 0 " << scale << " 0 0 0 0 " << scale << " " << tz
    << " 0 0 0 1</matrix><instance_geometry "
       "url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
       "<scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n";
  return s.str();
}

TEST(UnionCollada, MazeExportReadsToItsExactArea) {
  // Walls that overlap, share edges and meet in T-junctions.
  const std::vector<Box> boxes = {
      {0, 0, 80, 2},    {0, 0, 2, 80},    {78, 0, 80, 80},  {0, 78, 80, 80}, {20, 0, 22, 60},
      {22, 30, 60, 32}, {40, 20, 42, 78}, {58, 10, 60, 31}, {2, 50, 21, 52}, {41, 60, 78, 62}};
  std::set<std::pair<int, int>> cells;
  for (const Box& b : boxes)
    for (int x = b.x0; x < b.x1; ++x)
      for (int y = b.y0; y < b.y1; ++y) cells.insert({x, y});
  const double scale = 2.0;
  const double exact = 0.0625 * static_cast<double>(cells.size()) * scale * scale;
  const std::string dir = scratchDir();
  const World w =
      loadWorld(writeFile(dir, "maze_planar_env.dae", wallsDae(boxes, scale, -40.5, 12.25)));
  EXPECT_NEAR(area(w.obstacles), exact, 1e-6 * exact);
  // The node translation moves X by tx and Y (file z) by tz.
  EXPECT_NEAR(bounds(w.obstacles).minX, -40.5, 1e-6);
  EXPECT_NEAR(bounds(w.obstacles).minY, 12.25, 1e-6);
}

// ---- soundness against the raw triangles ----------------------------------------------------

/// Separating axes: two convex polygons are disjoint iff some edge normal of either separates
/// them. Closed sets: touching counts as intersecting.
bool convexIntersect(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  const auto separated = [](const std::vector<Point2>& p, const std::vector<Point2>& q) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Point2 e0 = p[i], e1 = p[(i + 1) % p.size()];
      const double nx = e1.y - e0.y, ny = e0.x - e1.x;
      double pMin = 1e300, pMax = -1e300, qMin = 1e300, qMax = -1e300;
      for (const Point2& v : p) {
        pMin = std::min(pMin, nx * v.x + ny * v.y);
        pMax = std::max(pMax, nx * v.x + ny * v.y);
      }
      for (const Point2& v : q) {
        qMin = std::min(qMin, nx * v.x + ny * v.y);
        qMax = std::max(qMax, nx * v.x + ny * v.y);
      }
      if (pMax < qMin || qMax < pMin) return true;
    }
    return false;
  };
  return !separated(a, b) && !separated(b, a);
}

/// The raw triangles in a uniform bucket grid, for "does this placed rectangle touch any?".
class RawTriangles {
 public:
  RawTriangles(std::vector<std::array<Point2, 3>> tris, double bucket)
      : tris_(std::move(tris)), h_(bucket) {
    for (std::size_t i = 0; i < tris_.size(); ++i) {
      const auto& t = tris_[i];
      const double area2 =
          (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x);
      if (area2 == 0.0) continue;
      const auto [x0, x1] = std::minmax({t[0].x, t[1].x, t[2].x});
      const auto [y0, y1] = std::minmax({t[0].y, t[1].y, t[2].y});
      for (long x = key(x0); x <= key(x1); ++x)
        for (long y = key(y0); y <= key(y1); ++y) buckets_[{x, y}].push_back(i);
    }
  }
  bool touches(const std::vector<Point2>& convex) const {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Point2& p : convex) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
    for (long x = key(x0); x <= key(x1); ++x)
      for (long y = key(y0); y <= key(y1); ++y) {
        const auto it = buckets_.find({x, y});
        if (it == buckets_.end()) continue;
        for (std::size_t i : it->second)
          if (convexIntersect(convex, {tris_[i][0], tris_[i][1], tris_[i][2]})) return true;
      }
    return false;
  }

 private:
  long key(double v) const { return static_cast<long>(std::floor(v / h_)); }
  std::vector<std::array<Point2, 3>> tris_;
  double h_;
  std::map<std::pair<long, long>, std::vector<std::size_t>> buckets_;
};

// Zero wrong answers, both ways: the checker is exact by design, so any disagreement with the
// raw triangles is a reading or union bug. The states are uniform and near the raw triangles'
// edges (where a lost wall would show).
TEST(UnionSoundness, CheckerAgreesWithTheRawTriangles) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  for (const int k : {0, 4, 7}) {
    const std::string path = dataFile("union/walls-" + std::to_string(k) + ".yaml");
    const std::vector<std::array<Point2, 3>> tris = rawTriangles(path);
    ASSERT_GT(tris.size(), 500u) << path;
    const RawTriangles truth(tris, 2.0);
    const World world = loadWorld(path);
    Robot robot;  // a 1.0 × 0.5 car about its centre
    const std::vector<Point2> car = {{-0.5, -0.25}, {0.5, -0.25}, {0.5, 0.25}, {-0.5, 0.25}};
    robot.shape = normalize({Polygon{car, {}}});
    const Box2 w = world.extent;
    const Box2 b{w.minX - 2, w.minY - 2, w.maxX + 2, w.maxY + 2};

    CspaceOptions o;
    o.cell = std::max(b.maxX - b.minX, b.maxY - b.minY) / 400.0;
    o.orientations = 72;
    o.storeOverlap = false;
    o.progress = false;
    auto grid = std::make_shared<const OverlapGrid>(buildOverlapGrid(world, robot, b, o));
    auto space = std::make_shared<ompl::base::SE2StateSpace>();
    space->setBounds(realVectorBounds(b));
    auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    auto checker = std::make_shared<GridValidityChecker>(si, grid, world, robot);
    si->setStateValidityChecker(checker);
    si->setup();

    std::mt19937_64 rng(99 + k);
    std::uniform_real_distribution<double> ux(b.minX, b.maxX), uy(b.minY, b.maxY), ut(-kPi, kPi),
        u01(0, 1);
    std::uniform_int_distribution<std::size_t> pick(0, tris.size() - 1);
    std::size_t checked = 0, free = 0, wrongValid = 0, wrongInvalid = 0, gridFree = 0,
                gridWrong = 0;
    ompl::base::ScopedState<ompl::base::SE2StateSpace> st(space);
    for (int i = 0; i < 40000; ++i) {
      double x, y;
      if (i % 2 == 0) {
        x = ux(rng), y = uy(rng);
      } else {  // within 0.6 m of a raw triangle's edge
        const auto& t = tris[pick(rng)];
        const double s = u01(rng), r = 0.6 * std::sqrt(u01(rng)), phi = 2 * kPi * u01(rng);
        x = t[0].x + s * (t[1].x - t[0].x) + r * std::cos(phi);
        y = t[0].y + s * (t[1].y - t[0].y) + r * std::sin(phi);
        if (x < b.minX || x > b.maxX || y < b.minY || y > b.maxY) continue;
      }
      const double th = ut(rng);
      std::vector<Point2> placed;
      for (const Point2& p : car)
        placed.push_back({x + std::cos(th) * p.x - std::sin(th) * p.y,
                          y + std::sin(th) * p.x + std::cos(th) * p.y});
      const bool collides = truth.touches(placed);
      st->setXY(x, y);
      st->setYaw(th);
      const bool valid = si->isValid(st.get());
      ++checked;
      free += !collides;
      wrongValid += valid && collides;
      wrongInvalid += !valid && !collides;
      if (grid->classify(x, y, th) == CellClass::Free) {
        ++gridFree;
        gridWrong += collides;
      }
    }
    EXPECT_EQ(wrongValid, 0u) << path;
    EXPECT_EQ(wrongInvalid, 0u) << path;
    EXPECT_EQ(gridWrong, 0u) << path;
    // Both verdicts occur often, so neither count above is vacuous.
    EXPECT_GT(free, checked / 10) << path;
    EXPECT_GT(checked - free, checked / 10) << path;
    EXPECT_GT(gridFree, checked / 10) << path;
    std::printf(
        "walls-%d: %zu states, %zu free by the raw triangles, %zu grid-free; wrong: %zu valid, %zu "
        "invalid\n",
        k, checked, free, gridFree, wrongValid, wrongInvalid);
  }
}

}  // namespace
}  // namespace dmg
