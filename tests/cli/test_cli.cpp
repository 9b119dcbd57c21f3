// End-to-end tests of `dmg convolve` (and of `dmg plan` refusing a colliding start): the
// built executable is run as a user would run it, on .npy files written by the library, and
// its output is compared with the library's own functions. Error cases check the exit code,
// that the message names the file (or option) and what was expected, and that no output file
// is left behind.
#include <gtest/gtest.h>

#include <chrono>

#include "support/cli_run.hpp"

#include <sys/wait.h>
#include "support/npy_bytes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dmg/io/npy.hpp"
#include "dmg/transform/convolution.hpp"
#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"
#include "support/fields.hpp"

using dmg::Field;
using dmg::GridSpec;

namespace {

namespace fs = std::filesystem;

constexpr double kCell = 0.1;

using dmg::test::CliRun;
using dmg::test::quoted;
using dmg::test::readAll;
using dmg::test::runDmg;
std::string testDir() { return dmg::test::testDir("dmg_cli_"); }

std::string convolveArgs(const std::string& a, const std::string& b, const std::string& out,
                         const std::string& extra = "--cell 0.1") {
  return "convolve " + quoted(a) + " " + quoted(b) + " " + extra + " -o " + quoted(out);
}

GridSpec smallGrid(int nx = 16, int ny = 16, int n = 4) {
  return GridSpec::centered(nx, ny, n, kCell);
}

/// Writes two smooth fields on `g` as a.npy and b.npy in `dir`; returns them as read back.
std::pair<Field<float>, Field<float>> writeInputs(const std::string& dir, const GridSpec& g) {
  dmg::writeFieldNpy(dir + "a.npy", dmg::test::randomSmoothField<float>(g, 11));
  dmg::writeFieldNpy(dir + "b.npy", dmg::test::randomSmoothField<float>(g, 23));
  return {dmg::readFieldNpy<float>(dir + "a.npy", kCell),
          dmg::readFieldNpy<float>(dir + "b.npy", kCell)};
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// The failure contract: non-zero exit, nothing on stdout, every `needles` in stderr, and
/// no output file.
void expectFailure(const CliRun& r, const std::string& out,
                   const std::vector<std::string>& needles) {
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  for (const std::string& needle : needles)
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr lacks \"" << needle << "\":\n"
                                                     << r.err;
  EXPECT_FALSE(fs::exists(out)) << out << " was created by a failing run";
}

nlohmann::json parseSummary(const CliRun& r) {
  // One line: the JSON object and a newline, nothing else on stdout.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  return nlohmann::json::parse(r.out);
}

Field<float> readOutput(const std::string& path, const GridSpec& g, dmg::NpyDtype dtype) {
  const dmg::NpyArray array = dmg::readNpy(path);
  EXPECT_EQ(array.dtype, dtype);
  EXPECT_EQ(array.shape, (std::vector<std::size_t>{static_cast<std::size_t>(g.orientations),
                                                   static_cast<std::size_t>(g.ny),
                                                   static_cast<std::size_t>(g.nx)}));
  const Field<float> f = dmg::readFieldNpy<float>(path, g.cell);
  EXPECT_EQ(f.spec(), g);
  return f;
}

// ---- happy path --------------------------------------------------------------------------

GTEST_TEST(Cli, ConvolveDmgJsonMatchesLibrary) {
  const std::string dir = testDir();
  const GridSpec g = smallGrid();
  const auto [a, b] = writeInputs(dir, g);
  ASSERT_EQ(a.spec(), g);  // the file's grid is the centred one: cell (8, 8) at the origin

  const auto started = std::chrono::steady_clock::now();
  const CliRun r = runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", dir + "c.npy",
                                            "--cell 0.1 --json --method dmg"));
  const double processSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json s = parseSummary(r);
  EXPECT_EQ(s.at("command"), "convolve");
  EXPECT_EQ(s.at("method"), "dmg");
  EXPECT_EQ(s.at("requested_method"), "dmg");
  EXPECT_EQ(s.at("precision"), "float");
  const nlohmann::json& grid = s.at("grid");
  EXPECT_EQ(grid.at("nx"), 16);
  EXPECT_EQ(grid.at("ny"), 16);
  EXPECT_EQ(grid.at("orientations"), 4);
  EXPECT_DOUBLE_EQ(grid.at("cell").get<double>(), kCell);
  EXPECT_DOUBLE_EQ(grid.at("origin").at(0).get<double>(), -0.8);
  EXPECT_DOUBLE_EQ(grid.at("origin").at(1).get<double>(), -0.8);
  ASSERT_TRUE(s.at("seconds").is_number());
  // The convolution's own time: positive, and within the whole process's (not a bound on speed).
  EXPECT_GT(s.at("seconds").get<double>(), 0.0);
  EXPECT_LT(s.at("seconds").get<double>(), processSeconds);
  EXPECT_DOUBLE_EQ(s.at("padding").get<double>(), 2.0);
  EXPECT_EQ(s.at("output"), dir + "c.npy");
  EXPECT_NEAR(s.at("mass").at("a").get<double>(), a.mass(), 1e-9 * a.mass());
  EXPECT_NEAR(s.at("mass").at("b").get<double>(), b.mass(), 1e-9 * b.mass());

  const Field<float> c = readOutput(dir + "c.npy", g, dmg::NpyDtype::Float32);
  const dmg::DmgFourier<float> transform(g);
  EXPECT_EQ(s.at("nphi"), transform.nphi());
  EXPECT_EQ(s.at("radii"), transform.radii());
  EXPECT_EQ(s.at("frame"), (nlohmann::json{transform.paddedNx(), transform.paddedNy()}));
  EXPECT_EQ(s.at("products"), transform.products());
  const Field<float> reference = transform.convolve(a, b);
  EXPECT_LT(dmg::quadraticDeviation(reference, c), 1e-10);  // the same computation
  EXPECT_NEAR(s.at("mass").at("result").get<double>(), reference.mass(), 1e-5 * reference.mass());
}

// Without --method the size decides, and the summary says which method ran: rotate below
// 64²·10² cells·N², dmg above.
GTEST_TEST(Cli, ConvolveAutoMethodFollowsTheGridSize) {
  const std::string dir = testDir();
  for (const auto& [grid, expected] :
       {std::pair{smallGrid(), "rotate"}, std::pair{smallGrid(96, 96, 8), "dmg"}}) {
    SCOPED_TRACE(grid.describe());
    const auto [a, b] = writeInputs(dir, grid);
    const CliRun r =
        runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", dir + "c.npy", "--cell 0.1 --json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json s = parseSummary(r);
    EXPECT_EQ(s.at("requested_method"), "auto");
    EXPECT_EQ(s.at("method"), expected);
    EXPECT_EQ(dmg::toString(dmg::chooseConvolutionMethod(grid)), std::string(expected));
    const CliRun text =
        runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", dir + "c.npy", "--cell 0.1"));
    ASSERT_EQ(text.code, 0) << text.err;
    EXPECT_NE(text.out.find(std::string("with ") + expected + " (auto: "), std::string::npos)
        << text.out;
  }
}

GTEST_TEST(Cli, ConvolveTextSummaryAndOptions) {
  const std::string dir = testDir();
  const GridSpec g = smallGrid(12, 10, 3);  // non-square, odd N
  const auto [a, b] = writeInputs(dir, g);
  const CliRun r = runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", dir + "c.npy",
                                            "--cell 0.1 --pad 3 --nphi 5 --method dmg"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("convolved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(dir + "c.npy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dmg"), std::string::npos) << r.out;
  dmg::FourierOptions options;
  options.padding = 3;
  options.nphi = 5;
  const Field<float> c = readOutput(dir + "c.npy", g, dmg::NpyDtype::Float32);
  EXPECT_LT(dmg::quadraticDeviation(dmg::DmgFourier<float>(g, options).convolve(a, b), c), 1e-10);
}

// Tolerances: `direct` is the library's convolveDirect itself (r < 1e-10, float rounding of
// one sum order); `rotate` equals the direct sum up to float FFT rounding at padding 2
// (r < 1e-8 — measured ~1e-13); `dmg` approximates it by polar interpolation (r < 1e-3).
GTEST_TEST(Cli, ConvolveDirectAndRotateMatchDirectSum) {
  const std::string dir = testDir();
  const GridSpec g = smallGrid();
  const auto [a, b] = writeInputs(dir, g);
  const Field<float> reference = dmg::convolveDirect(a, b);

  const struct {
    const char* method;
    double tolerance;
  } cases[] = {{"direct", 1e-10}, {"rotate", 1e-8}, {"dmg", 1e-3}};
  for (const auto& m : cases) {
    SCOPED_TRACE(m.method);
    const std::string out = dir + "c_" + m.method + ".npy";
    const CliRun r =
        runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", out,
                                 std::string("--cell 0.1 --json --method ") + m.method));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json s = parseSummary(r);
    EXPECT_EQ(s.at("method"), m.method);
    EXPECT_EQ(s.at("grid").at("nx"), 16);
    EXPECT_TRUE(s.at("seconds").is_number());
    const Field<float> c = readOutput(out, g, dmg::NpyDtype::Float32);
    const double dev = dmg::quadraticDeviation(reference, c);
    EXPECT_LT(dev, m.tolerance);
    std::printf("  %-6s r = %.3g vs convolveDirect\n", m.method, dev);
  }
}

GTEST_TEST(Cli, ConvolveDoubleWritesFloat64) {
  const std::string dir = testDir();
  const GridSpec g = smallGrid();
  writeInputs(dir, g);
  const CliRun r = runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", dir + "c.npy",
                                            "--cell 0.1 --double --json --method dmg"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parseSummary(r).at("precision"), "double");
  const dmg::NpyArray array = dmg::readNpy(dir + "c.npy");
  EXPECT_EQ(array.dtype, dmg::NpyDtype::Float64);
  EXPECT_EQ(array.shape, (std::vector<std::size_t>{4, 16, 16}));
  const Field<double> c = dmg::readFieldNpy<double>(dir + "c.npy", kCell);
  const Field<double> a = dmg::readFieldNpy<double>(dir + "a.npy", kCell);
  const Field<double> b = dmg::readFieldNpy<double>(dir + "b.npy", kCell);
  EXPECT_LT(dmg::quadraticDeviation(dmg::DmgFourier<double>(g).convolve(a, b), c), 1e-20);
}

GTEST_TEST(Cli, ConvolveReadsRank2AsOneOrientation) {
  const std::string dir = testDir();
  const GridSpec g = smallGrid(16, 16, 1);
  const Field<float> a = dmg::test::randomSmoothField<float>(g, 5);
  const Field<float> b = dmg::test::randomSmoothField<float>(g, 6);
  dmg::writeNpy(dir + "a.npy", {16, 16}, a.data());
  dmg::writeNpy(dir + "b.npy", {16, 16}, b.data());
  const CliRun r = runDmg(
      dir, convolveArgs(dir + "a.npy", dir + "b.npy", dir + "c.npy", "--cell 0.1 --method direct"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Field<float> c = readOutput(dir + "c.npy", g, dmg::NpyDtype::Float32);
  EXPECT_LT(dmg::quadraticDeviation(dmg::convolveDirect(a, b), c), 1e-10);
}

// ---- bad input ---------------------------------------------------------------------------

GTEST_TEST(Cli, ConvolveMissingFileFails) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  const std::string out = dir + "c.npy";
  expectFailure(runDmg(dir, convolveArgs(dir + "missing.npy", dir + "b.npy", out)), out,
                {"dmg convolve", dir + "missing.npy", "cannot open for reading"});
  expectFailure(runDmg(dir, convolveArgs(dir + "a.npy", dir + "missing_b.npy", out)), out,
                {dir + "missing_b.npy", "cannot open for reading"});
}

GTEST_TEST(Cli, ConvolveWrongDtypeFails) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  const std::string ints(4 * 16 * 16 * 4, '\0');
  writeBytes(
      dir + "int.npy",
      dmg::test::npyV1("{'descr': '<i4', 'fortran_order': False, 'shape': (4, 16, 16), }", ints));
  const std::string out = dir + "c.npy";
  expectFailure(runDmg(dir, convolveArgs(dir + "a.npy", dir + "int.npy", out)), out,
                {dir + "int.npy", "expected dtype '<f4' or '<f8'", "'<i4'"});
}

GTEST_TEST(Cli, ConvolveRank4Fails) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  const std::vector<float> values(2 * 4 * 16 * 16, 1.0f);
  dmg::writeNpy(dir + "rank4.npy", {2, 4, 16, 16}, values.data());
  const std::string out = dir + "c.npy";
  expectFailure(runDmg(dir, convolveArgs(dir + "rank4.npy", dir + "b.npy", out)), out,
                {dir + "rank4.npy", "expected shape (N, ny, nx) or (ny, nx)", "(2, 4, 16, 16)"});
}

GTEST_TEST(Cli, ConvolveMismatchedShapesFails) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  dmg::writeFieldNpy(dir + "other.npy",
                     dmg::test::randomSmoothField<float>(smallGrid(12, 16, 4), 3));
  const std::string out = dir + "c.npy";
  expectFailure(
      runDmg(dir, convolveArgs(dir + "a.npy", dir + "other.npy", out)), out,
      {dir + "other.npy: expected the shape of " + dir + "a.npy", "(4, 16, 16)", "(4, 16, 12)"});
  // Same slices, different N.
  dmg::writeFieldNpy(dir + "n2.npy", dmg::test::randomSmoothField<float>(smallGrid(16, 16, 2), 3));
  expectFailure(runDmg(dir, convolveArgs(dir + "a.npy", dir + "n2.npy", out)), out,
                {dir + "n2.npy", "(4, 16, 16)", "(2, 16, 16)"});
}

GTEST_TEST(Cli, ConvolveZeroLengthDimensionFails) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  dmg::writeNpy<float>(dir + "empty.npy", {0, 16, 16}, nullptr);  // N = 0
  const std::string out = dir + "c.npy";
  expectFailure(runDmg(dir, convolveArgs(dir + "empty.npy", dir + "b.npy", out)), out,
                {dir + "empty.npy", "expected every dimension in [1, 2^31)", "(0, 16, 16)"});
  dmg::writeNpy<float>(dir + "empty_x.npy", {4, 16, 0}, nullptr);
  expectFailure(runDmg(dir, convolveArgs(dir + "a.npy", dir + "empty_x.npy", out)), out,
                {dir + "empty_x.npy", "(4, 16, 0)"});
}

GTEST_TEST(Cli, ConvolveNonFiniteValueFails) {
  const std::string dir = testDir();
  const GridSpec g = smallGrid();
  writeInputs(dir, g);
  Field<float> bad = dmg::test::randomSmoothField<float>(g, 7);
  bad(3, 5, 1) = std::numeric_limits<float>::quiet_NaN();
  dmg::writeFieldNpy(dir + "nan.npy", bad);  // the writer does not check values
  const std::string out = dir + "c.npy";
  const std::string element = "element " + std::to_string(g.index(3, 5, 1));
  expectFailure(runDmg(dir, convolveArgs(dir + "a.npy", dir + "nan.npy", out)), out,
                {dir + "nan.npy", "expected finite values", element});
  bad(3, 5, 1) = std::numeric_limits<float>::infinity();
  dmg::writeFieldNpy(dir + "inf.npy", bad);
  expectFailure(runDmg(dir, convolveArgs(dir + "inf.npy", dir + "b.npy", out)), out,
                {dir + "inf.npy", "expected finite values", "inf"});
}

GTEST_TEST(Cli, ConvolveBadOptionsFail) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  const std::string a = dir + "a.npy", b = dir + "b.npy", out = dir + "c.npy";
  expectFailure(runDmg(dir, "convolve " + quoted(a) + " " + quoted(b) + " -o " + quoted(out)), out,
                {"--cell", "required"});
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell -0.1")), out, {"--cell", "-0.1"});
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell 0")), out, {"--cell"});
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell abc")), out, {"--cell", "abc"});
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell 0.1 --method bogus")), out,
                {"--method", "bogus", "dmg", "rotate", "direct"});
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell 0.1 --pad 0.5")), out,
                {"--pad", "0.5"});
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell 0.1 --nphi -1")), out, {"--nphi"});
  // No output option at all.
  expectFailure(runDmg(dir, "convolve " + quoted(a) + " " + quoted(b) + " --cell 0.1"), out,
                {"--output", "required"});
  // A NaN cell slips past CLI11's PositiveNumber (NaN compares false with both bounds); the
  // grid still refuses it.
  expectFailure(runDmg(dir, convolveArgs(a, b, out, "--cell nan")), out, {"cell"});
}

GTEST_TEST(Cli, ConvolveUnwritableOutputFails) {
  const std::string dir = testDir();
  writeInputs(dir, smallGrid());
  const std::string out = "/nonexistent/dir/c.npy";
  expectFailure(runDmg(dir, convolveArgs(dir + "a.npy", dir + "b.npy", out, "--cell 0.1 --json")),
                out, {out, "cannot open for writing"});
}

// ---- dmg plan: a start inside an obstacle ---------------------------------------------------

GTEST_TEST(Cli, PlanRefusesACollidingStartBeforePlanning) {
  const std::string dir = testDir();
  std::ofstream(dir + "w.yaml")
      << "bounds: [0, 0, 10, 10]\npolygons:\n  - outer: [[4, 4], [6, 4], [6, 6], [4, 6]]\n";
  std::ofstream(dir + "r.yaml") << "type: circle\nradius: 0.25\n";
  std::ofstream(dir + "p.cfg")
      << "[problem]\nrobot = r.yaml\nworld = w.yaml\nstart.x = 4.5\nstart.y = 5.5\n"
         "start.theta = 1.2\ngoal.x = 9\ngoal.y = 9\nvolume.min.x = 0\n"
         "volume.min.y = 0\nvolume.max.x = 10\nvolume.max.y = 10\n";
  for (const char* checker : {"fcl", "grid"}) {
    const CliRun r = runDmg(dir, "plan --problem " + quoted(dir + "p.cfg") + " --checker " +
                                     checker + " --cell 0.25 --orientations 8 --runtime 5");
    EXPECT_EQ(r.code, 1) << checker << ": " << r.out << r.err;
    for (const std::string& needle :
         {dir + "p.cfg", std::string("the start (x, y, theta) = (4.5, 5.5, 1.2) collides")})
      EXPECT_NE(r.err.find(needle), std::string::npos)
          << checker << ": missing '" << needle << "' in " << r.err;
    EXPECT_EQ(r.err.find("the goal"), std::string::npos) << r.err;
    // Ours, not OMPL's log line, and no planning report.
    EXPECT_EQ(r.err.find("Skipping invalid start state"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("rrtconnect"), std::string::npos) << r.out;
  }
}

// ---- help ----------------------------------------------------------------------------------

GTEST_TEST(Cli, HelpMentionsCommandsAndOptions) {
  const std::string dir = testDir();
  const CliRun top = runDmg(dir, "--help");
  EXPECT_EQ(top.code, 0) << top.err;
  EXPECT_NE(top.out.find("convolve"), std::string::npos) << top.out;

  const CliRun sub = runDmg(dir, "convolve --help");
  EXPECT_EQ(sub.code, 0) << sub.err;
  for (const char* word : {"--cell", "-o,--output", "--pad", "--nphi", "--method", "dmg", "rotate",
                           "direct", "--double", "--json", "(nx/2, ny/2)"})
    EXPECT_NE(sub.out.find(word), std::string::npos) << "help lacks " << word << ":\n" << sub.out;

  const CliRun none = runDmg(dir, "");
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.err.find("subcommand"), std::string::npos) << none.err;
  const CliRun unknown = runDmg(dir, "frobnicate");
  EXPECT_NE(unknown.code, 0);
}

}  // namespace
