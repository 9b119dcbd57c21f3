// States files: SE(2) states x,y,theta, one a line, as `dmg query` and `dmg check` read them.
#pragma once

#include <functional>
#include <string>

namespace dmg {

/// Reads a states file: one `x,y,theta` per line; blank lines, `#` comments and a first line
/// starting with "x" (a header) are skipped. Calls `state` for each, as it is read (so a long
/// file streams); throws std::runtime_error naming the file, the line and what was expected
/// at the first malformed line.
void forEachState(const std::string& path, const std::function<void(double, double, double)>& state);

}  // namespace dmg
