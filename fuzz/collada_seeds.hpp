// Grammar-aware seeds for the COLLADA harness: instance graphs that a mutating fuzzer would
// take a long time to build from the mesh files of fuzz/corpus/collada. Assimp follows every
// <instance_node url="#id"> recursively and copies the node's meshes once per path through
// the graph, so
//  * a cycle (a node that instances itself, or a -> b -> a, a -> b -> c -> a) recurses until
//    the stack is gone, and
//  * a chain of nodes that each instance the previous one twice (or three times) reaches
//    2^k (3^k) copies of one triangle from a file of a few KB.
// The seeds also name ids that do not exist and cycles that hang below a legal node, so that
// the refusal has to look at the whole graph, not only at the scene's roots. Every seed is
// written in three lengths (size % 3 picks loadWorld, loadRobot or loadColladaTriangles in
// fuzz_collada.cpp), each under the harness's -max_len of 8192 bytes.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace dmg::fuzz {

/// One triangle in the plane z = 0, the geometry every node below instances.
inline std::string colladaTriangleGeometry() {
  return "<library_geometries><geometry id=\"g\"><mesh>\n"
         "<source id=\"pos\"><float_array id=\"pa\" count=\"9\">0 0 0 1 0 0 0 1 0</float_array>\n"
         "<technique_common><accessor source=\"#pa\" count=\"3\" stride=\"3\"><param name=\"X\" "
         "type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>"
         "</accessor></technique_common></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
         "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 "
         "2</p>"
         "</triangles>\n</mesh></geometry></library_geometries>\n";
}

/// A whole document: the triangle, `libraryNodes` inside <library_nodes> (none when empty)
/// and `sceneNodes` inside the visual scene.
inline std::string colladaDocument(const std::string& libraryNodes, const std::string& sceneNodes) {
  std::string s =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n";
  s += colladaTriangleGeometry();
  if (!libraryNodes.empty()) s += "<library_nodes>\n" + libraryNodes + "</library_nodes>\n";
  s += "<library_visual_scenes><visual_scene id=\"s\">\n" + sceneNodes +
       "</visual_scene></library_visual_scenes>\n"
       "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  return s;
}

/// <node id="id"> with the triangle when `geometry`, and one <instance_node> per url.
inline std::string colladaNode(const std::string& id, bool geometry,
                               const std::vector<std::string>& urls) {
  std::string s = "<node id=\"" + id + "\" name=\"" + id + "\">";
  if (geometry) s += "<instance_geometry url=\"#g\"/>";
  for (const std::string& u : urls) s += "<instance_node url=\"" + u + "\"/>";
  return s + "</node>\n";
}

/// A scene root that instances `url`.
inline std::string colladaRoot(const std::string& url) { return colladaNode("root", false, {url}); }

/// n0 holds the triangle; n(i+1) instances n(i) `fanOut` times; the scene instances n(depth):
/// fanOut^depth triangles.
inline std::string colladaFanOut(int depth, int fanOut) {
  std::string nodes = colladaNode("n0", true, {});
  for (int i = 1; i <= depth; ++i)
    nodes += colladaNode(
        "n" + std::to_string(i), false,
        std::vector<std::string>(static_cast<std::size_t>(fanOut), "#n" + std::to_string(i - 1)));
  return colladaDocument(nodes, colladaRoot("#n" + std::to_string(depth)));
}

/// The seeds, by file stem.
inline std::vector<std::pair<std::string, std::string>> colladaGraphSeeds() {
  std::vector<std::pair<std::string, std::string>> seeds;
  const auto add = [&](const std::string& name, const std::string& text) {
    seeds.emplace_back(name, text);
  };
  // A legal graph (a node instanced twice, a chain of three): what must keep loading.
  add("graph-shared",
      colladaDocument(colladaNode("a", true, {}) + colladaNode("b", false, {"#a", "#a"}),
                      colladaRoot("#b") + colladaRoot("#a")));
  // Cycles through <library_nodes>.
  add("cycle-self", colladaDocument(colladaNode("a", true, {"#a"}), colladaRoot("#a")));
  add("cycle-2", colladaDocument(colladaNode("a", true, {"#b"}) + colladaNode("b", false, {"#a"}),
                                 colladaRoot("#a")));
  add("cycle-3", colladaDocument(colladaNode("a", true, {"#b"}) + colladaNode("b", false, {"#c"}) +
                                     colladaNode("c", false, {"#a"}),
                                 colladaRoot("#a")));
  // A cycle that only a legal node leads to, and one that no scene root reaches.
  add("cycle-below",
      colladaDocument(colladaNode("a", true, {"#b"}) + colladaNode("b", false, {"#c"}) +
                          colladaNode("c", false, {"#b"}),
                      colladaRoot("#a")));
  add("cycle-unreached",
      colladaDocument(colladaNode("a", true, {}) + colladaNode("x", false, {"#y"}) +
                          colladaNode("y", false, {"#x"}),
                      colladaRoot("#a")));
  // A cycle among the scene's own nodes (Assimp looks ids up in the scene too).
  add("cycle-scene",
      colladaDocument("", colladaNode("p", true, {"#q"}) + colladaNode("q", false, {"#p"})));
  add("cycle-nested", colladaDocument(colladaNode("a", true, {}),
                                      "<node id=\"outer\"><instance_geometry url=\"#g\"/>" +
                                          colladaNode("inner", false, {"#outer"}) + "</node>\n"));
  // Assimp also finds a node by its name: a cycle of nodes that have names only, and an id
  // that is another node's name.
  add("cycle-by-name",
      colladaDocument("",
                      "<node name=\"p\"><instance_geometry url=\"#g\"/><instance_node url=\"#q\"/>"
                      "</node>\n<node name=\"q\"><instance_node url=\"#p\"/></node>\n"));
  add("id-is-a-name",
      colladaDocument(colladaNode("a", true, {}) +
                          "<node id=\"b\" name=\"a\"><instance_node url=\"#a\"/></node>\n",
                      colladaRoot("#b")));
  // Missing and malformed targets.
  add("missing-id", colladaDocument(colladaNode("a", true, {"#nowhere"}), colladaRoot("#a")));
  add("missing-root", colladaDocument(colladaNode("a", true, {}), colladaRoot("#nowhere")));
  add("empty-url", colladaDocument(colladaNode("a", true, {"", "#"}), colladaRoot("#a")));
  add("url-without-hash", colladaDocument(colladaNode("a", true, {"a"}), colladaRoot("#a")));
  add("missing-geometry",
      colladaDocument("<node id=\"a\"><instance_geometry url=\"#none\"/></node>\n",
                      colladaRoot("#a")));
  // Fan-out: 2^k and 3^k copies of the triangle from a few KB.
  add("fanout-2-10", colladaFanOut(10, 2));  // 1024: a legal size
  add("fanout-2-24", colladaFanOut(24, 2));  // 16.8 M triangles
  add("fanout-2-40", colladaFanOut(40, 2));  // 1.1e12
  add("fanout-3-16", colladaFanOut(16, 3));  // 43 M
  add("fanout-16-8", colladaFanOut(8, 16));  // 4.3e9
  return seeds;
}

/// Writes every seed to `dir` three times, padded so that the sizes are 0, 1 and 2 mod 3.
inline void writeColladaSeeds(const std::string& dir) {
  for (const auto& [name, text] : colladaGraphSeeds()) {
    for (int pad = 0; pad < 3; ++pad) {
      std::string t = text;
      while (t.size() % 3 != static_cast<std::size_t>(pad)) t += '\n';
      std::ofstream(dir + "/" + name + "-" + std::to_string(pad) + ".dae", std::ios::binary) << t;
    }
  }
}

}  // namespace dmg::fuzz
