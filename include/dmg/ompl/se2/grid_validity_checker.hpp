// The state-validity checker: OMPL's face of a GridScene (grid_scene.hpp), which answers
// from the precomputed overlap grid where the grid is sure and from an exact check where it
// is not (docs/conventions.md §4; grid_scene.hpp has the rules and why they are never wrong).
// On top of the scene: a state outside the space's x–y bounds is invalid (the heading is
// never a bounds test), and the answers are counted.
//
// A checker answers for one fixed scene, or for a LiveGrid's current one (live_grid.hpp):
// then each query reads the scene current when it starts and answers wholly from it, and a
// query that starts after LiveGrid::update() returned answers for the new world.
//
// Thread-safe: scenes are immutable (the grid may be a shared memory map), the counters are
// atomic; OMPL's PRM, pRRT, CForest and GoalLazySamples call isValid() from several threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <ompl/base/StateValidityChecker.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/grid_scene.hpp"
#include "dmg/ompl/se2/published_scene.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

class GridValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// Where an answer came from: the grid, or the band's exact check.
  using Source = AnswerSource;

  /// A fixed scene: `grid` must have been built from `world` and `robot` (digests compared;
  /// throws std::invalid_argument otherwise) and si's space must derive from SE2StateSpace.
  GridValidityChecker(const ::ompl::base::SpaceInformationPtr& si,
                      std::shared_ptr<const OverlapGrid> grid, const World& world,
                      const Robot& robot, const GridCheckerOptions& options = {});
  /// The current scene of `live` (a LiveGrid, live_grid.hpp), whatever updates it; the
  /// scenes' own options apply.
  GridValidityChecker(const ::ompl::base::SpaceInformationPtr& si,
                      std::shared_ptr<const PublishedScene> live);

  bool isValid(const ::ompl::base::State* state) const override;
  /// See "Clearance" in grid_scene.hpp. Not counted.
  double clearance(const ::ompl::base::State* state) const override;
  double clearance(double x, double y, double theta) const;

  /// The answer for a pose, where it came from (for `dmg check`) and the version of the scene
  /// that gave it (LiveGrid: 0 for the first world, one more per update). Counted.
  bool check(double x, double y, double theta, Source* source = nullptr,
             std::uint64_t* version = nullptr) const;

  std::uint64_t gridAnswers() const { return grid_answers_.load(std::memory_order_relaxed); }
  std::uint64_t exactAnswers() const { return exact_answers_.load(std::memory_order_relaxed); }
  void resetCounts();

  /// The scene a query of this thread starts from now. With a LiveGrid the reference stays
  /// valid only until this thread's next query of the checker: to hold a scene across queries
  /// (a motion check does), take pinScene().
  const GridScene& scene() const;
  /// The current scene, kept alive by the pointer.
  std::shared_ptr<const GridScene> pinScene() const;
  /// Whether the checker follows a published (live) scene.
  bool isLive() const { return live_ != nullptr; }
  /// scene().grid(), and the same caveat for a LiveGrid.
  const OverlapGrid& grid() const { return scene().grid(); }
  /// scene().clearanceBound(): see grid_scene.hpp. Not counted.
  double clearanceBound(double x, double y, double theta, double need) const;

  const GridCheckerOptions& options() const { return options_; }
  /// r_max: the robot's farthest point from its reference point (the same in every scene).
  double robotRadius() const { return robotRadius_; }
  /// scene()'s exact checkers, with scene()'s caveat.
  const FclCollisionChecker& fclChecker() const { return scene().fclChecker(); }
  const PlanarCollisionChecker& planarChecker() const { return scene().planarChecker(); }

 private:
  void checkSpace();

  std::shared_ptr<const GridScene> fixed_;      ///< a fixed scene, or
  std::shared_ptr<const PublishedScene> live_;  ///< a live grid's current one
  GridCheckerOptions options_;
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
