// End-to-end tests of `dmg update`: a saved class grid brought up to date with an edited map
// equals, byte for byte, the grid `dmg cspace` builds from the edited map (the independent
// reference: a full build through the FFTs); the wrong map, a grid with overlap values or a
// missing file are refused with a message naming them, and leave the output untouched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dmg/cspace/cspace.hpp"
#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::runDmg;

/// A 10 × 6 m room with fixed bounds (so both maps give the same state box) and a crate at x.
std::string roomYaml(double crateX) {
  return "bounds: [0, 0, 10, 6]\n"
         "polygons:\n"
         "  - outer: [[0, 0], [10, 0], [10, 0.2], [0, 0.2]]\n"
         "  - outer: [[0, 5.8], [10, 5.8], [10, 6], [0, 6]]\n"
         "  - outer: [[4, 1], [4.4, 1], [4.4, 4], [4, 4]]\n"
         "  - outer: [[" +
         std::to_string(crateX) + ", 3], [" + std::to_string(crateX + 0.8) + ", 3], [" +
         std::to_string(crateX + 0.8) + ", 3.8], [" + std::to_string(crateX) + ", 3.8]]\n";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<std::uint8_t> classes(const std::string& gridPath) {
  const OverlapGrid g = loadOverlapGrid(gridPath);
  return std::vector<std::uint8_t>(g.classData(), g.classData() + g.classBytes());
}

struct Room {
  std::string dir, old, now, robot, grid;
};

Room makeRoom() {
  Room r;
  r.dir = test::testDir();
  r.old = r.dir + "old.yaml", r.now = r.dir + "new.yaml", r.robot = r.dir + "robot.yaml",
  r.grid = r.dir + "g.dmgc";
  write(r.old, roomYaml(6.0));
  write(r.now, roomYaml(7.3));
  write(r.robot, "type: polygon\npoints: [[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]]\n");
  return r;
}

std::string build(const Room& r, const std::string& map, const std::string& out,
                  const std::string& extra = "--no-overlap") {
  return "cspace --map " + quoted(map) + " --robot " + quoted(r.robot) +
         " --cell 0.05 --orientations 16 " + extra + " -o " + quoted(out);
}

TEST(UpdateCli, AnUpdatedGridEqualsTheEditedMapsBuildAndCanReplaceItsFile) {
  const Room r = makeRoom();
  ASSERT_EQ(runDmg(r.dir, build(r, r.old, r.grid)).code, 0);
  const std::string rebuilt = r.dir + "rebuilt.dmgc", updated = r.dir + "updated.dmgc";
  ASSERT_EQ(runDmg(r.dir, build(r, r.now, rebuilt)).code, 0);
  const std::vector<std::uint8_t> before = classes(r.grid);
  ASSERT_NE(before, classes(rebuilt)) << "the edit changes nothing: the test would prove nothing";

  const test::CliRun u = runDmg(r.dir, "update " + quoted(r.grid) + " --from " + quoted(r.old) +
                                           " --map " + quoted(r.now) + " --robot " +
                                           quoted(r.robot) + " -o " + quoted(updated) + " --json");
  ASSERT_EQ(u.code, 0) << u.err;
  const auto s = nlohmann::json::parse(u.out);
  EXPECT_EQ(s["polygons_removed"], 1);
  EXPECT_EQ(s["polygons_added"], 1);
  EXPECT_GT(s["changed_samples"].get<std::size_t>(), 0u);
  // Local: the crate and the robot's reach, a small part of the room's samples.
  EXPECT_LT(s["recomputed_samples"].get<std::size_t>(), s["samples"].get<std::size_t>() / 4);
  EXPECT_EQ(classes(updated), classes(rebuilt));
  EXPECT_EQ(classes(r.grid), before) << "-o given: the input grid must stay as it was";

  // Without -o the grid file itself is replaced (atomically), and then equals the rebuild.
  const test::CliRun inPlace =
      runDmg(r.dir, "update " + quoted(r.grid) + " --from " + quoted(r.old) + " --map " +
                        quoted(r.now) + " --robot " + quoted(r.robot));
  ASSERT_EQ(inPlace.code, 0) << inPlace.err;
  EXPECT_NE(inPlace.out.find("changed class"), std::string::npos) << inPlace.out;
  EXPECT_EQ(classes(r.grid), classes(rebuilt));
}

TEST(UpdateCli, TheWrongMapAGridWithOverlapOrAMissingFileIsRefusedAndNothingIsWritten) {
  const Room r = makeRoom();
  ASSERT_EQ(runDmg(r.dir, build(r, r.old, r.grid)).code, 0);
  const std::vector<std::uint8_t> before = classes(r.grid);
  const std::string out = r.dir + "out.dmgc";
  // --from names a map the grid was not built for.
  const test::CliRun wrong =
      runDmg(r.dir, "update " + quoted(r.grid) + " --from " + quoted(r.now) + " --map " +
                        quoted(r.old) + " --robot " + quoted(r.robot) + " -o " + quoted(out));
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.err.find("another map"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("g.dmgc"), std::string::npos) << wrong.err;
  EXPECT_FALSE(fs::exists(out));
  // A grid that holds overlap values c.
  const std::string withC = r.dir + "c.dmgc";
  ASSERT_EQ(runDmg(r.dir, build(r, r.old, withC, "")).code, 0);
  const test::CliRun c =
      runDmg(r.dir, "update " + quoted(withC) + " --from " + quoted(r.old) + " --map " +
                        quoted(r.now) + " --robot " + quoted(r.robot) + " -o " + quoted(out));
  EXPECT_NE(c.code, 0);
  EXPECT_NE(c.err.find("overlap"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(out));
  // A missing edited map.
  const test::CliRun missing =
      runDmg(r.dir, "update " + quoted(r.grid) + " --from " + quoted(r.old) + " --map " +
                        quoted(r.dir + "nope.yaml") + " --robot " + quoted(r.robot));
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos) << missing.err;
  EXPECT_EQ(classes(r.grid), before) << "a refused update must leave the grid as it was";
}

}  // namespace
}  // namespace dmg
