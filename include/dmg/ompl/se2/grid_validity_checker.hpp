// The state-validity checker: answers from the precomputed overlap grid where the
// grid is sure, from an exact FCL check where it is not (docs/conventions.md §4).
//
//   state outside the space's bounds or the grid's box → invalid (grid)
//   nearest sample Free       → valid   (grid) — sound by the margin argument of cspace.hpp
//   nearest sample Collision  → invalid (grid) — the robot overlaps an obstacle with positive
//                                                area at every state near that sample
//   nearest sample Band       → FclCollisionChecker::inCollision (fcl)
// So the checker is never wrong in either direction: a state it calls valid is collision-free
// for FCL, and one it calls invalid from the grid really collides (or is out of bounds). The
// only states whose answer can differ from an FCL-only checker are those FCL itself answers
// within its tolerance of touching (fcl_world.hpp), which the grid never marks Free.
//
// Thread-safe: the grid is immutable (and may be a shared memory map), the FCL checker is
// thread-safe, and the counters are atomic; OMPL's PRM, pRRT, CForest and GoalLazySamples
// call isValid() from several threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <ompl/base/StateValidityChecker.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "dmg/io/world.hpp"

namespace dmg {

class GridValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  enum class Source { Grid, Fcl };

  /// `grid` must have been built from `world` and `robot` (digests compared; throws
  /// std::invalid_argument otherwise) and si's space must derive from SE2StateSpace.
  GridValidityChecker(const ::ompl::base::SpaceInformationPtr& si,
                      std::shared_ptr<const OverlapGrid> grid, const World& world,
                      const Robot& robot);

  bool isValid(const ::ompl::base::State* state) const override;
  /// Exact distance to the obstacles (FCL), 0 when invalid. Not counted.
  double clearance(const ::ompl::base::State* state) const override;

  /// The answer for a pose, and where it came from (for `dmg check`). Counted.
  bool check(double x, double y, double theta, Source* source = nullptr) const;

  std::uint64_t gridAnswers() const { return grid_answers_.load(std::memory_order_relaxed); }
  std::uint64_t fclAnswers() const { return fcl_answers_.load(std::memory_order_relaxed); }
  void resetCounts();

  const OverlapGrid& grid() const { return *grid_; }
  const FclCollisionChecker& collisionChecker() const { return fcl_; }

 private:
  std::shared_ptr<const OverlapGrid> grid_;
  FclCollisionChecker fcl_;
  mutable std::atomic<std::uint64_t> grid_answers_{0};
  mutable std::atomic<std::uint64_t> fcl_answers_{0};
};

/// Loads the grid cached at `path` if it exists and was built from these inputs with these
/// options' cell and orientations; otherwise builds it (progress on a TTY) and saves it there.
/// `rebuilt` tells which happened. A corrupt or stale file is rebuilt, never trusted.
std::shared_ptr<const OverlapGrid> loadOrBuildGrid(const std::string& path, const World& world,
                                                   const Robot& robot, const Box2& bounds,
                                                   const CspaceOptions& options,
                                                   bool* rebuilt = nullptr,
                                                   std::string* reason = nullptr);

}  // namespace dmg
