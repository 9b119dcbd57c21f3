// The grid file: round trip, and every kind of bad file refused with a clear message.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "dmg/cspace/cspace.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;

struct GridFileTest : ::testing::Test {
  World world;
  Robot robot;
  OverlapGrid grid;
  std::string dir, path;

  void SetUp() override {
    world.obstacles = normalize({Polygon{{{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.0}, {0.5, 1.0}}, {}}});
    world.source = "w";
    robot.shape = normalize({Polygon{{{-0.2, -0.1}, {0.2, -0.1}, {0.2, 0.1}, {-0.2, 0.1}}, {}}});
    robot.source = "r";
    CspaceOptions o;
    o.cell = 0.1;
    o.orientations = 6;
    o.method = OverlapMethod::Rotate;
    o.progress = false;
    grid = buildOverlapGrid(world, robot, Box2{-1, -1, 2, 2}, o);
    dir = (fs::temp_directory_path() / ("dmg-grid-" + std::to_string(::getpid()))).string();
    fs::create_directories(dir);
    path = dir + "/g.dmgc";
    saveOverlapGrid(path, grid);
  }
  void TearDown() override { fs::remove_all(dir); }

  std::vector<char> bytes() const {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
  }
  void write(const std::vector<char>& b) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
  }
  void expectRefused(const std::string& words, const ExpectedInputs& e = {}) const {
    try {
      loadOverlapGrid(path, e);
      ADD_FAILURE() << "accepted a bad file; expected: " << words;
    } catch (const std::runtime_error& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  }
};

TEST_F(GridFileTest, RoundTripIsBitExact) {
  const OverlapGrid back =
      loadOverlapGrid(path, {true, geometryDigest(world.obstacles), geometryDigest(robot.shape)});
  EXPECT_EQ(back.spec(), grid.spec());
  EXPECT_EQ(back.info().margin, grid.info().margin);
  EXPECT_EQ(back.info().method, OverlapMethod::Rotate);
  ASSERT_EQ(back.classBytes(), grid.classBytes());
  EXPECT_EQ(0, std::memcmp(back.classData(), grid.classData(), grid.classBytes()));
  ASSERT_TRUE(back.hasOverlap());
  EXPECT_EQ(0, std::memcmp(back.overlapData(), grid.overlapData(), grid.spec().size() * 4));
  EXPECT_EQ(back.classify(1.0, 0.75, 0.0), CellClass::Band);  // robot too thin to erode by m
  EXPECT_EQ(back.classify(-0.5, -0.5, 0.3), CellClass::Free);
  EXPECT_FALSE(fs::exists(path + ".part"));
}

// Every size round-trips: the reader hashes the sections in blocks that the writer hashed
// whole, and version 4 refused sound grids as corrupted whenever a class section whose length
// is not a multiple of 32 bytes preceded more than one block of overlap values (90 × 90 × 4).
TEST_F(GridFileTest, EverySizeRoundTrips) {
  CspaceOptions o;
  o.cell = 0.1;
  o.orientations = 6;
  o.method = OverlapMethod::Rotate;
  o.progress = false;
  // nx = ny = 90, 91, 93, 95, 97: class sections of 22, 6, 14, 2, 2 bytes past a multiple of 32
  for (const double side : {9.0, 9.1, 9.3, 9.5, 9.7}) {
    SCOPED_TRACE("side " + std::to_string(side));
    const OverlapGrid g = buildOverlapGrid(world, robot, Box2{-1, -1, side - 1, side - 1}, o);
    ASSERT_GT(g.spec().size(), 16384u * 2) << "overlap values span several of the reader's blocks";
    saveOverlapGrid(path, g);
    const OverlapGrid back = loadOverlapGrid(path);
    EXPECT_EQ(back.spec(), g.spec());
    EXPECT_EQ(0, std::memcmp(back.classData(), g.classData(), g.classBytes()));
  }
}

TEST_F(GridFileTest, TruncatedFilesAreRefused) {
  std::vector<char> b = bytes();
  b.resize(b.size() - 1);
  write(b);
  expectRefused("truncated");
  b.resize(100);
  write(b);
  expectRefused("truncated");
}

TEST_F(GridFileTest, TrailingBytesAreRefused) {
  std::vector<char> b = bytes();
  b.push_back(0);
  write(b);
  expectRefused("trailing data");
}

TEST_F(GridFileTest, AFlippedDataBitIsDetected) {
  std::vector<char> b = bytes();
  b[b.size() - 7] ^= 0x10;
  write(b);
  expectRefused("data checksum");
  b = bytes();
}

TEST_F(GridFileTest, AFlippedHeaderBitIsDetected) {
  std::vector<char> b = bytes();
  b[40] ^= 0x01;  // inside the cell size
  write(b);
  expectRefused("header checksum");
}

TEST_F(GridFileTest, WrongMagicAndVersionAreNamed) {
  std::vector<char> b = bytes();
  b[16] = 99;
  write(b);
  expectRefused("version 99");
  b[0] = 'X';
  write(b);
  expectRefused("not a dmg grid file");
}

TEST_F(GridFileTest, AGridForOtherInputsIsRefused) {
  expectRefused("another map",
                {true, geometryDigest(world.obstacles) ^ 1, geometryDigest(robot.shape)});
  expectRefused("another robot",
                {true, geometryDigest(world.obstacles), geometryDigest(robot.shape) + 1});
}

TEST_F(GridFileTest, MissingFileIsNamed) {
  fs::remove(path);
  expectRefused("cannot open");
}

}  // namespace
}  // namespace dmg
