// The grid-first validity checker (see the header).
#include "dmg/ompl/se2/grid_validity_checker.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "core/detail/output_file.hpp"
#include "ompl/se2/detail/se2_bounds.hpp"

namespace dmg {

namespace ob = ::ompl::base;

GridValidityChecker::GridValidityChecker(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const OverlapGrid> grid,
                                         const World& world, const Robot& robot,
                                         const GridCheckerOptions& options)
    : ob::StateValidityChecker(si) {
  checkSpace();
  fixed_ = std::make_shared<const GridScene>(std::move(grid), world, robot, options);
  options_ = fixed_->options();
  robotRadius_ = fixed_->robotRadius();
}

GridValidityChecker::GridValidityChecker(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const PublishedScene> live)
    : ob::StateValidityChecker(si), live_(std::move(live)) {
  checkSpace();
  if (!live_) throw std::invalid_argument("GridValidityChecker: no live grid");
  const std::shared_ptr<const GridScene> first = live_->scene();
  options_ = first->options();
  robotRadius_ = first->robotRadius();  // the robot never changes
}

void GridValidityChecker::checkSpace() {
  if (!si_ || !dynamic_cast<const ob::SE2StateSpace*>(si_->getStateSpace().get()))
    throw std::invalid_argument(
        "GridValidityChecker: the state space must derive from SE2StateSpace");
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

const GridScene& GridValidityChecker::scene() const { return live_ ? live_->acquire() : *fixed_; }

std::shared_ptr<const GridScene> GridValidityChecker::pinScene() const {
  return live_ ? live_->scene() : fixed_;
}

bool GridValidityChecker::check(double x, double y, double theta, Source* source,
                                std::uint64_t* version) const {
  const GridScene& s = scene();
  Source from = Source::Grid;
  const bool valid = s.check(x, y, theta, &from);
  (from == Source::Grid ? grid_answers_ : exact_answers_).fetch_add(1, std::memory_order_relaxed);
  if (source) *source = from;
  if (version) *version = s.version();
  return valid;
}

bool GridValidityChecker::isValid(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  if (!detail::withinXY(*si_, state)) {
    grid_answers_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return check(s->getX(), s->getY(), s->getYaw());
}

double GridValidityChecker::clearance(double x, double y, double theta) const {
  return scene().clearance(x, y, theta);
}

double GridValidityChecker::clearance(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  if (!detail::withinXY(*si_, state)) return 0.0;
  return clearance(s->getX(), s->getY(), s->getYaw());
}

double GridValidityChecker::clearanceBound(double x, double y, double theta, double need) const {
  return scene().clearanceBound(x, y, theta, need);
}

void GridValidityChecker::resetCounts() {
  grid_answers_.store(0, std::memory_order_relaxed);
  exact_answers_.store(0, std::memory_order_relaxed);
}

namespace {

/// Whether the grid's cells cover the x–y box (centres ± cell/2, as GridSpec::containsXY).
bool coversBounds(const GridSpec& g, const Box2& b) {
  const double h = g.cell;
  return g.originX - h / 2 <= b.minX && g.originX + (g.nx - 0.5) * h >= b.maxX &&
         g.originY - h / 2 <= b.minY && g.originY + (g.ny - 0.5) * h >= b.maxY;
}

}  // namespace

std::shared_ptr<const OverlapGrid> loadOrBuildGrid(const std::string& path, const World& world,
                                                   const Robot& robot, const Box2& bounds,
                                                   const CspaceOptions& options, bool* rebuilt,
                                                   std::string* reason, StaleGrid stale) {
  const GridSpec wanted = cspaceGrid(bounds, options);
  std::string why = "no cached grid";
  if (std::filesystem::exists(path)) {
    // Only a grid file may be rebuilt (a stale or corrupt one): anything else at the cache path
    // (the problem file itself, a states CSV, a device) is the user's, and an error.
    if (!std::filesystem::is_regular_file(path))
      throw std::runtime_error("grid cache '" + path +
                               "': not a regular file; choose another grid path");
    // One way of recognising a grid file, the output rule's (core/detail/output_file.hpp,
    // holdsKind, behind checkCachePath too): its magic, or a prefix of it (a grid cut short).
    std::string head(64, '\0');
    std::ifstream probe(path, std::ios::binary);
    probe.read(&head[0], static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(std::max<std::streamsize>(probe.gcount(), 0)));
    if (!detail::holdsKind(detail::OutputKind::Grid, head))
      throw std::runtime_error("grid cache '" + path + "': not a dmg grid file (it holds " +
                               detail::describeFile(path) +
                               "); refusing to replace it: choose another grid path");
    std::optional<OverlapGrid> cached;
    try {
      cached.emplace(
          loadOverlapGrid(path));  // checksums and version; the inputs are compared below
    } catch (const std::exception& e) {
      why = e.what();  // unreadable (cut short, corrupt, an older version): nothing usable is lost
    }
    if (cached) {
      const bool sameWorld = cached->info().worldDigest == geometryDigest(world.obstacles);
      const bool sameInputs =
          sameWorld && cached->info().robotDigest == geometryDigest(robot.shape);
      const bool covers = coversBounds(cached->spec(), bounds);
      if (sameInputs && cached->spec() == wanted) {
        if (rebuilt) *rebuilt = false;
        if (reason) *reason = "cached";
        return std::make_shared<const OverlapGrid>(std::move(*cached));
      }
      // A user's grid of these inputs at another cell or N is as sound as the one asked for
      // (every class is proven for its own spec), so it is used rather than replaced.
      const bool refuse = stale == StaleGrid::Refuse && !detail::outputForced();
      if (refuse && sameInputs && covers) {
        if (rebuilt) *rebuilt = false;
        if (reason)
          *reason = "cached, built as " + cached->spec().describe() + " (the options ask " +
                    wanted.describe() + "; --force rebuilds it)";
        return std::make_shared<const OverlapGrid>(std::move(*cached));
      }
      const std::string what = "cached grid '" + path + "' ";
      why = !sameInputs ? what + "was built for another " + (sameWorld ? "robot" : "map")
            : !covers   ? what + cached->spec().describe() + " does not cover the volume"
                      : what + "is " + cached->spec().describe() + ", wanted " + wanted.describe();
      if (refuse)
        throw std::runtime_error(
            why + " (asked: " + world.source + " with " + robot.source +
            "); refusing to replace a grid at a path you chose: choose another grid "
            "path, or --force to rebuild it there");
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
