// `--split` of `dmg workspace` and `dmg ik`: the arm file read with the command line's split
// in place of its own. Private to the tool.
//
// The split is applied before the arm is built, by the arm files' own rule (the `split:` key,
// include/dmg/arm/arm.hpp, parsed by parseArm): building the arm first would refuse a file without
// `split:` whose one segment is too long for brute force (60^6 configurations) before the
// command line could cut it. So the description's `split:` is replaced in the YAML and the
// text parsed again; no second copy of the rule exists here.
//
//   1. The file is parsed with every description cut into single modules (always within the
//      brute-force limit): an error there is the file's own, and loadArm() reports it with
//      the file's line numbers.
//   2. One description of the whole arm: the file's top-level one, or, for a `segments:` list,
//      the segments of step 1 joined (joinedSegment: one kind, same parameters).
//   3. Its `split:` set to the command line's parts, parsed: the only errors left are the
//      split's (sum, positive parts, brute-force limit), named as "--split A,B of FILE".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_density.hpp"

namespace dmg::cli {

namespace arm_split_detail {

/// Every module its own segment (step 1), where the description says how many it has; a
/// description that does not is left alone for the parser to refuse.
inline void cutIntoModules(YAML::Node description) {
  if (!description.IsMap()) return;
  long long count = 0;
  try {
    if (description["modules"] && description["modules"].IsScalar())
      count = description["modules"].as<long long>();
    else if (description["links"] && description["links"].IsSequence())
      count = static_cast<long long>(description["links"].size());
  } catch (const YAML::Exception&) {
    return;
  }
  if (count < 1 || count > 100000) return;
  description["split"] = std::vector<int>(static_cast<std::size_t>(count), 1);
}

/// A number as YAML text that reads back as the same double.
inline std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Step 2 for a `segments:` list: the joined segment as one top-level description.
inline YAML::Node describe(const ArmSegment& s, const std::string& name) {
  YAML::Node d;
  if (!name.empty()) d["name"] = name;
  d["type"] = s.typeName();
  if (s.type() == ArmSegment::Type::BinaryVgt) {
    d["modules"] = s.modules();
    d["l_min"] = exact(s.lMin());
    d["l_max"] = exact(s.lMax());
    d["s"] = exact(s.s());
  } else {
    d["stops"] = s.stops();
    for (double l : s.links()) d["links"].push_back(exact(l));
  }
  return d;
}

}  // namespace arm_split_detail

/// The arm of `path`, cut into segments of `parts` modules (base first) when `parts` is not
/// empty, else as the file says. Throws std::runtime_error naming the file (and its line) for
/// an error of the file, "--split …" for a split that does not fit the arm.
inline Arm loadArmWithSplit(const std::string& path, const std::vector<int>& parts) {
  if (parts.empty()) return loadArm(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception&) {
    loadArm(path);  // reports the missing file or the syntax error as the library words it
    throw;
  }
  const bool list = root.IsMap() && root["segments"];
  YAML::Node modules = YAML::Clone(root);
  if (list && modules["segments"].IsSequence())
    for (YAML::Node segment : modules["segments"]) arm_split_detail::cutIntoModules(segment);
  else
    arm_split_detail::cutIntoModules(modules);
  Arm singles;
  try {
    singles = parseArm(YAML::Dump(modules), path);
  } catch (const std::runtime_error&) {
    loadArm(path);  // the file's own error, with the file's line numbers
    throw;
  }

  std::string label = "--split ";
  for (std::size_t i = 0; i < parts.size(); ++i) label += (i ? "," : "") + std::to_string(parts[i]);
  label += " of " + path;
  YAML::Node whole;
  if (list) {
    try {
      whole = arm_split_detail::describe(joinedSegment(singles), singles.name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(label + ": the file holds segments of different kinds; " +
                                  e.what());
    }
  } else {
    whole = YAML::Clone(root);
  }
  whole["split"] = parts;
  try {
    Arm arm = parseArm(YAML::Dump(whole), label);
    if (arm.name.empty()) arm.name = std::filesystem::path(path).stem().string();  // as loadArm
    return arm;
  } catch (const std::runtime_error& e) {
    // Line numbers here would point into the rewritten text, not the user's file: dropped.
    throw std::runtime_error(std::regex_replace(e.what(), std::regex(R"( \(line [0-9]+\))"), ""));
  }
}

}  // namespace dmg::cli
