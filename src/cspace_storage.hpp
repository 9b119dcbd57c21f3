// The memory behind an OverlapGrid (private header): vectors it owns after a build, or a
// read-only memory map of a grid file.
#pragma once

#include <cstdint>
#include <vector>

#include "dmg/cspace.hpp"

namespace dmg {

struct OverlapGrid::Storage {
  GridSpec spec;
  CspaceBuildInfo info;
  const std::uint8_t* classes = nullptr;  ///< 2 bits per sample, sample i in byte i/4
  std::size_t classBytes = 0;
  const float* overlap = nullptr;         ///< grid layout, or nullptr

  std::vector<std::uint8_t> ownedClasses;
  std::vector<float> ownedOverlap;
  void* map = nullptr;  ///< the mmap of a loaded file
  std::size_t mapBytes = 0;

  Storage() = default;
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;
  ~Storage();
};

/// Bytes of the packed classes of `samples` samples.
inline std::size_t packedClassBytes(std::size_t samples) { return (samples + 3) / 4; }

}  // namespace dmg
