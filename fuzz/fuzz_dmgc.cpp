// libFuzzer harness: the grid file .dmgc (src/cspace/cspace_file.cpp, format in
// dmg/cspace/cspace.hpp).
//
// The reader checks a header checksum and a data checksum before it trusts any field, so a
// mutated file would almost always stop there. The harness therefore repairs both
// checksums (the same Hasher64 the writer uses) before writing the file: mutations reach
// the size, offset and class checks behind them. Both repairs are deterministic, so a
// saved finding reproduces by running the harness on it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/detail/hash.hpp"
#include "dmg/cspace/cspace.hpp"
#include "fuzz_support.hpp"

namespace {

// Header layout (cspace_file.cpp, `fields`): magic 16, version 4, header size 4, then
// i32 nx ny N reserved (24..40), f64 cell originX originY (40..64), u32 method, i32 nphi
// (64..72), 7 f64 (72..128), u64 world and robot digests (128..144), 4 f64 state bounds
// (144..176), u64 class offset, class bytes, overlap offset, overlap bytes, data checksum.
constexpr std::size_t kHeaderBytes = 512;
constexpr std::size_t kHeaderChecksumAt = kHeaderBytes - 8;
constexpr std::size_t kClassOffsetAt = 176;
constexpr std::size_t kDataChecksumAt = 208;

std::uint64_t load64(const std::vector<unsigned char>& b, std::size_t at) {
  std::uint64_t v;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}

/// True when [offset, offset + bytes) lies inside a file of `size` bytes (no wrap-around).
bool inside(std::uint64_t offset, std::uint64_t bytes, std::size_t size) {
  return offset <= size && bytes <= size - offset;
}

void repairChecksums(std::vector<unsigned char>& b) {
  if (b.size() < kHeaderBytes) return;
  const std::uint64_t classOffset = load64(b, kClassOffsetAt),
                      classBytes = load64(b, kClassOffsetAt + 8);
  const std::uint64_t overlapOffset = load64(b, kClassOffsetAt + 16),
                      overlapBytes = load64(b, kClassOffsetAt + 24);
  // Only sections that lie in the file can be hashed; for the others the stored checksum
  // stays as mutated, and the reader must refuse the offsets before it hashes them.
  if (inside(classOffset, classBytes, b.size()) &&
      (overlapBytes == 0 || inside(overlapOffset, overlapBytes, b.size()))) {
    dmg::detail::Hasher64 h;
    h.update(b.data() + classOffset, classBytes);
    if (overlapBytes) h.update(b.data() + overlapOffset, overlapBytes);
    const std::uint64_t digest = h.digest();
    std::memcpy(b.data() + kDataChecksumAt, &digest, 8);
  }
  dmg::detail::Hasher64 h;
  h.update(b.data(), kHeaderChecksumAt);
  const std::uint64_t digest = h.digest();
  std::memcpy(b.data() + kHeaderChecksumAt, &digest, 8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  std::vector<unsigned char> bytes(data, data + size);
  repairChecksums(bytes);
  const std::string path = ScratchDir::get().write("input.dmgc", bytes.data(), bytes.size());
  expectRefusalOrSuccess([&] {
    const dmg::OverlapGrid grid = dmg::loadOverlapGrid(path);
    // A loaded grid answers every lookup: its corners, its centre, and states outside it.
    const dmg::GridSpec& s = grid.spec();
    for (int j : {0, s.orientations - 1})
      for (int iy : {0, s.ny / 2, s.ny - 1})
        for (int ix : {0, s.nx / 2, s.nx - 1}) (void)grid.classAt(ix, iy, j);
    const double cx = s.originX + 0.5 * s.nx * s.cell, cy = s.originY + 0.5 * s.ny * s.cell;
    for (double dx : {-1e9, 0.0, 1e9}) (void)grid.classify(cx + dx, cy, 0.3);
    if (grid.hasOverlap()) (void)grid.overlap(cx, cy, 0.3);
    (void)grid.classFractions();
  });
  return 0;
}
