#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/io/png_image.hpp"

using dmg::Field;
using dmg::GreyScale;
using dmg::GridSpec;
using dmg::RgbImage;

namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + name; }

std::uint8_t grey(const RgbImage& im, int x, int y) {
  const std::uint8_t* p = im.rgb.data() + 3 * (static_cast<std::size_t>(y) * im.width + x);
  EXPECT_TRUE(p[0] == p[1] && p[1] == p[2]) << "pixel (" << x << ", " << y << ") is not grey";
  return p[0];
}

std::uint32_t bigEndian32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int b = 0; b < 4; ++b) v = v << 8 | static_cast<unsigned char>(s[at + b]);
  return v;
}

}  // namespace

GTEST_TEST(Png, WritesEightBitRgbThatLibpngReadsBack) {
  RgbImage im(3, 2, 0);
  im.set(0, 0, 255, 0, 0);
  im.set(1, 0, 0, 255, 0);
  im.set(2, 0, 0, 0, 255);
  im.set(0, 1, 10, 20, 30);
  im.set(2, 1, 255, 255, 255);
  const std::string path = tempPath("three_by_two.png");
  dmg::writePng(path, im);

  // The IHDR chunk, read byte by byte: 3×2, bit depth 8, colour type 2 (RGB), not interlaced.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GE(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(bigEndian32(bytes, 16), 3u);
  EXPECT_EQ(bigEndian32(bytes, 20), 2u);
  EXPECT_EQ(bytes[24], 8);
  EXPECT_EQ(bytes[25], 2);
  EXPECT_EQ(bytes[28], 0);

  const RgbImage back = dmg::readPng(path);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.rgb, im.rgb);  // row 0 is the top row in both
}

GTEST_TEST(Png, UnwritablePathThrowsNamingIt) {
  const std::string path = "/nonexistent/dir/x.png";
  try {
    dmg::writePng(path, RgbImage(4, 4));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(dmg::readPng(path), std::runtime_error);
  EXPECT_THROW(dmg::writePng(tempPath("empty.png"), RgbImage()), std::invalid_argument);
}

GTEST_TEST(Png, ReadRejectsNonPngNamingTheFile) {
  const std::string path = tempPath("not_a.png");
  std::ofstream(path) << "certainly not a PNG file";
  try {
    dmg::readPng(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

GTEST_TEST(Png, SliceImageTopRowIsTheLargestIyAndScaleIsLinear) {
  // nx = 3, ny = 2, two orientations; slice 1 holds the values that matter.
  Field<double> f(GridSpec::centered(3, 2, 2, 1.0));
  f(0, 0, 1) = 4.0;    // bottom-left, the maximum → black
  f(1, 0, 1) = 2.0;    // half → 255·(1 − ½) = 127.5 → 128
  f(2, 1, 1) = 1.0;    // top-right, a quarter → 191.25 → 191
  f(0, 1, 1) = -3.0;   // negative → white
  f(0, 0, 0) = 100.0;  // other slices do not affect slice 1's maximum
  const RgbImage im = dmg::sliceImage(f, 1);
  ASSERT_EQ(im.width, 3);
  ASSERT_EQ(im.height, 2);
  EXPECT_EQ(grey(im, 0, 1), 0);  // iy = 0 is the bottom image row
  EXPECT_EQ(grey(im, 1, 1), 128);
  EXPECT_EQ(grey(im, 2, 1), 255);  // zero
  EXPECT_EQ(grey(im, 2, 0), 191);  // iy = 1 is the top image row
  EXPECT_EQ(grey(im, 0, 0), 255);
  EXPECT_EQ(grey(im, 1, 0), 255);

  // An explicit maximum; values above it saturate.
  const RgbImage fixed = dmg::sliceImage(f, 1, GreyScale::Linear, 2.0);
  EXPECT_EQ(grey(fixed, 0, 1), 0);
  EXPECT_EQ(grey(fixed, 1, 1), 0);
  EXPECT_EQ(grey(fixed, 2, 0), 128);
}

GTEST_TEST(Png, SliceImageLogScaleSpansSixDecades) {
  Field<float> f(GridSpec::centered(5, 1, 1, 1.0));
  f(0, 0, 0) = 1.0f;   // max → black
  f(1, 0, 0) = 1e-4f;  // 2 of 6 decades up → 255·(1 − 1/3) = 170
  f(2, 0, 0) = 1e-6f;  // the floor → white
  f(3, 0, 0) = 1e-9f;  // below the floor → white
  f(4, 0, 0) = 1e-2f;  // 4 of 6 decades up → 255/3 = 85
  const RgbImage im = dmg::sliceImage(f, 0, GreyScale::Log);
  EXPECT_EQ(grey(im, 0, 0), 0);
  EXPECT_EQ(grey(im, 1, 0), 170);
  EXPECT_EQ(grey(im, 2, 0), 255);
  EXPECT_EQ(grey(im, 3, 0), 255);
  EXPECT_EQ(grey(im, 4, 0), 85);
  // With maxValue 100 everything moves two decades lighter: 1 → 85, 1e-4 → the floor.
  const RgbImage lighter = dmg::sliceImage(f, 0, GreyScale::Log, 100.0);
  EXPECT_EQ(grey(lighter, 0, 0), 85);
  EXPECT_EQ(grey(lighter, 1, 0), 255);
}

GTEST_TEST(Png, SliceImageZoomAllZeroAndRange) {
  Field<double> f(GridSpec::centered(2, 2, 3, 1.0));
  f(1, 1, 0) = 5.0;
  const RgbImage im = dmg::sliceImage(f, 0, GreyScale::Linear, 0, 3);
  ASSERT_EQ(im.width, 6);
  ASSERT_EQ(im.height, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x)
      EXPECT_EQ(grey(im, x, y), x >= 3 && y < 3 ? 0 : 255) << x << ", " << y;

  const RgbImage blank = dmg::sliceImage(f, 2, GreyScale::Log);
  for (std::uint8_t v : blank.rgb) EXPECT_EQ(v, 255);

  EXPECT_THROW(dmg::sliceImage(f, 3), std::out_of_range);
  EXPECT_THROW(dmg::sliceImage(f, -1), std::out_of_range);
  EXPECT_THROW(dmg::sliceImage(f, 0, GreyScale::Linear, 0, 0), std::invalid_argument);
}

GTEST_TEST(Png, TileImagesLaysOutRowsWithTwoPixelWhiteGutter) {
  std::vector<RgbImage> images(3, RgbImage(2, 1, 0));
  images[1] = RgbImage(1, 2, 50);  // smaller images sit top-left in a max-size cell
  const RgbImage t = dmg::tileImages(images, 2);
  // Cells are 2×2; two columns: 2 + 2 + 2 wide; two rows: 2 + 2 + 2 high.
  ASSERT_EQ(t.width, 6);
  ASSERT_EQ(t.height, 6);
  const std::vector<std::string> expected = {
      "00WW5W", "WWWW5W", "WWWWWW", "WWWWWW", "00WWWW", "WWWWWW",
  };
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) {
      const char c = expected[y][x];
      EXPECT_EQ(grey(t, x, y), c == 'W' ? 255 : c == '5' ? 50 : 0) << x << ", " << y;
    }
  EXPECT_EQ(dmg::tileImages({}, 3).width, 0);
  EXPECT_THROW(dmg::tileImages(images, 0), std::invalid_argument);
}
