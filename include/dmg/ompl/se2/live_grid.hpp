// A map that changes while planners ask about it: one robot's GridScene (grid_scene.hpp) in a
// changing world, replaced whole by update() and read as published_scene.hpp says (a query
// answers wholly from the old world or wholly from the new one; after update() returns,
// every new query answers for the new world). Give it to GridValidityChecker's live
// constructor.
//
// update(newWorld) makes the new scene beside the old one, then publishes it:
//   * the grid updated only where the change can reach (GridUpdater, dmg/cspace/
//     grid_update.hpp: classes identical to a full rebuild; the old grid stays whole for its
//     readers, so the classes are copied);
//   * the band's exact checkers made for the new obstacles (FCL's trees and the planar
//     check's index: linear in the obstacles' edges).
// update() calls are serialised; queries never wait for them.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>

#include "dmg/cspace/grid_update.hpp"
#include "dmg/ompl/se2/grid_scene.hpp"
#include "dmg/ompl/se2/published_scene.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

class LiveGrid : public PublishedScene {
 public:
  /// `grid` (classes only: GridUpdater's rule) built from `world` and `robot`; throws as
  /// GridScene and GridUpdater do.
  LiveGrid(std::shared_ptr<const OverlapGrid> grid, const World& world, const Robot& robot,
           const GridCheckerOptions& options = {});

  struct UpdateReport {
    GridUpdateStats grid;       ///< what the grid update did
    double gridSeconds = 0;     ///< the grid update
    double exactSeconds = 0;    ///< the band's exact checkers for the new world
    double totalSeconds = 0;    ///< until the new scene was published
    std::uint64_t version = 0;  ///< of the new scene
  };
  /// Makes `newWorld` current (see above). Throws, leaving the current scene in place, when
  /// the new world cannot be checked (as GridUpdater::update and the exact checkers throw).
  UpdateReport update(const World& newWorld);

  const Robot& robot() const { return robot_; }
  /// A copy of the current world (waits for a running update).
  World world() const;

 private:
  Robot robot_;
  GridCheckerOptions options_;
  mutable std::mutex updateMutex_;  ///< one update at a time; guards world_ and updater_
  World world_;                     ///< the current scene's
  GridUpdater updater_;
};

}  // namespace dmg
