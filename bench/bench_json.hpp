// Writing a benchmark's table as JSON (`--json FILE`) and its goal lines, shared by the bench
// programs.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <optional>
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

/// Prints "Goal TEXT: VERDICT, MEASURED" (VERDICT "met", "NOT met", or `notJudged` when `met`
/// is empty) and appends {goal, verdict, met (null when not judged), measured, value} to
/// `goals`. Text only: a goal never changes the exit code.
inline void printGoal(nlohmann::json& goals, const std::string& text, std::optional<bool> met,
                      const std::string& measured, double value,
                      const char* notJudged = "not judged") {
  const char* verdict = met ? (*met ? "met" : "NOT met") : notJudged;
  std::printf("Goal %s: %s, %s\n", text.c_str(), verdict, measured.c_str());
  goals.push_back({{"goal", text},
                   {"verdict", verdict},
                   {"met", met ? nlohmann::json(*met) : nlohmann::json(nullptr)},
                   {"measured", measured},
                   {"value", value}});
}

}  // namespace dmg::bench
