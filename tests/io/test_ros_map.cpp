// ROS map_server maps: Nav2's pixel semantics, the rectangle geometry, and every malformed
// map or image. All maps are tiny files written here; areas and positions are hand-counted.
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/io/world.hpp"
#include "io/detail/world_detail.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectErrorNaming;
using test::scratchDir;
using test::writeFile;

std::string pgm5(int w, int h, const std::vector<int>& v, int maxval = 255) {
  std::string s = "P5\n# written by test_ros_map\n" + std::to_string(w) + " " + std::to_string(h) +
                  "\n" + std::to_string(maxval) + "\n";
  for (int x : v) {
    if (maxval > 255) s += static_cast<char>(x >> 8);
    s += static_cast<char>(x & 0xff);
  }
  return s;
}

std::string pgm2(int w, int h, const std::vector<int>& v, int maxval = 255) {
  std::string s = "P2\n# plain\n" + std::to_string(w) + " # width\n" + std::to_string(h) + "\n" +
                  std::to_string(maxval) + "\n";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += std::to_string(v[i]) + ((i + 1) % static_cast<std::size_t>(w) ? " " : "\n# row\n");
  return s;
}

std::string mapYaml(const std::string& image, const std::string& extra = "",
                    const std::string& origin = "[1.0, 2.0, 0.0]", double resolution = 0.5) {
  return "image: " + image + "\nresolution: " + std::to_string(resolution) + "\norigin: " + origin +
         "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

// Top row first. 0 = black = occupied (negate 0), 255 = white = free.
const std::vector<int> kImage = {0,   0,   255, 255,  // row 0 (top)
                                 0,   0,   255, 0,    // row 1
                                 255, 255, 255, 0};   // row 2 (bottom)

World loadMap(const std::string& dir, const std::string& image, const std::string& imageBytes,
              const std::string& yamlExtra = "", const WorldOptions& options = {},
              const std::string& origin = "[1.0, 2.0, 0.0]", double resolution = 0.5) {
  writeFile(dir, image, imageBytes);
  return loadWorld(writeFile(dir, "map.yaml", mapYaml(image, yamlExtra, origin, resolution)),
                   options);
}

TEST(RosMap, ObstacleCellsBecomeMergedRectanglesAtNav2Positions) {
  const std::string dir = scratchDir();
  const World w = loadMap(dir, "map.pgm", pgm5(4, 3, kImage));
  // The 2x2 block (rows 0-1, columns 0-1) and the column-3 pair (rows 1-2): two rectangles.
  ASSERT_EQ(w.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(area(w.obstacles), 6 * 0.25);
  // Row r spans y in [2 + (2 - r) * 0.5, 2 + (3 - r) * 0.5]: the block is x [1, 2], y [2.5, 3.5].
  EXPECT_TRUE(covers(w.obstacles, {1.5, 3.0}));
  EXPECT_TRUE(covers(w.obstacles, {1.01, 3.49}));
  EXPECT_TRUE(covers(w.obstacles, {2.75, 2.25}));  // column 3, bottom row
  EXPECT_FALSE(covers(w.obstacles, {2.25, 2.25}));
  EXPECT_FALSE(covers(w.obstacles, {1.5, 2.25}));
  EXPECT_FALSE(covers(w.obstacles, {2.75, 3.25}));  // column 3, top row is free
  EXPECT_DOUBLE_EQ(w.extent.minX, 1.0);
  EXPECT_DOUBLE_EQ(w.extent.minY, 2.0);
  EXPECT_DOUBLE_EQ(w.extent.maxX, 3.0);
  EXPECT_DOUBLE_EQ(w.extent.maxY, 3.5);
  const Box2 b = bounds(w.obstacles);
  EXPECT_DOUBLE_EQ(b.minX, 1.0);
  EXPECT_DOUBLE_EQ(b.minY, 2.0);
  EXPECT_DOUBLE_EQ(b.maxY, 3.5);
  EXPECT_EQ(w.source, dir + "/map.yaml");
}

TEST(RosMap, NegateSwapsBlackAndWhite) {
  const std::string dir = scratchDir();
  const World w = loadMap(dir, "map.pgm", pgm5(4, 3, kImage), "negate: 1\n");
  EXPECT_DOUBLE_EQ(area(w.obstacles), 6 * 0.25);
  EXPECT_FALSE(covers(w.obstacles, {1.5, 3.0}));
  EXPECT_TRUE(covers(w.obstacles, {2.25, 2.25}));
  EXPECT_TRUE(covers(w.obstacles, {2.75, 3.25}));
  const World t = loadMap(dir, "map.pgm", pgm5(4, 3, kImage), "negate: true\n");
  EXPECT_EQ(geometryDigest(t.obstacles), geometryDigest(w.obstacles));
}

TEST(RosMap, TrinaryThresholdsAndUnknownCells) {
  const std::string dir = scratchDir();
  // occ = 1, 0.608, 0.216, 0: occupied, unknown, unknown (> free 0.196), free.
  const std::string img = pgm5(4, 1, {0, 100, 200, 255});
  const World on = loadMap(dir, "m.pgm", img);
  EXPECT_DOUBLE_EQ(area(on.obstacles), 3 * 0.25);
  EXPECT_EQ(on.obstacles.size(), 1u);  // one run of three cells
  WorldOptions off;
  off.unknownIsObstacle = false;
  const World known = loadMap(dir, "m.pgm", img, "", off);
  EXPECT_DOUBLE_EQ(area(known.obstacles), 1 * 0.25);
  EXPECT_TRUE(covers(known.obstacles, {1.25, 2.25}));
  EXPECT_FALSE(covers(known.obstacles, {1.75, 2.25}));
  // The mode key spelled out changes nothing.
  EXPECT_EQ(geometryDigest(loadMap(dir, "m.pgm", img, "mode: trinary\n").obstacles),
            geometryDigest(on.obstacles));
}

TEST(RosMap, ScaleAndRawModes) {
  const std::string dir = scratchDir();
  // scale: 100 -> occ 0.608 -> value 91 (free by our rule); 0 -> 100 (obstacle); 200 -> 4.
  const World scale = loadMap(dir, "m.pgm", pgm5(4, 1, {0, 100, 200, 255}), "mode: scale\n");
  EXPECT_DOUBLE_EQ(area(scale.obstacles), 0.25);
  // raw: the value itself (negate ignored): 100 -> obstacle, 255 -> unknown, 50, 0 -> free.
  const std::string raw = pgm5(4, 1, {100, 255, 50, 0});
  const World r = loadMap(dir, "m.pgm", raw, "mode: raw\nnegate: 1\n");
  EXPECT_DOUBLE_EQ(area(r.obstacles), 2 * 0.25);
  EXPECT_TRUE(covers(r.obstacles, {1.25, 2.25}));
  EXPECT_TRUE(covers(r.obstacles, {1.75, 2.25}));
  WorldOptions off;
  off.unknownIsObstacle = false;
  EXPECT_DOUBLE_EQ(area(loadMap(dir, "m.pgm", raw, "mode: raw\n", off).obstacles), 0.25);
}

TEST(RosMap, YawRotatesAboutTheOrigin) {
  const std::string dir = scratchDir();
  // One black pixel, 1 m cells, origin (10, 20) turned by 90 degrees: local [0,1]^2 maps to
  // x in [9, 10], y in [20, 21].
  const World w =
      loadMap(dir, "m.pgm", pgm5(2, 1, {0, 255}), "", {}, "[10.0, 20.0, 1.5707963267948966]", 1.0);
  EXPECT_NEAR(area(w.obstacles), 1.0, 1e-12);
  const Box2 b = bounds(w.obstacles);
  EXPECT_NEAR(b.minX, 9.0, 1e-12);
  EXPECT_NEAR(b.maxX, 10.0, 1e-12);
  EXPECT_NEAR(b.minY, 20.0, 1e-12);
  EXPECT_NEAR(b.maxY, 21.0, 1e-12);
  // The extent is the rotated image rectangle's box: 2 m along local x becomes world y.
  EXPECT_NEAR(w.extent.minX, 9.0, 1e-12);
  EXPECT_NEAR(w.extent.maxY, 22.0, 1e-12);
}

TEST(RosMap, PlainAndBinaryAnd16BitImagesAgree) {
  const std::string dir = scratchDir();
  const auto ref = geometryDigest(loadMap(dir, "a.pgm", pgm5(4, 3, kImage)).obstacles);
  EXPECT_EQ(geometryDigest(loadMap(dir, "b.pgm", pgm2(4, 3, kImage)).obstacles), ref);
  std::vector<int> wide;
  for (int v : kImage) wide.push_back(v * 257);  // 255 -> 65535
  EXPECT_EQ(geometryDigest(loadMap(dir, "c.pgm", pgm5(4, 3, wide, 65535)).obstacles), ref);
  EXPECT_EQ(geometryDigest(loadMap(dir, "d.pgm", pgm2(4, 3, wide, 65535)).obstacles), ref);
}

TEST(RosMap, MaxvalIsScaledTo255) {
  const std::string dir = scratchDir();
  // maxval 1000: 500 -> 128 (occ 0.498, unknown); 1000 -> 255 free; 0 occupied.
  const std::string img = pgm2(3, 1, {0, 500, 1000}, 1000);
  EXPECT_DOUBLE_EQ(area(loadMap(dir, "m.pgm", img).obstacles), 2 * 0.25);
  WorldOptions off;
  off.unknownIsObstacle = false;
  EXPECT_DOUBLE_EQ(area(loadMap(dir, "m.pgm", img, "", off).obstacles), 0.25);
  const detail::MapImage m = detail::readPnm(dir + "/m.pgm");
  ASSERT_EQ(m.data.size(), 3u);
  EXPECT_EQ(m.data[1], 128);
  EXPECT_EQ(m.data[2], 255);
}

TEST(RosMap, ColourPixelsAverageTheirChannels) {
  const std::string dir = scratchDir();
  // P6: red (avg 85, occ 0.667: occupied), yellow (avg 170, occ 0.333: unknown), white.
  std::string ppm = "P6\n3 1\n255\n";
  for (int v : {255, 0, 0, 255, 255, 0, 255, 255, 255}) ppm += static_cast<char>(v);
  EXPECT_DOUBLE_EQ(area(loadMap(dir, "m.ppm", ppm).obstacles), 2 * 0.25);
  WorldOptions off;
  off.unknownIsObstacle = false;
  const World w = loadMap(dir, "m.ppm", ppm, "", off);
  EXPECT_DOUBLE_EQ(area(w.obstacles), 0.25);
  EXPECT_TRUE(covers(w.obstacles, {1.25, 2.25}));
  // P3 is the same picture.
  const World p3 = loadMap(dir, "n.ppm", "P3\n3 1 255\n255 0 0  255 255 0\n255 255 255\n", "", off);
  EXPECT_EQ(geometryDigest(p3.obstacles), geometryDigest(w.obstacles));
}

/// An RGBA PNG through libpng's simplified writer (dmg::writePng writes RGB only).
void writeRgba(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgba) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(w);
  image.height = static_cast<png_uint_32>(h);
  image.format = PNG_FORMAT_RGBA;
  ASSERT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, rgba.data(), 0, nullptr))
      << image.message;
}

TEST(RosMap, PngImagesAndAlpha) {
  const std::string dir = scratchDir();
  RgbImage rgb(4, 3);
  for (int i = 0; i < 12; ++i)
    rgb.set(i % 4, i / 4, static_cast<std::uint8_t>(kImage[i]),
            static_cast<std::uint8_t>(kImage[i]), static_cast<std::uint8_t>(kImage[i]));
  writePng(dir + "/map.png", rgb);
  const World png = loadWorld(writeFile(dir, "png.yaml", mapYaml("map.png")));
  EXPECT_EQ(geometryDigest(png.obstacles),
            geometryDigest(loadMap(dir, "map.pgm", pgm5(4, 3, kImage)).obstacles));

  // White pixels: opaque, half transparent, fully transparent.
  writeRgba(dir + "/alpha.png", 3, 1, {255, 255, 255, 255, 255, 255, 255, 128, 255, 255, 255, 0});
  WorldOptions off;
  off.unknownIsObstacle = false;
  // trinary averages alpha in: shade 1, 0.875 (occ 0.125, free), 0.75 (occ 0.25, unknown).
  const std::string yaml = writeFile(dir, "a.yaml", mapYaml("alpha.png"));
  EXPECT_DOUBLE_EQ(area(loadWorld(yaml).obstacles), 0.25);
  EXPECT_TRUE(covers(loadWorld(yaml).obstacles, {2.25, 2.25}));
  EXPECT_DOUBLE_EQ(area(loadWorld(yaml, off).obstacles), 0.0);
  // scale: any transparency is unknown.
  const std::string scale = writeFile(dir, "s.yaml", mapYaml("alpha.png", "mode: scale\n"));
  EXPECT_DOUBLE_EQ(area(loadWorld(scale).obstacles), 2 * 0.25);
  EXPECT_DOUBLE_EQ(area(loadWorld(scale, off).obstacles), 0.0);
}

TEST(RosMap, RunsMergeOnlyWhenIdentical) {
  const std::string dir = scratchDir();
  // A staircase and a checkerboard: rectangles stay disjoint and cover exactly the cells.
  const std::vector<int> img = {0, 0,   0,   255,  //
                                0, 0,   255, 0,    //
                                0, 255, 0,   255,  //
                                0, 0,   0,   0};
  const World w = loadMap(dir, "m.pgm", pgm5(4, 4, img), "", {}, "[0, 0, 0]", 1.0);
  EXPECT_DOUBLE_EQ(area(w.obstacles), 12.0);
  double sum = 0;
  for (const Polygon& p : w.obstacles) sum += area(p);
  EXPECT_DOUBLE_EQ(sum, area(normalize(w.obstacles)));  // disjoint: no overlap lost in a union
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(covers(w.obstacles, {c + 0.5, 3 - r + 0.5}), img[r * 4 + c] == 0) << r << "," << c;
}

// ---- malformed maps and images -------------------------------------------------------------

TEST(RosMapErrors, YamlFields) {
  const std::string dir = scratchDir();
  writeFile(dir, "m.pgm", pgm5(4, 3, kImage));
  const auto bad = [&](const std::string& yaml, const std::vector<std::string>& parts) {
    const std::string path = writeFile(dir, "bad.yaml", yaml);
    std::vector<std::string> all = parts;
    all.push_back(path);
    expectErrorNaming([&] { loadWorld(path); }, all);
  };
  const std::string ok = "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n";
  const std::string th = "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  bad("image: m.pgm\norigin: [0, 0, 0]\n" + th, {"'resolution'", "missing"});
  bad("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n" + th, {"'resolution'", "line 2", "> 0"});
  bad("image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\n" + th, {"'resolution'", "'fine'"});
  bad("image: m.pgm\nresolution: 0.5\norigin: [0, 0]\n" + th,
      {"'origin'", "line 3", "[x, y, yaw]"});
  bad("image: m.pgm\nresolution: 0.5\n" + th, {"'origin'", "missing"});
  bad(ok + "occupied_thresh: 1.5\nfree_thresh: 0.196\n", {"'occupied_thresh'", "[0, 1]"});
  bad(ok + "occupied_thresh: 0.65\n", {"'free_thresh'", "missing"});
  bad(ok + "occupied_thresh: 0.2\nfree_thresh: 0.5\n", {"'free_thresh'", "<="});
  bad(ok + th + "mode: fancy\n", {"'mode'", "line 6", "trinary, scale or raw"});
  bad(ok + th + "negate: maybe\n", {"'negate'", "0, 1"});
  bad("image: nothere.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n" + th,
      {"'image'", "line 1", dir + "/nothere.pgm", "cannot open"});
  bad("image: [m.pgm\n", {"YAML syntax error", "line"});
  bad("just text\n", {"expected a mapping"});
  bad("resolution: 1\n", {"'image' or 'polygons'", "missing"});
}

TEST(RosMapErrors, Images) {
  const std::string dir = scratchDir();
  const auto bad = [&](const std::string& bytes, const std::vector<std::string>& parts) {
    const std::string img = writeFile(dir, "bad.pgm", bytes);
    const std::string yaml = writeFile(dir, "bad.yaml", mapYaml("bad.pgm"));
    std::vector<std::string> all = parts;
    all.push_back(img);
    all.push_back(yaml);
    all.push_back("'image'");
    expectErrorNaming([&] { loadWorld(yaml); }, all);
  };
  bad("P7\n2 2\n255\n", {"magic number", "P2, P3, P5 or P6"});
  bad("GIF89a", {"magic number"});
  bad("", {"magic number"});
  bad("P5\n4 3\n255\n\x01\x02", {"pixel data", "truncated", "12 bytes", "got 2"});
  bad("P5\n4 3\n65535\n\x01\x02", {"pixel data", "truncated", "24 bytes"});
  bad("P5\n100000 100000\n255\n", {"width x height", "2^28", "100000 x 100000"});
  bad("P5\n4294967296 2\n255\n", {"width", "line 2"});
  bad("P5\n99999999999999999999 2\n255\n", {"width", "too large"});
  bad("P5\n0 3\n255\n", {"width", ">= 1"});
  bad("P5\n4 3\n0\n", {"maxval", "[1, 65535]"});
  bad("P5\n4 3\n70000\n", {"maxval", "70000"});
  bad("P5\n4 x\n255\n", {"height", "'x'"});
  bad("P5\n4", {"height", "ends early"});
  bad("P5\n2 1\n100\n\x10\x70", {"pixel data", "exceeds maxval"});
  bad("P2\n2 2\n255\n1 2\n", {"pixel data", "truncated", "4 samples", "got 5 bytes"});
  bad("P2\n2 2\n255\n1 2 3        \n", {"pixel data", "truncated", "4 samples", "got 3"});
  bad("P2\n16384 16384\n255\n1 2 3\n", {"pixel data", "truncated", "268435456 samples"});
  bad("P6\n16384 16384\n255\n\x01", {"pixel data", "truncated", "805306368 bytes", "got 1"});
  bad("P2\n2 1\n255\n1 300\n", {"pixel data", "line 4", "[0, 255]"});
  bad("P2\n2 1\n255\n1 2x\n", {"pixel data", "trailing 'x'"});
  bad("\x89PNG\r\n\x1a\nnot really", {"PNG"});
}

TEST(RosMapErrors, PngClaimingHugeSizeIsRefusedBeforeAllocating) {
  const std::string dir = scratchDir();
  writeRgba(dir + "/small.png", 2, 2, std::vector<std::uint8_t>(16, 255));
  std::ifstream in(dir + "/small.png", std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(png.substr(12, 4), "IHDR");
  // Rewrite IHDR's width and height (and its CRC): 16384 x 16384 in a file of ~70 bytes.
  for (int k : {16, 20}) {
    png[k] = 0, png[k + 1] = 0, png[k + 2] = 0x40, png[k + 3] = 0;
  }
  const auto crc = crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17);
  for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<char>((crc >> (24 - 8 * i)) & 0xff);
  writeFile(dir, "huge.png", png);
  expectErrorNaming([&] { loadWorld(writeFile(dir, "m.yaml", mapYaml("huge.png"))); },
                    {dir + "/m.yaml", dir + "/huge.png", "'image'", "16384 x 16384", "truncated"});
}

}  // namespace
}  // namespace dmg
