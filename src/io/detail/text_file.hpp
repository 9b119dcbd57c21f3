// Reading the small text files users write (maps, robots, problems, arms), private header.
#pragma once

#include <cstddef>
#include <fstream>  // for the includers that rely on it
#include <stdexcept>
#include <string>

#include "core/detail/input_file.hpp"

namespace dmg::detail {

/// The whole file by the input rule (core/detail/input_file.hpp: only a regular file, never
/// blocking on a FIFO), refusing (with the path and `kind` in the message) files over
/// maxBytes: a description file never needs unbounded memory. A leading UTF-8 byte order mark
/// is removed.
inline std::string readTextFile(const std::string& path, std::size_t maxBytes,
                                const std::string& kind) {
  return readWholeFile(path, maxBytes, kind);
}

/// The file name without folder and extension: the default name of what a file describes.
inline std::string fileStem(const std::string& path) {
  std::string base = path.substr(path.find_last_of("/\\") + 1);
  if (const auto dot = base.find_last_of('.'); dot != std::string::npos && dot > 0)
    base = base.substr(0, dot);
  return base;
}

}  // namespace dmg::detail
