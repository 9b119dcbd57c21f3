// Hand-made hostile inputs (tests/data/hostile/) and close variants: each gets a clear error
// naming the file and the field or element, or the correct result — never a crash, a hang or
// a silent wrong answer. The command line runs under a time and memory limit, so a
// regression fails the test instead of taking the machine down.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/detail/hash.hpp"
#include "dmg/arm/arm.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/world.hpp"
#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"
#include "io/detail/collada_check.hpp"
#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;

const std::string kHostile = std::string(DMG_SOURCE_DIR) + "/tests/data/hostile/";
const std::string kCar = std::string(DMG_SOURCE_DIR) + "/maps/robots/car.yaml";
const std::string kBugtrap = std::string(DMG_SOURCE_DIR) + "/maps/worlds/bugtrap.yaml";

/// The message of what `f` throws (any std::exception); a failure when it returns.
template <class F>
std::string thrownMessage(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

void expectNames(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "lacks '" << p << "': " << message;
}

/// `dmg <args>` under 60 s and 8 GiB of address space: the defects these tests pin down
/// crashed, or hung while allocating without bound.
test::CliRun runGuarded(const std::string& dir, const std::string& args) {
  const std::string outPath = dir + "stdout.txt", errPath = dir + "stderr.txt";
  const std::string command = "ulimit -v 8388608; timeout 60 " + quoted(DMG_CLI) + " " + args +
                              " >" + quoted(outPath) + " 2>" + quoted(errPath) + " </dev/null";
  const int status = std::system(command.c_str());
  test::CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::readAll(outPath);
  r.err = test::readAll(errPath);
  return r;
}

/// A clean refusal: exit status 1 (not a signal, not timeout's 124) and every part named.
void expectRefused(const test::CliRun& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.code, 1) << r.err;
  expectNames(r.err, parts);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `name` copied with its image into `dir`, with `from` replaced by `to` (variants of a map).
std::string variant(const std::string& dir, const std::string& name, const std::string& from,
                    const std::string& to, const std::string& as) {
  std::string s = readText(kHostile + name);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << name;
  s.replace(at, from.size(), to);
  fs::copy_file(kHostile + "a.pgm", dir + "a.pgm", fs::copy_options::overwrite_existing);
  std::ofstream(dir + as) << s;
  return dir + as;
}

// ---- D1: grid files whose section offsets wrap past 2^64 -------------------------------------

TEST(HostileGridFile, WrappedClassOffsetIsRefused) {
  // classOffset = 2^64 − 4096 and 8192 class bytes sum to 4096 = the file size, with the
  // header checksum recomputed: only a check that never forms the sum catches it.
  const std::string path = kHostile + "wrap_class.dmgc";
  expectNames(thrownMessage([&] { loadOverlapGrid(path); }),
              {"grid file '" + path + "'", "class section at 18446744073709547520 + 8192 bytes",
               "beyond the file's 4096 bytes"});
}

TEST(HostileGridFile, WrappedOverlapOffsetIsRefused) {
  const std::string path = kHostile + "wrap_overlap.dmgc";
  expectNames(thrownMessage([&] { loadOverlapGrid(path); }),
              {"grid file '" + path + "'", "overlap section at 18446744073709432832 + 131072 bytes",
               "beyond the file's 12288 bytes"});
}

TEST(HostileGridFile, QueryExitsWithTheReason) {
  const std::string dir = test::testDir("dmg_hostile_");
  std::ofstream(dir + "states.csv") << "x,y,theta\n0,0,0\n";
  for (const char* name : {"wrap_class.dmgc", "wrap_overlap.dmgc"}) {
    const test::CliRun r = runGuarded(
        dir, "query " + quoted(kHostile + name) + " --states " + quoted(dir + "states.csv"));
    expectRefused(r, {name, "section at", "beyond the file's"});
    EXPECT_EQ(r.out, "");
  }
}

/// The bytes of a small grid file written by a real build (bugtrap, the car, cell 0.5, N = 4)
/// at dir + "g.dmgc".
std::string builtGridFile(const std::string& dir) {
  const World world = loadWorld(kBugtrap);
  CspaceOptions o;
  o.cell = 0.5;
  o.orientations = 4;
  saveOverlapGrid(dir + "g.dmgc", buildOverlapGrid(world, loadRobot(kCar), world.extent, o));
  return readText(dir + "g.dmgc");
}

/// Writes `bytes` to dir + name after recomputing what the repros recompute: the data
/// checksum (classes then overlap, at header byte 208) and the header checksum (bytes 0..503,
/// at 504). Returns the path.
std::string writeWithChecksums(const std::string& dir, const std::string& name, std::string bytes) {
  std::uint64_t section[4];  // class offset and bytes, overlap offset and bytes
  std::memcpy(section, bytes.data() + 176, sizeof section);
  detail::Hasher64 data;
  data.update(bytes.data() + section[0], section[1]);
  data.update(bytes.data() + section[2], section[3]);
  const std::uint64_t dataChecksum = data.digest();
  std::memcpy(bytes.data() + 208, &dataChecksum, 8);
  detail::Hasher64 header;
  header.update(bytes.data(), 504);
  const std::uint64_t headerChecksum = header.digest();
  std::memcpy(bytes.data() + 504, &headerChecksum, 8);
  std::ofstream(dir + name, std::ios::binary) << bytes;
  return dir + name;
}

TEST(HostileGridFile, NonFiniteBuildInfoIsRefused) {
  // The margin (header bytes 96..103) set to NaN.
  const std::string dir = test::testDir("dmg_hostile_");
  std::string bytes = builtGridFile(dir);
  const double nan = std::nan("");
  std::memcpy(bytes.data() + 96, &nan, 8);
  const std::string path = writeWithChecksums(dir, "nan.dmgc", bytes);
  expectNames(thrownMessage([&] { loadOverlapGrid(path); }),
              {"grid file '" + path + "'", "build info 'margin': expected a finite value"});
  EXPECT_NO_THROW(loadOverlapGrid(dir + "g.dmgc"));
}

TEST(HostileGridFile, DataNoBuildWritesIsRefused) {
  const std::string dir = test::testDir("dmg_hostile_");
  const std::string bytes = builtGridFile(dir);
  std::uint64_t section[4];
  std::memcpy(section, bytes.data() + 176, sizeof section);
  ASSERT_GT(section[3], 0u);
  // The first overlap value set to NaN.
  std::string nanOverlap = bytes;
  const float nan = std::nanf("");
  std::memcpy(nanOverlap.data() + section[2], &nan, 4);
  const std::string a = writeWithChecksums(dir, "nan.dmgc", nanOverlap);
  expectNames(thrownMessage([&] { loadOverlapGrid(a); }),
              {"grid file '" + a + "'", "overlap section: sample 0 holds nan",
               "expected an overlap c in [0, 1]"});
  // Class code 3 (OutOfBounds, never stored) in the last class byte.
  std::string code3 = bytes;
  code3[section[0] + section[1] - 1] = static_cast<char>(0x03);
  const std::string b = writeWithChecksums(dir, "code3.dmgc", code3);
  expectNames(thrownMessage([&] { loadOverlapGrid(b); }),
              {"class section: code 3 in byte " + std::to_string(section[1] - 1),
               "expected free, band or collision"});
}

// ---- D2: COLLADA that makes Assimp 5.2.5 allocate without bound ------------------------------

const std::string kBadToken = kHostile + "collada-bad-token-in-p.dae";

/// The repro file with `from` replaced by `to`.
std::string badTokenWith(const std::string& from, const std::string& to) {
  std::string s = readText(kBadToken);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string checkMessage(const std::string& text) {
  return thrownMessage([&] { detail::checkColladaText("mesh.dae", text); });
}

TEST(HostileCollada, NonNumericTokenInPIsRefusedBeforeAssimp) {
  expectNames(thrownMessage([&] { detail::checkColladaFile(kBadToken); }),
              {kBadToken, "<p> (line 8) of <triangles> in <geometry id=\"g\">",
               "expected only non-negative integers", "got 'x' (value 73)"});
  // The same through the robot reader, which checks before Assimp sees the file.
  expectNames(thrownMessage([&] { loadRobot(kBadToken); }), {kBadToken, "<p> (line 8)", "'x'"});
}

TEST(HostileCollada, CommandLineRefusesQuickly) {
  const std::string dir = test::testDir("dmg_hostile_");
  const test::CliRun r = runGuarded(dir, "cspace --map " + quoted(kBugtrap) + " --robot " +
                                             quoted(kBadToken) + " -o " + quoted(dir + "g.dmgc"));
  expectRefused(r, {"collada-bad-token-in-p.dae", "<p> (line 8)", "got 'x'"});
  EXPECT_FALSE(fs::exists(dir + "g.dmgc"));
}

TEST(HostileCollada, TheRepairedMeshLoadsAsItsTrapezoid) {
  // Without the stray token the file is a valid prism over the trapezoid (0,0) (4,0) (1,2)
  // (0,2) of area 5: the check must not refuse what Assimp reads correctly.
  const std::string dir = test::testDir("dmg_hostile_");
  const std::string path = dir + "prism.dae";
  std::ofstream(path) << badTokenWith(" x</p>", "</p>");
  const Robot robot = loadRobot(path);
  EXPECT_NEAR(area(robot.shape), 5.0, 1e-9);
}

TEST(HostileCollada, ArrayCountsMustMatchTheirValues) {
  // A count above the data makes Assimp reserve it; below, values are silently dropped.
  expectNames(checkMessage(badTokenWith("count=\"24\"", "count=\"240000000\"")),
              {"mesh.dae", "<float_array id=\"pa\"> (line 5) in <source id=\"pos\">",
               "attribute 'count': expected the number of values it holds, 24, got 240000000"});
  expectNames(checkMessage(badTokenWith("count=\"24\"", "count=\"4294967296\"")),
              {"attribute 'count': expected a non-negative integer below 2^31, got '4294967296'"});
  expectNames(checkMessage(badTokenWith("count=\"24\"", "count=\"23\"")), {"24, got 23"});
  expectNames(checkMessage(badTokenWith("count=\"24\"", "count=\"-1\"")),
              {"attribute 'count'", "non-negative integer", "got '-1'"});
}

TEST(HostileCollada, ArraysWithoutACountAreRefused) {
  // Found by fuzzing: Assimp 5.2 dereferences the missing attribute (SIGSEGV).
  const std::string path = kHostile + "collada-float-array-without-count.dae";
  expectNames(thrownMessage([&] { loadWorld(path); }),
              {path, "<float_array id=\"pa\"> (line 5)", "attribute 'count': missing",
               "expected the number of values it holds, 18"});
  expectNames(checkMessage(badTokenWith(" count=\"24\"", "")), {"attribute 'count': missing"});
}

TEST(HostileCollada, ElementsOutsideTheirSchemaParentsAreRefused) {
  // Found by fuzzing (minimised): a <library_geometries> inside a <mesh> crashes Assimp 5.2
  // (SIGSEGV in its importer), through every reader of COLLADA.
  const std::string path = kHostile + "collada-library-inside-mesh.dae";
  const std::vector<std::string> expected = {path, "<library_geometries> (line 1) of <mesh>",
                                             "expected inside <COLLADA>", "found inside <mesh>"};
  expectNames(thrownMessage([&] { loadWorld(path); }), expected);
  expectNames(thrownMessage([&] { loadRobot(path); }), expected);
  expectNames(thrownMessage([&] { loadColladaTriangles(path); }), expected);
  // The other placements the check holds to the schema, on the valid repro mesh.
  expectNames(
      checkMessage(badTokenWith("<library_geometries>", "<library_geometries><library_nodes/>")),
      {"<library_nodes>", "expected inside <COLLADA>", "found inside <library_geometries>"});
  expectNames(checkMessage(badTokenWith("<mesh>", "<mesh><geometry/>")),
              {"<geometry>", "expected inside <library_geometries>", "found inside <mesh>"});
  expectNames(checkMessage(badTokenWith("<triangles", "<node/><triangles")),
              {"<node>", "expected inside <node> or <visual_scene> or <library_nodes>"});
}

TEST(HostileCollada, NonFiniteVerticesAfterTheTransformsAreRefused) {
  // Found by fuzzing: a degenerate node matrix made Assimp's vertices NaN; the robot came out
  // with NaN vertices (the NaN triangles passed as degenerate, the NaN mean shifted the rest).
  const std::string path = kHostile + "collada-robot-non-finite-outline.dae";
  expectNames(thrownMessage([&] { loadRobot(path); }),
              {path, "vertex 0", "expected finite coordinates after the node transforms"});
  expectNames(thrownMessage([&] { loadWorld(path); }), {path, "expected finite coordinates"});
}

TEST(HostileCollada, FloatArraysHoldFiniteNumbersOnly) {
  expectNames(checkMessage(badTokenWith("0 0.0 0 4", "0 nan 0 4")),
              {"<float_array id=\"pa\">", "finite numbers", "got 'nan' (value 2)"});
  expectNames(checkMessage(badTokenWith("0 0.0 0 4", "0 1e999 0 4")), {"got '1e999'"});
  expectNames(checkMessage(badTokenWith("0 0.0 0 4", "0 0,5 0 4")), {"got '0,5'"});
  // Signs and exponents are numbers.
  std::string fine = badTokenWith(" x</p>", "</p>");
  fine.replace(fine.find("0 0.0 0 4"), 9, "+0 -0.0 0e0 4");
  EXPECT_NO_THROW(detail::checkColladaText("mesh.dae", fine));
}

TEST(HostileCollada, IndicesAreNonNegativeAndWithinTheirSource) {
  // Assimp reads a negative index as 0: a silently different mesh.
  expectNames(checkMessage(badTokenWith("<p>0 1 2", "<p>0 -1 2")), {"<p> (line 8)", "got '-1'"});
  // Index 8 of 8 positions.
  std::string s = badTokenWith(" x</p>", "</p>");
  s.replace(s.find("<p>0 1 2"), 8, "<p>0 1 8");
  expectNames(checkMessage(s),
              {"index 8 (value 3, offset 0) is beyond the 8 elements of its VERTEX source 'pos'"});
  expectNames(checkMessage(badTokenWith("<p>0 1 2", "<p>0 1 99999999999")), {"got '99999999999'"});
}

TEST(HostileCollada, TriangleCountsMustMatchTheIndices) {
  std::string s = badTokenWith(" x</p>", "</p>");
  s.replace(s.find("<triangles count=\"24\""), 21, "<triangles count=\"25\"");
  expectNames(checkMessage(s),
              {"<p> (line 8)", "expected 75 vertices of 1 indices each", "got 72"});
}

TEST(HostileCollada, PolylistCountsMustMatch) {
  std::string s = badTokenWith(" x</p>", "</p>");
  s.replace(s.find("<triangles count=\"24\">"), 22, "<polylist count=\"24\"><vcount>3 3</vcount>");
  s.replace(s.find("</triangles>"), 12, "</polylist>");
  expectNames(checkMessage(s), {"<vcount> (line 8)", "expected 24 polygon sizes", "got 2"});
}

TEST(HostileCollada, NodeTransformsHoldTheirNumbers) {
  expectNames(checkMessage(badTokenWith("0 0 0 1</matrix>", "0 0 1</matrix>")),
              {"<matrix> (line 11) in <node id=\"n0\">", "expected 16 finite numbers, got 15"});
  expectNames(checkMessage(badTokenWith("<unit meter=\"1\"/>", "<unit meter=\"0\"/>")),
              {"attribute 'meter'", "finite number > 0", "got '0'"});
}

TEST(HostileCollada, XmlThatDoesNotParseOrNestsTooDeepIsRefused) {
  expectNames(checkMessage("<COLLADA><p>1 2"),
              {"mesh.dae", "cannot read COLLADA mesh", "XML error at line 1"});
  std::string deep = "<COLLADA>";
  for (int i = 0; i < 300; ++i) deep += "<node>";
  for (int i = 0; i < 300; ++i) deep += "</node>";
  deep += "</COLLADA>";
  expectNames(checkMessage(deep), {"<node>", "nested at most 256 deep"});
  expectNames(checkMessage(std::string("<COLLADA>\0</COLLADA>", 21)), {"NUL byte at offset 9"});
}

// ---- D3: a map of resolution <= 1e-8 with the default cell -----------------------------------

/// The cspace build of the car on `map` with the default cell (the map's longer side / 512).
std::string cspaceMessage(const std::string& map, double cell = 0) {
  const World world = loadWorld(map);
  const Robot car = loadRobot(kCar);
  CspaceOptions o;
  o.cell = cell;
  return thrownMessage([&] { estimateCspaceMemory(world, car, world.extent, o); });
}

TEST(HostileMapResolution, TinyResolutionsAreRefusedNamingTheCell) {
  const std::string dir = test::testDir("dmg_hostile_");
  for (const char* r : {"1e-4", "1e-6", "1e-8", "1e-10", "1e-12"}) {
    SCOPED_TRACE(r);
    const std::string map =
        r == std::string("1e-8")
            ? kHostile + "map-resolution-1e-8.yaml"
            : variant(dir, "map-resolution-1e-8.yaml", "1e-8", r, std::string("m") + r + ".yaml");
    const std::string message = cspaceMessage(map);
    expectNames(message, {"option 'cell'",
                          "(the default: the state box's longer side / 512, from "
                          "map '" +
                              map + "')",
                          "pixels per side", "expected at most 2^20", "use a cell of at least"});
    // The advice is right: the suggested cell passes the frame check (an estimate only:
    // nothing is allocated).
    std::smatch m;
    ASSERT_TRUE(std::regex_search(message, m, std::regex("at least ([0-9.e+-]+) m")));
    const World world = loadWorld(map);
    CspaceOptions o;
    o.cell = std::stod(m[1]);
    EXPECT_NO_THROW(estimateCspaceMemory(world, loadRobot(kCar), world.extent, o));
  }
}

TEST(HostileMapResolution, AnExplicitTinyCellIsRefusedToo) {
  expectNames(cspaceMessage(kHostile + "map-resolution-1e-8.yaml", 1e-8),
              {"option 'cell': a cell of 1e-08 m makes the FFT frame", "expected at most 2^20"});
}

TEST(HostileMapResolution, CommandLineExitsWithTheReason) {
  const std::string dir = test::testDir("dmg_hostile_");
  const test::CliRun r =
      runGuarded(dir, "cspace --map " + quoted(kHostile + "map-resolution-1e-8.yaml") +
                          " --robot " + quoted(kCar) + " -o " + quoted(dir + "g.dmgc"));
  expectRefused(r, {"option 'cell'", "map-resolution-1e-8.yaml", "expected at most 2^20"});
  EXPECT_FALSE(fs::exists(dir + "g.dmgc"));
}

// ---- D7: map numbers whose extent is not finite ----------------------------------------------

TEST(HostileMapExtent, HugeResolutionNamesTheField) {
  const std::string map = kHostile + "map-resolution-1e300.yaml";
  expectNames(thrownMessage([&] { loadWorld(map); }),
              {map + ": field 'resolution' (line 2)",
               "expected a finite positive resolution whose map extent is finite",
               "got 1e+300 m per pixel", "4 x 3 pixel image spans 4e+300 m"});
}

TEST(HostileMapExtent, HugeOriginNamesTheField) {
  const std::string map = kHostile + "map-origin-1e308.yaml";
  expectNames(thrownMessage([&] { loadWorld(map); }),
              {map + ": field 'origin' (line 3)", "expected an origin whose map extent is finite",
               "got [1e+308, 0]"});
}

TEST(HostileMapExtent, OriginsWherePixelsLoseTheirPrecisionAreRefused) {
  // At 1e8 m a double still resolves 1.5e-8 m: 0.1 m pixels are fine, 1e-5 m pixels are not
  // (1e13 pixels from (0, 0), beyond 2^40).
  const std::string dir = test::testDir("dmg_hostile_");
  const std::string fine = variant(dir, "map-origin-1e308.yaml", "1e308", "1e8", "fine.yaml");
  const World w = loadWorld(fine);
  EXPECT_NEAR(w.extent.minX, 1e8, 1e-6);
  EXPECT_NEAR(w.extent.maxX - w.extent.minX, 0.4, 1e-6);
  std::string text = readText(fine);
  text.replace(text.find("resolution: 0.1"), 15, "resolution: 1e-5");
  std::ofstream(dir + "coarse.yaml") << text;
  expectNames(thrownMessage([&] { loadWorld(dir + "coarse.yaml"); }),
              {"field 'origin'", "within 2^40 pixels of (0, 0)"});
}

TEST(HostileMapExtent, CommandLineNamesFileAndField) {
  const std::string dir = test::testDir("dmg_hostile_");
  for (const auto& [name, field] :
       {std::pair<std::string, std::string>{"map-resolution-1e300.yaml", "resolution"},
        {"map-origin-1e308.yaml", "origin"}}) {
    const test::CliRun r = runGuarded(dir, "cspace --map " + quoted(kHostile + name) + " --robot " +
                                               quoted(kCar) + " -o " + quoted(dir + "g.dmgc"));
    expectRefused(r, {name, "field '" + field + "'", "map extent is finite"});
  }
}

TEST(HostileYamlNumbers, NumbersThatOverflowDoubleNameFileAndField) {
  const std::string dir = test::testDir("dmg_hostile_");
  const std::string map = variant(dir, "map-resolution-1e300.yaml", "1e300", "1e400", "map.yaml");
  expectNames(thrownMessage([&] { loadWorld(map); }),
              {map, "field 'resolution'", "got '1e400', which overflows double"});
  std::ofstream(dir + "world.yaml") << "bounds: [-1e999, 0, 10, 10]\npolygons: []\n";
  expectNames(thrownMessage([&] { loadWorld(dir + "world.yaml"); }),
              {dir + "world.yaml", "field 'bounds[0]'", "overflows double"});
  std::ofstream(dir + "robot.yaml") << "type: circle\nradius: 2e308\n";
  expectNames(thrownMessage([&] { loadRobot(dir + "robot.yaml"); }),
              {dir + "robot.yaml", "field 'radius'", "overflows double"});
  std::ofstream(dir + "arm.yaml") << "type: revolute\nstops: 4\nlinks: [1, 1e309]\n";
  expectNames(thrownMessage([&] { loadArm(dir + "arm.yaml"); }),
              {dir + "arm.yaml", "field 'links[1]'", "overflows double"});
}

// ---- D6: arm lengths that make the workspace grid non-finite ---------------------------------

TEST(HostileArm, AbsurdLinkLengthsNameTheField) {
  const std::string arm = kHostile + "arm-links-1e300.yaml";
  expectNames(thrownMessage([&] { loadArm(arm); }),
              {arm + ": field 'links[0]' (line 3)", "expected a link length in [0, 1e6] metres",
               "got 1e+300"});
  expectNames(thrownMessage([] {
                ArmSegment::revolute({1, 1e300}, 60);
              }),
              {"revolute: field 'links[1]'", "[0, 1e6] metres"});
  expectNames(thrownMessage([] { ArmSegment::binaryVgt(2, 1, 2, 1e7); }),
              {"binary_vgt: field 's'", "(0, 1e6] metres"});
}

TEST(HostileArm, TheLongestAllowedLinksGiveTheRightMass) {
  // Links of 1e6 m, 8 stops: 64 configurations on the default grid, none dropped. Float
  // densities sum to the mass to float rounding.
  Arm arm;
  arm.segments.push_back(ArmSegment::revolute({1e6, 1e6}, 8));
  const Field<float> w = armDensity<float>(arm);
  EXPECT_NEAR(w.mass(), 64.0, 64 * 1e-5);
}

TEST(HostileArm, TinyArmsAreRefusedInsteadOfOverflowingTheDensity) {
  // Reach 2e-30 m: the default cell's volume (~1e-64) makes densities overflow float.
  Arm arm;
  arm.segments.push_back(ArmSegment::revolute({1e-30, 1e-30}, 60));
  expectNames(thrownMessage([&] { armDensity<float>(arm); }),
              {"workspace density: the grid", "cell volume", "floating-point range"});
}

TEST(HostileArm, WorkspaceCommandRefusesAndWritesNothing) {
  const std::string dir = test::testDir("dmg_hostile_");
  const test::CliRun r =
      runGuarded(dir, "workspace --arm " + quoted(kHostile + "arm-links-1e300.yaml") + " -o " +
                          quoted(dir + "w.npy"));
  expectRefused(r, {"arm-links-1e300.yaml", "field 'links[0]'", "[0, 1e6] metres"});
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "w.npy"));
}

// ---- No command prints NaN: convolutions that leave float's range are refused ---------------

TEST(HostileConvolution, OverflowingConvolutionsAreRefused) {
  // Finite float inputs (3e38) whose convolution is far beyond float: each method refuses
  // the result instead of returning NaN or infinity; in double the same inputs are fine.
  const GridSpec g = GridSpec::centered(8, 8, 2, 1.0);
  const Field<float> big(g, 3e38f);
  const std::string range = "expected inputs whose convolution fits the field's floating-point";
  expectNames(thrownMessage([&] { DmgFourier<float>(g).convolve(big, big); }),
              {"DmgFourier::convolve: the result on grid 8x8x2", "is not finite", range});
  expectNames(thrownMessage([&] { convolveRotate(big, big); }), {"convolveRotate", range});
  expectNames(thrownMessage([&] { convolveDirect(big, big); }), {"convolveDirect", range});
  const Field<double> bigDouble(g, 3e38);
  EXPECT_TRUE(std::isfinite(convolveDirect(bigDouble, bigDouble).mass()));

  const std::string dir = test::testDir("dmg_hostile_");
  writeFieldNpy(dir + "big.npy", big);
  const test::CliRun r =
      runGuarded(dir, "convolve " + quoted(dir + "big.npy") + " " + quoted(dir + "big.npy") +
                          " --cell 1 -o " + quoted(dir + "c.npy"));
  expectRefused(r, {"is not finite", range});
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "c.npy"));
}

}  // namespace
}  // namespace dmg
