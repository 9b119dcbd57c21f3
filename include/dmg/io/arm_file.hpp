// Arm files (YAML): reading the discretely actuated arms of dmg/arm/arm.hpp.
//
// A file holds either one segment description at the top level, or a `segments:` list of
// them (base first); every description may carry a `split:` that cuts it into consecutive
// segments (the paper's halves, each computed by brute force, the whole by convolution).
//
//   name: vgt12                 # optional (default: the file name without extension)
//   type: binary_vgt            # or: revolute
//   modules: 12                 # binary_vgt: integer >= 1
//   l_min: 0.12                 # binary_vgt: actuator lengths, 0 < l_min < l_max (metres)
//   l_max: 0.2
//   s: 0.2                      # binary_vgt: crossbar length > 0
//   split: [6, 6]               # optional: positive integers summing to the module count
//
//   type: revolute
//   stops: 60                   # revolute: K >= 1 (at most 2^20)
//   links: [0.2, 0.3, 0.3, 0.2, 0.3, 0.4]   # revolute: lengths >= 0, one per joint
//   split: [3, 3]               # optional: sums to the number of links
//
//   segments:                   # heterogeneous arms
//     - {type: binary_vgt, modules: 6, l_min: 0.12, l_max: 0.2, s: 0.2}
//     - {type: revolute, stops: 60, links: [0.2, 0.3]}
//
// Unknown keys are errors (they are usually typos). The VGT geometry must be possible in all
// 8 states (the circles of dmg/arm/arm.hpp must intersect in two points). Each resulting
// segment must have at most kMaxBruteForceConfigurations configurations, since it is computed
// by brute force; split longer arms. Every error is a std::runtime_error whose message names the
// file, the field (e.g. `segments[1].links[2]`, with its line) and what was expected.
//
// The split rule is dmg/arm/arm_split.hpp's, for a file's `split:` and a split given at run
// time alike.
#pragma once

#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"

namespace dmg {

/// Reads an arm file (schema above). Throws std::runtime_error naming the file and field.
///
/// A non-empty `split` replaces the file's own: the file's descriptions are read whole and
/// joined into one chain (one kind, same parameters, as joinedSegment), which is then cut into
/// segments of `split` modules, base first. It applies before any segment is built, so it can
/// cut a file whose one segment is too long for brute force. A split that does not fit is a
/// std::runtime_error (std::invalid_argument for descriptions of different kinds) naming it
/// as "--split A,B of FILE" and the rule it breaks.
Arm loadArm(const std::string& path, const std::vector<int>& split = {});
/// Parses arm YAML text; `source` names it in error messages.
Arm parseArm(const std::string& yamlText, const std::string& source = "<string>");

}  // namespace dmg
