// Motion validity of a discretely actuated arm between lattice states (see the header).
#include "dmg/ompl/arm/arm_motion_validator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

namespace dmg {

namespace ob = ::ompl::base;

namespace {

const ArmStateSpace* armSpaceOf(const ob::SpaceInformationPtr& si) {
  const auto* space = si ? dynamic_cast<const ArmStateSpace*>(si->getStateSpace().get()) : nullptr;
  if (!space) throw std::invalid_argument("ArmMotionValidator: the state space must be an ArmStateSpace");
  return space;
}

double dist(const Point2& p, double x, double y) { return std::hypot(p.x - x, p.y - y); }

// Bisection depth beyond which a step is not resolved: 2^-30 of a step. A continuous motion
// never gets there (its chords shrink with the parameter); a jump would.
constexpr int kMaxDepth = 30;

}  // namespace

ArmMotionValidator::ArmMotionValidator(const ob::SpaceInformationPtr& si,
                                       std::shared_ptr<const ArmLinkChecker> checker, double resolution)
    : ob::MotionValidator(si), space_(armSpaceOf(si)), checker_(std::move(checker)), resolution_(resolution) {
  if (!checker_) throw std::invalid_argument("ArmMotionValidator: no validity checker");
  if (!(resolution_ > 0)) resolution_ = checker_->body().options().linkWidth;
  if (!std::isfinite(resolution_)) throw std::invalid_argument("ArmMotionValidator: the resolution must be finite");
}

double ArmMotionValidator::displacementBound(const Sample& a, const Sample& b, int moving, double width) {
  if (a.links.size() != b.links.size() || a.frames.size() != b.frames.size() || moving < 0 ||
      static_cast<std::size_t>(moving) + 1 >= a.frames.size())
    throw std::invalid_argument("displacementBound: configurations of different arms or a bad module");
  double bound = 0, r = -1;  // r: the rigid part's radius about o (−1: no rigid links)
  const Pose2& ea = a.frames[static_cast<std::size_t>(moving) + 1];
  const Pose2& eb = b.frames[static_cast<std::size_t>(moving) + 1];
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    const ArmLink &la = a.links[i], &lb = b.links[i];
    if (la.module < moving) continue;  // fixed
    if (la.module == moving) {
      const double dn = std::max(dist(la.a, lb.a.x, lb.a.y), dist(la.b, lb.b.x, lb.b.y));
      const double dphi = wrapAngle(lb.pose.theta - la.pose.theta);
      bound = std::max(bound, dn + width * std::fabs(std::sin(dphi / 2)));
    } else {
      r = std::max(r, std::max(dist(la.a, ea.x, ea.y), dist(la.b, ea.x, ea.y)));
    }
  }
  if (r >= 0) {
    const double dtheta = wrapAngle(eb.theta - ea.theta);
    bound = std::max(bound, std::hypot(eb.x - ea.x, eb.y - ea.y) + 2 * std::fabs(std::sin(dtheta / 2)) * (r + width / 2));
  }
  return bound;
}

std::vector<ArmMotionValidator::Sample> ArmMotionValidator::stepSamples(const std::vector<int>& from,
                                                                        const std::vector<int>& to) const {
  if (from.size() != to.size() || static_cast<int>(from.size()) != space_->modules())
    throw std::invalid_argument("stepSamples: configurations of the wrong size");
  int module = -1;
  for (int m = 0; m < space_->modules(); ++m)
    if (from[static_cast<std::size_t>(m)] != to[static_cast<std::size_t>(m)]) {
      if (module >= 0) throw std::invalid_argument("stepSamples: more than one module changes");
      module = m;
    }
  if (module < 0) throw std::invalid_argument("stepSamples: no module changes");
  if (space_->moduleDistance(module, from[static_cast<std::size_t>(module)], to[static_cast<std::size_t>(module)]) != 1)
    throw std::invalid_argument("stepSamples: a revolute joint must change by one stop");
  const ArmBody& body = checker_->body();
  const double w = body.options().linkWidth;
  const int target = to[static_cast<std::size_t>(module)];
  auto at = [&](double t) {
    Sample s;
    s.t = t;
    s.links = body.linksBetween(from, module, target, t, &s.frames);
    return s;
  };
  std::vector<Sample> out;
  // Appends b after a, with midpoints until every chord is within the resolution. `a` by value:
  // pushing onto `out` may move the sample it came from.
  auto refine = [&](Sample a, Sample b, int depth, auto& self) -> void {
    if (displacementBound(a, b, module, w) <= resolution_) {
      out.push_back(std::move(b));
      return;
    }
    if (depth >= kMaxDepth) throw std::logic_error("ArmMotionValidator: a step's motion is not continuous");
    Sample m = at(0.5 * (a.t + b.t));
    self(a, m, depth + 1, self);
    self(out.back(), std::move(b), depth + 1, self);
  };
  out.push_back(at(0));
  const Sample end = at(1);
  // A first uniform split by the whole step's bound (usually all it takes), then bisection.
  const double whole = displacementBound(out.front(), end, module, w);
  const int n = static_cast<int>(std::clamp(std::ceil(whole / resolution_), 1.0, 65536.0));
  for (int i = 1; i <= n; ++i) {
    refine(out.back(), i == n ? end : at(static_cast<double>(i) / n), 0, refine);
  }
  return out;
}

bool ArmMotionValidator::checkStep(const std::vector<int>& from, const std::vector<int>& to, std::string* why) const {
  const std::vector<Sample> samples = stepSamples(from, to);
  int module = 0;
  while (from[static_cast<std::size_t>(module)] == to[static_cast<std::size_t>(module)]) ++module;
  // Coarse to fine (strides of powers of two): a collision somewhere in the swing is usually
  // found after a few checks rather than after sweeping up to it.
  const std::size_t n = samples.size() - 1;
  std::size_t stride = 1;
  while (2 * stride < n) stride *= 2;
  for (bool top = true; stride >= 1; stride /= 2, top = false)
    for (std::size_t i = stride; i < n; i += stride) {
      if (!top && i % (2 * stride) == 0) continue;  // visited at a coarser stride
      if (!checker_->checkLinks(samples[i].links, module, why)) {
        if (why) *why += " at t = " + std::to_string(samples[i].t);
        return false;
      }
    }
  return true;
}

bool ArmMotionValidator::check(const std::vector<int>& from, const std::vector<int>& to, std::string* why) const {
  const std::vector<std::vector<int>> walk = space_->walk(from, to);
  // The lattice points first (one check each, as OMPL's discrete validator), then the swings.
  for (std::size_t i = 1; i < walk.size(); ++i)
    if (!checker_->linksValid(checker_->body().links(walk[i]), why)) {
      if (why) *why = "lattice point " + std::to_string(i) + ": " + *why;
      return false;
    }
  for (std::size_t i = 1; i < walk.size(); ++i)
    if (!checkStep(walk[i - 1], walk[i], why)) {
      if (why) *why = "step " + std::to_string(i) + ": " + *why;
      return false;
    }
  return true;
}

bool ArmMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const std::vector<std::vector<int>> walk = space_->walk(space_->toVector(s1), space_->toVector(s2));
  ob::State* tmp = si_->allocState();
  bool ok = true;
  // Through si's validity checker, so the lattice points count as checks and respect bounds.
  for (std::size_t i = 1; ok && i < walk.size(); ++i) {
    space_->fromVector(walk[i], tmp);
    ok = si_->isValid(tmp);
  }
  si_->freeState(tmp);
  for (std::size_t i = 1; ok && i < walk.size(); ++i) ok = checkStep(walk[i - 1], walk[i]);
  ok ? ++valid_ : ++invalid_;
  return ok;
}

bool ArmMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                     std::pair<ob::State*, double>& lastValid) const {
  const std::vector<std::vector<int>> walk = space_->walk(space_->toVector(s1), space_->toVector(s2));
  ob::State* tmp = si_->allocState();
  std::size_t failed = 0;  // the first step that fails (0: none)
  // Step by step, so the first failing step is found; which configuration within it fails
  // does not matter, lastValid is the lattice state before it either way.
  for (std::size_t i = 1; i < walk.size() && !failed; ++i) {
    space_->fromVector(walk[i], tmp);
    if (!si_->isValid(tmp) || !checkStep(walk[i - 1], walk[i])) failed = i;
  }
  if (failed) {
    if (lastValid.first) space_->fromVector(walk[failed - 1], lastValid.first);
    lastValid.second = static_cast<double>(failed - 1) / static_cast<double>(walk.size() - 1);
  }
  si_->freeState(tmp);
  failed ? ++invalid_ : ++valid_;
  return !failed;
}

}  // namespace dmg
