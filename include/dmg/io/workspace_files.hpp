// The files of an arm's workspace (dmg/arm/arm_workspace.hpp), as `dmg workspace` writes them:
// the density as .npy, the reachable set beside it, and PNG slices in linear and log scale.
#pragma once

#include <functional>
#include <string>

#include "dmg/arm/arm_workspace.hpp"

namespace dmg {

struct WorkspaceFiles {
  std::string density;    ///< (N, ny, nx) float32 .npy
  std::string reachable;  ///< "W-reachable.npy" beside it, or "" when not written
  std::string png;        ///< linear-scale slices (slicesWithContour), or ""
  std::string logPng;     ///< log-scale slices, "W-log.png" beside png, or ""

  /// The names for density file `npy`, with the reachable set when asked and PNGs when `png`
  /// is not empty (a suffix goes before the extension, or at the end).
  static WorkspaceFiles named(const std::string& npy, const std::string& png, bool reachable);
};

/// compute()'s workspace written to `files`, all or nothing: every file is reserved (created
/// as a temporary) before compute() runs, so an unwritable path fails at once rather than after
/// the work, and a failure leaves none of them behind. Throws std::runtime_error naming the
/// file ("cannot open for writing"), and whatever compute() throws.
ArmWorkspace writeWorkspace(const WorkspaceFiles& files,
                            const std::function<ArmWorkspace()>& compute);

}  // namespace dmg
