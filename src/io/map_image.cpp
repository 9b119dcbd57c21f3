// The images behind ROS maps: a strict PGM/PPM reader of our own and PNG through libpng.
// Both check the declared size against kMaxMapPixels before allocating anything, so a
// hostile header cannot make us reserve gigabytes.
#include <png.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <istream>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/detail/input_file.hpp"
#include "io/detail/world_detail.hpp"

namespace dmg::detail {

namespace {

/// Byte-wise reader of a PNM file that knows the line it is on (for error messages).
class PnmReader {
 public:
  explicit PnmReader(InputFile& file) : path_(file.path()), in_(file.stream()), size_(file.size()) {
    in_.seekg(0);
  }

  /// Bytes from the current position to the end of the file.
  std::uint64_t remaining() {
    const auto pos = in_.tellg();
    return pos < 0 ? 0 : size_ - static_cast<std::uint64_t>(pos);
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error(path_ + ": line " + std::to_string(line_) + ": " + field + ": " +
                             what);
  }

  int get() {
    const int c = in_.get();
    if (c == '\n') ++line_;
    return c;
  }
  int peek() { return in_.peek(); }

  static bool space(int c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }

  /// Skips whitespace and '#' comments (allowed between header tokens and, in the plain
  /// formats, between samples).
  void skipSpaceAndComments() {
    for (;;) {
      const int c = peek();
      if (c == '#') {
        while (peek() != '\n' && peek() != EOF) get();
      } else if (space(c)) {
        get();
      } else {
        return;
      }
    }
  }

  /// A decimal integer in [lo, hi]; `field` names it in errors.
  std::uint64_t integer(const std::string& field, std::uint64_t lo, std::uint64_t hi,
                        const std::string& expected) {
    skipSpaceAndComments();
    if (peek() == EOF) fail(field, "file ends early; expected " + expected);
    if (peek() < '0' || peek() > '9') {
      std::string got(1, static_cast<char>(peek()));
      fail(field, "expected " + expected + ", got '" + got + "'");
    }
    std::uint64_t v = 0;
    int digits = 0;
    while (peek() >= '0' && peek() <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(get() - '0');
      // 12 digits already exceed every limit we check; stop before the value overflows.
      if (++digits > 12) fail(field, "expected " + expected + ", got a number too large");
    }
    if (peek() != EOF && !space(peek()) && peek() != '#')
      fail(field, "expected " + expected + ", got trailing '" +
                      std::string(1, static_cast<char>(peek())) + "'");
    if (v < lo || v > hi) fail(field, "expected " + expected + ", got " + std::to_string(v));
    return v;
  }

  std::size_t readBytes(char* dst, std::size_t n) {
    in_.read(dst, static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount());
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::istream& in_;
  std::uint64_t size_ = 0;
  int line_ = 1;
};

std::uint8_t to8(std::uint32_t v, std::uint32_t maxval) {
  return static_cast<std::uint8_t>((v * 255u + maxval / 2) / maxval);
}

}  // namespace

/// The kind every image reader names in its refusals ("expected an image file").
constexpr const char* kImageKind = "image file (PGM/PPM or PNG)";

static MapImage readPnmFrom(InputFile& file) {
  PnmReader r(file);
  const int m0 = r.get(), m1 = r.get();
  if (m0 != 'P' || (m1 != '2' && m1 != '3' && m1 != '5' && m1 != '6'))
    r.fail("magic number", "expected P2, P3, P5 or P6 (PGM/PPM)");
  if (!PnmReader::space(r.peek()) && r.peek() != '#')
    r.fail("magic number", "expected whitespace after P" + std::string(1, static_cast<char>(m1)));
  const bool plain = m1 == '2' || m1 == '3';
  const int channels = (m1 == '3' || m1 == '6') ? 3 : 1;
  const auto width = r.integer("width", 1, 1u << 30, "a width >= 1");
  const auto height = r.integer("height", 1, 1u << 30, "a height >= 1");
  if (width * height > kMaxMapPixels)
    r.fail("width x height", "expected at most 2^28 pixels, got " + std::to_string(width) + " x " +
                                 std::to_string(height));
  const auto maxval =
      static_cast<std::uint32_t>(r.integer("maxval", 1, 65535, "a maxval in [1, 65535]"));

  MapImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.channels = channels;
  const std::size_t samples = static_cast<std::size_t>(width * height) * channels;

  // The file must be able to hold the samples before we allocate room for them, so that a
  // short file claiming a huge image costs nothing.
  if (plain) {
    if (r.remaining() + 1 < 2 * std::uint64_t{samples})  // a digit and a separator each
      r.fail("pixel data", "truncated: expected " + std::to_string(samples) +
                               " samples (at least " + std::to_string(2 * samples - 1) +
                               " bytes), got " + std::to_string(r.remaining()) + " bytes");
    img.data.resize(samples);
    for (std::size_t i = 0; i < samples; ++i) {
      r.skipSpaceAndComments();
      if (r.peek() == EOF)
        r.fail("pixel data", "truncated: expected " + std::to_string(samples) + " samples, got " +
                                 std::to_string(i));
      const auto v =
          r.integer("pixel data", 0, maxval, "a sample in [0, " + std::to_string(maxval) + "]");
      img.data[i] = to8(static_cast<std::uint32_t>(v), maxval);
    }
    return img;
  }

  // Binary: exactly one whitespace byte after maxval, then the samples (big-endian words when
  // maxval > 255).
  if (!PnmReader::space(r.get())) r.fail("maxval", "expected one whitespace byte after maxval");
  const std::size_t bytesPerSample = maxval > 255 ? 2 : 1;
  const std::size_t bytes = samples * bytesPerSample;
  if (r.remaining() < bytes)
    r.fail("pixel data", "truncated: expected " + std::to_string(bytes) + " bytes, got " +
                             std::to_string(r.remaining()));
  if (bytesPerSample == 1) {
    img.data.resize(samples);
    const std::size_t got = r.readBytes(reinterpret_cast<char*>(img.data.data()), bytes);
    if (got != bytes)
      r.fail("pixel data",
             "truncated: expected " + std::to_string(bytes) + " bytes, got " + std::to_string(got));
    if (maxval != 255)
      for (auto& v : img.data) {
        if (v > maxval)
          r.fail("pixel data",
                 "sample " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
        v = to8(v, maxval);
      }
    return img;
  }
  // 16-bit: read in chunks so that the raw words never need a second full-size buffer.
  img.data.resize(samples);
  std::array<unsigned char, 1 << 16> chunk{};
  std::size_t done = 0;
  while (done < samples) {
    const std::size_t n = std::min<std::size_t>(chunk.size() / 2, samples - done);
    const std::size_t got = r.readBytes(reinterpret_cast<char*>(chunk.data()), 2 * n);
    if (got != 2 * n)
      r.fail("pixel data", "truncated: expected " + std::to_string(bytes) + " bytes, got " +
                               std::to_string(2 * done + got));
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t v = (std::uint32_t{chunk[2 * k]} << 8) | chunk[2 * k + 1];
      if (v > maxval)
        r.fail("pixel data",
               "sample " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
      img.data[done + k] = to8(v, maxval);
    }
    done += n;
  }
  return img;
}

namespace {
/// Frees libpng's simplified-API state on every way out (libpng's own setjmp stays inside
/// libpng there: errors come back as a return value and a message, never a longjmp through
/// our frames).
struct PngReadState {
  png_image image{};
  PngReadState() { image.version = PNG_IMAGE_VERSION; }
  ~PngReadState() { png_image_free(&image); }
};
}  // namespace

static MapImage readMapPngFrom(InputFile& file) {
  const std::string& path = file.path();
  file.rewind();
  PngReadState png;  // freed on return, before the caller's `file` closes the stream it reads
  if (!png_image_begin_read_from_stdio(&png.image, file.stdio()))
    throw std::runtime_error(path + ": cannot read PNG: " + png.image.message);
  const std::uint64_t w = png.image.width, h = png.image.height;
  if (w == 0 || h == 0 || w * h > kMaxMapPixels)
    throw std::runtime_error(path + ": PNG size: expected at most 2^28 pixels, got " +
                             std::to_string(w) + " x " + std::to_string(h));
  // Deflate expands at most ~1032:1, so a file this small cannot hold the pixels it declares:
  // refuse it before allocating them.
  const std::uint64_t fileBytes = file.size();
  if (w * h > 1100 * fileBytes + (1u << 20))
    throw std::runtime_error(path + ": PNG data: truncated or corrupt: " + std::to_string(w) +
                             " x " + std::to_string(h) + " pixels cannot fit in " +
                             std::to_string(fileBytes) + " bytes");
  const bool colour = (png.image.format & PNG_FORMAT_FLAG_COLOR) != 0;
  const bool alpha = (png.image.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  MapImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.channels = (colour ? 3 : 1) + (alpha ? 1 : 0);
  png.image.format = colour ? (alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB)
                            : (alpha ? PNG_FORMAT_GA : PNG_FORMAT_GRAY);
  // Map values are data, not light: without a gAMA/sRGB chunk take 16-bit samples as encoded
  // like the 8-bit output, so 0xFFFF -> 255 and 0x8080 -> 128 (no linear-to-sRGB curve).
  png.image.flags |= PNG_IMAGE_FLAG_16BIT_sRGB;
  img.data.resize(static_cast<std::size_t>(w * h) * img.channels);
  if (!png_image_finish_read(&png.image, nullptr, img.data.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot read PNG: " + png.image.message);
  return img;
}

MapImage readPnm(const std::string& path) {
  InputFile file(path, kImageKind);
  return readPnmFrom(file);
}

MapImage readMapPng(const std::string& path) {
  InputFile file(path, kImageKind);
  return readMapPngFrom(file);
}

MapImage readMapImage(const std::string& path) {
  // One open for the probe and the read: the file probed is the file read, and a FIFO or a
  // directory is refused by the open before any byte is consumed (core/detail/input_file.hpp).
  InputFile file(path, kImageKind);
  std::array<char, 8> magic{};
  const std::size_t got = file.read(magic.data(), magic.size());
  file.rewind();
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (got == 8 && std::equal(magic.begin(), magic.end(), reinterpret_cast<const char*>(kPng)))
    return readMapPngFrom(file);
  if (got >= 2 && magic[0] == 'P') return readPnmFrom(file);
  throw std::runtime_error(path +
                           ": magic number: expected a PGM/PPM (P2, P3, P5, P6) or PNG "
                           "image");
}

}  // namespace dmg::detail
