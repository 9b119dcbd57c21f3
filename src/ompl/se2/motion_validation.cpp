// Motion validation: the swept check and the sampled baseline (see the header for both arguments).
#include "dmg/ompl/se2/motion_validation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/state_spaces.hpp"
#include "ompl/se2/detail/motion_count.hpp"
#include "ompl/se2/detail/se2_bounds.hpp"

#include "dmg/core/se2.hpp"

namespace dmg {

namespace ob = ::ompl::base;

namespace {

// OMPL accepts fractions in (0, 1); a cell larger than the whole space checks the ends only.
double usable(double fraction, double extent) {
  if (!(extent > 0) || !std::isfinite(extent))
    throw std::invalid_argument("segmentFractionForCell: set the space's bounds first");
  return std::min(fraction, 1.0 - 1e-6);
}
}  // namespace

double segmentFractionForCell(const ob::StateSpace& space, double cellSize, double robotRadius) {
  if (!(cellSize > 0) || !std::isfinite(cellSize))
    throw std::invalid_argument("segmentFractionForCell: the cell size must be positive");
  if (!(robotRadius >= 0) || !std::isfinite(robotRadius))
    throw std::invalid_argument("segmentFractionForCell: the robot radius must be >= 0");
  double rho = 0;
  if (const auto* d = dynamic_cast<const DubinsStateSpace*>(&space))
    rho = d->turningRadius();
  else if (const auto* r = dynamic_cast<const ReedsSheppStateSpace*>(&space))
    rho = r->turningRadius();
  else if (dynamic_cast<const ob::DubinsStateSpace*>(&space) ||
           dynamic_cast<const ob::ReedsSheppStateSpace*>(&space))
    throw std::invalid_argument(
        "segmentFractionForCell: OMPL 1.5.2's Dubins/Reeds-Shepp spaces under-count motion "
        "segments; use dmg::DubinsStateSpace / dmg::ReedsSheppStateSpace (state_spaces.hpp)");
  else if (const auto* se2 = dynamic_cast<const ob::SE2StateSpace*>(&space)) {
    const double position = se2->getSubspace(0)->getMaximumExtent();
    return usable(cellSize / (position + robotRadius * kPi), position);
  } else
    throw std::invalid_argument(
        "segmentFractionForCell: the state space must derive from SE2StateSpace");
  const double extent = space.getMaximumExtent();
  return usable(cellSize / ((1.0 + robotRadius / rho) * extent), extent);
}

void useCellMotionValidation(ob::SpaceInformation& si, double cellSize, double robotRadius) {
  si.setStateValidityCheckingResolution(
      segmentFractionForCell(*si.getStateSpace(), cellSize, robotRadius));
  si.setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(&si));
}

}  // namespace dmg

// ---- SweptMotionValidator (the argument is in the header) -----------------------------------

namespace dmg {

namespace {

enum class Kind { SE2, Curve };

// Certifies [t_a, t_b] of one motion by clearance sums, halving where they fall short.
struct IntervalCheck {
  const ob::SpaceInformation& si;
  const GridScene& scene;  // one scene for the whole motion (GridValidityChecker::pinScene)
  const ob::State* from;
  const ob::State* to;
  ob::State* scratch;
  double rate;   // D(t₁, t₂) = rate·(t₂ − t₁)
  double floor;  // D below which a failing interval is invalid
  bool checkBounds;
  std::atomic<std::uint64_t>& queries;
  double certified = 0;  // every placement for t ≤ certified is proven free

  double bound(double t, double need) {
    si.getStateSpace()->interpolate(from, to, t, scratch);
    if (checkBounds && !detail::withinXY(si, scratch)) return -1.0;
    const auto* s = scratch->as<ob::SE2StateSpace::StateType>();
    queries.fetch_add(1, std::memory_order_relaxed);
    return scene.clearanceBound(s->getX(), s->getY(), s->getYaw(), need);
  }

  // Both ends' bounds are known (La, Lb >= 0).
  bool certify(double ta, double La, double tb, double Lb) {
    const double d = rate * (tb - ta);
    if (La + Lb > d) {
      certified = tb;
      return true;
    }
    if (d <= floor) return false;
    const double tm = 0.5 * (ta + tb);
    const double need = std::max(0.25 * d, (0.5 * d - std::min(La, Lb)) * (1 + 1e-6));
    const double Lm = bound(tm, need);
    if (Lm < 0) return false;
    return certify(ta, La, tm, Lm) && certify(tm, Lm, tb, Lb);
  }

  // [t0, t1] split evenly so that each piece moves the robot at most `step`, then certified.
  bool run(double t0, double t1, double step) {
    const double d = rate * (t1 - t0);
    const int n = static_cast<int>(std::min(1e6, std::max(1.0, std::ceil(d / step))));
    // At least the floor: a zero-length run (a motion that stays put, a box touched at a corner)
    // then passes on two positive clearances instead of asking for none.
    const double need = std::max(0.5 * d / n, floor);
    double ta = t0, La = bound(t0, need);
    if (La < 0) return false;
    for (int k = 1; k <= n; ++k) {
      const double tb = k == n ? t1 : t0 + (t1 - t0) * k / n;
      const double Lb = bound(tb, need);
      if (Lb < 0 || !certify(ta, La, tb, Lb)) return false;
      ta = tb;
      La = Lb;
    }
    return true;
  }
};

// OMPL's SO(2) interpolation turns by this signed angle (SO2StateSpace::interpolate).
double so2Turn(double from, double to) {
  double diff = to - from;
  if (std::fabs(diff) <= kPi) return diff;
  return diff > 0 ? diff - kTwoPi : diff + kTwoPi;
}

}  // namespace

struct SweptMotionValidator::Impl {
  std::shared_ptr<const GridValidityChecker> checker;
  Kind kind = Kind::SE2;
  double rho = 0;
  mutable std::atomic<std::uint64_t> queries{0}, voxels{0};
};

SweptMotionValidator::SweptMotionValidator(ob::SpaceInformation* si,
                                           std::shared_ptr<const GridValidityChecker> checker)
    : ob::MotionValidator(si), impl_(std::make_shared<Impl>()) {
  if (!checker) throw std::invalid_argument("SweptMotionValidator: no checker");
  impl_->checker = std::move(checker);
  const ob::StateSpace& space = *si->getStateSpace();
  if (const auto* d = dynamic_cast<const DubinsStateSpace*>(&space)) {
    impl_->kind = Kind::Curve;
    impl_->rho = d->turningRadius();
  } else if (const auto* r = dynamic_cast<const ReedsSheppStateSpace*>(&space)) {
    impl_->kind = Kind::Curve;
    impl_->rho = r->turningRadius();
  } else if (dynamic_cast<const ob::DubinsStateSpace*>(&space) ||
             dynamic_cast<const ob::ReedsSheppStateSpace*>(&space)) {
    throw std::invalid_argument(
        "SweptMotionValidator: use dmg::DubinsStateSpace / dmg::ReedsSheppStateSpace "
        "(state_spaces.hpp)");
  } else if (!dynamic_cast<const ob::SE2StateSpace*>(&space)) {
    throw std::invalid_argument(
        "SweptMotionValidator: the state space must derive from SE2StateSpace");
  }
}

std::uint64_t SweptMotionValidator::boundQueries() const {
  return impl_->queries.load(std::memory_order_relaxed);
}
std::uint64_t SweptMotionValidator::voxelLookups() const {
  return impl_->voxels.load(std::memory_order_relaxed);
}

bool SweptMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(s1, s2, unused);
}

bool SweptMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                       std::pair<ob::State*, double>& lastValid) const {
  // A live map may change during the motion: the whole motion is checked in one scene.
  // (A fixed scene outlives the checker, which this validator holds: no pin needed.)
  std::shared_ptr<const GridScene> pinned;
  const GridScene& scene =
      impl_->checker->isLive() ? *(pinned = impl_->checker->pinScene()) : impl_->checker->scene();
  const double rMax = scene.robotRadius();
  const GridSpec& g = scene.grid().spec();
  const double margin = scene.grid().info().margin;
  const auto* a = s1->as<ob::SE2StateSpace::StateType>();
  const auto* b = s2->as<ob::SE2StateSpace::StateType>();

  ob::State* scratch = si_->allocState();
  IntervalCheck check{
      *si_,          scene, s1, s2, scratch, 0.0, kMotionFloor * rMax, impl_->kind == Kind::Curve,
      impl_->queries};
  bool ok = detail::withinXY(*si_, s1) && detail::withinXY(*si_, s2);
  if (ok && impl_->kind == Kind::Curve) {
    check.rate = (1.0 + rMax / impl_->rho) * si_->distance(s1, s2) * (1 + 1e-9);
    ok = std::isfinite(check.rate) && check.run(0.0, 1.0, margin);
  } else if (ok) {
    const double turn = so2Turn(a->getYaw(), b->getYaw());
    const double dx = b->getX() - a->getX(), dy = b->getY() - a->getY();
    check.rate = (std::hypot(dx, dy) + rMax * std::fabs(turn)) * (1 + 1e-9);
    ok = std::isfinite(check.rate);
    // The voxel walk in grid units: x, y in cells (+½ so that floor gives the nearest
    // sample), θ in orientation steps; box k along an axis covers [k, k + 1).
    const double p0[3] = {(a->getX() - g.originX) / g.cell + 0.5,
                          (a->getY() - g.originY) / g.cell + 0.5,
                          a->getYaw() / kTwoPi * g.orientations + 0.5};
    const double dp[3] = {dx / g.cell, dy / g.cell, turn / kTwoPi * g.orientations};
    long idx[3];
    double tMax[3], tDelta[3];
    int stepDir[3];
    for (int k = 0; k < 3; ++k) {
      idx[k] = static_cast<long>(std::floor(p0[k]));
      stepDir[k] = dp[k] > 0 ? 1 : (dp[k] < 0 ? -1 : 0);
      tDelta[k] =
          stepDir[k] != 0 ? 1.0 / std::fabs(dp[k]) : std::numeric_limits<double>::infinity();
      tMax[k] = stepDir[k] > 0   ? (idx[k] + 1 - p0[k]) / dp[k]
                : stepDir[k] < 0 ? (p0[k] - idx[k]) / -dp[k]
                                 : std::numeric_limits<double>::infinity();
    }
    double t = 0.0, bandStart = -1.0;
    std::uint64_t visited = 0;
    while (ok) {
      const int ix = static_cast<int>(std::clamp<long>(idx[0], 0, g.nx - 1));
      const int iy = static_cast<int>(std::clamp<long>(idx[1], 0, g.ny - 1));
      const int j = g.wrapOrientation(idx[2]);
      const CellClass c = scene.grid().classAt(ix, iy, j);
      ++visited;
      const int axis =
          tMax[0] <= tMax[1] ? (tMax[0] <= tMax[2] ? 0 : 2) : (tMax[1] <= tMax[2] ? 1 : 2);
      const double tEnd = std::min(1.0, tMax[axis]);
      if (c == CellClass::Band) {
        if (bandStart < 0) bandStart = t;
      } else {
        if (bandStart >= 0) {  // a run of Band boxes ended at t
          ok = check.run(bandStart, t, margin);
          bandStart = -1.0;
        }
        if (ok && c != CellClass::Free) ok = false;  // every state in a Collision box collides
        if (ok) check.certified = tEnd;
      }
      if (!ok || tEnd >= 1.0) break;
      t = tEnd;
      idx[axis] += stepDir[axis];
      tMax[axis] += tDelta[axis];
    }
    if (ok && bandStart >= 0) ok = check.run(bandStart, 1.0, margin);
    impl_->voxels.fetch_add(visited, std::memory_order_relaxed);
  }
  if (!ok && lastValid.first)
    si_->getStateSpace()->interpolate(s1, s2, check.certified, lastValid.first);
  if (!ok) lastValid.second = check.certified;
  si_->freeState(scratch);
  detail::countMotion(ok ? valid_ : invalid_);
  return ok;
}

void useSweptMotionValidation(ob::SpaceInformation& si,
                              std::shared_ptr<const GridValidityChecker> checker) {
  si.setMotionValidator(std::make_shared<SweptMotionValidator>(&si, std::move(checker)));
}

}  // namespace dmg
