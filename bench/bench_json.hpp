// Writing a benchmark's table as JSON (`--json FILE`), shared by the bench programs.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>

namespace dmg::bench {

/// Writes `table` to `path` (nothing when path is empty); false, after a message on stderr
/// naming `program` and the path, when the file cannot be written.
inline bool writeJson(const std::string& path, const nlohmann::json& table, const char* program) {
  if (path.empty()) return true;
  std::ofstream file(path);
  file << table.dump(2) << '\n';
  if (file) return true;
  std::fprintf(stderr, "%s: cannot write %s\n", program, path.c_str());
  return false;
}

}  // namespace dmg::bench
