// One world's answers (see the header).
#include "dmg/ompl/se2/grid_scene.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dmg {

const char* toString(BandCheck b) { return b == BandCheck::Exact ? "exact" : "fcl"; }

BandCheck parseBandCheck(const std::string& name) {
  if (name == "exact") return BandCheck::Exact;
  if (name == "fcl") return BandCheck::Fcl;
  throw std::invalid_argument("band check '" + name + "': expected exact or fcl");
}

namespace {

/// Names both digests: after an edit in memory the world keeps its source, so "another map
/// than 'warehouse.yaml'" alone would name the very map the grid was built from.
std::string digestMismatch(const char* what, const std::string& source, std::uint64_t built,
                           std::uint64_t now) {
  return std::string("GridValidityChecker: the grid was built for another ") + what + " than '" +
         source + "' as it is now (the grid's " + what + " digest " + digestText(built) +
         ", this " + what + "'s " + digestText(now) +
         "): the geometry changed since the grid was built; build the grid again, or follow the "
         "change with "
         "a LiveGrid (dmg/ompl/se2/live_grid.hpp) or `dmg update`";
}

}  // namespace

GridScene::GridScene(std::shared_ptr<const OverlapGrid> grid, const World& world,
                     const Robot& robot, const GridCheckerOptions& options, std::uint64_t version)
    : grid_(std::move(grid)),
      options_(options),
      obstacles_(world.obstacles),
      robotShape_(robot.shape),
      planar_(world.obstacles, robot.shape),
      version_(version),
      worldSource_(world.source) {
  if (!grid_) throw std::invalid_argument("GridValidityChecker: no grid");
  const std::uint64_t worldDigest = geometryDigest(world.obstacles);
  if (grid_->info().worldDigest != worldDigest)
    throw std::invalid_argument(
        digestMismatch("map", world.source, grid_->info().worldDigest, worldDigest));
  const std::uint64_t robotDigest = geometryDigest(robot.shape);
  if (grid_->info().robotDigest != robotDigest)
    throw std::invalid_argument(
        digestMismatch("robot", robot.source, grid_->info().robotDigest, robotDigest));
  if (!(options_.clearanceReach >= 0) || !std::isfinite(options_.clearanceReach))
    throw std::invalid_argument("GridValidityChecker: clearanceReach must be a finite number >= 0");
  robotRadius_ = std::max(grid_->info().robotMaxRadius, planar_.robotRadius());
  if (options_.clearanceReach == 0) options_.clearanceReach = 2.0 * robotRadius_;
  if (options_.band == BandCheck::Fcl) fclChecker();  // its queries should not pay for the trees
}

const FclCollisionChecker& GridScene::fclChecker() const {
  std::call_once(fclOnce_, [this] {
    fcl_ = std::make_unique<const FclCollisionChecker>(obstacles_, robotShape_);
  });
  return *fcl_;
}

bool GridScene::exactCollision(double x, double y, double theta) const {
  return options_.band == BandCheck::Exact ? planar_.inCollision(x, y, theta)
                                           : fcl_->inCollision(x, y, theta);
}

bool GridScene::check(double x, double y, double theta, AnswerSource* source) const {
  const CellClass c = grid_->classify(x, y, theta);
  if (c != CellClass::Band) {
    if (source) *source = AnswerSource::Grid;
    return c == CellClass::Free;
  }
  if (source) *source = AnswerSource::Exact;
  return !exactCollision(x, y, theta);
}

double GridScene::clearance(double x, double y, double theta) const {
  // 0 when invalid (the header): a non-finite pose is, and its placement decides nothing.
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) return 0.0;
  if (options_.band == BandCheck::Fcl) return fcl_->clearance(x, y, theta);
  return planar_.clearance(x, y, theta, options_.clearanceReach);
}

double GridScene::clearanceBound(double x, double y, double theta, double need) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) return -1.0;
  int ix, iy, j;
  const CellClass c = grid_->nearestSample(x, y, theta, ix, iy, j);
  if (c == CellClass::OutOfBounds || c == CellClass::Collision) return -1.0;
  double bound = 0.0;
  if (c == CellClass::Free) {
    // robot(g) ⊂ robot(s) ⊕ disp(g, s), and Free means robot(s) ⊕ margin misses the obstacles
    // (cspace.hpp), so robot(g) ⊕ (margin − disp) does too. 1e-9 of the scale for rounding.
    const GridSpec& g = grid_->spec();
    const double dTheta = theta - g.theta(j);
    const double disp = std::hypot(x - g.x(ix), y - g.y(iy)) +
                        2.0 * robotRadius_ * std::abs(std::sin(0.5 * dTheta));
    const double margin = grid_->info().margin;
    bound = margin - disp - 1e-9 * (margin + robotRadius_);
    if (bound >= need) return bound;
  }
  const double exact = options_.band == BandCheck::Exact ? planar_.clearance(x, y, theta, need)
                                                         : fcl_->clearance(x, y, theta);
  if (!(exact > 0)) return -1.0;
  return std::max(bound, exact);
}

}  // namespace dmg
