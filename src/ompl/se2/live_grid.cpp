// Following a map's edits (see the header).
#include "dmg/ompl/se2/live_grid.hpp"

#include <chrono>

namespace dmg {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

LiveGrid::LiveGrid(std::shared_ptr<const OverlapGrid> grid, const World& world, const Robot& robot,
                   const GridCheckerOptions& options)
    : PublishedScene(std::make_shared<const GridScene>(grid, world, robot, options, 0)),
      robot_(robot),
      options_(options),
      world_(world),
      updater_(grid, world, robot) {}

World LiveGrid::world() const {
  std::lock_guard<std::mutex> lock(updateMutex_);
  return world_;
}

LiveGrid::UpdateReport LiveGrid::update(const World& newWorld) {
  std::lock_guard<std::mutex> serial(updateMutex_);
  const auto start = std::chrono::steady_clock::now();
  UpdateReport report;
  report.version = version() + 1;
  std::shared_ptr<const OverlapGrid> grid = updater_.update(newWorld, &report.grid);
  report.gridSeconds = secondsSince(start);
  const auto exactStart = std::chrono::steady_clock::now();
  std::shared_ptr<const GridScene> scene;
  try {
    scene = std::make_shared<const GridScene>(std::move(grid), newWorld, robot_, options_,
                                              report.version);
  } catch (...) {
    updater_.update(world_);  // back in step with the scene that stays current
    throw;
  }
  report.exactSeconds = secondsSince(exactStart);
  world_ = newWorld;
  publish(std::move(scene));
  report.totalSeconds = secondsSince(start);
  return report;
}

}  // namespace dmg
