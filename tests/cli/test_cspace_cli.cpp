// End-to-end tests of `dmg cspace`, `query`, `render` and `export` on a bundled problem and
// on small files written here; bad inputs exit non-zero, name the file or option and leave
// no output behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dmg/cspace/cspace.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/png_image.hpp"
#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::runDmg;

const std::string kProblem = std::string(DMG_SOURCE_DIR) + "/maps/worlds/bugtrap.cfg";

std::string buildArgs(const std::string& out, const std::string& extra = "") {
  return "cspace --problem " + quoted(kProblem) + " --cell 0.2 --orientations 8 " + extra + " -o " +
         quoted(out);
}

TEST(CspaceCli, BuildsQueriesRendersAndExports) {
  const std::string dir = test::testDir();
  const std::string grid = dir + "g.dmgc";
  const test::CliRun built = runDmg(dir, buildArgs(grid, "--json"));
  ASSERT_EQ(built.code, 0) << built.err;
  const auto summary = nlohmann::json::parse(built.out);
  EXPECT_EQ(summary["method"], "rotate");
  EXPECT_EQ(summary["grid"]["orientations"], 8);
  const double free = summary["classes"]["free"], band = summary["classes"]["band"],
               col = summary["classes"]["collision"];
  EXPECT_NEAR(free + band + col, 1.0, 1e-9);

  // The file the CLI wrote is the library's grid: its lookups are the query's answers.
  const OverlapGrid g = loadOverlapGrid(grid);
  std::ofstream(dir + "states.csv") << "x,y,theta\n0,0,0\n1.5,-2.25,0.7\n# comment\n100,0,0\n";
  const test::CliRun q =
      runDmg(dir, "query " + quoted(grid) + " --states " + quoted(dir + "states.csv"));
  ASSERT_EQ(q.code, 0) << q.err;
  std::istringstream lines(q.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "x,y,theta,overlap,class");
  const double states[3][3] = {{0, 0, 0}, {1.5, -2.25, 0.7}, {100, 0, 0}};
  for (const auto& s : states) {
    ASSERT_TRUE(std::getline(lines, line));
    const std::string cls = line.substr(line.rfind(',') + 1);
    EXPECT_EQ(cls, toString(g.classify(s[0], s[1], s[2]))) << line;
  }
  EXPECT_EQ(line.substr(line.rfind(',') + 1), "out_of_bounds");

  const test::CliRun r = runDmg(dir, "render " + quoted(grid) + " --problem " + quoted(kProblem) +
                                         " --theta 0.7 -o " + quoted(dir + "s.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  const RgbImage image = readPng(dir + "s.png");
  EXPECT_EQ(image.width, g.spec().nx * 2);

  const test::CliRun e = runDmg(dir, "export " + quoted(grid) + " -o " + quoted(dir + "c.npy"));
  ASSERT_EQ(e.code, 0) << e.err;
  const NpyArray a = readNpy(dir + "c.npy");
  ASSERT_EQ(a.values.size(), g.spec().size());
  EXPECT_FLOAT_EQ(static_cast<float>(a.values[g.spec().index(3, 4, 5)]),
                  g.overlapData()[g.spec().index(3, 4, 5)]);
}

// The summary reports the world as read, so a user can compare it with what the file holds:
// two overlapping 2 × 2 squares (union 7) and a bow-tie (two lobes of area 1).
TEST(CspaceCli, JsonReportsTheWorldRead) {
  const std::string dir = test::testDir();
  const std::string world = dir + "w.yaml";
  std::ofstream(world) << "bounds: [-5, -5, 10, 10]\npolygons:\n"
                          "  - outer: [[0, 0], [2, 0], [2, 2], [0, 2]]\n"
                          "  - outer: [[1, 1], [3, 1], [3, 3], [1, 3]]\n"
                          "  - outer: [[5, 5], [7, 7], [7, 5], [5, 7]]\n";
  const std::string robot = std::string(DMG_SOURCE_DIR) + "/maps/robots/car.yaml";
  const test::CliRun r =
      runDmg(dir, "cspace --map " + quoted(world) + " --robot " + quoted(robot) +
                      " --cell 0.25 --orientations 4 --json -o " + quoted(dir + "g.dmgc"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_NEAR(summary["world"]["area"].get<double>(), 9.0, 1e-9);
  EXPECT_GE(summary["world"]["polygons"].get<int>(), 2);
  EXPECT_EQ(summary["world"]["source"], world);
  EXPECT_EQ(summary["robot"]["source"], robot);
}

// `--unknown-free` through the CLI: a 10 × 10 ROS map of 0.5 m pixels written here holds 4
// occupied pixels (1 m²) and 3 unknown ones (0.75 m²), apart. Unknown cells are obstacles by
// default and free with the flag: the world read differs by exactly their area.
TEST(CspaceCli, UnknownFreeDropsTheUnknownCells) {
  const std::string dir = test::testDir();
  std::string pixels(100, static_cast<char>(254));  // free: occ = 1 − 254/255 < free_thresh
  for (int p : {11, 12, 21, 22}) pixels[p] = 0;     // occupied: occ = 1
  for (int p : {75, 76, 77}) pixels[p] = static_cast<char>(128);  // unknown: occ ≈ 0.5
  std::ofstream(dir + "m.pgm", std::ios::binary) << "P5\n10 10\n255\n" << pixels;
  std::ofstream(dir + "m.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n";
  std::ofstream(dir + "r.yaml") << "type: circle\nradius: 0.2\n";
  auto build = [&](const std::string& extra) {
    const test::CliRun r = runDmg(
        dir, "cspace --map " + quoted(dir + "m.yaml") + " --robot " + quoted(dir + "r.yaml") +
                 " --cell 0.1 --orientations 4 --json " + extra + " -o " + quoted(dir + "g.dmgc"));
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto blocked = build(""), freed = build("--unknown-free");
  EXPECT_NEAR(blocked["world"]["area"].get<double>(), 1.75, 1e-9);
  EXPECT_NEAR(freed["world"]["area"].get<double>(), 1.0, 1e-9);
  EXPECT_GT(freed["classes"]["free"].get<double>(), blocked["classes"]["free"].get<double>());
}

// `--margin` above the minimum through the CLI: a wider band only moves samples into it. The
// free test dilates the robot by the margin and the collision test erodes it by the margin, so
// every sample Free (Collision) at twice the minimum margin is Free (Collision) at the minimum.
TEST(CspaceCli, LargerMarginOnlyWidensTheBand) {
  const std::string dir = test::testDir();
  const test::CliRun narrowRun = runDmg(dir, buildArgs(dir + "narrow.dmgc", "--json"));
  ASSERT_EQ(narrowRun.code, 0) << narrowRun.err;
  const double minimum = nlohmann::json::parse(narrowRun.out)["displacement"].get<double>();
  const double wanted = std::ceil(2 * minimum * 1e4) / 1e4;  // printed exactly below
  char margin[32];
  std::snprintf(margin, sizeof margin, "%.4f", wanted);
  const test::CliRun wideRun =
      runDmg(dir, buildArgs(dir + "wide.dmgc", std::string("--json --margin ") + margin));
  ASSERT_EQ(wideRun.code, 0) << wideRun.err;
  EXPECT_NEAR(nlohmann::json::parse(wideRun.out)["margin"].get<double>(), wanted, 1e-12);
  const OverlapGrid narrow = loadOverlapGrid(dir + "narrow.dmgc"),
                    wide = loadOverlapGrid(dir + "wide.dmgc");
  ASSERT_EQ(narrow.spec(), wide.spec());
  const GridSpec& g = narrow.spec();
  std::size_t widened = 0, wrong = 0;
  for (int j = 0; j < g.orientations; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        const CellClass n = narrow.classAt(ix, iy, j), w = wide.classAt(ix, iy, j);
        wrong += (w == CellClass::Free && n != CellClass::Free) ||
                 (w == CellClass::Collision && n != CellClass::Collision);
        widened += w == CellClass::Band && n != CellClass::Band;
      }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(widened, 0u);  // the margin did change something
}

void expectFailure(const test::CliRun& r, std::initializer_list<std::string> needles) {
  EXPECT_NE(r.code, 0);
  for (const std::string& n : needles)
    EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
}

TEST(CspaceCli, BadInputsAreNamed) {
  const std::string dir = test::testDir();
  const std::string grid = dir + "g.dmgc";
  expectFailure(runDmg(dir, buildArgs(dir + "no/such/dir/g.dmgc")),
                {"no/such/dir/g.dmgc", "cannot be written"});
  expectFailure(
      runDmg(dir, "cspace --problem " + quoted(dir + "missing.cfg") + " -o " + quoted(grid)),
      {"missing.cfg"});
  expectFailure(runDmg(dir, buildArgs(grid, "--rim 10")), {"--rim", "V,k"});
  expectFailure(runDmg(dir, buildArgs(grid, "--margin 0.001")), {"margin", "worst-case"});
  expectFailure(runDmg(dir, buildArgs(grid, "--memory-limit 0.000001")), {"GiB"});
  // Below one byte is one byte, not 0 ("80% of available"): the build is refused.
  expectFailure(runDmg(dir, buildArgs(grid, "--memory-limit 1e-12")), {"GiB"});
  EXPECT_FALSE(fs::exists(grid));
  ASSERT_EQ(runDmg(dir, buildArgs(grid)).code, 0);
  std::ofstream(dir + "bad.csv") << "1,2\n";
  expectFailure(runDmg(dir, "query " + quoted(grid) + " --states " + quoted(dir + "bad.csv")),
                {"bad.csv", "line 1", "x,y,theta"});
  // A grid shown against another world is refused.
  const std::string other = std::string(DMG_SOURCE_DIR) + "/maps/worlds/maze.cfg";
  expectFailure(runDmg(dir, "render " + quoted(grid) + " --problem " + quoted(other) + " -o " +
                                quoted(dir + "x.png")),
                {"another map"});
  EXPECT_FALSE(fs::exists(dir + "x.png"));
}

// `dmg cspace` says which grid `dmg plan` builds by default, and `plan --grid` then uses the
// cspace grid as it is (same map and robot, covering the volume) rather than rebuilding it.
TEST(CspaceCli, SaysWhichGridPlanWantsAndPlanUsesThisOne) {
  const std::string dir = test::testDir();
  const std::string grid = dir + "look.dmgc";
  const test::CliRun built = runDmg(dir, buildArgs(grid));
  ASSERT_EQ(built.code, 0) << built.err;
  EXPECT_NE(built.out.find("dmg plan --grid " + grid + " uses this grid as it is"),
            std::string::npos)
      << built.out;
  EXPECT_NE(built.out.find("1024x1024x144"), std::string::npos) << built.out;
  const std::string before = test::readAll(grid);
  const test::CliRun plan =
      runDmg(dir, "plan --problem " + quoted(kProblem) + " --grid " + quoted(grid) + " --json");
  ASSERT_EQ(plan.code, 0) << plan.err;
  EXPECT_NE(plan.out.find("\"grid_rebuilt\":false"), std::string::npos) << plan.out;
  EXPECT_EQ(test::readAll(grid), before) << "the cspace grid was replaced";
}

}  // namespace
}  // namespace dmg
