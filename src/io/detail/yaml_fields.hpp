// Checked field access for the YAML readers of worlds and robots: every failure names the
// file, the field, its line and what was expected (the library's error contract).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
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
        fail(field, n, "expected a finite number, got " + describe(n) +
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

}  // namespace dmg::detail
