// The one place where the library follows OMPL's API across versions (1.5 as Debian bookworm
// ships it, 1.7 as ROS 2 Humble and Jazzy ship it, 2.0 as later ROS 2 releases ship it).
// Branch here on OMPL_VERSION_VALUE, never in the callers.
//
// What differs, per version, for what this library uses:
//  * 1.7: PathSimplifier::shortcutPath became partialShortcutPath (below).
//  * 2.0: nothing this library calls changed its name or signature; the package config still
//    sets OMPL_INCLUDE_DIRS / OMPL_LIBRARIES beside the ompl::ompl target (CMakeLists.txt uses
//    them) and needs Boost.Serialization only (1.7 also needed Filesystem and System). 2.0
//    adds geometric planners; those that apply to our SE(2), Dubins and Reeds–Shepp spaces
//    are offered here (newPlannerNames()), AORRTC and BLIT* with fixes for crashes before setup()
//    (SetupSafeAORRTC, SetupSafeBLITstar).
#pragma once

#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#if OMPL_VERSION_VALUE >= 2000000
#include <ompl/geometric/planners/lazyinformedtrees/BLITstar.h>
#include <ompl/geometric/planners/rrt/AORRTC.h>
#endif

namespace dmg::detail {

/// PathSimplifier's shortcutting by random pairs of states (OMPL 1.7 renamed shortcutPath to
/// partialShortcutPath, same parameters, and added ropeShortcutPath). True when the path
/// changed.
inline bool shortcutPath(::ompl::geometric::PathSimplifier& simplifier,
                         ::ompl::geometric::PathGeometric& path) {
#if OMPL_VERSION_VALUE >= 1007000
  return simplifier.partialShortcutPath(path);
#else
  return simplifier.shortcutPath(path);
#endif
}

/// The planners of this OMPL that older ones lack, as `--planner` names them (empty before 2.0):
///  * aorrtc — AORRTC (ompl/geometric/planners/rrt/AORRTC.h): RRT-Connect searches repeated
///    under a shrinking cost bound, asymptotically optimal; it runs to its deadline (it does
///    not read the objective's cost threshold), so `dmg bench` ends its runs at the first
///    exact solution through the termination condition (benchmark.cpp).
///  * blitstar — BLIT* (ompl/geometric/planners/lazyinformedtrees/BLITstar.h): bidirectional
///    lazy informed trees. It checks edges itself, by states sampled at the space's
///    validity-checking resolution, not through the SpaceInformation's motion validator, so
///    under the grid checker its edges are sampled, not proven by the swept check
///    (solvePlan's pathValid and Benchmark's "correct solution" recheck the path with it).
/// Not offered: TRRT* and AT-RRT (2.0's rrt/TRRTstar.h, rrt/ATRRT.h). Their transition test
/// filters motions by the state costs of a cost map, which our problems do not have: without
/// an objective they default to OMPL's mechanical work, whose motion cost on uniform state
/// costs is 1e-5 × length and passes the test (near certainly at its initial temperature),
/// and under path length the test only throttles long steps at random; either way they are
/// slower RRT* variants here. AT-RRT also hands over its solution only at its deadline, so
/// `dmg bench` could not end its runs at the first solution.
inline std::vector<std::string> newPlannerNames() {
#if OMPL_VERSION_VALUE >= 2000000
  return {"aorrtc", "blitstar"};
#else
  return {};
#endif
}

#if OMPL_VERSION_VALUE >= 2000000
/// OMPL 2.0.2's AORRTC, safe to clear and to destroy before setup(). AORRTC's freeMemory()
/// (called by clear() and the destructor) dereferences its inner AOXRRTConnect, which only
/// setup() makes, so an AORRTC never set up crashes when it goes away: `dmg bench` makes every
/// planner entry once to check it before any work (checkPlannerEntries), and SimpleSetup's
/// clear() clears the planner it holds, set up or not. An inner planner made here, with
/// nothing in it, is what clear() and the destructor then free; setup() replaces it as before.
class SetupSafeAORRTC : public ::ompl::geometric::AORRTC {
 public:
  explicit SetupSafeAORRTC(const ::ompl::base::SpaceInformationPtr& si) : AORRTC(si) {
    aox_planner = std::make_shared<::ompl::geometric::AOXRRTConnect>(si);
    aox_planner->setName("AOXRRTConnect");
  }
};

/// OMPL 2.0.2's BLIT*, safe to clear before setup(): its clear() reads the objective that
/// setup() takes from the problem, and crashes without one (SimpleSetup::clear() after
/// setPlanner() and before solve(), say). Before setup() there is nothing of BLIT*'s own to
/// clear.
class SetupSafeBLITstar : public ::ompl::geometric::BLITstar {
 public:
  using BLITstar::BLITstar;
  void clear() override {
    if (isSetup())
      BLITstar::clear();
    else
      ::ompl::base::Planner::clear();
  }
};
#endif

/// The planner for a name of newPlannerNames(), else nullptr.
inline ::ompl::base::PlannerPtr makeNewPlanner(
    [[maybe_unused]] const std::string& name,
    [[maybe_unused]] const ::ompl::base::SpaceInformationPtr& si) {
#if OMPL_VERSION_VALUE >= 2000000
  if (name == "aorrtc") return std::make_shared<SetupSafeAORRTC>(si);
  if (name == "blitstar") return std::make_shared<SetupSafeBLITstar>(si);
#endif
  return nullptr;
}

}  // namespace dmg::detail
