// Cutting a chain of modules into the segments that are computed by brute force: the one rule
// behind an arm file's `split:` (dmg/io/arm_file.hpp), a split given at run time (`dmg
// workspace --split`) and the size checks of the commands that enumerate segments.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"

namespace dmg {

/// A split that does not fit its chain. `part` indexes the offending part (for TooLarge the
/// first segment beyond the limit); readers use kind and part to name the field at fault.
class SplitError : public std::invalid_argument {
 public:
  enum class Kind { NotPositive, WrongSum, TooLarge };
  SplitError(Kind kind, std::size_t part, const std::string& what)
      : std::invalid_argument(what), kind(kind), part(part) {}
  Kind kind;
  std::size_t part;
};

/// A configuration count as people read it: every digit below 10^15, else 6 significant ones.
std::string countText(long double count);
/// "8^12 = 68719476736 configurations": a segment's size in messages.
std::string configurationsText(const ArmSegment& segment);

/// `whole` cut into consecutive segments of `parts` modules, base first; empty `parts` keeps
/// it whole. Throws SplitError for a part < 1, parts not summing to whole.modules(), or a
/// resulting segment with more than kMaxBruteForceConfigurations configurations.
std::vector<ArmSegment> splitSegment(const ArmSegment& whole, const std::vector<long long>& parts);

/// The arm re-cut: its segments joined into one chain (joinedSegment, which throws
/// std::invalid_argument for segments of different kinds), then split by `parts`.
Arm resplitArm(const Arm& arm, const std::vector<long long>& parts);

}  // namespace dmg
