// libFuzzer harness: map images (src/io/map_image.cpp: PGM/PPM of our own, PNG through libpng)
// through the public loadWorld, with a fixed map YAML beside the image.
//
// libpng refuses a chunk whose CRC does not match, so a mutated PNG would rarely get past
// its first chunk: the harness recomputes every chunk's CRC-32 first (deterministically, so
// a finding reproduces by running the harness on it). PNM has no checksum.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "dmg/io/world.hpp"
#include "fixtures.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

void repairPngCrcs(std::vector<unsigned char>& b) {
  if (b.size() < 8 || std::memcmp(b.data(), kPngSignature, 8) != 0) return;
  std::size_t at = 8;
  while (b.size() - at >= 12) {  // length, type, data, crc
    const std::uint32_t length = bigEndian32(b.data() + at);
    if (length > b.size() - at - 12) return;  // a chunk running past the end: leave it
    const std::uint32_t crc =
        static_cast<std::uint32_t>(::crc32(0L, b.data() + at + 4, static_cast<uInt>(length + 4)));
    unsigned char* out = b.data() + at + 8 + length;
    out[0] = static_cast<unsigned char>(crc >> 24);
    out[1] = static_cast<unsigned char>(crc >> 16);
    out[2] = static_cast<unsigned char>(crc >> 8);
    out[3] = static_cast<unsigned char>(crc);
    at += 12 + length;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const ScratchDir& dir = ScratchDir::get();
  static const std::string yaml = dir.write("image-map.yaml", mapYamlFixture("input.img"));
  std::vector<unsigned char> bytes(data, data + size);
  repairPngCrcs(bytes);
  dir.write("input.img", bytes.data(), bytes.size());
  loadMapBothWays(yaml, "loadWorld (map image): obstacle vertices are finite",
                  "loadWorld (map image): extent is a finite box");
  return 0;
}
