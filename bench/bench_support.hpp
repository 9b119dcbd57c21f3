// What every benchmark program shares: wall-clock timing, medians, readable durations, peak
// resident memory.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>

namespace dmg::bench {

using Clock = std::chrono::steady_clock;

/// Wall-clock seconds of one call of f.
template <class F>
double seconds(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Seconds since t.
inline double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// "95 ns", "8.12 us", "3.4 ms", "2.51 s".
inline std::string fmtTime(double s) {
  char buf[32];
  if (s < 1e-6)
    std::snprintf(buf, sizeof buf, "%.0f ns", s * 1e9);
  else if (s < 1e-3)
    std::snprintf(buf, sizeof buf, "%.2f us", s * 1e6);
  else if (s < 1)
    std::snprintf(buf, sizeof buf, "%.1f ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

/// Peak resident set of the whole process so far, in bytes (getrusage ru_maxrss, KiB on
/// Linux); 0 when unavailable.
inline double peakRssBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return 1024.0 * static_cast<double>(usage.ru_maxrss);
}

/// Resets the kernel's high-water mark of this process's resident set (Linux: "5" written to
/// /proc/self/clear_refs), so that peakSinceResetBytes() measures one step. False when the
/// kernel does not allow it.
inline bool resetPeakRss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  f.flush();
  return static_cast<bool>(f);
}

/// VmHWM of /proc/self/status in bytes: the peak resident set since the last resetPeakRss()
/// (or since the start); 0 when unavailable.
inline double peakSinceResetBytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0;
}

/// "812 MB", "1.42 GB" (decimal units).
inline std::string fmtBytes(double b) {
  char buf[32];
  if (b < 1e9)
    std::snprintf(buf, sizeof buf, "%.0f MB", b / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.2f GB", b / 1e9);
  return buf;
}

}  // namespace dmg::bench
