// Small helpers the `dmg` subcommands share (private to the tool).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dmg::cli {

/// A finite number in [low, high] (CLI11's Range lets NaN through: every comparison is false).
inline CLI::Validator finiteIn(double low, double high, bool lowExclusive, const std::string& what) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < low ||
            (lowExclusive && v == low) || v > high)
          return "expected " + what + ", got " + text;
        return {};
      },
      what);
}

/// Fails early, before long work, when `path` cannot be created (missing folder, no
/// permission). Leaves nothing behind.
inline void checkWritable(const std::string& path, const std::string& what) {
  const std::string probe = path + ".probe";
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(what + " '" + path + "': cannot be written (does its folder exist?)");
  }
  std::remove(probe.c_str());
}

/// Reads a states file: one `x,y,theta` per line; blank lines, `#` comments and a first line
/// starting with "x" (a header) are skipped. Calls `state` for each; throws naming the file,
/// the line and what was expected at the first malformed line.
inline void forEachState(const std::string& path, const std::function<void(double, double, double)>& state) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("states file '" + path + "': cannot open");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double x, y, t;
    char c1 = 0, c2 = 0;
    if (!(fields >> x >> c1 >> y >> c2 >> t) || c1 != ',' || c2 != ',' || !(fields >> std::ws).eof() ||
        !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(t)) {
      if (number == 1 && line.rfind("x", 0) == 0) continue;
      throw std::runtime_error("states file '" + path + "' line " + std::to_string(number) +
                               ": expected x,y,theta (three finite numbers), got '" + line + "'");
    }
    state(x, y, t);
  }
}

}  // namespace dmg::cli
