// Validity of a discretely actuated arm's configuration among planar obstacles, in any arm state
// space (arm_space.hpp): the configuration's links (ArmBody, dmg/arm/arm_body.hpp: placed from
// the space's posture of it) are checked against the map (a per-link-shape overlap grid, FCL
// where the grid is unsure) and against each other.
//
// Checks (ArmValidityChecker): a state is valid iff it satisfies the space's bounds, no link
// shares a point with the obstacles (exact and closed: touching counts; each link placed by its
// pose — up to rounding: a link whose edge lies on an obstacle's edge to within ~1e-16 m can be
// answered free, as FCL answers it; tests/ompl/arm/test_arm_grid_checker.cpp finds 7 such
// lattice links of vgt12 in 1.2 million, every other link agreeing with an exact
// rectangle-polygon test), and, unless disabled, no two links collide (linksCollide: non-adjacent
// links share a point, or adjacent ones fold over each other at a revolute joint, arm_body.hpp;
// exact separating-axis tests on the rectangles, after a bounding-circle cull). The checks work on
// placed links only (ArmLinkChecker), so every space — lattice states, continuous joint angles,
// the intermediate configurations of a lattice step — is checked by the same code.
//
// The obstacle check of one placed link, per distinct link shape (ArmBody::shapeLengths(): the
// rectangle [0, L] × [−w/2, w/2], reference point the link's origin a):
//   grid Free       → no collision  (grid)
//   grid Collision  → collision     (grid)
//   Band / OutOfBounds → FclCollisionChecker::inCollision, one checker per shape (fcl)
// The grid is an SE(2) overlap grid (cspace.hpp) of that shape among the obstacles, classes only
// (storeOverlap = false), built in the constructor when ArmCheckerOptions::useGrid is set.
// Sound for the same reason as GridValidityChecker's: cspace.hpp's Free and Collision classes
// hold for every pose whose nearest sample has them (the margin covers the displacement to the
// nearest sample, cell·√2/2 + 2·r_max·sin(π/2N), r_max = √(L² + w²/4)), so a grid answer is
// FCL's answer; everything the grid is unsure of — poses within about the margin of an
// obstacle, and any pose outside its box — goes to FCL. The band is about the distance to the
// obstacles, not about thinness: a link far from every obstacle is Free. Thinness only takes
// away the Collision class (a link thinner than twice the margin, ~2 cm, erodes to nothing), so
// colliding links are answered by FCL. The copies of a lattice shape that checkLinks covers a VGT
// actuator between l_min and l_max with are placed links of that shape, so they are served the same
// way.
//
// The grids' box: the base ± (Arm::reach() + the longest shape length) on both axes. Every
// link origin is a truss node, a frame origin (within reach of the base) or a node at most s/2
// beside one; copies start on their link; the extra length is slack for the continuous motion
// between lattice states. A pose outside the box still gets FCL's answer, never "invalid".
// Default cell: the box's side / 256 (vgt12: 0.020 m, revolute6: 0.016 m), N = 72. Why a fixed
// count per side rather than a fixed cell: the grid's share of the link checks hardly depends on
// the cell, since what the grid cannot answer is mostly the colliding links themselves, and
// neither does the time per check, while the build grows as N/cell²; 256 per side keeps the
// build bounded for any arm size (tests/ompl/arm/test_arm_grid_checker.cpp, ReportTimings with
// DMG_ARM_GRID_SWEEP=1, measures the sweep). The remaining band is about equally the cell
// (cell·√2/2) and the rotation step (2·r_max·sin(π/2N) ≈ 0.01–0.02 m).
// No obstacles: no grids (FCL answers at once).
//
// Thread safety: the geometry and the grids are built once and never modified; the counters
// are atomic; so one checker serves all of OMPL's planning threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_body.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/ompl/arm/arm_space.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"

namespace dmg {

/// The overlap grids in front of FCL (see the header comment).
struct ArmCheckerOptions {
  bool useGrid = false;       ///< off: FCL only (the reference); the arm planning setup turns it on
  double gridCell = 0;        ///< grid cell (m); 0 = the grids' box side / 256 (see above)
  int gridOrientations = 72;  ///< N
  unsigned gridThreads = 0;   ///< threads of the grid build; 0 = all
};

/// The checks of placed links (the header), whatever state space they come from.
class ArmLinkChecker {
 public:
  /// `obstacles` in world coordinates (normalized, see geometry.hpp). With checker.useGrid,
  /// builds one overlap grid per link shape (cspace.hpp's exceptions for bad grid options).
  ArmLinkChecker(const Arm& arm, const PolygonSet& obstacles, const ArmBodyOptions& options = {},
                 const ArmCheckerOptions& checker = {});

  /// Placed links (e.g. ArmBody::links) against the obstacles, then (unless disabled) each
  /// other; `why` (optional) says what collides. Not counted in checkCount().
  bool linksValid(const std::vector<ArmLink>& links, std::string* why = nullptr) const;
  /// The parts of the check, for tests and reports.
  /// Whether a link of shape `shape` placed at `pose` shares a point with the obstacles
  /// (grid first, FCL where the grid is unsure). Counted in gridAnswers()/fclAnswers().
  bool linkHitsObstacles(int shape, const Pose2& pose) const;
  bool obstacleCollision(const std::vector<ArmLink>& links, int* which = nullptr) const;
  bool selfCollision(const std::vector<ArmLink>& links, int* first = nullptr,
                     int* second = nullptr) const;
  /// linksValid() of an explicit list of placed links, e.g. an intermediate configuration from
  /// ArmBody::linksBetween. A link's length is |b − a|; when that is not its shape's length (an
  /// actuator between l_min and l_max) the link is covered exactly by ⌈|b − a| / L⌉
  /// overlapping copies of its shape of length L ≤ |b − a| (std::logic_error if longer), so
  /// the FCL checkers of the lattice shapes serve.
  /// `moving` >= 0 names the one module that moves in a lattice step: links of lower modules
  /// are fixed and links of higher ones move rigidly together, so fixed links are not checked
  /// against the obstacles, and pairs of two fixed or two rigid links are not checked against
  /// each other — both are as at the step's lattice ends, which the caller checks in full.
  /// The two links at the joint that turns are never such a pair — the link it turns against
  /// belongs to a lower module, the joint's link to `moving` or (after zero-length links) a
  /// higher one — so their fold is checked at every intermediate configuration.
  /// Counts as one check (checkCount).
  bool checkLinks(const std::vector<ArmLink>& links, int moving = -1,
                  std::string* why = nullptr) const;

  const ArmBody& body() const { return body_; }
  const PolygonSet& obstacles() const { return obstacles_; }
  /// Checks counted: isValid() calls and checkLinks() calls.
  std::uint64_t checkCount() const { return checks_.load(std::memory_order_relaxed); }
  void resetCount() { checks_.store(0, std::memory_order_relaxed); }
  /// Link-against-obstacle answers by source (each placed link or copy is one answer).
  std::uint64_t gridAnswers() const { return grid_answers_.load(std::memory_order_relaxed); }
  std::uint64_t fclAnswers() const { return fcl_answers_.load(std::memory_order_relaxed); }
  void resetAnswerCounts();

  const ArmCheckerOptions& checkerOptions() const { return checker_; }
  /// The grid of shape `shape`, or nullptr (grid off, or no obstacles).
  const OverlapGrid* grid(int shape) const;
  /// The grids' x–y box (above), whether or not grids are used.
  Box2 gridBounds() const;
  double gridBuildSeconds() const { return grid_seconds_; }

 protected:
  void countCheck() const { checks_.fetch_add(1, std::memory_order_relaxed); }

 private:
  bool checkPlaced(const std::vector<ArmLink>& links, int moving, std::string* why) const;

  ArmBody body_;
  PolygonSet obstacles_;
  ArmCheckerOptions checker_;
  std::vector<FclCollisionChecker> fcl_;                   ///< one per shape
  std::vector<std::shared_ptr<const OverlapGrid>> grids_;  ///< one per shape, or none
  double grid_seconds_ = 0;
  mutable std::atomic<std::uint64_t> checks_{0};
  mutable std::atomic<std::uint64_t> grid_answers_{0};
  mutable std::atomic<std::uint64_t> fcl_answers_{0};
};

/// The OMPL validity checker of an arm space whose configurations are `Config`
/// (ArmValidityChecker<std::vector<int>> for ArmStateSpace, <std::vector<double>> for
/// ArmJointStateSpace): a state's links placed from the space's posture, checked by
/// ArmLinkChecker.
template <class Config>
class ArmValidityChecker : public ::ompl::base::StateValidityChecker, public ArmLinkChecker {
 public:
  /// si's state space must be an ArmSpace<Config> (std::invalid_argument otherwise); the rest
  /// as for ArmLinkChecker.
  ArmValidityChecker(const ::ompl::base::SpaceInformationPtr& si, const PolygonSet& obstacles,
                     const ArmBodyOptions& options = {}, const ArmCheckerOptions& checker = {})
      : ::ompl::base::StateValidityChecker(si),
        ArmLinkChecker(armSpaceOf<Config>(si, "ArmValidityChecker").arm(), obstacles, options,
                       checker),
        space_(&armSpaceOf<Config>(si, "ArmValidityChecker")) {}

  /// Bounds, then check(); counts as one check.
  bool isValid(const ::ompl::base::State* state) const override {
    countCheck();
    return si_->satisfiesBounds(state) && check(space_->toVector(state));
  }
  /// The same answer for a configuration (linksValid of its links); `why` (optional) says what
  /// collides. Not counted.
  bool check(const Config& config, std::string* why = nullptr) const {
    return linksValid(links(config), why);
  }
  /// The placed links of a configuration in the world.
  std::vector<ArmLink> links(const Config& config) const {
    return body().links(space_->posture(config));
  }
  /// World frames: the base, then each module's end frame.
  std::vector<Pose2> frames(const Config& config) const {
    return body().frames(space_->posture(config));
  }

 private:
  const ArmSpace<Config>* space_;
};

}  // namespace dmg
