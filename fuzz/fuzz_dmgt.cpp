// libFuzzer harness: the arm tail-density cache .dmgt (src/arm/tail_cache.cpp, format in
// src/arm/detail/tail_cache.hpp).
//
// As for the grid file, the harness repairs the header checksum and every tail's data
// checksum (Hasher64, as the writer computes them) so that mutations reach the record
// checks. The caller's side is modelled from the file too: the expected input digest is
// the one stored, and the expected grids are the stored ones where they are valid grids
// (a real caller's grids always are) and a fixed small grid where not, so every record
// check is reached with inputs a caller could pass.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>

#include "arm/detail/tail_cache.hpp"
#include "core/detail/hash.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr std::size_t kFixedBytes = 32, kRecordBytes = 64;
constexpr std::uint32_t kMaxTails = 4096;  // the reader refuses more before reading records

template <class T>
T load(const std::vector<unsigned char>& b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

template <class T>
void store(std::vector<unsigned char>& b, std::size_t at, const T& v) {
  std::memcpy(b.data() + at, &v, sizeof v);
}

std::uint64_t checksum(const unsigned char* p, std::size_t n) {
  dmg::detail::Hasher64 h;
  h.update(p, n);
  return h.digest();
}

/// The header's records' count, or 0 when the header cannot hold them.
std::uint32_t recordCount(const std::vector<unsigned char>& b) {
  if (b.size() < kFixedBytes + 8) return 0;
  const auto count = load<std::uint32_t>(b, 20);
  if (count > kMaxTails || b.size() < kFixedBytes + kRecordBytes * count + 8) return 0;
  return count;
}

void repairChecksums(std::vector<unsigned char>& b) {
  if (b.size() < kFixedBytes + 8) return;
  const std::uint32_t count = recordCount(b);
  const std::size_t headerBytes = kFixedBytes + kRecordBytes * count + 8;
  if (count == 0 && load<std::uint32_t>(b, 20) != 0) return;  // header too short to repair
  // Data checksums first (they are inside the header), walking the data as the reader does.
  std::size_t at = headerBytes;
  for (std::uint32_t t = 0; t < count; ++t) {
    const std::size_t r = kFixedBytes + kRecordBytes * t;
    const auto bytes = load<std::uint64_t>(b, r + 40);
    if (bytes > b.size() - at) break;  // the reader refuses it as truncated
    store(b, r + 48, checksum(b.data() + at, bytes));
    at += bytes;
  }
  store(b, headerBytes - 8, checksum(b.data(), headerBytes - 8));
}

std::vector<dmg::GridSpec> expectedGrids(const std::vector<unsigned char>& b) {
  std::vector<dmg::GridSpec> grids;
  for (std::uint32_t t = 0, n = recordCount(b); t < n; ++t) {
    const std::size_t r = kFixedBytes + kRecordBytes * t;
    dmg::GridSpec g;
    g.nx = load<std::int32_t>(b, r);
    g.ny = load<std::int32_t>(b, r + 4);
    g.orientations = load<std::int32_t>(b, r + 8);
    g.cell = load<double>(b, r + 16);
    g.originX = load<double>(b, r + 24);
    g.originY = load<double>(b, r + 32);
    try {
      g.validate();
    } catch (const std::exception&) {
      g = dmg::GridSpec::centered(4, 4, 2, 0.5);
    }
    grids.push_back(g);
  }
  return grids;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  std::vector<unsigned char> bytes(data, data + size);
  repairChecksums(bytes);
  const std::uint64_t digest = bytes.size() >= 32 ? load<std::uint64_t>(bytes, 24) : 0;
  const std::vector<dmg::GridSpec> expected = expectedGrids(bytes);
  const std::string path = ScratchDir::get().write("input.dmgt", bytes.data(), bytes.size());
  expectRefusalOrSuccess([&] {
    const std::vector<dmg::Field<float>> tails = dmg::detail::loadTailCache(path, digest, expected);
    expect(tails.size() == expected.size(), "loadTailCache: one tail per expected grid");
    for (std::size_t t = 0; t < tails.size(); ++t)
      expect(tails[t].spec() == expected[t] && tails[t].size() == expected[t].size(),
             "loadTailCache: each tail on its expected grid");
  });
  return 0;
}
