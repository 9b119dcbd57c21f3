// The state-validity checker: answers from the precomputed overlap grid where the grid is
// sure, from an exact check where it is not (docs/conventions.md §4).
//
//   state outside the space's x–y bounds or the grid's box → invalid (grid)
//   nearest sample Free       → valid   (grid) — sound by the margin argument of cspace.hpp
//   nearest sample Collision  → invalid (grid) — the robot overlaps an obstacle with positive
//                                                area at every state near that sample
//   nearest sample Band       → the band's exact check (BandCheck):
//       Exact (default) — PlanarCollisionChecker (geometry/planar_collision.hpp), the exact
//                         2-D test of the placed robot against the obstacle edges near it;
//       Fcl             — FclCollisionChecker (fcl_world.hpp), the reference.
// Both exact checks decide the same closed-set question on the same polygons; they may differ
// only on poses within about 1e-9 m of touching (each header says why), and a test holds them
// against each other on 10⁶ band states per bundled problem (tests/ompl/se2/
// test_band_check.cpp) and both against an independent truth (test_soundness_raw.cpp). So
// the checker is never wrong in either direction: a state it calls valid is collision-free,
// and one it calls invalid from the grid really collides (or is out of bounds). The grid
// never marks touching states Free, so those always reach the exact check.
//
// Angles: θ is taken modulo 2π everywhere (the grid's orientation index and both exact checks
// use only cos θ and sin θ), so θ and θ + 2πk get the same answer; the heading is never a
// bounds test. A non-finite θ is invalid.
//
// Clearance (OMPL's clearance objectives call it on every state), 0 when invalid:
//   Exact — the exact distance from the local geometry (PlanarCollisionChecker::clearance)
//           when it is at most the options' clearanceReach, and otherwise clearanceReach
//           itself, a lower bound (the search is bounded, so is its cost);
//   Fcl   — FCL's distance on the wall meshes, exact at any distance (several µs).
// The motion check's lower bounds (clearanceBound) are documented in motion_validation.hpp.
//
// Thread-safe: the grid is immutable (and may be a shared memory map), both exact checkers
// are immutable, and the counters are atomic; OMPL's PRM, pRRT, CForest and GoalLazySamples
// call isValid() from several threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <ompl/base/StateValidityChecker.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/planar_collision.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

/// Which exact check answers the band's states (see above).
enum class BandCheck { Exact, Fcl };
const char* toString(BandCheck b);                 ///< "exact" | "fcl"
BandCheck parseBandCheck(const std::string& name);  ///< throws std::invalid_argument naming both

struct GridCheckerOptions {
  BandCheck band = BandCheck::Exact;
  /// clearance() is exact up to this distance (metres); 0 = twice the robot's radius.
  double clearanceReach = 0;
};

class GridValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// Where an answer came from: the grid, or the band's exact check.
  enum class Source { Grid, Exact };

  /// `grid` must have been built from `world` and `robot` (digests compared; throws
  /// std::invalid_argument otherwise) and si's space must derive from SE2StateSpace.
  GridValidityChecker(const ::ompl::base::SpaceInformationPtr& si,
                      std::shared_ptr<const OverlapGrid> grid, const World& world,
                      const Robot& robot, const GridCheckerOptions& options = {});

  bool isValid(const ::ompl::base::State* state) const override;
  /// See "Clearance" above. Not counted.
  double clearance(const ::ompl::base::State* state) const override;
  double clearance(double x, double y, double theta) const;

  /// The answer for a pose, and where it came from (for `dmg check`). Counted.
  bool check(double x, double y, double theta, Source* source = nullptr) const;

  std::uint64_t gridAnswers() const { return grid_answers_.load(std::memory_order_relaxed); }
  std::uint64_t exactAnswers() const { return exact_answers_.load(std::memory_order_relaxed); }
  void resetCounts();

  const OverlapGrid& grid() const { return *grid_; }
  /// A lower bound L on the clearance of the pose, trying for L >= need (motion_validation.hpp
  /// says how it is used and why it is sound): the grid's bound when the nearest sample is Free
  /// and that bound reaches `need`, else the exact local clearance searched up to `need`.
  /// Negative when the pose is invalid (out of the grid's box, in collision, non-finite).
  /// Not counted.
  double clearanceBound(double x, double y, double theta, double need) const;

  const GridCheckerOptions& options() const { return options_; }
  /// r_max: the robot's farthest point from its reference point.
  double robotRadius() const { return robotRadius_; }
  const FclCollisionChecker& fclChecker() const { return fcl_; }
  const PlanarCollisionChecker& planarChecker() const { return planar_; }

 private:
  bool exactCollision(double x, double y, double theta) const;

  std::shared_ptr<const OverlapGrid> grid_;
  GridCheckerOptions options_;
  FclCollisionChecker fcl_;
  PlanarCollisionChecker planar_;
  double robotRadius_ = 0;
  mutable std::atomic<std::uint64_t> grid_answers_{0};
  mutable std::atomic<std::uint64_t> exact_answers_{0};
};

/// What loadOrBuildGrid does with a readable grid at its path that was built for another map
/// or robot, or with other options.
enum class StaleGrid {
  /// A cache dmg named after the inputs and options (defaultGridCache): it is stale, and
  /// rebuilt in place.
  Rebuild,
  /// A path the user chose: the file may be their only copy of another map's grid. A grid of
  /// the same map and robot built with another cell or N that covers the bounds is used as it
  /// is (every class is proven for its own spec); anything else is refused, naming why,
  /// unless --force (detail::outputForced) asks for a rebuild.
  Refuse,
};

/// Loads the grid cached at `path` if it exists and was built from these inputs with these
/// options' cell and orientations (or, with StaleGrid::Refuse, any cell and N covering the
/// bounds); otherwise builds it (progress on a TTY) and saves it there. `rebuilt` and `reason`
/// tell which happened and why. A file that is not a grid is refused, never replaced; a grid
/// file that cannot be read (cut short, corrupt, an older version) is rebuilt, never trusted.
std::shared_ptr<const OverlapGrid> loadOrBuildGrid(const std::string& path, const World& world,
                                                   const Robot& robot, const Box2& bounds,
                                                   const CspaceOptions& options,
                                                   bool* rebuilt = nullptr,
                                                   std::string* reason = nullptr,
                                                   StaleGrid stale = StaleGrid::Rebuild);

}  // namespace dmg
