// States files: SE(2) states x,y,theta, one a line, as `dmg query` and `dmg check` read them.
#pragma once

#include <functional>
#include <string>

namespace dmg {

/// Reads a states file: one `x,y,theta` per line; blank lines, `#` comments and a first line
/// starting with "x" (a header) are skipped. Calls `state` for each, as it is read (so a long
/// file streams), with theta wrapped into OMPL's SE(2) range [−π, π) (wrapAngleSo2), so that
/// θ and θ + 2πk are the same state everywhere (π arrives as −π). A line is read by the one
/// number-list parser (dmg/core/number_list.hpp, poseList). Throws std::runtime_error at the
/// first malformed line with that parser's message led by "states file 'PATH' line N": what
/// was expected, the line, and why (the field x, y or theta when one is empty, text or
/// non-finite). A CRLF line end is accepted.
void forEachState(const std::string& path,
                  const std::function<void(double, double, double)>& state);

}  // namespace dmg
