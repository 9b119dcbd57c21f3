// The memory behind an OverlapGrid (private header): vectors it owns after a build, or a
// read-only memory map of a grid file.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dmg/cspace/cspace.hpp"
#include "dmg/transform/fourier.hpp"  // LargeBufferAllocator

namespace dmg {

/// Coarse levels in front of the packed classes (cspace_grid.cpp). Why: a planner's queries
/// are spread over the whole grid, and a grid of 10^8 samples (29 MB of classes) misses every
/// cache, so each lookup costs a DRAM access (~100 ns measured, bench_validity). A level holds
/// one 2-bit code per block of 2^shift samples along x, y and θ — Free or Collision when every
/// sample of the block has that class, Band ("look closer") otherwise. Two levels, blocks of
/// 16³ and 4³ samples (4096× and 64× smaller than the classes), stay in cache and answer most
/// queries. They are derived from the classes (never stored in a file), so they cannot disagree.
struct ClassSummary {
  int shift = 0;                    ///< blocks of 2^shift samples along x, y and θ
  int bx = 0, by = 0, bt = 0;       ///< blocks along x, y, θ
  std::vector<std::uint8_t> codes;  ///< block b's code: bits 2(b mod 4)..+1 of byte b/4

  unsigned code(int ix, int iy, int j) const {
    const std::size_t b =
        (static_cast<std::size_t>(j >> shift) * by + (iy >> shift)) * bx + (ix >> shift);
    return (codes[b / 4] >> (2 * (b % 4))) & 3u;
  }
};

struct OverlapGrid::Storage {
  GridSpec spec;
  CspaceBuildInfo info;
  const std::uint8_t* classes = nullptr;  ///< 2 bits per sample, sample i in byte i/4
  std::size_t classBytes = 0;
  const float* overlap = nullptr;  ///< grid layout, or nullptr

  /// Filled by summarizeClasses() once the classes are in place: blocks of 16³, then 4³.
  std::array<ClassSummary, 2> summaries;

  // Built grids: the overlap values are 4 bytes per sample (1.2 GB at 2048²×72), so both
  // come in huge pages (first touch in 4 KiB pages cost seconds), and resize() leaves the
  // overlap values unset: the build writes every one.
  std::vector<std::uint8_t, detail::LargeBufferAllocator<std::uint8_t>> ownedClasses;
  std::vector<float, detail::LargeBufferAllocator<float>> ownedOverlap;
  void* map = nullptr;  ///< the mmap of a loaded file
  std::size_t mapBytes = 0;

  Storage() = default;
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;
  ~Storage();
};

/// Fills storage.summaries from storage.classes (all hardware threads).
void summarizeClasses(OverlapGrid::Storage& storage);

/// Bytes of the packed classes of `samples` samples.
inline std::size_t packedClassBytes(std::size_t samples) { return (samples + 3) / 4; }

}  // namespace dmg
