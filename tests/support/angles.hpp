// The angle helpers of the angle-wrap property tests (tests/io/test_angle_wrap.cpp and
// tests/cli/test_angle_cli.cpp): exact printing, the gap on the circle, and how far two
// doubles for one angle may be apart.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "dmg/core/se2.hpp"

namespace dmg::test {

/// v at 17 significant digits: reads back as the same double.
inline std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

/// a − b on the circle, in [−π, π]: 0 when they are the same angle.
inline double circleGap(double a, double b) { return std::remainder(a - b, kTwoPi); }

/// How far two doubles for one angle may be apart: θ + 2πk (|k| <= 3) rounds at the size of
/// θ + 20, fmod is exact, the one subtraction of 2π rounds, and 2π as a double is off by
/// 2.4e-16 per turn, which large angles accumulate.
inline double tolerance(double theta) { return 1e-15 * (25 + std::fabs(theta)); }

}  // namespace dmg::test
