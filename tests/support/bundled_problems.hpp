// The problems the soundness tests run on: every .cfg below maps/ (globbed at run time, so a
// new bundled problem is covered without touching a test), optionally a folder named by an
// environment variable (OMPL.app's resources, say), and test names made from their paths.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace dmg::test {

/// A positive integer from the environment, or `dflt` when unset or not one.
inline long envLong(const char* name, long dflt) {
  const char* v = std::getenv(name);
  if (!v || !*v) return dflt;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end != v && n > 0 ? n : dflt;
}

/// The .cfg files below maps/, plus those below the folder `extraFolderEnv` names (when not
/// null and set), sorted.
inline std::vector<std::string> bundledProblems(const char* extraFolderEnv = nullptr) {
  namespace fs = std::filesystem;
  std::vector<std::string> roots{std::string(DMG_SOURCE_DIR) + "/maps"};
  if (const char* extra = extraFolderEnv ? std::getenv(extraFolderEnv) : nullptr; extra && *extra)
    roots.push_back(extra);
  std::vector<std::string> files;
  for (const std::string& root : roots) {
    if (!fs::is_directory(root)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file() && e.path().extension() == ".cfg") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// A GoogleTest-safe name: the path below maps/ without ".cfg" ("ompl_mazes_normal"), or
/// "extra_<stem>" for a problem outside maps/.
inline std::string problemTestName(const std::string& path) {
  namespace fs = std::filesystem;
  std::string rel = fs::path(path).lexically_relative(fs::path(DMG_SOURCE_DIR) / "maps").string();
  if (rel.empty() || rel.rfind("..", 0) == 0) rel = "extra_" + fs::path(path).stem().string();
  if (rel.size() >= 4 && rel.compare(rel.size() - 4, 4, ".cfg") == 0) rel.resize(rel.size() - 4);
  for (char& c : rel)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return rel;
}

}  // namespace dmg::test
