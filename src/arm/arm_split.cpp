#include "dmg/arm/arm_split.hpp"

#include <climits>
#include <sstream>

#include "dmg/arm/convolved_density.hpp"

namespace dmg {

std::string countText(long double count) {
  std::ostringstream o;
  o.precision(count < 1e15L ? 15 : 6);
  o << static_cast<double>(count);
  return o.str();
}

std::string configurationsText(const ArmSegment& segment) {
  return std::to_string(segment.statesPerModule()) + "^" + std::to_string(segment.modules()) +
         " = " + countText(segment.configurationCount()) + " configurations";
}

std::vector<ArmSegment> splitSegment(const ArmSegment& whole, const std::vector<long long>& parts) {
  const bool vgt = whole.type() == ArmSegment::Type::BinaryVgt;
  const int total = whole.modules();
  const std::vector<long long> cut = parts.empty() ? std::vector<long long>{total} : parts;
  long long sum = 0;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    if (cut[i] < 1)
      throw SplitError(SplitError::Kind::NotPositive, i,
                       "expected a positive integer, got " + std::to_string(cut[i]));
    sum = cut[i] > LLONG_MAX - sum ? LLONG_MAX : sum + cut[i];  // a file may hold any integer
  }
  if (sum != total)
    throw SplitError(SplitError::Kind::WrongSum, cut.size(),
                     "expected parts summing to " + std::to_string(total) + " (" +
                         (vgt ? "'modules'" : "the number of 'links'") + "), got a sum of " +
                         std::to_string(sum));
  std::vector<ArmSegment> out;
  int at = 0;
  for (std::size_t p = 0; p < cut.size(); ++p) {
    const int m = static_cast<int>(cut[p]);
    // One part is the chain itself: not built again (a revolute chain's tables are m·K poses).
    ArmSegment seg =
        cut.size() == 1 ? whole
        : vgt           ? ArmSegment::binaryVgt(m, whole.lMin(), whole.lMax(), whole.s())
              : ArmSegment::revolute({whole.links().begin() + at, whole.links().begin() + at + m},
                                     whole.stops());
    if (!seg.bruteForceFeasible())
      throw SplitError(SplitError::Kind::TooLarge, p,
                       "a segment of " + std::to_string(m) + (vgt ? " modules" : " links") +
                           " has " + configurationsText(seg) +
                           ", more than the brute-force limit 2^32 = 4294967296; expected " +
                           (parts.empty() ? "a 'split' into smaller segments" : "smaller parts"));
    out.push_back(std::move(seg));
    at += m;
  }
  return out;
}

Arm resplitArm(const Arm& arm, const std::vector<long long>& parts) {
  Arm out;
  out.name = arm.name;
  out.segments = splitSegment(joinedSegment(arm), parts);
  return out;
}

}  // namespace dmg
