// The largest planning budgets dmg accepts: a planning time, a benchmark's run count and its
// memory limit. The .cfg reader ([benchmark] time_limit, run_count, mem_limit), the CLI
// (--runtime, --time, --runs) and the library calls that hand them to OMPL (solvePlan,
// solveArmSetup, runCheckerBenchmark) all check against these constants, and each refuses a
// value beyond them with an error naming its field and the maximum: a value is never
// clamped, since a clamped budget would be a run the user did not ask for.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dmg {

/// Seconds. OMPL turns a time limit into a deadline system_clock::now() + seconds(t), in
/// 64-bit nanoseconds since 1970: that sum overflows once t passes 2^63 ns (9.2e9 s) less the
/// time since 1970 (about 7.4e9 s in 2026), and the deadline then lies in the past, so every
/// run "fails" at once (time_limit = 1e10 did that). 1e9 s (31.7 years) stays representable
/// until the year 2230.
constexpr double kMaxPlanningSeconds = 1e9;

/// Runs per planner and checker of a benchmark. OMPL's Benchmark keeps every run's properties
/// (a map of some 20 strings) in memory until the log is written, so the count bounds memory.
constexpr double kMaxBenchmarkRuns = 100000;

/// Megabytes, a benchmark run's memory limit. OMPL converts it to a 64-bit byte count
/// (MB · 2^20 plus the process's use), which overflows past 1.7e13 MB; 1e9 MB (a petabyte)
/// is beyond any machine and far from that.
constexpr double kMaxBenchmarkMemoryMB = 1e9;

/// Metres and radians: the bounds of a problem's coordinates (volume, start, goal) and of its
/// headings, shared by the .cfg reader and the CLI's --start/--goal/--volume. Beyond 1e9 m the
/// margins and cells that follow the map overflow the geometry, and OMPL's extent of the space
/// (the volume's diagonal) overflows a double near 1e154. A double of 1e6 rad is exact to
/// 1.2e-10 rad, far finer than any grid's orientation step, so wrapping it into [−π, π) keeps
/// the heading; at 1e17 the spacing of doubles is 16 rad and a written θ names no heading.
constexpr double kMaxProblemCoordinate = 1e9;
constexpr double kMaxHeading = 1e6;

namespace detail {

/// A limit as written in messages: %g without its exponent's "+0" (1e9, 0.5, 100000), or
/// %.17g where %g would not read back as the same double.
inline std::string limitText(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%g", v);
  if (std::strtod(text, nullptr) != v) {
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
  }
  std::string s = text;
  if (const auto e = s.find("e+"); e != std::string::npos) s.erase(e + 1, 1);
  if (const auto e = s.find("e-0"); e != std::string::npos) s.erase(e + 2, 1);
  if (const auto e = s.find("e0"); e != std::string::npos) s.erase(e + 1, 1);
  return s;
}

}  // namespace detail

/// Throws std::invalid_argument "<field>: expected seconds in (0, 1e9], got <seconds> (...)"
/// unless 0 < seconds <= kMaxPlanningSeconds (NaN fails too).
inline void requirePlanningSeconds(double seconds, const std::string& field) {
  if (!(seconds > 0 && seconds <= kMaxPlanningSeconds)) {
    char got[40];
    std::snprintf(got, sizeof got, "%.17g", seconds);
    throw std::invalid_argument(
        field + ": expected seconds in (0, " + detail::limitText(kMaxPlanningSeconds) + "], got " +
        got +
        " (OMPL's deadline, now + seconds in 64-bit "
        "nanoseconds, is representable up to that; core/planning_limits.hpp)");
  }
}

}  // namespace dmg
