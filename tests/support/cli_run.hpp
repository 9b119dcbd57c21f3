// Running the built `dmg` executable as a user would, for end-to-end tests (DMG_CLI is its
// path, set by CMake).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace dmg::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A fresh directory for the current test under gtest's temp dir, with a trailing '/'.
inline std::string testDir(const std::string& prefix = "dmg_cli_") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    (prefix + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string() + "/";
}

/// Single-quoted for the shell.
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `dmg <args>` (args already shell-quoted where needed) in `dir`'s files, capturing
/// stdout and stderr.
inline CliRun runDmg(const std::string& dir, const std::string& args) {
  const std::string outPath = dir + "stdout.txt", errPath = dir + "stderr.txt";
  const std::string command = quoted(DMG_CLI) + " " + args + " >" + quoted(outPath) + " 2>" +
                              quoted(errPath) + " </dev/null";
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = status == -1 ? -1 : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  r.out = readAll(outPath);
  r.err = readAll(errPath);
  return r;
}

}  // namespace dmg::test
