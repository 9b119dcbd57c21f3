// The arm file reader (include/dmg/io/arm_file.hpp) with a split given at run time: the arm
// equals the file with that `split:` written in, and a split that does not fit is named with
// the file. The reader's field errors without a split are tests/arm/test_arm.cpp's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dmg/arm/convolved_density.hpp"
#include "dmg/io/arm_file.hpp"

namespace dmg {
namespace {

/// This suite's folder under gtest's temp dir, with a trailing '/'.
std::string freshDir() {
  const std::string dir = ::testing::TempDir() + "dmg_arm_file/";
  std::filesystem::create_directories(dir);
  return dir;
}

const std::string kVgt11 = "type: binary_vgt\nmodules: 11\nl_min: 0.12\nl_max: 0.2\ns: 0.2\n";

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir + name) << text;
  return dir + name;
}

std::string loadError(const std::string& path, const std::vector<int>& split) {
  try {
    (void)loadArm(path, split);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

void expectAll(const std::string& message, const std::vector<std::string>& needles) {
  for (const std::string& n : needles)
    EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' not in: " << message;
}

TEST(LoadArmSplit, EqualsTheFileWithThatSplit) {
  const std::string dir = freshDir();
  const std::string arm = write(dir, "arm.yaml", kVgt11);  // 8^11: beyond brute force whole
  const std::string ref = write(dir, "ref.yaml", kVgt11 + "split: [5, 6]\n");
  expectAll(loadError(arm, {}), {arm, "'modules'", "brute-force limit"});
  const Arm cut = loadArm(arm, {5, 6}), expected = loadArm(ref);
  EXPECT_EQ(cut.name, "arm");  // the file's stem, as without a split
  ASSERT_EQ(cut.segments.size(), expected.segments.size());
  for (std::size_t i = 0; i < cut.segments.size(); ++i)
    EXPECT_TRUE(sameSegment(cut.segments[i], expected.segments[i]));
  // The file's own split is replaced, not checked: a run-time split is how a wrong one is fixed.
  const std::string wrong = write(dir, "wrong.yaml", kVgt11 + "split: [5, 5]\n");
  EXPECT_EQ(loadArm(wrong, {4, 7}).segments.at(1).modules(), 7);
}

TEST(LoadArmSplit, JoinsASegmentsList) {
  const std::string dir = freshDir();
  const std::string list =
      write(dir, "list.yaml",
            "name: pair\nsegments:\n  - {type: revolute, stops: 8, links: [0.1, 0.2]}\n"
            "  - {type: revolute, stops: 8, links: [0.3], split: [1]}\n");
  const Arm cut = loadArm(list, {1, 2});
  EXPECT_EQ(cut.name, "pair");
  ASSERT_EQ(cut.segments.size(), 2u);
  EXPECT_EQ(cut.segments[0].links(), std::vector<double>({0.1}));
  EXPECT_EQ(cut.segments[1].links(), std::vector<double>({0.2, 0.3}));
  const std::string mixed = write(dir, "mixed.yaml",
                                  "segments:\n  - {type: revolute, stops: 8, links: [0.1]}\n"
                                  "  - {type: revolute, stops: 6, links: [0.3]}\n");
  EXPECT_THROW((void)loadArm(mixed, {2}), std::invalid_argument);
  expectAll(loadError(mixed, {2}), {"--split 2 of " + mixed, "different kinds"});
}

TEST(LoadArmSplit, ASplitThatDoesNotFitIsNamed) {
  const std::string dir = freshDir();
  const std::string arm = write(dir, "arm.yaml", kVgt11);
  expectAll(loadError(arm, {5, 5}),
            {"--split 5,5 of " + arm + ": field 'split': ", "summing to 11", "sum of 10"});
  expectAll(loadError(arm, {0, 11}),
            {"--split 0,11 of " + arm + ": field 'split[0]': ", "positive"});
  expectAll(loadError(arm, {11}),
            {"--split 11 of " + arm + ": field 'split': ", "8^11 = 8589934592", "smaller parts"});
  // The file's own errors stay the file's, with its line.
  const std::string bad = write(dir, "bad.yaml", "type: revolute\nstops: 4\nlinks: [0.2, -0.1]\n");
  expectAll(loadError(bad, {1, 1}), {bad + ": field 'links[1]' (line 3)", ">= 0"});
}

TEST(ArmYamlSplit, ANonPositivePartIsReportedBeforeALaterNonInteger) {
  const std::string base = "type: binary_vgt\nmodules: 4\nl_min: 0.12\nl_max: 0.2\ns: 0.2\n";
  auto error = [&](const std::string& split) {
    try {
      (void)parseArm(base + "split: " + split + "\n", "text");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  expectAll(error("[0, x]"), {"field 'split[0]'", "positive"});
  expectAll(error("[1, x]"), {"field 'split[1]'", "expected an integer"});
  expectAll(error("[1, 1]"), {"field 'split'", "summing to 4"});
}

}  // namespace
}  // namespace dmg
