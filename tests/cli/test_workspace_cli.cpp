// End-to-end tests of `dmg workspace`: the built executable is run as a user would, on arm
// files written here, and its outputs are compared with the library's own functions. Error
// cases check the exit code, that the message names the file or option and what was
// expected, and that no output file (not even a partial one) is left behind.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "support/cli_run.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/png_image.hpp"

using dmg::Field;
using dmg::GridSpec;

namespace {

namespace fs = std::filesystem;

using dmg::test::CliRun;
using dmg::test::quoted;
using dmg::test::readAll;
using dmg::test::runDmg;
std::string testDir() { return dmg::test::testDir("dmg_ws_cli_"); }

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Small arms: brute force of the whole arm is affordable (12^4 and 8^4 configurations).
const char* kRevolute =
    "name: rev4\ntype: revolute\nstops: 12\nlinks: [0.2, 0.3, 0.2, 0.3]\nsplit: [2, 2]\n";
const char* kVgt = "type: binary_vgt\nmodules: 4\nl_min: 0.12\nl_max: 0.2\ns: 0.2\nsplit: [2, 2]\n";

nlohmann::json parseSummary(const CliRun& r) {
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  return nlohmann::json::parse(r.out);
}

/// No output at all, a non-zero exit and every needle in stderr.
void expectFailure(const CliRun& r, const std::string& dir,
                   const std::vector<std::string>& needles) {
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  for (const std::string& needle : needles)
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr lacks \"" << needle << "\":\n"
                                                     << r.err;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "stdout.txt" || name == "stderr.txt" || name == "arm.yaml" ||
                name == "bad.yaml")
        << "left behind: " << name;
  }
}

// ---- happy path --------------------------------------------------------------------------

// Tolerance r < 1e-10: the CLI runs the library's armDensity on the same grid and options
// (the same float computation; FFTW plans may differ in rounding, ~1e-14).
GTEST_TEST(WorkspaceCli, ConvolveJsonGridAndOutputsMatchLibrary) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kRevolute);
  const CliRun r =
      runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml") + " -o " + quoted(dir + "W.npy") +
                      " --png " + quoted(dir + "W.png") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json s = parseSummary(r);
  const dmg::Arm arm = dmg::loadArm(dir + "arm.yaml");
  const GridSpec g = dmg::reachGrid(arm);
  EXPECT_EQ(s.at("command"), "workspace");
  EXPECT_EQ(s.at("arm"), "rev4");
  EXPECT_EQ(s.at("method"), "convolve");
  const nlohmann::json& grid = s.at("grid");
  EXPECT_EQ(grid.at("nx"), g.nx);
  EXPECT_EQ(grid.at("ny"), g.ny);
  EXPECT_EQ(grid.at("N"), 12);  // the stop count
  EXPECT_DOUBLE_EQ(grid.at("cell").get<double>(), g.cell);
  EXPECT_DOUBLE_EQ(grid.at("originX").get<double>(), g.originX);
  EXPECT_DOUBLE_EQ(grid.at("originY").get<double>(), -(g.ny / 2) * g.cell);  // base at the centre
  EXPECT_DOUBLE_EQ(s.at("configurations").get<double>(), 20736.0);
  EXPECT_DOUBLE_EQ(s.at("dropped").get<double>(), 0.0);
  EXPECT_EQ(s.at("convolutions"), 1);
  EXPECT_EQ(s.at("segments").size(), 2u);
  EXPECT_TRUE(s.at("time").is_number());
  EXPECT_EQ(s.at("png"), (nlohmann::json{dir + "W.png", dir + "W-log.png"}));

  const dmg::NpyArray a = dmg::readNpy(dir + "W.npy");
  EXPECT_EQ(a.dtype, dmg::NpyDtype::Float32);
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{12, static_cast<std::size_t>(g.ny),
                                               static_cast<std::size_t>(g.nx)}));
  const Field<float> w = dmg::readFieldNpy<float>(dir + "W.npy", g.cell);
  ASSERT_EQ(w.spec(), g);  // readFieldNpy's centred grid is the reach grid
  const Field<float> reference = dmg::armDensity<float>(arm, g);
  EXPECT_LT(dmg::quadraticDeviation(reference, w), 1e-10);
  EXPECT_NEAR(s.at("mass").get<double>(), reference.mass(), 1e-5 * reference.mass());
  EXPECT_NEAR(s.at("mass").get<double>(), 20736.0, 0.01 * 20736.0);

  for (const char* png : {"W.png", "W-log.png"}) {
    const dmg::RgbImage im = dmg::readPng(dir + png);
    // 12 slices of 2×-zoomed cells, 10 per row: 2 rows.
    EXPECT_EQ(im.width, 10 * 2 * g.nx + 9 * 2) << png;
    EXPECT_EQ(im.height, 2 * 2 * g.ny + 2) << png;
    std::size_t red = 0;
    for (std::size_t i = 0; i < im.rgb.size(); i += 3)
      red += im.rgb[i] == 220 && im.rgb[i + 1] == 0 && im.rgb[i + 2] == 0;
    EXPECT_GT(red, 0u) << png << " has no boundary contour";
  }
  EXPECT_NE(readAll(dir + "W.png"), readAll(dir + "W-log.png"));
}

GTEST_TEST(WorkspaceCli, BruteIsTheJoinedArmsBruteForce) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kVgt);
  const CliRun r = runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml") +
                                   " --method brute --cell 0.02 --orientations 8 --json -o " +
                                   quoted(dir + "W.npy"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = parseSummary(r);
  EXPECT_EQ(s.at("method"), "brute");
  EXPECT_EQ(s.at("grid").at("N"), 8);
  EXPECT_DOUBLE_EQ(s.at("grid").at("cell").get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(s.at("configurations").get<double>(), 4096.0);
  const dmg::Arm arm = dmg::loadArm(dir + "arm.yaml");
  const GridSpec g = dmg::reachGrid(arm, 0.02, 8);
  const Field<float> w = dmg::readFieldNpy<float>(dir + "W.npy", 0.02);
  EXPECT_EQ(w.values(), dmg::bruteForceDensity<float>(dmg::joinedSegment(arm), g).values());
  EXPECT_NEAR(s.at("mass").get<double>(), 4096.0, 1e-6 * 4096);  // exact up to float sums
}

GTEST_TEST(WorkspaceCli, SplitOverridesTheFile) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kVgt);
  const CliRun r = runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml") +
                                   " --split 1,3 --json -o " + quoted(dir + "W.npy"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = parseSummary(r);
  ASSERT_EQ(s.at("segments").size(), 2u);
  EXPECT_EQ(s.at("segments").at(0).at("modules"), 1);
  EXPECT_EQ(s.at("segments").at(1).at("modules"), 3);
  EXPECT_DOUBLE_EQ(s.at("configurations").get<double>(), 4096.0);
}

GTEST_TEST(WorkspaceCli, SplitCutsAnArmTooLongForBruteForce) {
  // 8^11 = 8589934592 configurations in one segment: the file alone is refused (no `split:`),
  // and --split must cut it before the arm is built. The result equals the file with the
  // same `split:` written in, bit for bit.
  const std::string dir = testDir();
  const std::string arm = "type: binary_vgt\nmodules: 11\nl_min: 0.12\nl_max: 0.2\ns: 0.2\n";
  writeText(dir + "arm.yaml", arm);
  writeText(dir + "split.yaml", arm + "split: [5, 6]\n");
  const std::string grid = " --cell 0.1 --orientations 8 --json -o ";
  const CliRun alone =
      runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml") + grid + quoted(dir + "A.npy"));
  EXPECT_NE(alone.code, 0);
  EXPECT_NE(alone.err.find("brute-force limit"), std::string::npos) << alone.err;
  const CliRun r = runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml") + " --split 5,6" +
                                   grid + quoted(dir + "W.npy"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = parseSummary(r);
  ASSERT_EQ(s.at("segments").size(), 2u);
  EXPECT_EQ(s.at("segments").at(0).at("modules"), 5);
  EXPECT_EQ(s.at("segments").at(1).at("modules"), 6);
  EXPECT_EQ(s.at("arm"), "arm");  // the file's stem, as without --split
  EXPECT_DOUBLE_EQ(s.at("configurations").get<double>(), 8589934592.0);
  const CliRun ref =
      runDmg(dir, "workspace --arm " + quoted(dir + "split.yaml") + grid + quoted(dir + "R.npy"));
  ASSERT_EQ(ref.code, 0) << ref.err;
  EXPECT_EQ(readAll(dir + "W.npy"), readAll(dir + "R.npy"));

  // A `segments:` list is joined first, then cut.
  writeText(dir + "list.yaml",
            "segments:\n  - {type: binary_vgt, modules: 2, l_min: 0.12, l_max: 0.2, s: 0.2}\n"
            "  - {type: binary_vgt, modules: 2, l_min: 0.12, l_max: 0.2, s: 0.2}\n");
  const CliRun list = runDmg(dir, "workspace --arm " + quoted(dir + "list.yaml") + " --split 1,3" +
                                      grid + quoted(dir + "L.npy"));
  ASSERT_EQ(list.code, 0) << list.err;
  const nlohmann::json l = parseSummary(list);
  ASSERT_EQ(l.at("segments").size(), 2u);
  EXPECT_EQ(l.at("segments").at(0).at("modules"), 1);
  EXPECT_EQ(l.at("segments").at(1).at("modules"), 3);
}

GTEST_TEST(WorkspaceCli, BoundaryWritesTheReachableSet) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kRevolute);
  const CliRun r = runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml") +
                                   " --boundary --json -o " + quoted(dir + "W.npy"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = parseSummary(r);
  EXPECT_EQ(s.at("boundary").at("mode"), "boundary");
  EXPECT_EQ(s.at("reachable"), dir + "W-reachable.npy");
  const dmg::Arm arm = dmg::loadArm(dir + "arm.yaml");
  const GridSpec g = dmg::reachGrid(arm);
  const Field<float> reach = dmg::readFieldNpy<float>(dir + "W-reachable.npy", g.cell);
  EXPECT_EQ(reach.values(), dmg::armReachableSet<float>(arm, g).values());
  std::size_t marked = 0;
  for (float v : reach.values()) marked += v > 0;
  EXPECT_EQ(s.at("boundary").at("reachable_samples"), marked);
  // Every sample the brute force of the joined arm occupies is in the set (tolerance and
  // measurements: tests/arm/test_convolved_density.cpp).
  const Field<float> brute = dmg::bruteForceDensity<float>(dmg::joinedSegment(arm), g);
  std::size_t occupied = 0, covered = 0;
  for (std::size_t i = 0; i < brute.size(); ++i) {
    occupied += brute.data()[i] > 0;
    covered += brute.data()[i] > 0 && reach.data()[i] > 0;
  }
  EXPECT_GE(static_cast<double>(covered), 0.99 * occupied);
}

// ---- bad input ---------------------------------------------------------------------------

GTEST_TEST(WorkspaceCli, MissingOrMalformedArmFails) {
  const std::string dir = testDir();
  const std::string out = " -o " + quoted(dir + "W.npy");
  expectFailure(runDmg(dir, "workspace --arm " + quoted(dir + "missing.yaml") + out), dir,
                {"dmg workspace", dir + "missing.yaml", "cannot open"});
  writeText(dir + "bad.yaml", "type: revolute\nstops: 12\nlinks: [0.2, -0.3]\n");
  expectFailure(runDmg(dir, "workspace --arm " + quoted(dir + "bad.yaml") + out), dir,
                {dir + "bad.yaml", "links[1]", "expected a length >= 0"});
  writeText(dir + "bad.yaml", "type: binary_vgt\nmodules: 4\nl_min: 0.12\nl_max: 0.2\n");
  expectFailure(runDmg(dir, "workspace --arm " + quoted(dir + "bad.yaml") + out), dir,
                {dir + "bad.yaml", "s"});
}

GTEST_TEST(WorkspaceCli, BruteRefusesTooManyConfigurations) {
  const std::string dir = testDir();
  const std::string arm = std::string(DMG_SOURCE_DIR) + "/maps/arms/vgt12.yaml";
  expectFailure(
      runDmg(dir, "workspace --arm " + quoted(arm) + " --method brute -o " + quoted(dir + "W.npy")),
      dir, {"--method brute", "vgt12.yaml", "8^12 = 68719476736", "--method convolve"});
}

GTEST_TEST(WorkspaceCli, BadSplitFails) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kVgt);
  const std::string base =
      "workspace --arm " + quoted(dir + "arm.yaml") + " -o " + quoted(dir + "W.npy");
  // The arm files' own split rule (arm.hpp) words these.
  expectFailure(runDmg(dir, base + " --split 2,3"), dir,
                {"--split 2,3 of", "summing to 4", "sum of 5"});
  expectFailure(runDmg(dir, base + " --split 0,4"), dir, {"--split 0,4 of", "positive"});
  expectFailure(runDmg(dir, base + " --split a,b"), dir, {"--split"});
}

GTEST_TEST(WorkspaceCli, BadOptionsFail) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kVgt);
  const std::string base =
      "workspace --arm " + quoted(dir + "arm.yaml") + " -o " + quoted(dir + "W.npy");
  expectFailure(runDmg(dir, base + " --cell -1"), dir, {"--cell", "-1"});
  expectFailure(runDmg(dir, base + " --cell nan"), dir, {"--cell"});
  expectFailure(runDmg(dir, base + " --cell 1e-6"), dir, {"cell", "too small"});
  expectFailure(runDmg(dir, base + " --orientations -2"), dir, {"--orientations"});
  expectFailure(runDmg(dir, base + " --method fft"), dir, {"--method", "fft"});
  expectFailure(runDmg(dir, "workspace --arm " + quoted(dir + "arm.yaml")), dir,
                {"--output", "required"});
  expectFailure(runDmg(dir, "workspace -o " + quoted(dir + "W.npy")), dir, {"--arm", "required"});
}

// The output is checked before any work, and a failure on a later output (the PNG) leaves
// none of the earlier ones behind.
GTEST_TEST(WorkspaceCli, UnwritableOutputsFailWithoutPartialFiles) {
  const std::string dir = testDir();
  writeText(dir + "arm.yaml", kVgt);
  const std::string arm = " --arm " + quoted(dir + "arm.yaml");
  expectFailure(runDmg(dir, "workspace" + arm + " -o /nonexistent/dir/W.npy"), dir,
                {"/nonexistent/dir/W.npy", "cannot open for writing"});
  expectFailure(runDmg(dir, "workspace" + arm + " -o " + quoted(dir + "W.npy") +
                                " --png /nonexistent/dir/W.png"),
                dir, {"/nonexistent/dir/W.png", "cannot open for writing"});
  EXPECT_FALSE(fs::exists(dir + "W.npy"));
}

GTEST_TEST(WorkspaceCli, HelpListsOptions) {
  const std::string dir = testDir();
  const CliRun r = runDmg(dir, "workspace --help");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* word : {"--arm", "--split", "--cell", "--orientations", "--method", "brute",
                           "convolve", "--boundary", "-o,--output", "--png", "--json", "--pad"})
    EXPECT_NE(r.out.find(word), std::string::npos) << "help lacks " << word << ":\n" << r.out;
}

}  // namespace
