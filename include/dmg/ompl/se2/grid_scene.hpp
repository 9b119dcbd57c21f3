// One world's answers: the precomputed grid and the exact checks that answer its
// near-collision band, for one world and one robot. Immutable once made, so any number of
// threads may ask it at once; GridValidityChecker (grid_validity_checker.hpp) is the OMPL face
// of a scene, and a LiveGrid (live_grid.hpp) replaces a map's scene whole when the map
// changes, so that each query sees one world, never half of two.
//
//   pose outside the grid's box → invalid (grid)
//   nearest sample Free         → valid   (grid) — sound by the margin argument of cspace.hpp
//   nearest sample Collision    → invalid (grid) — the robot overlaps an obstacle with
//                                                  positive area at every state near that sample
//   nearest sample Band         → the band's exact check (BandCheck):
//       Exact (default) — PlanarCollisionChecker (geometry/planar_collision.hpp), the exact
//                         2-D test of the placed robot against the obstacle edges near it;
//       Fcl             — FclCollisionChecker (fcl_world.hpp), the reference.
// Both exact checks decide the same closed-set question on the same polygons; they may differ
// only on poses within about 1e-9 m of touching (each header says why), and a test holds them
// against each other on 10⁶ band states per bundled problem (tests/ompl/se2/
// test_band_check.cpp) and both against an independent truth (test_soundness_raw.cpp). So a
// scene is never wrong in either direction: a pose it calls valid is collision-free, and one
// it calls invalid from the grid really collides (or is outside the grid). The grid never
// marks touching states Free, so those always reach the exact check.
//
// Angles: θ is taken modulo 2π everywhere (the grid's orientation index and both exact checks
// use only cos θ and sin θ), so θ and θ + 2πk get the same answer. A non-finite θ is invalid.
//
// Clearance, 0 when invalid:
//   Exact — the exact distance from the local geometry (PlanarCollisionChecker::clearance)
//           when it is at most the options' clearanceReach, and otherwise clearanceReach
//           itself, a lower bound (the search is bounded, so is its cost);
//   Fcl   — FCL's distance on the wall meshes, exact at any distance (several µs).
// The motion check's lower bounds (clearanceBound) are documented in motion_validation.hpp.
//
// Cost of a scene: the planar check's index is built at once (linear in the obstacles'
// edges: 1–7 ms for the bundled warehouse's 860 rectangles on a loaded 2-core machine). FCL's
// trees cost 14–30 ms there (bench/bench_live_checker prints both), so with BandCheck::Exact they
// are built only when first asked for (fclChecker(): the exact start and goal verdicts,
// BandCheck::Fcl's clearance), once, by whichever thread asks first (std::call_once), and a
// LiveGrid's update does not pay for them.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/planar_collision.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

/// Which exact check answers the band's states (see above).
enum class BandCheck { Exact, Fcl };
const char* toString(BandCheck b);                  ///< "exact" | "fcl"
BandCheck parseBandCheck(const std::string& name);  ///< throws std::invalid_argument naming both

struct GridCheckerOptions {
  BandCheck band = BandCheck::Exact;
  /// clearance() is exact up to this distance (metres); 0 = twice the robot's radius.
  double clearanceReach = 0;
};

/// Where an answer came from: the grid, or the band's exact check.
enum class AnswerSource { Grid, Exact };

class GridScene {
 public:
  /// `grid` must have been built from `world` and `robot` (digests compared; throws
  /// std::invalid_argument naming the world's and robot's sources otherwise). `version`
  /// numbers the scenes of one LiveGrid (0 for the first).
  GridScene(std::shared_ptr<const OverlapGrid> grid, const World& world, const Robot& robot,
            const GridCheckerOptions& options = {}, std::uint64_t version = 0);

  /// The answer for a pose, and where it came from.
  bool check(double x, double y, double theta, AnswerSource* source = nullptr) const;
  /// See "Clearance" above.
  double clearance(double x, double y, double theta) const;
  /// A lower bound L on the clearance of the pose, trying for L >= need (motion_validation.hpp
  /// says how it is used and why it is sound): the grid's bound when the nearest sample is Free
  /// and that bound reaches `need`, else the exact local clearance searched up to `need`.
  /// Negative when the pose is invalid (out of the grid's box, in collision, non-finite).
  double clearanceBound(double x, double y, double theta, double need) const;

  const OverlapGrid& grid() const { return *grid_; }
  const std::shared_ptr<const OverlapGrid>& sharedGrid() const { return grid_; }
  /// Built on first use unless the band is Fcl (see "Cost of a scene"); thread-safe.
  const FclCollisionChecker& fclChecker() const;
  const PlanarCollisionChecker& planarChecker() const { return planar_; }
  /// The options with clearanceReach resolved (never 0).
  const GridCheckerOptions& options() const { return options_; }
  /// r_max: the robot's farthest point from its reference point.
  double robotRadius() const { return robotRadius_; }
  std::uint64_t version() const { return version_; }
  /// The world's World::source (a file, or what an in-memory world calls itself).
  const std::string& worldSource() const { return worldSource_; }

 private:
  bool exactCollision(double x, double y, double theta) const;

  std::shared_ptr<const OverlapGrid> grid_;
  GridCheckerOptions options_;
  PolygonSet obstacles_, robotShape_;  ///< for FCL's trees, made on first use
  mutable std::once_flag fclOnce_;
  mutable std::unique_ptr<const FclCollisionChecker> fcl_;
  PlanarCollisionChecker planar_;
  double robotRadius_ = 0;
  std::uint64_t version_ = 0;
  std::string worldSource_;
};

}  // namespace dmg
