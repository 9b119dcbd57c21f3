// States files: SE(2) states x,y,theta, one a line, as `dmg query` and `dmg check` read them.
#pragma once

#include <functional>
#include <string>

namespace dmg {

/// Reads a states file: one `x,y,theta` per line; blank lines, `#` comments and a first line
/// starting with "x" (a header) are skipped. Calls `state` for each, as it is read (so a long
/// file streams), with theta wrapped into OMPL's SE(2) range [−π, π) (wrapAngleSo2), so that
/// θ and θ + 2πk are the same state everywhere (π arrives as −π). Throws std::runtime_error
/// naming the file, the line and what was expected at the first malformed line, and the field
/// (x, y or theta) when it holds NaN or ±inf.
void forEachState(const std::string& path, const std::function<void(double, double, double)>& state);

}  // namespace dmg
