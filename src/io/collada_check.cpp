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

/// One <source>'s accessor: how many elements it offers.
struct Accessor {
  std::string array;  // the id of the array it reads
  std::uint64_t count = 0, offset = 0, stride = 1;
  pugi::xml_node node;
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
          name == "linestrips" || name == "trifans" || name == "tristrips")
        primitives(n, name);
    });
  }

 private:
  // ---- messages ---------------------------------------------------------------------------

  std::size_t lineOf(std::ptrdiff_t offset) const {
    const auto at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, offset));
    return static_cast<std::size_t>(std::upper_bound(lineStarts_.begin(), lineStarts_.end(), at) -
                                    lineStarts_.begin() + 1);
  }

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
      case TokenKind::Index:
        return "non-negative integers below 2^31 separated by spaces";
      case TokenKind::SignedInteger:
        return "integers of magnitude below 2^31 separated by spaces";
      case TokenKind::Real:
        return "finite numbers separated by spaces";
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
    const std::string parent =
        parentNode && parentNode.type() == pugi::node_element ? localName(parentNode) : std::string();
    std::vector<std::string> allowed;
    if (name.rfind("library_", 0) == 0) allowed = {"COLLADA"};
    const auto it = kParents.find(name);
    if (it != kParents.end()) allowed = it->second;
    if (allowed.empty() || std::find(allowed.begin(), allowed.end(), parent) != allowed.end()) return;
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

  void primitives(const pugi::xml_node& n, const std::string& name) const {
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
    if (name == "triangles") vertices = 3 * count;
    if (name == "polylist") {
      const pugi::xml_node vc = n.child("vcount");
      const Values v = vc ? values(vc, TokenKind::Index) : Values{};
      if (count > 0 && v.count != count)
        fail(vc ? vc : n, "expected " + std::to_string(count) +
                              " polygon sizes (the polylist's "
                              "'count'), got " +
                              std::to_string(v.count));
      for (std::uint64_t k : v.indices) vertices += k;
    }

    std::uint64_t indices = 0;
    auto checkP = [&](const pugi::xml_node& p) {
      const Values v = values(p, TokenKind::Index);
      indices += v.count;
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
  }

  const std::string& path_;
  const std::string& text_;
  std::vector<std::size_t> lineStarts_;
  pugi::xml_document doc_;
  std::map<std::string, std::uint64_t> arrays_;       // array id → values
  std::map<std::string, Accessor> sources_;           // source id → its accessor
  std::map<std::string, std::string> vertexSources_;  // vertices id → POSITION source id
};

}  // namespace

void checkColladaText(const std::string& path, const std::string& text) {
  Checker(path, text).run();
}

void checkColladaFile(const std::string& path) {
  checkColladaText(path, readTextFile(path, kMaxColladaBytes, "COLLADA mesh"));
}

}  // namespace dmg::detail
