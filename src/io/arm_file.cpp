#include "dmg/io/arm_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dmg/arm/arm_split.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "io/detail/text_file.hpp"
#include "io/detail/yaml_fields.hpp"

namespace dmg {
namespace {

/// Numbers in messages, as ArmSegment's own.
std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);  // as an ostream at precision 10
  return text;
}

/// ArmSegment's own bound on every length; checked here too, to name the field and its line.
constexpr double kMaxArmLength = 1e6;
const std::string kLengthRange = "(0, 1e6] metres";

/// The arm files' fields on top of the readers' shared checked access (yaml_fields.hpp):
/// dotted field paths, integers and the allowed-key check.
class ArmParser : public detail::YamlFields {
 public:
  /// `wholeOnly`: descriptions are read as whole chains, their `split:` left unread (a split
  /// given at run time replaces them).
  ArmParser(std::string source, bool wholeOnly)
      : detail::YamlFields(std::move(source)), wholeOnly_(wholeOnly) {}
  using detail::YamlFields::require;

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  YAML::Node require(const YAML::Node& map, const std::string& prefix, const std::string& key,
                     const std::string& expected) const {
    const YAML::Node n = map[key];
    if (!n || n.IsNull()) fail(join(prefix, key), map, "missing; expected " + expected);
    return n;
  }

  long long integer(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, n, "expected an integer, got " + describe(n));
    try {
      return n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(field, n, "expected an integer, got " + describe(n));
    }
  }

  /// One segment description → its whole chain, its fields checked.
  ArmSegment chain(const YAML::Node& map, const std::string& prefix, bool topLevel) const {
    if (!map.IsMap())
      fail(prefix, map,
           "expected a mapping with 'type' (binary_vgt or revolute), got " + describe(map));
    const YAML::Node typeNode = require(map, prefix, "type", "binary_vgt or revolute");
    if (!typeNode.IsScalar())
      fail(join(prefix, "type"), typeNode,
           "expected binary_vgt or revolute, got " + describe(typeNode));
    const std::string type = typeNode.Scalar();
    std::set<std::string> allowed{"type", "split"};
    if (topLevel) allowed.insert("name");
    if (type == "binary_vgt") {
      allowed.insert({"modules", "l_min", "l_max", "s"});
      checkKeys(map, prefix, allowed, "a binary_vgt segment");
      const std::string countField = join(prefix, "modules");
      const YAML::Node mn = require(map, prefix, "modules", "an integer >= 1");
      const long long m = integer(mn, countField);
      if (m < 1 || m > 100000)
        fail(countField, mn, "expected an integer in [1, 100000], got " + std::to_string(m));
      auto length = [&](const std::string& key, const std::string& what) {
        const YAML::Node n = require(map, prefix, key, what);
        const double v = number(n, join(prefix, key));
        if (!(v > 0)) fail(join(prefix, key), n, "expected " + what + ", got " + num(v));
        if (!(v <= kMaxArmLength))
          fail(join(prefix, key), n,
               "expected a length in " + kLengthRange + " (" + what + "), got " + num(v));
        return v;
      };
      const double lMin = length("l_min", "a length > 0 (the short actuator state, metres)");
      const double lMax = length("l_max", "a length > 0 (the long actuator state, metres)");
      const double s = length("s", "a length > 0 (the crossbar, metres)");
      if (!(lMin < lMax))
        fail(join(prefix, "l_min"), map["l_min"],
             "expected l_min < l_max, got l_min = " + num(lMin) + ", l_max = " + num(lMax));
      try {  // checks the truss geometry in all 8 states
        (void)ArmSegment::binaryVgt(1, lMin, lMax, s);
      } catch (const std::invalid_argument& e) {
        fail("", map, std::string(e.what()) + (prefix.empty() ? "" : " (in " + prefix + ")"));
      }
      return ArmSegment::binaryVgt(static_cast<int>(m), lMin, lMax, s);
    }
    if (type != "revolute")
      fail(join(prefix, "type"), typeNode,
           "expected binary_vgt or revolute, got " + describe(typeNode));
    allowed.insert({"stops", "links"});
    checkKeys(map, prefix, allowed, "a revolute segment");
    const YAML::Node kn = require(map, prefix, "stops", "an integer K >= 1");
    const long long k = integer(kn, join(prefix, "stops"));
    if (k < 1 || k > (1 << 20))
      fail(join(prefix, "stops"), kn,
           "expected an integer K in [1, 2^20], got " + std::to_string(k));
    const std::string countField = join(prefix, "links");
    const YAML::Node ln = require(map, prefix, "links", "a list of link lengths");
    if (!ln.IsSequence() || ln.size() == 0)
      fail(countField, ln, "expected a non-empty list of link lengths, got " + describe(ln));
    if (ln.size() > 100000) fail(countField, ln, "expected at most 100000 links");
    std::vector<double> links;
    for (std::size_t i = 0; i < ln.size(); ++i) {
      const std::string f = countField + "[" + std::to_string(i) + "]";
      const double v = number(ln[i], f);
      if (v < 0) fail(f, ln[i], "expected a length >= 0, got " + num(v));
      if (!(v <= kMaxArmLength))
        fail(f, ln[i],
             "expected a link length in [0, 1e6] metres, got " + num(v) +
                 " (longer links make the arm's reach and workspace grid overflow)");
      links.push_back(v);
    }
    return ArmSegment::revolute(std::move(links), static_cast<int>(k));
  }

  /// One description → its segments: the chain cut by its `split:` (arm_split.hpp's rule).
  void segmentSpec(const YAML::Node& map, const std::string& prefix, bool topLevel,
                   std::vector<ArmSegment>& out) const {
    const ArmSegment whole = chain(map, prefix, topLevel);
    if (wholeOnly_) {
      out.push_back(whole);
      return;
    }
    const YAML::Node sp = map["split"];
    const std::string splitField = join(prefix, "split");
    const bool given = sp && !sp.IsNull();
    std::vector<long long> parts;
    try {
      if (given) {
        if (!sp.IsSequence() || sp.size() == 0)
          fail(splitField, sp,
               "expected a list of positive integers summing to " +
                   std::to_string(whole.modules()) + ", got " + describe(sp));
        for (std::size_t i = 0; i < sp.size(); ++i) {
          parts.push_back(integer(sp[i], splitField + "[" + std::to_string(i) + "]"));
          // The rule words a part < 1; asked at once, so that it is reported before a later
          // element that is not an integer, in the order the file reads.
          if (parts.back() < 1) splitSegment(whole, parts);
        }
      }
      for (ArmSegment& s : splitSegment(whole, parts)) out.push_back(std::move(s));
    } catch (const SplitError& e) {
      if (e.kind == SplitError::Kind::NotPositive)
        fail(splitField + "[" + std::to_string(e.part) + "]", sp[e.part], e.what());
      if (given) fail(splitField, sp, e.what());
      fail(join(prefix, whole.type() == ArmSegment::Type::BinaryVgt ? "modules" : "links"),
           map[whole.type() == ArmSegment::Type::BinaryVgt ? "modules" : "links"], e.what());
    }
  }

  Arm parse(const YAML::Node& root) const {
    if (!root.IsMap())
      fail("", root,
           "expected a mapping with 'type' or 'segments' at the top level, got " + describe(root));
    Arm arm;
    if (const YAML::Node nn = root["name"]; nn && !nn.IsNull()) {
      if (!nn.IsScalar()) fail("name", nn, "expected a string, got " + describe(nn));
      arm.name = nn.Scalar();
    }
    const YAML::Node segs = root["segments"];
    if (segs) {
      if (root["type"])
        fail("type", root, "expected either 'type' or 'segments' at the top level, not both");
      checkKeys(root, "", {"name", "segments"}, "an arm with 'segments'");
      if (!segs.IsSequence() || segs.size() == 0)
        fail("segments", segs, "expected a non-empty list of segments, got " + describe(segs));
      for (std::size_t i = 0; i < segs.size(); ++i)
        segmentSpec(segs[i], "segments[" + std::to_string(i) + "]", false, arm.segments);
    } else {
      if (!root["type"])
        fail("type", root,
             "missing; expected 'type' (binary_vgt or revolute) or a 'segments' list");
      segmentSpec(root, "", true, arm.segments);
    }
    return arm;
  }

 private:
  bool wholeOnly_;
};

Arm parse(const std::string& yamlText, const std::string& source, bool wholeOnly) {
  // Duplicate keys, deep nesting and alias bombs refused (yaml_fields.hpp).
  const YAML::Node root = detail::parseYamlDocument(yamlText, source);
  const ArmParser parser(source, wholeOnly);
  try {
    return parser.parse(root);
  } catch (const YAML::Exception& e) {  // anything the checks above did not anticipate
    throw std::runtime_error(source + ": malformed arm description: " + e.what());
  }
}

}  // namespace

Arm parseArm(const std::string& yamlText, const std::string& source) {
  return parse(yamlText, source, false);
}

Arm loadArm(const std::string& path, const std::vector<int>& split) {
  constexpr std::size_t kMaxArmBytes = std::size_t{16} << 20;  // a description, not data
  const std::string text = detail::readTextFile(path, kMaxArmBytes, "arm file");
  Arm arm = parse(text, path, !split.empty());
  if (arm.name.empty()) arm.name = detail::fileStem(path);
  if (split.empty()) return arm;
  std::string label = "--split ";
  for (std::size_t i = 0; i < split.size(); ++i) label += (i ? "," : "") + std::to_string(split[i]);
  label += " of " + path;
  try {
    return resplitArm(arm, std::vector<long long>(split.begin(), split.end()));
  } catch (const SplitError& e) {
    const std::string field =
        e.kind == SplitError::Kind::NotPositive ? "split[" + std::to_string(e.part) + "]" : "split";
    throw std::runtime_error(label + ": field '" + field + "': " + e.what());
  } catch (const std::invalid_argument& e) {  // joinedSegment: descriptions of different kinds
    throw std::invalid_argument(label + ": the file holds segments of different kinds; " +
                                e.what());
  }
}

}  // namespace dmg
