// Checked field access for the YAML readers of worlds and robots: every failure names the
// file, the field, its line and what was expected (the library's error contract).
#pragma once

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "dmg/geometry/geometry.hpp"

namespace dmg::detail {

class YamlFields {
 public:
  explicit YamlFields(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const std::string& field, const YAML::Node& node,
                         const std::string& what) const {
    std::string msg = source_;
    if (!field.empty()) msg += ": field '" + field + "'";
    if (node.IsDefined() && node.Mark().line >= 0)
      msg += " (line " + std::to_string(node.Mark().line + 1) + ")";
    msg += ": " + what;
    throw std::runtime_error(msg);
  }

  static std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    return "a mapping";
  }

  bool has(const YAML::Node& map, const std::string& key) const {
    const YAML::Node n = map[key];
    return n.IsDefined() && !n.IsNull();
  }

  YAML::Node require(const YAML::Node& map, const std::string& key,
                     const std::string& expected) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) fail(key, map, "missing; expected " + expected);
    return n;
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, n, "expected a number, got " + describe(n));
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      // yaml-cpp refuses a decimal beyond double's range like any other non-number; say why.
      if (overflowsDouble(n.Scalar()))
        fail(field, n,
             "expected a finite number, got " + describe(n) +
                 ", which overflows double (magnitude above 1.8e308)");
      fail(field, n, "expected a number, got " + describe(n));
    }
    if (!std::isfinite(v)) fail(field, n, "expected a finite number, got " + describe(n));
    return v;
  }

  /// True when `text` is a decimal number whose magnitude is too large for a double.
  static bool overflowsDouble(const std::string& text) {
    if (text.empty()) return false;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size() && errno == ERANGE && std::isinf(v);
  }

  double positive(const YAML::Node& n, const std::string& field) const {
    const double v = number(n, field);
    if (!(v > 0)) fail(field, n, "expected a number > 0, got " + describe(n));
    return v;
  }

  /// 0/1 or true/false (Nav2 accepts both for `negate`).
  bool flag(const YAML::Node& n, const std::string& field) const {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "0" || s == "false" || s == "False" || s == "FALSE") return false;
      if (s == "1" || s == "true" || s == "True" || s == "TRUE") return true;
    }
    fail(field, n, "expected 0, 1, true or false, got " + describe(n));
  }

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, n, "expected a string, got " + describe(n));
    return n.Scalar();
  }

  Point2 point(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 2)
      fail(field, n, "expected a point [x, y], got " + describe(n));
    return {number(n[0], field + "[0]"), number(n[1], field + "[1]")};
  }

  /// A ring of at least 3 points [[x, y], ...].
  Ring ring(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() < 3)
      fail(field, n, "expected a list of at least 3 points [x, y], got " + describe(n));
    Ring r;
    r.reserve(n.size());
    for (std::size_t i = 0; i < n.size(); ++i)
      r.push_back(point(n[i], field + "[" + std::to_string(i) + "]"));
    return r;
  }

  void checkKeys(const YAML::Node& map, const std::string& prefix,
                 const std::set<std::string>& allowed, const std::string& context) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (allowed.count(key)) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(prefix.empty() ? key : prefix + "." + key, kv.first,
           "unknown key for " + context + "; expected one of " + list);
    }
  }

 private:
  std::string source_;
};

/// The document checks every YAML reader makes after parsing, before any field is read:
///
///  - Each key at most once per mapping. yaml-cpp keeps both entries of `a: 1 / a: 2` and
///    answers the first to a lookup, so a later correction in the file would be silently lost.
///    Keys must be plain text (no file of ours has a list, a mapping or nothing as a key).
///  - At most kMaxYamlDepth levels of lists and mappings inside each other. Our descriptions
///    need fewer than ten; yaml-cpp's own guard trips near 500 levels with only "bad file".
///  - Aliases (`*name`) may repeat what an anchor holds, but the document they expand to is
///    bounded by the text: a document of B bytes without aliases has fewer than B + 1 nodes,
///    so more than kYamlExpansion * B + kYamlExpansionSlack nodes is an alias bomb ("billion
///    laughs": 10 aliases of 10 aliases ... expand 10^k-fold), refused after visiting that many
///    nodes rather than walked (or read by a field check) without end. The depth bound also
///    stops a cyclic alias.
constexpr int kMaxYamlDepth = 64;
constexpr std::size_t kYamlExpansion = 4;
constexpr std::size_t kYamlExpansionSlack = 4096;

namespace yaml_check {

inline std::string lineOf(const YAML::Mark& m) {
  return m.line >= 0 ? "line " + std::to_string(m.line + 1) : "an unknown line";
}

struct Walk {
  const std::string& source;
  std::size_t textBytes, limit;
  std::size_t budget = limit;  // nodes still allowed

  void visit(const YAML::Node& n, int depth) {
    if (budget == 0)
      throw std::runtime_error(
          source + ": " + lineOf(n.Mark()) + ": aliases expand the document to more than " +
          std::to_string(limit) + " nodes, from " + std::to_string(textBytes) +
          " bytes of text; refusing an alias bomb (expected aliases that repeat little)");
    --budget;
    if (!n.IsMap() && !n.IsSequence()) return;
    if (depth >= kMaxYamlDepth)
      throw std::runtime_error(source + ": " + lineOf(n.Mark()) + ": nesting deeper than " +
                               std::to_string(kMaxYamlDepth) +
                               " levels of lists and mappings (or a cyclic alias); "
                               "expected a description a few levels deep");
    if (n.IsSequence()) {
      for (const YAML::Node& item : n) visit(item, depth + 1);
      return;
    }
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw std::runtime_error(source + ": " + lineOf(kv.first.Mark()) +
                                 ": expected a text key, got " + YamlFields::describe(kv.first));
      const auto [at, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark());
      if (!fresh)
        throw std::runtime_error(source + ": key '" + kv.first.Scalar() +
                                 "' appears twice in one mapping, at " + lineOf(at->second) +
                                 " and " + lineOf(kv.first.Mark()) +
                                 "; expected each key once (YAML readers would silently keep one)");
      visit(kv.first, depth + 1);
      visit(kv.second, depth + 1);
    }
  }
};

}  // namespace yaml_check

/// Throws std::runtime_error naming `source` (and the line) when `root`, parsed from a text of
/// textBytes bytes, breaks a rule above.
inline void checkYamlDocument(const YAML::Node& root, const std::string& source,
                              std::size_t textBytes) {
  yaml_check::Walk walk{source, textBytes, kYamlExpansion * textBytes + kYamlExpansionSlack};
  walk.visit(root, 0);
}

/// The one parse of every YAML file dmg reads: yaml-cpp's errors turned into messages naming
/// `source` and the line, then checkYamlDocument. A UTF-8 byte order mark is dropped first
/// (readTextFile drops it already; a text handed in by a caller may still hold one).
inline YAML::Node parseYamlDocument(std::string text, const std::string& source) {
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw std::runtime_error(source + ": " + yaml_check::lineOf(e.mark) + ": nesting deeper than " +
                             std::to_string(kMaxYamlDepth) +
                             " levels of lists and mappings; expected a "
                             "description a few levels deep");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(source + ": YAML syntax error at line " +
                             std::to_string(e.mark.line + 1) + ", column " +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  checkYamlDocument(root, source, text.size());
  return root;
}

}  // namespace dmg::detail
