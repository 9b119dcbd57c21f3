// COLLADA scene graphs resolved before Assimp sees them (src/io/detail/collada_check.hpp):
// <instance_node> cycles, references to nothing, and fan-outs whose expanded tree is too big
// are refused with the file, the nodes and the counts; legal instancing is read as Assimp
// expands it. Every file is generated here, a few KB each.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "io/detail/collada_check.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectErrorNaming;
using test::scratchDir;
using test::writeFile;

/// A Z_UP COLLADA file with one geometry "tri", the triangle (0,0,0) (1,0,0) (0,0,1) in the
/// file's x–z plane (the planar X–Y plane, X = x, Y = z), whose area is 1/2; `body` holds
/// the libraries of nodes and scenes, one element per line so that the tests know the lines.
/// The geometry takes lines 1–9, so `body` starts on line 10.
std::string dae(
    const std::string& body,
    const std::string& scene = "<scene><instance_visual_scene url=\"#scene\"/></scene>\n") {
  return "<?xml version=\"1.0\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset><up_axis>Z_UP</up_axis></asset>\n"
         "<library_geometries><geometry id=\"tri\"><mesh>\n"
         "<source id=\"pos\"><float_array id=\"pa\" count=\"9\">0 0 0 1 0 0 0 0 1</float_array>\n"
         "<technique_common><accessor source=\"#pa\" count=\"3\" stride=\"3\"><param name=\"X\" "
         "type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>"
         "</accessor></technique_common></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
         "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 "
         "2</p>"
         "</triangles>\n"
         "</mesh></geometry></library_geometries>\n" +
         body + scene + "</COLLADA>\n";
}

/// A visual scene "scene" holding `nodes` (lines of <node> elements).
std::string visualScene(const std::string& nodes) {
  return "<library_visual_scenes><visual_scene id=\"scene\">\n" + nodes +
         "</visual_scene></library_visual_scenes>\n";
}

/// Expects every reader of COLLADA (world, robot, 3-D triangles, the check itself) to refuse
/// the file with a message naming the file and `parts`.
void expectRefusedByEveryReader(const std::string& path, std::vector<std::string> parts) {
  parts.insert(parts.begin(), path);
  expectErrorNaming([&] { detail::checkColladaFile(path); }, parts);
  expectErrorNaming([&] { loadWorld(path); }, parts);
  expectErrorNaming([&] { loadRobot(path); }, parts);
  expectErrorNaming([&] { loadColladaTriangles(path); }, parts);
}

// ---- cycles (each crashed Assimp 5.2.5 with SIGSEGV: endless recursion) -------------------

TEST(ColladaInstances, ANodeInstancingItselfIsRefused) {
  const std::string dir = scratchDir();
  const std::string path =
      writeFile(dir, "self.dae",
                dae(visualScene("<node id=\"a\" name=\"A\"><instance_geometry url=\"#tri\"/>"
                                "<instance_node url=\"#a\"/></node>\n")));
  expectRefusedByEveryReader(
      path, {"<instance_node> cycle",
             "<node id=\"a\" name=\"A\"> (line 11) instances <node id=\"a\"", "acyclic"});
}

TEST(ColladaInstances, TwoNodesInstancingEachOtherAreRefused) {
  const std::string dir = scratchDir();
  // p sits in the visual scene (found by Assimp's search of the scene), q in the library.
  const std::string path =
      writeFile(dir, "two.dae",
                dae("<library_nodes>\n"
                    "<node id=\"q\"><instance_node url=\"#p\"/></node>\n"
                    "</library_nodes>\n" +
                    visualScene("<node id=\"p\"><instance_node url=\"#q\"/></node>\n")));
  expectRefusedByEveryReader(path, {"<instance_node> cycle", "<node id=\"q\"> (line 11)",
                                    "<node id=\"p\"> (line 14)", " instances "});
}

TEST(ColladaInstances, AThreeCycleThroughLibraryNodesIsRefused) {
  const std::string dir = scratchDir();
  const std::string path = writeFile(
      dir, "three.dae",
      dae("<library_nodes>\n"
          "<node id=\"a\"><instance_node url=\"#b\"/></node>\n"
          "<node id=\"b\"><instance_node url=\"#c\"/></node>\n"
          "<node id=\"c\"><instance_geometry url=\"#tri\"/><instance_node url=\"#a\"/></node>\n"
          "</library_nodes>\n" +
          visualScene("<node id=\"root\"><instance_node url=\"#a\"/></node>\n")));
  expectRefusedByEveryReader(
      path, {"<instance_node> cycle: <node id=\"a\"> (line 11) instances <node id=\"b\"> (line 12) "
             "instances <node id=\"c\"> (line 13) instances <node id=\"a\"> (line 11)"});
}

TEST(ColladaInstances, CyclesThroughNestingOrTheVisualSceneAreRefused) {
  const std::string dir = scratchDir();
  // A library node whose nested child instances it back.
  const std::string nested = writeFile(
      dir, "nested.dae",
      dae("<library_nodes>\n"
          "<node id=\"outer\"><node id=\"inner\"><instance_node url=\"#outer\"/></node></node>\n"
          "</library_nodes>\n" +
          visualScene("<node id=\"r\"><instance_node url=\"#inner\"/></node>\n")));
  // `inner` is nested in a library node, so Assimp's search (of the scene) does not find it.
  expectErrorNaming([&] { loadWorld(nested); }, {nested, "'#inner' names no <node>",
                                                 "<instance_node url=\"#inner\"> (line 14)"});
  const std::string nested2 = writeFile(
      dir, "nested2.dae",
      dae("<library_nodes>\n"
          "<node id=\"outer\"><node id=\"inner\"><instance_node url=\"#outer\"/></node></node>\n"
          "</library_nodes>\n" +
          visualScene("<node id=\"r\"><instance_node url=\"#outer\"/></node>\n")));
  expectRefusedByEveryReader(nested2, {"<node id=\"outer\"> (line 11) contains <node id=\"inner\"> "
                                       "(line 11) instances <node id=\"outer\">"});
  // A node instancing the visual scene that holds it (Assimp's library holds visual scenes).
  const std::string scene =
      writeFile(dir, "scene.dae",
                dae(visualScene("<node id=\"n\"><instance_geometry url=\"#tri\"/>"
                                "<instance_node url=\"#scene\"/></node>\n")));
  expectRefusedByEveryReader(scene,
                             {"<visual_scene id=\"scene\"> (line 10) contains <node id=\"n\"> "
                              "(line 11) instances <visual_scene id=\"scene\">"});
}

TEST(ColladaInstances, ControllersReadingEachOtherAreRefused) {
  // Assimp 5.2.5 follows the chain of controllers forever (measured: killed after 10 s).
  const std::string dir = scratchDir();
  const std::string path =
      writeFile(dir, "controllers.dae",
                dae("<library_controllers>\n"
                    "<controller id=\"c1\"><skin source=\"#c2\"/></controller>\n"
                    "<controller id=\"c2\"><skin source=\"#c1\"/></controller>\n"
                    "</library_controllers>\n" +
                    visualScene("<node id=\"n\"><instance_geometry url=\"#tri\"/></node>\n")));
  expectRefusedByEveryReader(path,
                             {"controllers read each other in a cycle", "'c1' -> 'c2' -> 'c1'"});
}

// ---- references to nothing (Assimp leaves the part out: a silently smaller shape) ----------

TEST(ColladaInstances, ReferencesToNothingAreRefused) {
  const std::string dir = scratchDir();
  const std::string missing =
      writeFile(dir, "missing.dae",
                dae(visualScene("<node id=\"n\"><instance_geometry url=\"#tri\"/></node>\n"
                                "<node id=\"m\"><instance_node url=\"#nowhere\"/></node>\n")));
  expectRefusedByEveryReader(
      missing, {"<instance_node url=\"#nowhere\"> (line 12)", "'#nowhere' names no <node>"});
  const std::string external =
      writeFile(dir, "external.dae",
                dae(visualScene("<node id=\"n\"><instance_node url=\"other.dae#n\"/></node>\n")));
  expectRefusedByEveryReader(external, {"(line 11)",
                                        "attribute 'url': expected '#id' of a <node> in "
                                        "this file, got 'other.dae#n'"});
  const std::string geometry =
      writeFile(dir, "geometry.dae",
                dae(visualScene("<node id=\"n\"><instance_geometry url=\"#tri\"/>"
                                "<instance_geometry url=\"#gone\"/></node>\n")));
  expectRefusedByEveryReader(
      geometry, {"<instance_geometry url=\"#gone\"> (line 11)", "'#gone' names no <geometry>"});
  const std::string noScene =
      writeFile(dir, "noscene.dae",
                dae(visualScene("<node id=\"n\"><instance_geometry url=\"#tri\"/></node>\n"), ""));
  expectRefusedByEveryReader(noScene, {"<scene>: missing"});
  const std::string wrongScene =
      writeFile(dir, "wrongscene.dae",
                dae(visualScene("<node id=\"n\"><instance_geometry url=\"#tri\"/></node>\n"),
                    "<scene><instance_visual_scene url=\"#elsewhere\"/></scene>\n"));
  expectRefusedByEveryReader(wrongScene, {"<instance_visual_scene url=\"#elsewhere\"> (line 13)",
                                          "expected '#id' of a <visual_scene>"});
}

// ---- fan-outs --------------------------------------------------------------------------

/// Library nodes L0 … L(levels−1), each placing L(k+1) twice, side by side along x (the copy
/// of level k shifted by 2^(k+1)), and L(levels) placing `geometry`; the scene places L0.
/// So 2^levels copies of the geometry, the copy numbered b = Σ b_k 2^k shifted by 2b in x.
std::string fanOut(int levels, const std::string& geometry = "#tri") {
  std::ostringstream s;
  s << "<library_nodes>\n";
  for (int k = 0; k < levels; ++k)
    s << "<node id=\"L" << k << "\"><node><instance_node url=\"#L" << k + 1
      << "\"/></node><node><translate>" << (2 << k) << " 0 0</translate><instance_node url=\"#L"
      << k + 1 << "\"/></node></node>\n";
  s << "<node id=\"L" << levels << "\"><instance_geometry url=\"" << geometry << "\"/></node>\n";
  s << "</library_nodes>\n";
  return s.str() + visualScene("<node id=\"top\"><instance_node url=\"#L0\"/></node>\n");
}

TEST(ColladaInstances, ALegalFanOutIsReadAsItsCopies) {
  const std::string dir = scratchDir();
  const std::string path = writeFile(dir, "fan8.dae", dae(fanOut(3)));
  // 2^3 = 8 disjoint copies of a triangle of area 1/2.
  const World world = loadWorld(path);
  EXPECT_NEAR(area(world.obstacles), 8 * 0.5, 1e-12);
  EXPECT_EQ(world.obstacles.size(), 8u);
  const Robot robot = loadRobot(path);
  EXPECT_NEAR(area(robot.shape), 8 * 0.5, 1e-12);

  const TriangleMesh mesh = loadColladaTriangles(path);
  ASSERT_EQ(mesh.triangles.size(), 8u);
  double total = 0;
  std::set<long> shifts;
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    const auto& b = mesh.vertices[t[1]];
    const auto& c = mesh.vertices[t[2]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    total += 0.5 * std::sqrt(std::pow(uy * vz - uz * vy, 2) + std::pow(uz * vx - ux * vz, 2) +
                             std::pow(ux * vy - uy * vx, 2));
    shifts.insert(std::lround(std::min({a[0], b[0], c[0]})));
  }
  EXPECT_NEAR(total, 8 * 0.5, 1e-12);
  EXPECT_EQ(shifts, (std::set<long>{0, 2, 4, 6, 8, 10, 12, 14}));  // every copy, each once
}

TEST(ColladaInstances, InstancesFoundByNameInTheSceneAreCopies) {
  // Assimp's fallback: an id not in the library is searched by id or name in the scene.
  const std::string dir = scratchDir();
  const std::string path = writeFile(
      dir, "byname.dae",
      dae(visualScene(
          "<node id=\"a\"><node name=\"B\"><instance_geometry url=\"#tri\"/></node></node>\n"
          "<node id=\"c\"><translate>3 0 0</translate><instance_node url=\"#B\"/></node>\n")));
  EXPECT_EQ(loadColladaTriangles(path).triangles.size(), 2u);
  EXPECT_NEAR(area(loadWorld(path).obstacles), 2 * 0.5, 1e-12);
}

TEST(ColladaInstances, AnExponentialFanOutIsRefusedWithItsCount) {
  const std::string dir = scratchDir();
  // Node k instances node k + 1 twice, 26 levels: 2^26 copies of one triangle in a 3 KB file
  // (Assimp 5.2.5 reached 8 GB, then threw std::bad_alloc).
  std::ostringstream body;
  body << "<library_nodes>\n";
  for (int k = 0; k < 26; ++k)
    body << "<node id=\"n" << k << "\"><instance_node url=\"#n" << k + 1
         << "\"/><instance_node url=\"#n" << k + 1 << "\"/></node>\n";
  body << "<node id=\"n26\"><instance_geometry url=\"#tri\"/></node>\n</library_nodes>\n";
  const std::string text =
      dae(body.str() + visualScene("<node id=\"top\"><instance_node url=\"#n0\"/></node>\n"));
  EXPECT_LT(text.size(), 3500u);
  const std::string path = writeFile(dir, "fan26.dae", text);
  // Nodes: the scene, top, and 2^k copies of n_k for k = 0 … 26; faces: 2^26 triangles.
  const std::uint64_t nodes = 2 + ((std::uint64_t{1} << 27) - 1);
  const std::uint64_t faces = std::uint64_t{1} << 26;
  expectRefusedByEveryReader(
      path,
      {"would build " + std::to_string(nodes) + " nodes",
       "holding " + std::to_string(faces) + " triangles and line segments",
       std::to_string(detail::kMaxColladaNodeInstances), std::to_string(detail::kMaxColladaFaces)});

  // 64 levels: 2^64 saturates, and is still refused rather than wrapped round to a small count.
  std::ostringstream huge;
  huge << "<library_nodes>\n";
  for (int k = 0; k < 70; ++k)
    huge << "<node id=\"n" << k << "\"><instance_node url=\"#n" << k + 1
         << "\"/><instance_node url=\"#n" << k + 1 << "\"/></node>\n";
  huge << "<node id=\"n70\"><instance_geometry url=\"#tri\"/></node>\n</library_nodes>\n";
  expectErrorNaming(
      [&] {
        detail::checkColladaText("huge.dae",
                                 dae(huge.str() + visualScene("<node><instance_node "
                                                              "url=\"#n0\"/></node>\n")));
      },
      {"huge.dae", "would build over 1.8e19 nodes"});
}

/// A geometry "soup" of `n` disjoint triangles in one <triangles>.
std::string soupGeometry(int n) {
  std::ostringstream pos, p;
  for (int t = 0; t < n; ++t) {
    pos << 2 * t << " 0 0 " << 2 * t + 1 << " 0 0 " << 2 * t << " 0 1 ";
    p << 3 * t << ' ' << 3 * t + 1 << ' ' << 3 * t + 2 << ' ';
  }
  std::ostringstream s;
  s << "<library_geometries><geometry id=\"soup\"><mesh>\n"
       "<source id=\"spos\"><float_array id=\"spa\" count=\""
    << 9 * n << "\">" << pos.str()
    << "</float_array><technique_common><accessor source=\"#spa\" count=\"" << 3 * n
    << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
       "<vertices id=\"sv\"><input semantic=\"POSITION\" source=\"#spos\"/></vertices>\n"
       "<triangles count=\""
    << n << "\"><input semantic=\"VERTEX\" source=\"#sv\" offset=\"0\"/><p>" << p.str()
    << "</p></triangles>\n</mesh></geometry></library_geometries>\n";
  return s.str();
}

TEST(ColladaInstances, TheFaceLimitCountsEveryInstance) {
  // 1000 triangles placed 2^levels times: the smallest fan-out over kMaxColladaFaces is
  // refused, the one of half as many copies (under the limit, and far under the node limit)
  // passes the check, so the count is neither short nor doubled.
  const int perGeometry = 1000;
  int levels = 0;
  while ((std::uint64_t{perGeometry} << levels) <= detail::kMaxColladaFaces) ++levels;
  ASSERT_LT(std::uint64_t{4} << levels, detail::kMaxColladaNodeInstances);
  const auto text = [&](int l) { return dae(soupGeometry(perGeometry) + fanOut(l, "#soup")); };
  expectErrorNaming([&] { detail::checkColladaText("many.dae", text(levels)); },
                    {"many.dae", "holding " + std::to_string(std::uint64_t{perGeometry} << levels) +
                                     " triangles and line segments"});
  EXPECT_NO_THROW(detail::checkColladaText("fewer.dae", text(levels - 1)));
}

TEST(ColladaInstances, InstanceChainsDeeperThanTheWalkAreRefused) {
  // A chain of 300 nodes, each instancing the next: not many nodes, but Assimp builds (and we
  // walk) the tree recursively.
  std::ostringstream body;
  body << "<library_nodes>\n";
  for (int k = 0; k < 300; ++k)
    body << "<node id=\"d" << k << "\"><instance_node url=\"#d" << k + 1 << "\"/></node>\n";
  body << "<node id=\"d300\"><instance_geometry url=\"#tri\"/></node>\n</library_nodes>\n";
  expectErrorNaming(
      [&] {
        detail::checkColladaText("deep.dae",
                                 dae(body.str() + visualScene("<node><instance_node "
                                                              "url=\"#d0\"/></node>\n")));
      },
      {"deep.dae", "<node id=\"d255\"> (line 266)", "at most 256 deep", "at depth 257"});
}

}  // namespace
}  // namespace dmg
