// Small helpers the `dmg` subcommands share (private to the tool).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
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

}  // namespace dmg::cli
