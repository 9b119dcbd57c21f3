// Polygon worlds, robot files, COLLADA meshes (OMPL.app's format, files written here) and the
// geometry digest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectErrorNaming;
using test::scratchDir;
using test::writeFile;

// ---- polygon worlds ------------------------------------------------------------------------

TEST(PolygonWorld, UnionHolesAndExtent) {
  const std::string dir = scratchDir();
  const World w = loadWorld(writeFile(dir, "w.yaml",
                                      "polygons:\n"
                                      "  - outer: [[0, 0], [2, 0], [2, 2], [0, 2]]\n"
                                      "  - outer: [[3, 3], [1, 3], [1, 1], [3, 1]]  # clockwise\n"
                                      "  - outer: [[10, 0], [14, 0], [14, 4], [10, 4]]\n"
                                      "    holes: [[[11, 1], [13, 1], [13, 3], [11, 3]]]\n"));
  EXPECT_NEAR(area(w.obstacles), 7.0 + 12.0, 1e-12);
  EXPECT_EQ(w.obstacles.size(), 2u);  // the overlapping squares became one
  EXPECT_TRUE(covers(w.obstacles, {2.5, 2.5}));
  EXPECT_FALSE(covers(w.obstacles, {12, 2}));  // in the hole
  EXPECT_TRUE(covers(w.obstacles, {10.5, 2}));
  EXPECT_DOUBLE_EQ(w.extent.minX, 0);
  EXPECT_DOUBLE_EQ(w.extent.maxX, 14);
  EXPECT_DOUBLE_EQ(w.extent.maxY, 4);

  const World b = loadWorld(writeFile(dir, "b.yml",
                                      "name: boxed\nbounds: [-5, -6, 20, 21]\n"
                                      "polygons:\n  - outer: [[0, 0], [1, 0], [0, 1]]\n"));
  EXPECT_DOUBLE_EQ(b.extent.minX, -5);
  EXPECT_DOUBLE_EQ(b.extent.minY, -6);
  EXPECT_DOUBLE_EQ(b.extent.maxX, 20);
  EXPECT_DOUBLE_EQ(b.extent.maxY, 21);
  EXPECT_NEAR(area(b.obstacles), 0.5, 1e-12);
  // An empty world is fine when it says how big it is.
  EXPECT_TRUE(loadWorld(writeFile(dir, "e.yaml", "bounds: [0, 0, 1, 1]\npolygons: []\n"))
                  .obstacles.empty());
}

TEST(PolygonWorld, Errors) {
  const std::string dir = scratchDir();
  const auto bad = [&](const std::string& yaml, const std::vector<std::string>& parts) {
    const std::string path = writeFile(dir, "bad.yaml", yaml);
    std::vector<std::string> all = parts;
    all.push_back(path);
    expectErrorNaming([&] { loadWorld(path); }, all);
  };
  bad("polygons: 3\n", {"'polygons'", "line 1", "list"});
  bad("polygons:\n  - outer: [[0, 0], [1, 0]]\n", {"'polygons[0].outer'", "line 2", "at least 3"});
  bad("polygons:\n  - outer: [[0, 0], [1, 0], [1, 1]]\n  - outer: [[0, 0], [1, 0], [x, 1]]\n",
      {"'polygons[1].outer[2][0]'", "line 3", "'x'"});
  bad("polygons:\n  - outer: [[0, 0], [1, 0], [1, .inf]]\n",
      {"'polygons[0].outer[2][1]'", "finite"});
  bad("polygons:\n  - outer: [[0, 0], [1, 0, 2], [1, 1]]\n", {"'polygons[0].outer[1]'", "[x, y]"});
  bad("polygons:\n  - inner: [[0, 0], [1, 0], [1, 1]]\n", {"'polygons[0].inner'", "unknown key"});
  bad("polygons:\n  - holes: []\n", {"'outer'", "missing"});
  bad("polygons:\n  - outer: [[0, 0], [1, 0], [1, 1]]\n    holes: [[0, 0]]\n",
      {"'polygons[0].holes[0]'", "at least 3"});
  bad("polygons: []\n", {"'bounds'", "no obstacles"});
  bad("polygons: []\nbounds: [0, 0, 1]\n", {"'bounds'", "line 2", "[min_x, min_y, max_x, max_y]"});
  bad("polygons: []\nbounds: [0, 0, -1, 1]\n", {"'bounds'", "min_x < max_x"});
  bad("polygons: []\nbounds: [0, 0, 1, 1]\ncolour: red\n", {"'colour'", "unknown key"});
  expectErrorNaming([&] { loadWorld(dir + "/missing.yaml"); },
                    {dir + "/missing.yaml", "cannot open"});
  expectErrorNaming([&] { loadWorld(writeFile(dir, "w.txt", "x")); }, {"w.txt", ".yaml", ".dae"});
}

// ---- robot files ---------------------------------------------------------------------------

TEST(RobotFile, PolygonCircleEllipse) {
  const std::string dir = scratchDir();
  const Robot l = loadRobot(writeFile(dir, "l.yaml",
                                      "name: ell\ntype: polygon\n"
                                      "points: [[-0.5, -0.3], [0.5, -0.3], [0.5, -0.05], "
                                      "[-0.25, -0.05], [-0.25, 0.3], [-0.5, 0.3]]\n"));
  EXPECT_EQ(l.name, "ell");
  EXPECT_EQ(l.source, dir + "/l.yaml");
  EXPECT_NEAR(area(l.shape), 1.0 * 0.25 + 0.25 * 0.35, 1e-12);
  EXPECT_FALSE(covers(l.shape, {0.2, 0.1}));  // the notch of the L
  EXPECT_TRUE(covers(l.shape, {-0.4, 0.2}));

  const Robot c = loadRobot(writeFile(dir, "disc.yaml", "type: circle\nradius: 2\n"));
  EXPECT_EQ(c.name, "disc");  // the file's stem
  const double k = 1 / std::cos(M_PI / kCircleVertices);
  EXPECT_GE(area(c.shape), M_PI * 4);
  EXPECT_LE(area(c.shape), M_PI * 4 * k * k);
  EXPECT_TRUE(covers(c.shape, {2.0, 0.0}));  // circumscribed: the circle is inside

  const Robot e = loadRobot(writeFile(dir, "e.yaml", "type: ellipse\na: 2\nb: 0.5\n"));
  EXPECT_GE(area(e.shape), M_PI * 1.0);
  EXPECT_LE(area(e.shape), M_PI * 1.0 * k * k);
  const Box2 b = bounds(e.shape);
  // Contains the ellipse, hugging it within a fraction of a percent.
  EXPECT_GE(b.maxX, 2.0);
  EXPECT_LE(b.maxX, 2.0 * 1.001);
  EXPECT_GE(b.maxY, 0.5);
  EXPECT_LE(b.maxY, 0.5 * 1.001);
}

TEST(RobotFile, Errors) {
  const std::string dir = scratchDir();
  const auto bad = [&](const std::string& yaml, const std::vector<std::string>& parts) {
    const std::string path = writeFile(dir, "bad.yaml", yaml);
    std::vector<std::string> all = parts;
    all.push_back(path);
    expectErrorNaming([&] { loadRobot(path); }, all);
  };
  bad("radius: 1\n", {"'type'", "missing", "polygon, circle or ellipse"});
  bad("type: triangle\n", {"'type'", "line 1", "'triangle'"});
  bad("type: circle\nradius: -1\n", {"'radius'", "line 2", "> 0"});
  bad("type: circle\n", {"'radius'", "missing"});
  bad("type: ellipse\na: 1\nb: zero\n", {"'b'", "line 3", "'zero'"});
  bad("type: polygon\npoints: [[0, 0], [1, 1]]\n", {"'points'", "at least 3"});
  bad("type: polygon\npoints: [[0, 0], [1, 0], [1, 1]]\nradius: 1\n", {"'radius'", "unknown key"});
  bad("type: polygon\npoints: [[0, 0], [1, 0], [2, 0]]\n", {"'points'", "positive area"});
  bad("- 1\n- 2\n", {"expected a robot mapping"});
  expectErrorNaming([&] { loadRobot(dir + "/none.yaml"); }, {dir + "/none.yaml", "cannot open"});
  expectErrorNaming([&] { loadRobot(writeFile(dir, "r.stl", "x")); }, {"r.stl", ".yaml", ".dae"});
}

// ---- COLLADA meshes ------------------------------------------------------------------------

/// A COLLADA 1.4.1 file the way SketchUp writes OMPL.app's meshes: a prism over a convex
/// outline in the file's x–z plane, extruded along y by `thickness`, Z_UP, every face twice
/// (both windings), optional per-face normals at a second offset, and scene nodes that place
/// the geometry with a <matrix> — directly or through <instance_node> into <library_nodes>.
struct DaeWriter {
  std::vector<std::pair<double, double>> outline;  // (x, z), convex, counter-clockwise
  double thickness = 7.874;
  bool normals = true;
  bool sideWallsOnly = false;
  std::vector<std::string> matrices;  // one scene node per matrix (16 numbers, row-major)
  bool viaInstanceNode = true;
  std::string unitMeter = "1";

  std::string str() const {
    const std::size_t n = outline.size();
    std::ostringstream pos, nor, p;
    for (double y : {0.0, thickness})
      for (const auto& [x, z] : outline) pos << x << ' ' << y << ' ' << z << ' ';
    // normals: 0 = -y (bottom), 1 = +y (top), 2 = side (roughly outward, not used by us)
    nor << "0 -1 0 0 1 0 1 0 0 -1 0 0 0 -1 0 0 1 0";
    std::size_t triangles = 0;
    const auto tri = [&](std::size_t a, std::size_t b, std::size_t c, int na, int nb) {
      for (std::size_t v : {a, b, c}) p << v << ' ' << (normals ? std::to_string(na) + " " : "");
      for (std::size_t v : {a, c, b}) p << v << ' ' << (normals ? std::to_string(nb) + " " : "");
      triangles += 2;
    };
    if (!sideWallsOnly)
      for (std::size_t i = 1; i + 1 < n; ++i) {
        tri(0, i, i + 1, 0, 1);          // bottom, both sides
        tri(n, n + i, n + i + 1, 1, 0);  // top, both sides
      }
    for (std::size_t i = 0; i < n; ++i) {  // side walls: zero area in the plane
      const std::size_t j = (i + 1) % n;
      tri(i, j, n + j, 2, 3);
      tri(i, n + j, n + i, 2, 3);
    }
    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "  <asset><unit meter=\""
      << unitMeter
      << "\"/><up_axis>Z_UP</up_axis></asset>\n"
         "  <library_geometries><geometry id=\"g\"><mesh>\n"
         "    <source id=\"pos\"><float_array id=\"pa\" count=\""
      << 6 * n << "\">" << pos.str()
      << "</float_array>\n"
         "      <technique_common><accessor source=\"#pa\" count=\""
      << 2 * n
      << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
         "    <source id=\"nor\"><float_array id=\"na\" count=\"18\">"
      << nor.str()
      << "</float_array>\n"
         "      <technique_common><accessor source=\"#na\" count=\"6\" stride=\"3\"><param "
         "name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" "
         "type=\"float\"/></accessor></technique_common></source>\n"
         "    <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
         "    <triangles count=\""
      << triangles
      << "\"><input semantic=\"VERTEX\" source=\"#v\" "
         "offset=\"0\"/>"
      << (normals ? "<input semantic=\"NORMAL\" source=\"#nor\" offset=\"1\"/>" : "") << "<p>"
      << p.str()
      << "</p></triangles>\n"
         "  </mesh></geometry></library_geometries>\n"
         "  <library_nodes><node id=\"shape\" name=\"shape\"><instance_geometry url=\"#g\"/>"
         "</node></library_nodes>\n"
         "  <library_visual_scenes><visual_scene id=\"scene\">\n";
    for (std::size_t i = 0; i < matrices.size(); ++i)
      s << "    <node id=\"n" << i << "\" name=\"n" << i << "\"><matrix>" << matrices[i]
        << "</matrix>"
        << (viaInstanceNode ? "<instance_node url=\"#shape\"/>" : "<instance_geometry url=\"#g\"/>")
        << "</node>\n";
    s << "  </visual_scene></library_visual_scenes>\n"
         "  <scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n";
    return s.str();
  }
};

std::string scaleTranslate(double s, double tx, double ty, double tz) {
  std::ostringstream m;
  m << s << " 0 0 " << tx << " 0 " << s << " 0 " << ty << " 0 0 " << s << " " << tz << " 0 0 0 1";
  return m.str();
}

// A trapezoid in x–z: its vertex mean (1.25, 1) is not its area centroid, so the reference
// point rule is really tested.
const std::vector<std::pair<double, double>> kTrapezoid = {{0, 0}, {4, 0}, {1, 2}, {0, 2}};

TEST(Collada, WorldIsTheXZOutlineAfterNodeTransforms) {
  const std::string dir = scratchDir();
  DaeWriter dae;
  dae.outline = kTrapezoid;
  dae.matrices = {scaleTranslate(100, 0, 0, 0), scaleTranslate(100, 1000, 55, 0)};
  const World w = loadWorld(writeFile(dir, "world_planar_env.dae", dae.str()));
  // Two instances of the trapezoid (area 5) scaled by 100: X = 100 x + tx, Y = 100 z.
  EXPECT_NEAR(area(w.obstacles), 2 * 5 * 1e4, 1e-6);
  EXPECT_EQ(w.obstacles.size(), 2u);
  EXPECT_NEAR(w.extent.minX, 0, 1e-9);
  EXPECT_NEAR(w.extent.maxX, 1400, 1e-9);
  EXPECT_NEAR(w.extent.minY, 0, 1e-9);
  EXPECT_NEAR(w.extent.maxY, 200, 1e-9);          // the file's z (the extrusion along y is dropped)
  EXPECT_TRUE(covers(w.obstacles, {50, 150}));    // near the (0, 2) corner
  EXPECT_FALSE(covers(w.obstacles, {300, 150}));  // beyond the slanted side
  EXPECT_TRUE(covers(w.obstacles, {1050, 150}));
  EXPECT_EQ(w.source, dir + "/world_planar_env.dae");

  // The same through <instance_geometry> and without normals: the same outline.
  dae.viaInstanceNode = false;
  dae.normals = false;
  const World v = loadWorld(writeFile(dir, "plain.dae", dae.str()));
  EXPECT_NEAR(area(v.obstacles), 2 * 5 * 1e4, 1e-6);

  // Assimp applies <unit meter> (a file in inches says 0.0254): everything scales by it.
  dae.unitMeter = "0.0254";
  const World inch = loadWorld(writeFile(dir, "inch.dae", dae.str()));
  EXPECT_NEAR(area(inch.obstacles), 2 * 5 * 1e4 * 0.0254 * 0.0254, 1e-3);
  EXPECT_NEAR(inch.extent.maxY, 200 * 0.0254, 1e-4);
}

TEST(Collada, RobotReferencePointIsTheMeanOfImportedVertices) {
  const std::string dir = scratchDir();
  DaeWriter dae;
  dae.outline = kTrapezoid;
  dae.normals = false;  // one imported vertex per distinct position: 8, mean (1.25, *, 1)
  dae.matrices = {scaleTranslate(100, 5, 7, -3)};
  const Robot r = loadRobot(writeFile(dir, "car_robot.dae", dae.str()));
  EXPECT_EQ(r.name, "car_robot");
  // Planar X = 100 x + 5, Y = 100 z - 3; reference (130, 97) moved to the origin.
  EXPECT_NEAR(area(r.shape), 5e4, 1e-6);
  const Box2 b = bounds(r.shape);
  EXPECT_NEAR(b.minX, 5 - 130, 1e-4);
  EXPECT_NEAR(b.maxX, 405 - 130, 1e-4);
  EXPECT_NEAR(b.minY, -3 - 97, 1e-4);
  EXPECT_NEAR(b.maxY, 197 - 97, 1e-4);
}

TEST(Collada, TrianglesIn3DAfterTheTransforms) {
  const std::string dir = scratchDir();
  DaeWriter dae;
  dae.outline = kTrapezoid;
  dae.normals = false;
  dae.matrices = {scaleTranslate(100, 5, 7, -3)};
  const std::string path = writeFile(dir, "car_robot.dae", dae.str());
  const TriangleMesh mesh = loadColladaTriangles(path);
  // The writer's triangles: caps (2 fans of 2 triangles, both sides) and walls (4 edges,
  // 2 triangles, both sides): 8 + 16.
  EXPECT_EQ(mesh.triangles.size(), 24u);
  // File (x, y, z) -> node (100x + 5, 100y + 7, 100z - 3) -> Z_UP (X, Z, -Y).
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, sx = 0, sy = 0;
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  for (const auto& v : mesh.vertices) sx += v[0], sy += v[1];
  EXPECT_NEAR(lo[0], 5, 1e-4);
  EXPECT_NEAR(hi[0], 405, 1e-4);
  EXPECT_NEAR(lo[1], -3, 1e-4);
  EXPECT_NEAR(hi[1], 197, 1e-4);
  EXPECT_NEAR(hi[2], -7, 1e-4);
  EXPECT_NEAR(lo[2], -7 - 100 * dae.thickness, 1e-3);
  // The same vertices as the robot's reference point (its mean): 8 distinct, (130, 97).
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_NEAR(sx / 8, 130, 1e-4);
  EXPECT_NEAR(sy / 8, 97, 1e-4);
}

TEST(Collada, Errors) {
  const std::string dir = scratchDir();
  expectErrorNaming([&] { loadWorld(dir + "/gone.dae"); }, {dir + "/gone.dae", "COLLADA"});
  expectErrorNaming([&] { loadRobot(writeFile(dir, "junk.dae", "<COLLADA><oops")); },
                    {dir + "/junk.dae", "cannot read COLLADA"});
  DaeWriter walls;
  walls.outline = kTrapezoid;
  walls.sideWallsOnly = true;
  walls.matrices = {scaleTranslate(1, 0, 0, 0)};
  expectErrorNaming([&] { loadWorld(writeFile(dir, "walls.dae", walls.str())); },
                    {dir + "/walls.dae", "triangles", "non-zero area"});
}

// ---- digest --------------------------------------------------------------------------------

TEST(GeometryDigest, BitExactAndStable) {
  PolygonSet a = {Polygon{{{0, 0}, {1, 0}, {1, 1}}, {}},
                  Polygon{{{2, 0}, {5, 0}, {5, 3}, {2, 3}}, {{{3, 1}, {3, 2}, {4, 2}, {4, 1}}}}};
  const auto d = geometryDigest(a);
  EXPECT_EQ(d, geometryDigest(a));
  // A fixed value: the digest goes into grid files and must not drift between builds.
  EXPECT_EQ(d, 0x4f8440588ab788e8ull) << std::hex << d;
  PolygonSet b = a;
  b[1].holes[0][2].x = std::nextafter(4.0, 5.0);
  EXPECT_NE(geometryDigest(b), d);
  PolygonSet c = {a[1], a[0]};
  EXPECT_NE(geometryDigest(c), d);
  PolygonSet e = a;
  e[1].holes.clear();
  e[1].outer.insert(e[1].outer.end(), a[1].holes[0].begin(), a[1].holes[0].end());
  EXPECT_NE(geometryDigest(e), d);  // ring sizes count, not just the coordinate stream
  EXPECT_NE(geometryDigest({}), geometryDigest({Polygon{}}));
}

}  // namespace
}  // namespace dmg
