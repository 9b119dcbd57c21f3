// The tail-density cache file (.dmgt) of the density-guided IK sampler (private header;
// include/dmg/arm/arm_ik.hpp). Same integrity rules as the grid file (src/cspace/cspace_file.cpp):
// magic, format version, a digest of everything the densities depend on (the arm's segments,
// the tail grids, the density method), checksums of header and data, written to a temporary
// file and renamed. A file that fails any check is refused with a message naming it; the
// sampler then rebuilds it. Described for users in docs/formats.md#dmgt.
//
// Layout (little-endian):
//   0   magic "DMGTAILS" + 8 zero bytes
//   16  u32 version, u32 tail count T
//   24  u64 input digest (tailCacheDigest)
//   32  T records of 64 bytes: i32 nx, ny, N, 0; f64 cell, originX, originY; u64 data bytes,
//       u64 data checksum, u64 0
//   32+64T  u64 checksum of bytes [0, 32+64T)
//   then the T float32 densities, grid layout, one after the other; nothing after them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/core/grid.hpp"

namespace dmg::detail {

constexpr std::uint32_t kTailCacheVersion = 1;

/// A digest of the inputs of the tail densities: every segment's type and parameters (not
/// the arm's name), the tail grids and `method` (the caller's code for how the densities are
/// computed, so a change of method makes old files stale).
std::uint64_t tailCacheDigest(const Arm& arm, const std::vector<GridSpec>& grids,
                              std::uint64_t method);

/// Writes `tails` to `path` (via `path`.part + rename). Throws std::runtime_error naming the
/// file when it cannot be written.
void saveTailCache(const std::string& path, std::uint64_t digest,
                   const std::vector<Field<float>>& tails);

/// Reads the tails back; throws std::runtime_error naming the file when it is missing,
/// truncated, corrupt, of another version or stale (digest or grids differ from `expected`).
std::vector<Field<float>> loadTailCache(const std::string& path, std::uint64_t digest,
                                        const std::vector<GridSpec>& expected);

}  // namespace dmg::detail
