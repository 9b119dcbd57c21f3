// The one place where the library follows OMPL's API across versions (1.5 as Debian bookworm
// ships it, 1.7 as ROS 2 Humble and Jazzy ship it). Branch here on OMPL_VERSION_VALUE, never in
// the callers.
#pragma once

#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

namespace dmg::detail {

/// PathSimplifier's shortcutting by random pairs of states (OMPL 1.7 renamed shortcutPath to
/// partialShortcutPath, same parameters, and added ropeShortcutPath). True when the path
/// changed.
inline bool shortcutPath(::ompl::geometric::PathSimplifier& simplifier, ::ompl::geometric::PathGeometric& path) {
#if OMPL_VERSION_VALUE >= 1007000
  return simplifier.partialShortcutPath(path);
#else
  return simplifier.shortcutPath(path);
#endif
}

}  // namespace dmg::detail
