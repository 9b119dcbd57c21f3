// The grid-first validity checker (see the header).
#include "dmg/ompl/se2/grid_validity_checker.hpp"

#include <filesystem>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace dmg {

namespace ob = ::ompl::base;

GridValidityChecker::GridValidityChecker(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const OverlapGrid> grid, const World& world,
                                         const Robot& robot)
    : ob::StateValidityChecker(si), grid_(std::move(grid)), fcl_(world.obstacles, robot.shape) {
  if (!si || !dynamic_cast<const ob::SE2StateSpace*>(si->getStateSpace().get()))
    throw std::invalid_argument("GridValidityChecker: the state space must derive from SE2StateSpace");
  if (!grid_) throw std::invalid_argument("GridValidityChecker: no grid");
  if (grid_->info().worldDigest != geometryDigest(world.obstacles))
    throw std::invalid_argument("GridValidityChecker: the grid was built for another map than '" + world.source + "'");
  if (grid_->info().robotDigest != geometryDigest(robot.shape))
    throw std::invalid_argument("GridValidityChecker: the grid was built for another robot than '" + robot.source + "'");
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool GridValidityChecker::check(double x, double y, double theta, Source* source) const {
  const CellClass c = grid_->classify(x, y, theta);
  if (c != CellClass::Band) {
    grid_answers_.fetch_add(1, std::memory_order_relaxed);
    if (source) *source = Source::Grid;
    return c == CellClass::Free;
  }
  fcl_answers_.fetch_add(1, std::memory_order_relaxed);
  if (source) *source = Source::Fcl;
  return !fcl_.inCollision(x, y, theta);
}

bool GridValidityChecker::isValid(const ob::State* state) const {
  if (!si_->satisfiesBounds(state)) {
    grid_answers_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return check(s->getX(), s->getY(), s->getYaw());
}

double GridValidityChecker::clearance(const ob::State* state) const {
  if (!si_->satisfiesBounds(state)) return 0.0;
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return fcl_.clearance(s->getX(), s->getY(), s->getYaw());
}

void GridValidityChecker::resetCounts() {
  grid_answers_.store(0, std::memory_order_relaxed);
  fcl_answers_.store(0, std::memory_order_relaxed);
}

std::shared_ptr<const OverlapGrid> loadOrBuildGrid(const std::string& path, const World& world,
                                                   const Robot& robot, const Box2& bounds,
                                                   const CspaceOptions& options, bool* rebuilt,
                                                   std::string* reason) {
  const GridSpec wanted = cspaceGrid(bounds, options);
  std::string why = "no cached grid";
  if (std::filesystem::exists(path)) {
    try {
      OverlapGrid cached = loadOverlapGrid(path, {true, geometryDigest(world.obstacles), geometryDigest(robot.shape)});
      if (cached.spec() == wanted) {
        if (rebuilt) *rebuilt = false;
        if (reason) *reason = "cached";
        return std::make_shared<const OverlapGrid>(std::move(cached));
      }
      why = "cached grid is " + cached.spec().describe() + ", wanted " + wanted.describe();
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  auto grid = std::make_shared<const OverlapGrid>(buildOverlapGrid(world, robot, bounds, options));
  try {
    saveOverlapGrid(path, *grid);
  } catch (const std::exception& e) {  // a read-only folder costs the cache, not the run
    why += "; not cached: " + std::string(e.what());
  }
  if (rebuilt) *rebuilt = true;
  if (reason) *reason = why;
  return grid;
}

}  // namespace dmg
