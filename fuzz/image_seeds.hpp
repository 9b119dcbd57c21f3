// Big-but-cheap map images: files of a few KB (or a few hundred KB) that decode to millions
// (up to 2^28, kMaxMapPixels) of pixels. A flat or periodic image compresses ~1000:1 in
// deflate, so the reader's checks of the declared size and of the file's length let them
// through, and what they cost is downstream: a 1-pixel checker is one obstacle rectangle per
// two pixels. Used as seeds of fuzz_map_image (the image is the input, so at most its
// -max_len of 8192 bytes) and as the fixed images a fuzzed ROS map YAML may name
// (fuzz_ros_map: written once per process, any size).
#pragma once

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

namespace dmg::fuzz {

enum class Pattern { Checker, Flat, FlatFree, VerticalStripes, HorizontalStripes };

/// The 8-bit (or 1-bit) grey value of pixel (x, y): 0 is occupied, 255 free.
inline unsigned char patternPixel(Pattern p, std::uint32_t x, std::uint32_t y) {
  switch (p) {
    case Pattern::Checker: return (x + y) % 2 ? 255 : 0;
    case Pattern::Flat: return 0;
    case Pattern::FlatFree: return 255;
    case Pattern::VerticalStripes: return x % 2 ? 255 : 0;
    case Pattern::HorizontalStripes: return y % 2 ? 255 : 0;
  }
  return 0;
}

namespace detail {

inline void put32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xff);
}

inline void chunk(std::string& png, const char* type, const std::string& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  put32(png, static_cast<std::uint32_t>(::crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                                static_cast<uInt>(body.size()))));
}

}  // namespace detail

/// Deflates `in` (raw deflate, no zlib header) up to a full flush: the flush resets the
/// compressor, so the same bytes deflated again give the same output.
inline std::string deflateChunk(z_stream& z, const std::vector<unsigned char>& in, int flush) {
  std::vector<unsigned char> out(in.size() / 2 + (1 << 16));
  std::string result;
  z.next_in = const_cast<unsigned char*>(in.data());
  z.avail_in = static_cast<uInt>(in.size());
  int rc;
  do {
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    rc = deflate(&z, flush);
    result.append(reinterpret_cast<const char*>(out.data()), out.size() - z.avail_out);
  } while (z.avail_out == 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
  return result;
}

/// A greyscale PNG of `width` x `height` (bit depth 8 or 1) at deflate level 9. The patterns
/// repeat every two rows, so one chunk of rows (about 1 MB) is deflated once, up to a full
/// flush, and its output repeated: a 16384 x 16384 image costs ~0.1 s, not the ~10 s of
/// deflating its 268 MB.
inline std::string bigPng(std::uint32_t width, std::uint32_t height, Pattern pattern,
                          int bitDepth = 8) {
  std::string png("\x89PNG\r\n\x1a\n", 8), header;
  detail::put32(header, width);
  detail::put32(header, height);
  header += static_cast<char>(bitDepth);
  header += std::string("\0\0\0\0", 4);  // greyscale, deflate, adaptive filters, no interlace
  detail::chunk(png, "IHDR", header);
  const std::size_t rowBytes =
      1 + (bitDepth == 8 ? width : (width + 7) / 8);  // filter byte 0 first
  const auto rowsOf = [&](std::uint32_t y0, std::uint32_t rows) {
    std::vector<unsigned char> raw(rowBytes * rows, 0);
    for (std::uint32_t r = 0; r < rows; ++r)
      for (std::uint32_t x = 0; x < width; ++x) {
        unsigned char* row = raw.data() + r * rowBytes + 1;
        const unsigned char v = patternPixel(pattern, x, y0 + r);
        if (bitDepth == 8)
          row[x] = v;
        else if (v)
          row[x / 8] |= static_cast<unsigned char>(0x80 >> (x % 8));
      }
    return raw;
  };
  std::uint32_t chunkRows =
      static_cast<std::uint32_t>(std::max<std::size_t>(2, (1u << 20) / rowBytes));
  chunkRows += chunkRows % 2;  // whole periods of the pattern
  chunkRows = std::min(chunkRows, height - height % 2);
  z_stream z{};
  if (deflateInit2(&z, 9, Z_DEFLATED, -15, 9, Z_DEFAULT_STRATEGY) != Z_OK)
    ScratchDir::die("deflateInit2 failed");
  std::string idat("\x78\xda", 2);  // zlib header: deflate, 32 KB window, level 9
  std::uint32_t y = 0;
  uLong adler = adler32(0L, Z_NULL, 0);
  if (chunkRows > 0) {
    const std::vector<unsigned char> raw = rowsOf(0, chunkRows);
    const std::string once = deflateChunk(z, raw, Z_FULL_FLUSH);
    if (deflateChunk(z, raw, Z_FULL_FLUSH) != once)
      ScratchDir::die("deflate: a full flush did not repeat");
    for (; y + chunkRows <= height; y += chunkRows) {
      idat += once;
      adler = adler32(adler, raw.data(), static_cast<uInt>(raw.size()));  // ~0.1 s for 2^28 bytes
    }
  }
  const std::vector<unsigned char> rest = rowsOf(y, height - y);
  idat += deflateChunk(z, rest, Z_FINISH);
  deflateEnd(&z);
  if (!rest.empty())
    adler = adler32(adler, rest.data(), static_cast<uInt>(rest.size()));  // NULL restarts it
  detail::put32(idat, static_cast<std::uint32_t>(adler));
  detail::chunk(png, "IDAT", idat);
  detail::chunk(png, "IEND", "");
  return png;
}

/// A binary PGM header that claims `width` x `height` pixels, followed by only `samples` bytes.
inline std::string pgmClaiming(std::uint64_t width, std::uint64_t height, std::size_t samples,
                               bool plain = false) {
  std::string s = std::string(plain ? "P2" : "P5") + "\n" + std::to_string(width) + " " +
                  std::to_string(height) + "\n255\n";
  for (std::size_t i = 0; i < samples; ++i)
    s += plain ? (i % 2 ? "255 " : "0 ") : std::string(1, i % 2 ? '\xff' : '\0');
  return s;
}

/// The images a fuzzed ROS map YAML may name besides map.pgm/ppm/png (fixtures.hpp), by
/// file name. kMaxMapRectangles (world.hpp) is 1e5: a 500 x 400 checker makes exactly that
/// many obstacle rectangles, 501 x 400 200 more. The 2^28-pixel PNGs (a few hundred KB)
/// are the largest maps the reader accepts; measured in Release they load in 7.6 s (checker,
/// refused) to 11.6 s (stripes) at 273 MB peak, so the default seeds do not name them (under
/// ASan they exceed any per-input timeout); DMG_FUZZ_BIG_MAPS=1 makes fuzz_make_seeds add
/// seeds that do.
inline std::vector<std::pair<std::string, std::string>> bigMapImages() {
  return {
      {"checker-limit.png", bigPng(500, 400, Pattern::Checker)},  // 1e5 rectangles: at the limit
      {"checker-over.png", bigPng(501, 400, Pattern::Checker)},   // 200 above it
      {"checker-2k.png", bigPng(2048, 2048, Pattern::Checker)},   // 2^21 rectangles
      {"stripes-2k.png", bigPng(2048, 2048, Pattern::VerticalStripes)},
      {"hstripes-2k.png", bigPng(2048, 2048, Pattern::HorizontalStripes)},
      {"flat-2k.png", bigPng(2048, 2048, Pattern::Flat)},
      {"wide-checker.png", bigPng(1u << 16, 64, Pattern::Checker)},
      {"checker-16k.png", bigPng(16384, 16384, Pattern::Checker)},  // 2^28 px from 274 KB
      {"flat-16k.png", bigPng(16384, 16384, Pattern::Flat)},
      {"huge-claim.pgm", pgmClaiming(16384, 16384, 64)},
      {"over-limit.pgm", pgmClaiming(16385, 16384, 64)},
      {"huge-claim-plain.pgm", pgmClaiming(16384, 16384, 64, true)},
  };
}

/// Seeds of fuzz_map_image, each at most 8192 bytes: as many pixels as the PNG reader's
/// length check lets through (~1100 per byte plus 2^20), and PGM headers claiming more.
inline std::vector<std::pair<std::string, std::string>> cheapImageSeeds() {
  return {
      {"checker-2400.png", bigPng(2400, 2400, Pattern::Checker)},  // 5.8e6 px, 2.9e6 rectangles
      {"vstripes-2200.png", bigPng(2200, 2200, Pattern::VerticalStripes)},
      {"flat-2400.png", bigPng(2400, 2400, Pattern::Flat)},
      {"free-2200.png", bigPng(2200, 2200, Pattern::FlatFree)},
      {"checker-1bit-1024.png",
       bigPng(1024, 1024, Pattern::Checker, 1)},                  // 2^20 px from ~700 bytes
      {"checker-limit.png", bigPng(500, 400, Pattern::Checker)},  // 1e5 rectangles: the limit
      {"checker-over.png", bigPng(501, 400, Pattern::Checker)},
      {"checker-1bit-4096.png", bigPng(4096, 4096, Pattern::Checker, 1)},  // refused: too short
      {"huge-claim.pgm", pgmClaiming(16384, 16384, 64)},
      {"over-limit.pgm", pgmClaiming(1u << 30, 1u << 30, 16)},
      {"huge-claim-plain.pgm", pgmClaiming(16384, 16384, 64, true)},
  };
}

}  // namespace dmg::fuzz
