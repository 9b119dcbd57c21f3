// COLLADA files checked as XML before Assimp reads them: the rules and why in
// collada_check.hpp.
#include "io/detail/collada_check.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/detail/text_file.hpp"

namespace dmg::detail {
namespace {

constexpr int kMaxDepth = 256;                 // Assimp walks the XML recursively
constexpr std::uint64_t kMaxInputOffset = 63;  // (max offset + 1) multiplies Assimp's reserve
constexpr std::uint64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();  // strtol10's int

/// The element name without a namespace prefix.
std::string localName(const pugi::xml_node& n) {
  const std::string name = n.name();
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

/// XML whitespace, which is also all that Assimp skips between values.
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// Up to 60 characters of a token, for messages.
std::string shown(const std::string& token) {
  return "'" + (token.size() > 60 ? token.substr(0, 60) + "..." : token) + "'";
}

enum class TokenKind { Index, SignedInteger, Real };

/// What one array-like element holds, parsed.
struct Values {
  std::vector<std::uint32_t> indices;  // TokenKind::Index only (each below 2^31)
  std::size_t count = 0;               // tokens of any kind
};

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b
             ? std::numeric_limits<std::uint64_t>::max()
             : a + b;
}

std::uint64_t saturatingMul(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  return a > std::numeric_limits<std::uint64_t>::max() / b
             ? std::numeric_limits<std::uint64_t>::max()
             : a * b;
}

/// The line (1-based) holding byte `offset`, from the offsets where lines start.
std::size_t lineAt(const std::vector<std::size_t>& lineStarts, std::ptrdiff_t offset) {
  const auto at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, offset));
  return static_cast<std::size_t>(std::upper_bound(lineStarts.begin(), lineStarts.end(), at) -
                                  lineStarts.begin() + 1);
}

/// What a <controller>'s <skin> or <morph> reads: a geometry or another controller.
struct ControllerSource {
  std::string id;          // what its <skin> / <morph> source names
  pugi::xml_node element;  // the <controller>
};

/// One <source>'s accessor: how many elements it offers.
struct Accessor {
  std::string array;  // the id of the array it reads
  std::uint64_t count = 0, offset = 0, stride = 1;
  pugi::xml_node node;
};

/// The scene graph as Assimp's ColladaLoader builds it (collada_check.hpp says what is refused
/// and why), resolved and counted without expanding it: the expanded tree may be exponential
/// in the file.
///
/// Assimp's rules, read from its ColladaParser / ColladaLoader: every <visual_scene> and every
/// <node> directly in <library_nodes> goes into one node library under its id (a later one
/// replaces an earlier one with the same id); <node>s nest as children; <scene>'s
/// <instance_visual_scene url="#id"> picks the root from that library as it stands when
/// <scene> is read; an <instance_node url="#id"> adds, as a further child, the library node
/// `id` or else the first node in a pre-order walk of the root's own children (instances not
/// followed) whose id or name is `id`; <instance_geometry> / <instance_controller> place the
/// geometry `id`, or the geometry a chain of controllers (<skin> / <morph> source) ends at.
class SceneGraph {
 public:
  SceneGraph(const std::string& path, const std::vector<std::size_t>& lineStarts,
             const pugi::xml_document& doc,
             const std::map<std::string, std::uint64_t>& geometryFaces,
             const std::map<std::string, ControllerSource>& controllers)
      : path_(path),
        lineStarts_(lineStarts),
        doc_(doc),
        geometryFaces_(geometryFaces),
        controllers_(controllers) {}

  void check() {
    for (pugi::xml_node lib = doc_.document_element().first_child(); lib; lib = lib.next_sibling())
      if (localName(lib) == "library_geometries")
        for (pugi::xml_node g = lib.first_child(); g; g = g.next_sibling())
          if (localName(g) == "geometry") geometries_.insert(g.attribute("id").value());
    for (const auto& entry : controllers_) (void)endOfControllers(entry.first);
    read();
    resolveInstances();
    refuseCycles();
    countInstances();
  }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  struct Node {
    pugi::xml_node element;  // <node> or <visual_scene>
    std::string id, name;    // as Assimp keeps them (a <visual_scene> without a name is "Scene")
    std::vector<std::size_t> children;      // the <node>s inside it
    std::vector<pugi::xml_node> instances;  // its <instance_node>s, in order
    std::vector<std::size_t> edges;         // children, then the nodes instanced
    std::uint64_t faces = 0;                // of the geometries it places itself
  };

  // ---- messages ---------------------------------------------------------------------------

  /// `<node id="a" name="b"> (line 7)`: what identifies the element.
  std::string label(const pugi::xml_node& n) const {
    std::string s = "<" + localName(n);
    for (const char* attribute : {"id", "name", "url"})
      if (const pugi::xml_attribute a = n.attribute(attribute))
        s += " " + std::string(attribute) + "=\"" + a.value() + "\"";
    return s + "> (line " + std::to_string(lineAt(lineStarts_, n.offset_debug())) + ")";
  }

  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& what) const {
    throw std::runtime_error(path_ + ": " + label(n) + ": " + what);
  }

  // ---- reading ----------------------------------------------------------------------------

  /// Where a chain of controllers starting at `id` ends (an id that is not a controller).
  std::string endOfControllers(std::string id) const {
    std::vector<std::string> chain;
    for (auto c = controllers_.find(id); c != controllers_.end(); c = controllers_.find(id)) {
      if (std::find(chain.begin(), chain.end(), id) != chain.end()) {
        std::string cycle;
        for (const std::string& link : chain) cycle += "'" + link + "' -> ";
        fail(c->second.element, "controllers read each other in a cycle (" + cycle + "'" + id +
                                    "'): expected a chain ending at a <geometry> (Assimp follows "
                                    "it forever)");
      }
      chain.push_back(id);
      id = c->second.id;
    }
    return id;
  }

  /// The faces of the geometry an <instance_geometry> / <instance_controller> places.
  std::uint64_t placedFaces(const pugi::xml_node& instance) const {
    const std::string url = instance.attribute("url").value();
    if (url.size() < 2 || url[0] != '#')
      fail(instance,
           "attribute 'url': expected '#id' of a <geometry> or <controller> in this "
           "file, got '" +
               url + "'");
    // Assimp looks the id up as a geometry first, then as a controller.
    const std::string id =
        geometries_.count(url.substr(1)) ? url.substr(1) : endOfControllers(url.substr(1));
    if (geometries_.count(id) == 0)
      fail(instance, "'#" + id +
                         "' names no <geometry> (nor a <controller> reading one) in this "
                         "file; Assimp would leave it out");
    const auto faces = geometryFaces_.find(id);
    return faces == geometryFaces_.end() ? 0 : faces->second;
  }

  /// Adds the node (a <visual_scene> or <node>) with everything nested in it.
  std::size_t addNode(const pugi::xml_node& element, std::string name) {
    Node node;
    node.element = element;
    node.id = element.attribute("id").value();
    node.name = std::move(name);
    nodes_.push_back(std::move(node));
    const std::size_t index = nodes_.size() - 1;
    // Iteratively, as everywhere here.
    std::vector<std::size_t> stack{index};
    while (!stack.empty()) {
      const std::size_t at = stack.back();
      stack.pop_back();
      for (pugi::xml_node c = nodes_[at].element.first_child(); c; c = c.next_sibling()) {
        if (c.type() != pugi::node_element) continue;
        const std::string what = localName(c);
        if (what == "node") {
          Node child;
          child.element = c;
          child.id = c.attribute("id").value();
          child.name = c.attribute("name").value();
          nodes_.push_back(std::move(child));
          nodes_[at].children.push_back(nodes_.size() - 1);
          stack.push_back(nodes_.size() - 1);
        } else if (what == "instance_node") {
          nodes_[at].instances.push_back(c);
        } else if (what == "instance_geometry" || what == "instance_controller") {
          nodes_[at].faces = saturatingAdd(nodes_[at].faces, placedFaces(c));
        }
      }
    }
    return index;
  }

  void read() {
    for (pugi::xml_node lib = doc_.document_element().first_child(); lib;
         lib = lib.next_sibling()) {
      const std::string what = localName(lib);
      if (what == "library_visual_scenes")
        for (pugi::xml_node v = lib.first_child(); v; v = v.next_sibling())
          if (localName(v) == "visual_scene") {
            const pugi::xml_attribute name = v.attribute("name");
            const std::size_t at = addNode(v, name ? name.value() : "Scene");
            library_[nodes_[at].id] = at;
          }
      if (what == "library_nodes")
        for (pugi::xml_node n = lib.first_child(); n; n = n.next_sibling())
          if (localName(n) == "node") {
            const std::size_t at = addNode(n, n.attribute("name").value());
            library_[nodes_[at].id] = at;
          }
      if (what == "scene") scene(lib);
    }
    if (root_ == kNone)
      throw std::runtime_error(path_ +
                               ": <scene>: missing; expected <scene><instance_visual_scene "
                               "url=\"#id\"/></scene> after the <visual_scene> it names");
  }

  void scene(const pugi::xml_node& scene) {
    for (pugi::xml_node i = scene.first_child(); i; i = i.next_sibling()) {
      if (localName(i) != "instance_visual_scene") continue;
      if (root_ != kNone) fail(i, "expected one <instance_visual_scene> in <scene>, got another");
      const std::string url = i.attribute("url").value();
      const auto found =
          !url.empty() && url[0] == '#' ? library_.find(url.substr(1)) : library_.end();
      if (found == library_.end())
        fail(i,
             "attribute 'url': expected '#id' of a <visual_scene> defined before <scene>, got '" +
                 url + "'");
      root_ = found->second;
    }
  }

  // ---- resolving --------------------------------------------------------------------------

  void resolveInstances() {
    // Assimp's fallback search, FindNode: pre-order from the root over nested nodes, the first
    // node whose name or id matches. A map of first matches gives the same answer in O(log n).
    std::map<std::string, std::size_t> firstMatch;
    std::vector<std::size_t> stack{root_};
    while (!stack.empty()) {
      const std::size_t at = stack.back();
      stack.pop_back();
      firstMatch.try_emplace(nodes_[at].name, at);
      firstMatch.try_emplace(nodes_[at].id, at);
      const auto& children = nodes_[at].children;
      for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back(*c);
    }
    for (Node& node : nodes_) {
      node.edges = node.children;
      for (const pugi::xml_node& instance : node.instances) {
        const pugi::xml_attribute url = instance.attribute("url");
        const std::string value = url.value();
        // Assimp skips these with a log line: the geometry would silently be missing.
        if (!url || value.empty() || value[0] != '#')
          fail(instance, "attribute 'url': expected '#id' of a <node> in this file, got " +
                             (url ? "'" + value + "'" : std::string("none")));
        const std::string id = value.substr(1);
        auto found = library_.find(id);
        if (found == library_.end()) found = firstMatch.find(id);
        if (found == firstMatch.end())
          fail(instance, "'#" + id +
                             "' names no <node> (by id in <library_nodes> or "
                             "<library_visual_scenes>, by id or name in the scene)");
        node.edges.push_back(found->second);
      }
    }
  }

  /// Depth-first over every node, iteratively: an edge back into the path is a cycle, which
  /// Assimp would expand forever.
  void refuseCycles() const {
    enum : unsigned char { kNew, kOnPath, kDone };
    std::vector<unsigned char> state(nodes_.size(), kNew);
    std::vector<std::pair<std::size_t, std::size_t>> path;  // node, next edge
    for (std::size_t start = 0; start < nodes_.size(); ++start) {
      if (state[start] != kNew) continue;
      path.emplace_back(start, 0);
      state[start] = kOnPath;
      while (!path.empty()) {
        auto& [at, next] = path.back();
        if (next == nodes_[at].edges.size()) {
          state[at] = kDone;
          path.pop_back();
          continue;
        }
        const std::size_t to = nodes_[at].edges[next++];
        if (state[to] == kOnPath) cycle(path, to);
        if (state[to] == kNew) {
          state[to] = kOnPath;
          path.emplace_back(to, 0);
        }
      }
    }
  }

  [[noreturn]] void cycle(const std::vector<std::pair<std::size_t, std::size_t>>& path,
                          std::size_t to) const {
    std::size_t from = 0;
    while (path[from].first != to) ++from;
    std::string chain;
    for (std::size_t i = from; i < path.size(); ++i) {
      const std::size_t at = path[i].first;
      // The edge taken from `at` (next was advanced past it): a nested node or an instance.
      const std::size_t taken = path[i].second - 1;
      chain += label(nodes_[at].element) +
               (taken < nodes_[at].children.size() ? " contains " : " instances ");
    }
    chain += label(nodes_[to].element);
    throw std::runtime_error(path_ + ": <instance_node> cycle: " + chain +
                             ": expected an acyclic scene graph (Assimp would expand it forever)");
  }

  // ---- counting ---------------------------------------------------------------------------

  /// Instances by dynamic programming over the (now acyclic) graph from the root: a node is
  /// reached by the sum of its parents' paths, and places its faces once per path.
  void countInstances() const {
    // Reverse post-order of a depth-first walk from the root: every node after its parents.
    std::vector<std::size_t> order;
    std::vector<bool> seen(nodes_.size(), false);
    std::vector<std::pair<std::size_t, std::size_t>> path{{root_, 0}};
    seen[root_] = true;
    while (!path.empty()) {
      auto& [at, next] = path.back();
      if (next == nodes_[at].edges.size()) {
        order.push_back(at);
        path.pop_back();
        continue;
      }
      const std::size_t to = nodes_[at].edges[next++];
      if (!seen[to]) {
        seen[to] = true;
        path.emplace_back(to, 0);
      }
    }
    std::reverse(order.begin(), order.end());

    std::vector<std::uint64_t> paths(nodes_.size(), 0);
    std::vector<std::size_t> depth(nodes_.size(), 0);
    paths[root_] = 1;
    std::uint64_t instances = 0, faces = 0;
    for (const std::size_t at : order) {
      if (depth[at] > static_cast<std::size_t>(kMaxDepth))
        fail(nodes_[at].element,
             "expected the node tree Assimp builds (nested nodes and <instance_node>s) at most " +
                 std::to_string(kMaxDepth) + " deep, got this node at depth " +
                 std::to_string(depth[at]));
      instances = saturatingAdd(instances, paths[at]);
      faces = saturatingAdd(faces, saturatingMul(paths[at], nodes_[at].faces));
      for (const std::size_t to : nodes_[at].edges) {
        paths[to] = saturatingAdd(paths[to], paths[at]);
        depth[to] = std::max(depth[to], depth[at] + 1);
      }
    }
    const auto count = [](std::uint64_t n) {
      return n == std::numeric_limits<std::uint64_t>::max() ? "over 1.8e19" : std::to_string(n);
    };
    if (instances > kMaxColladaNodeInstances || faces > kMaxColladaFaces)
      throw std::runtime_error(
          path_ + ": the scene (" + label(nodes_[root_].element) + ") would build " +
          count(instances) + " nodes holding " + count(faces) +
          " triangles and line segments, every <instance_node> expanded; expected at most " +
          std::to_string(kMaxColladaNodeInstances) + " nodes (kMaxColladaNodeInstances) and " +
          std::to_string(kMaxColladaFaces) + " faces (kMaxColladaFaces, collada_check.hpp)");
  }

  const std::string& path_;
  const std::vector<std::size_t>& lineStarts_;
  const pugi::xml_document& doc_;
  const std::map<std::string, std::uint64_t>& geometryFaces_;
  const std::map<std::string, ControllerSource>& controllers_;
  std::set<std::string> geometries_;
  std::vector<Node> nodes_;
  std::map<std::string, std::size_t> library_;  // Assimp's node library: id → node
  std::size_t root_ = kNone;
};

class Checker {
 public:
  Checker(const std::string& path, const std::string& text) : path_(path), text_(text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') lineStarts_.push_back(i + 1);
  }

  void run() {
    if (const auto nul = text_.find('\0'); nul != std::string::npos)
      throw std::runtime_error(path_ +
                               ": cannot read COLLADA mesh: expected XML text, got a "
                               "NUL byte at offset " +
                               std::to_string(nul));
    const pugi::xml_parse_result parsed =
        doc_.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed)
      throw std::runtime_error(path_ + ": cannot read COLLADA mesh: XML error at line " +
                               std::to_string(lineOf(parsed.offset)) + " (offset " +
                               std::to_string(parsed.offset) + "): " + parsed.description());
    const pugi::xml_node root = doc_.document_element();
    if (localName(root) != "COLLADA") fail(root, "expected the root element <COLLADA>");
    checkDepth(root);
    forEach(root, [&](const pugi::xml_node& n) { placement(n); });
    // Arrays first, then accessors and vertices (which refer to arrays), then primitives
    // (which refer to both): each pass only looks up what the earlier ones recorded.
    forEach(root, [&](const pugi::xml_node& n) {
      const std::string name = localName(n);
      if (name == "float_array") array(n, TokenKind::Real);
      if (name == "int_array") array(n, TokenKind::SignedInteger);
      if (name == "unit") unit(n);
      const std::string parent = n.parent() ? localName(n.parent()) : std::string();
      if (name == "h" && parent == "ph") (void)values(n, TokenKind::Index);
      if (name == "v" && parent == "vertex_weights") (void)values(n, TokenKind::SignedInteger);
      if (parent == "node") transform(n, name);
    });
    forEach(root, [&](const pugi::xml_node& n) {
      const std::string name = localName(n);
      if (name == "source") source(n);
      if (name == "vertices") vertices(n);
    });
    forEach(root, [&](const pugi::xml_node& n) {
      const std::string name = localName(n);
      if (name == "triangles" || name == "polylist" || name == "polygons" || name == "lines" ||
          name == "linestrips" || name == "trifans" || name == "tristrips") {
        const std::uint64_t faces = primitives(n, name);
        // Assimp's mesh library is keyed by the <geometry> id (the primitives' grandparent).
        const pugi::xml_node geometry = n.parent().parent();
        if (const char* id = geometry.attribute("id").value(); *id)
          geometryFaces_[id] = saturatingAdd(geometryFaces_[id], faces);
      }
      if (name == "controller") controller(n);
    });
    SceneGraph(path_, lineStarts_, doc_, geometryFaces_, controllers_).check();
  }

 private:
  // ---- messages ---------------------------------------------------------------------------

  std::size_t lineOf(std::ptrdiff_t offset) const { return lineAt(lineStarts_, offset); }

  /// "<p> (line 9) of <triangles> in <geometry id="g">": the element, its id or line, and
  /// the nearest ancestor with an id.
  std::string where(const pugi::xml_node& n) const {
    std::string s = "<" + localName(n);
    if (const char* id = n.attribute("id").value(); *id) s += " id=\"" + std::string(id) + "\"";
    s += "> (line " + std::to_string(lineOf(n.offset_debug())) + ")";
    const pugi::xml_node parent = n.parent();
    if (parent && parent.type() == pugi::node_element && !*n.attribute("id").value() &&
        !*parent.attribute("id").value())
      s += " of <" + localName(parent) + ">";
    for (pugi::xml_node a = parent; a && a.type() == pugi::node_element; a = a.parent())
      if (const char* id = a.attribute("id").value(); *id) {
        s += " in <" + localName(a) + " id=\"" + id + "\">";
        break;
      }
    return s;
  }

  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& what) const {
    throw std::runtime_error(path_ + ": " + where(n) + ": " + what);
  }

  // ---- traversal --------------------------------------------------------------------------

  /// Visits every element below `root` (and root), iteratively: no recursion on file depth.
  template <class Visit>
  void forEach(const pugi::xml_node& root, Visit&& visit) const {
    std::vector<pugi::xml_node> stack{root};
    while (!stack.empty()) {
      const pugi::xml_node n = stack.back();
      stack.pop_back();
      visit(n);
      for (pugi::xml_node c = n.last_child(); c; c = c.previous_sibling())
        if (c.type() == pugi::node_element) stack.push_back(c);
    }
  }

  void checkDepth(const pugi::xml_node& root) const {
    std::vector<std::pair<pugi::xml_node, int>> stack{{root, 1}};
    while (!stack.empty()) {
      const auto [n, depth] = stack.back();
      stack.pop_back();
      if (depth > kMaxDepth)
        fail(n, "expected elements nested at most " + std::to_string(kMaxDepth) + " deep");
      for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling())
        if (c.type() == pugi::node_element) stack.emplace_back(c, depth + 1);
    }
  }

  // ---- values -----------------------------------------------------------------------------

  static const char* expectation(TokenKind kind) {
    switch (kind) {
      case TokenKind::Index: return "non-negative integers below 2^31 separated by spaces";
      case TokenKind::SignedInteger: return "integers of magnitude below 2^31 separated by spaces";
      case TokenKind::Real: return "finite numbers separated by spaces";
    }
    return "";
  }

  /// The element's text, which must hold only tokens of `kind`.
  Values values(const pugi::xml_node& n, TokenKind kind) const {
    std::string text;
    for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling()) {
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
        text += c.value();
        text += ' ';
      } else if (c.type() == pugi::node_element) {
        fail(n, std::string("expected only ") + expectation(kind) + ", got a child element <" +
                    localName(c) + ">");
      }
    }
    Values out;
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && isSpace(text[i])) ++i;
      if (i == text.size()) break;
      std::size_t j = i;
      while (j < text.size() && !isSpace(text[j])) ++j;
      const std::string token = text.substr(i, j - i);
      if (!tokenIs(token, kind, out))
        fail(n, std::string("expected only ") + expectation(kind) + ", got " + shown(token) +
                    " (value " + std::to_string(out.count + 1) + ")");
      ++out.count;
      i = j;
    }
    return out;
  }

  static bool tokenIs(const std::string& token, TokenKind kind, Values& out) {
    const char* begin = token.data();
    const char* end = begin + token.size();
    if (kind == TokenKind::Real) {
      if (*begin == '+') ++begin;  // xs:double allows it; from_chars does not
      double v = 0;
      const auto r = std::from_chars(begin, end, v);
      return r.ec == std::errc() && r.ptr == end && std::isfinite(v);
    }
    const bool negative = kind == TokenKind::SignedInteger && *begin == '-';
    if (negative) ++begin;
    if (begin == end || end - begin > 10) return false;
    std::uint64_t v = 0;
    for (const char* p = begin; p != end; ++p) {
      if (*p < '0' || *p > '9') return false;
      v = v * 10 + static_cast<std::uint64_t>(*p - '0');
    }
    if (v > kMaxIndex) return false;
    if (kind == TokenKind::Index) out.indices.push_back(static_cast<std::uint32_t>(v));
    return true;
  }

  /// A non-negative integer attribute, or `fallback` when it is absent.
  std::uint64_t attributeCount(const pugi::xml_node& n, const char* name,
                               std::uint64_t fallback) const {
    const pugi::xml_attribute a = n.attribute(name);
    if (!a) return fallback;
    const std::string s = a.value();
    std::uint64_t v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v > kMaxIndex)
      fail(n, std::string("attribute '") + name +
                  "': expected a non-negative integer below "
                  "2^31, got '" +
                  s + "'");
    return v;
  }

  /// A "#id" reference attribute's id ("" when absent or not local).
  static std::string reference(const pugi::xml_node& n, const char* name) {
    const std::string s = n.attribute(name).value();
    return s.size() > 1 && s[0] == '#' ? s.substr(1) : std::string();
  }

  // ---- elements ---------------------------------------------------------------------------

  /// The schema's parents of the elements Assimp builds meshes and scenes from. Assimp 5.2
  /// keeps parser state across elements it finds elsewhere (a <library_geometries> inside a
  /// <mesh> crashed it, found by fuzzing), and no exporter writes them elsewhere.
  void placement(const pugi::xml_node& n) const {
    static const std::map<std::string, std::vector<std::string>> kParents = {
        {"geometry", {"library_geometries"}},
        {"mesh", {"geometry"}},
        {"convex_mesh", {"geometry"}},
        {"vertices", {"mesh", "convex_mesh"}},
        {"triangles", {"mesh", "convex_mesh"}},
        {"polylist", {"mesh", "convex_mesh"}},
        {"polygons", {"mesh", "convex_mesh"}},
        {"lines", {"mesh", "convex_mesh"}},
        {"linestrips", {"mesh", "convex_mesh"}},
        {"trifans", {"mesh", "convex_mesh"}},
        {"tristrips", {"mesh", "convex_mesh"}},
        {"visual_scene", {"library_visual_scenes"}},
        {"node", {"node", "visual_scene", "library_nodes"}},
        {"scene", {"COLLADA"}}};
    const std::string name = localName(n);
    const pugi::xml_node parentNode = n.parent();
    const std::string parent = parentNode && parentNode.type() == pugi::node_element
                                   ? localName(parentNode)
                                   : std::string();
    std::vector<std::string> allowed;
    if (name.rfind("library_", 0) == 0) allowed = {"COLLADA"};
    const auto it = kParents.find(name);
    if (it != kParents.end()) allowed = it->second;
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), parent) != allowed.end())
      return;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "<" : " or <") + a + ">";
    fail(n, "expected inside " + list + " (COLLADA's structure), found inside <" + parent + ">");
  }

  void array(const pugi::xml_node& n, TokenKind kind) {
    const Values v = values(n, kind);
    // COLLADA requires `count`, and Assimp 5.2 reads it unchecked: an array without one
    // crashes its importer (a null pointer), so a missing count is refused like a wrong one.
    if (!n.attribute("count"))
      fail(n, "attribute 'count': missing; expected the number of values it holds, " +
                  std::to_string(v.count));
    const std::uint64_t declared = attributeCount(n, "count", 0);
    if (declared != v.count)
      fail(n, "attribute 'count': expected the number of values it holds, " +
                  std::to_string(v.count) + ", got " + std::to_string(declared));
    if (const char* id = n.attribute("id").value(); *id) arrays_[id] = v.count;
  }

  void unit(const pugi::xml_node& n) const {
    const pugi::xml_attribute a = n.attribute("meter");
    if (!a) return;
    const std::string s = a.value();
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v) ||
        !(v > 0))
      fail(n, "attribute 'meter': expected a finite number > 0 (metres per unit), got '" + s + "'");
  }

  void transform(const pugi::xml_node& n, const std::string& name) const {
    static const std::map<std::string, std::size_t> kValues = {
        {"matrix", 16}, {"translate", 3}, {"scale", 3}, {"rotate", 4}, {"lookat", 9}, {"skew", 7}};
    const auto it = kValues.find(name);
    if (it == kValues.end()) return;
    const Values v = values(n, TokenKind::Real);
    if (v.count != it->second)
      fail(n, "expected " + std::to_string(it->second) + " finite numbers, got " +
                  std::to_string(v.count));
  }

  void source(const pugi::xml_node& n) {
    const char* id = n.attribute("id").value();
    const pugi::xml_node accessorNode = n.child("technique_common").child("accessor");
    if (!accessorNode) return;
    Accessor acc;
    acc.node = accessorNode;
    acc.array = reference(accessorNode, "source");
    acc.count = attributeCount(accessorNode, "count", 0);
    acc.offset = attributeCount(accessorNode, "offset", 0);
    acc.stride = attributeCount(accessorNode, "stride", 1);
    if (acc.stride == 0) fail(accessorNode, "attribute 'stride': expected >= 1, got 0");
    // All three are below 2^31, so the sum fits in 64 bits.
    const auto found = arrays_.find(acc.array);
    if (found != arrays_.end() && acc.offset + acc.count * acc.stride > found->second)
      fail(accessorNode, "expected offset + count * stride <= the " +
                             std::to_string(found->second) + " values of array '" + acc.array +
                             "', got " + std::to_string(acc.offset) + " + " +
                             std::to_string(acc.count) + " * " + std::to_string(acc.stride));
    if (*id) sources_[id] = acc;
  }

  void vertices(const pugi::xml_node& n) {
    const char* id = n.attribute("id").value();
    if (!*id) return;
    for (pugi::xml_node in = n.child("input"); in; in = in.next_sibling("input"))
      if (std::string(in.attribute("semantic").value()) == "POSITION")
        vertexSources_[id] = reference(in, "source");
  }

  /// The number of elements the input's source holds, or 0 when it does not resolve here.
  std::uint64_t elementsOf(const pugi::xml_node& input, std::string& sourceId) const {
    sourceId = reference(input, "source");
    if (std::string(input.attribute("semantic").value()) == "VERTEX") {
      const auto v = vertexSources_.find(sourceId);
      if (v == vertexSources_.end()) return 0;
      sourceId = v->second;
    }
    const auto s = sources_.find(sourceId);
    return s == sources_.end() ? 0 : s->second.count;
  }

  /// <controller id> → the id its <skin> or <morph> reads (a geometry or another controller).
  void controller(const pugi::xml_node& n) {
    const char* id = n.attribute("id").value();
    if (!*id) return;
    for (const char* child : {"skin", "morph"})
      if (const pugi::xml_node c = n.child(child)) controllers_[id] = {reference(c, "source"), n};
  }

  /// Checks the primitives element and returns the faces Assimp makes of it: triangles after
  /// aiProcess_Triangulate (a polygon, fan or strip of v vertices gives v − 2) and line
  /// segments (a strip of v vertices gives v − 1), counted from the indices given.
  std::uint64_t primitives(const pugi::xml_node& n, const std::string& name) const {
    const std::uint64_t count = attributeCount(n, "count", 0);
    // Per index offset: the fewest elements any input at that offset may index (0: unknown).
    std::uint64_t stride = 1;
    std::map<std::uint64_t, std::pair<std::uint64_t, std::string>> limits;
    for (pugi::xml_node in = n.child("input"); in; in = in.next_sibling("input")) {
      const std::uint64_t offset = attributeCount(in, "offset", 0);
      if (offset > kMaxInputOffset)
        fail(in, "attribute 'offset': expected at most " + std::to_string(kMaxInputOffset) +
                     ", got " + std::to_string(offset));
      stride = std::max(stride, offset + 1);
      std::string sourceId;
      const std::uint64_t elements = elementsOf(in, sourceId);
      if (elements == 0 && sources_.count(sourceId) == 0) continue;  // unresolved: Assimp's turn
      const std::string what =
          std::string(in.attribute("semantic").value()) + " source '" + sourceId + "'";
      auto [it, fresh] = limits.try_emplace(offset, elements, what);
      if (!fresh && elements < it->second.first) it->second = {elements, what};
    }

    std::uint64_t vertices = 0;  // per <p>, where the element type fixes it
    std::uint64_t faces = 0;
    if (name == "triangles") vertices = 3 * count;
    if (name == "polylist") {
      const pugi::xml_node vc = n.child("vcount");
      const Values v = vc ? values(vc, TokenKind::Index) : Values{};
      if (count > 0 && v.count != count)
        fail(vc ? vc : n, "expected " + std::to_string(count) +
                              " polygon sizes (the polylist's "
                              "'count'), got " +
                              std::to_string(v.count));
      for (std::uint64_t k : v.indices) {
        vertices += k;
        faces += k > 2 ? k - 2 : 0;
      }
    }

    std::uint64_t indices = 0;
    auto checkP = [&](const pugi::xml_node& p) {
      const Values v = values(p, TokenKind::Index);
      indices += v.count;
      const std::uint64_t corners = v.count / stride;
      if (name == "triangles") faces += corners / 3;
      if (name == "lines") faces += corners / 2;
      if (name == "polygons" || name == "trifans" || name == "tristrips")
        faces += corners > 2 ? corners - 2 : 0;
      if (name == "linestrips") faces += corners > 1 ? corners - 1 : 0;
      if (vertices > 0 && v.count != vertices * stride)
        fail(p, "expected " + std::to_string(vertices) + " vertices of " + std::to_string(stride) +
                    " indices each (" + std::to_string(vertices * stride) + " values, from <" +
                    name + "> count=" + std::to_string(count) + "), got " +
                    std::to_string(v.count));
      if (v.count % stride != 0)
        fail(p, "expected a multiple of " + std::to_string(stride) +
                    " indices (one per input "
                    "offset), got " +
                    std::to_string(v.count));
      for (std::size_t i = 0; i < v.indices.size(); ++i) {
        const auto limit = limits.find(i % stride);
        if (limit != limits.end() && v.indices[i] >= limit->second.first)
          fail(p, "index " + std::to_string(v.indices[i]) + " (value " + std::to_string(i + 1) +
                      ", offset " + std::to_string(i % stride) + ") is beyond the " +
                      std::to_string(limit->second.first) + " elements of its " +
                      limit->second.second);
      }
    };
    for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling()) {
      if (localName(c) == "p") checkP(c);
      if (localName(c) == "ph")
        for (pugi::xml_node p = c.child("p"); p; p = p.next_sibling("p")) checkP(p);
    }
    if (name == "lines" && count > indices)
      fail(n, "attribute 'count': expected at most one line per index given (" +
                  std::to_string(indices) + "), got " + std::to_string(count));
    return faces;
  }

  const std::string& path_;
  const std::string& text_;
  std::vector<std::size_t> lineStarts_;
  pugi::xml_document doc_;
  std::map<std::string, std::uint64_t> arrays_;          // array id → values
  std::map<std::string, Accessor> sources_;              // source id → its accessor
  std::map<std::string, std::string> vertexSources_;     // vertices id → POSITION source id
  std::map<std::string, std::uint64_t> geometryFaces_;   // geometry id → faces (primitives())
  std::map<std::string, ControllerSource> controllers_;  // controller id → what it reads
};

}  // namespace

void checkColladaText(const std::string& path, const std::string& text) {
  Checker(path, text).run();
}

void checkColladaFile(const std::string& path) {
  checkColladaText(path, readTextFile(path, kMaxColladaBytes, "COLLADA mesh"));
}

}  // namespace dmg::detail
