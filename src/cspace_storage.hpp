// The memory behind an OverlapGrid (private header): vectors it owns after a build, or a
// read-only memory map of a grid file.
#pragma once

#include <cstdint>
#include <vector>

#include "dmg/cspace.hpp"

namespace dmg {

/// The coarse level in front of the packed classes (cspace_grid.cpp). Why: a planner's queries
/// are spread over the whole grid, and a grid of 10^8 samples (29 MB of classes) misses every
/// cache, so each lookup costs a DRAM access (~100 ns measured, bench_validity). One 2-bit code
/// per block of 2^kSummaryShift samples along x, y and θ — Free or Collision when every sample
/// of the block has that class, Band ("look at the samples") otherwise — is 64× smaller and
/// stays in cache; most queries end there. It is derived from the classes (never stored in a
/// file), so it cannot disagree with them.
struct ClassSummary {
  static constexpr int kShift = 2;  ///< blocks of 4 × 4 × 4 samples
  int bx = 0, by = 0, bt = 0;       ///< blocks along x, y, θ
  std::vector<std::uint8_t> codes;  ///< block b's code: bits 2(b mod 4)..+1 of byte b/4
};

struct OverlapGrid::Storage {
  GridSpec spec;
  CspaceBuildInfo info;
  const std::uint8_t* classes = nullptr;  ///< 2 bits per sample, sample i in byte i/4
  std::size_t classBytes = 0;
  const float* overlap = nullptr;         ///< grid layout, or nullptr

  ClassSummary summary;  ///< filled by summarizeClasses() once the classes are in place

  std::vector<std::uint8_t> ownedClasses;
  std::vector<float> ownedOverlap;
  void* map = nullptr;  ///< the mmap of a loaded file
  std::size_t mapBytes = 0;

  Storage() = default;
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;
  ~Storage();
};

/// Fills storage.summary from storage.classes (all hardware threads).
void summarizeClasses(OverlapGrid::Storage& storage);

/// Bytes of the packed classes of `samples` samples.
inline std::size_t packedClassBytes(std::size_t samples) { return (samples + 3) / 4; }

}  // namespace dmg
