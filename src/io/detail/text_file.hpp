// Reading the small text files users write (maps, robots, problems, arms), private header.
#pragma once

#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string>

namespace dmg::detail {

/// The whole file, refusing (with the path and `kind` in the message) files over maxBytes:
/// a description file never needs unbounded memory.
inline std::string readTextFile(const std::string& path, std::size_t maxBytes, const std::string& kind) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open " + kind);
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0 || static_cast<std::size_t>(size) > maxBytes)
    throw std::runtime_error(path + ": expected a " + kind + " of at most " + std::to_string(maxBytes >> 20) + " MiB");
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (in.gcount() != size) throw std::runtime_error(path + ": cannot read " + kind);
  return text;
}

/// The file name without folder and extension: the default name of what a file describes.
inline std::string fileStem(const std::string& path) {
  std::string base = path.substr(path.find_last_of("/\\") + 1);
  if (const auto dot = base.find_last_of('.'); dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base;
}

}  // namespace dmg::detail
