// Motion validity of a discretely actuated arm: the clearance-sum sweep of every motion (see the
// header for the argument and the speed bounds).
#include "dmg/ompl/arm/arm_motion_validator.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

#include "dmg/core/grid.hpp"  // kTwoPi
#include "dmg/geometry/planar_collision.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"
#include "ompl/se2/detail/motion_count.hpp"

namespace dmg {

namespace ob = ::ompl::base;

namespace {

const ArmStateSpace* armSpaceOf(const ob::SpaceInformationPtr& si) {
  const auto* space = si ? dynamic_cast<const ArmStateSpace*>(si->getStateSpace().get()) : nullptr;
  if (!space)
    throw std::invalid_argument("ArmMotionValidator: the state space must be an ArmStateSpace");
  return space;
}

double dist(const Point2& p, double x, double y) { return std::hypot(p.x - x, p.y - y); }

// Bisection depth beyond which the resolution sampling does not resolve a step: 2^-30 of a
// step. A continuous motion never gets there (its chords shrink with the parameter).
constexpr int kMaxDepth = 30;
// The sweep's halving stops here at the latest (2^-60 of a motion), whatever the floor says.
constexpr int kMaxSweepDepth = 60;
constexpr double kRelSlack = 1e-9;   // on the displacement sums (the header)
constexpr double kAbsSlack = 1e-12;  // × the arm's size
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- rectangles ------------------------------------------------------------------------------

// The corners of a link's rectangle (the same construction as linksIntersect).
void corners(const ArmLink& l, double h, Point2 c[4]) {
  const double dx = l.b.x - l.a.x, dy = l.b.y - l.a.y;
  const double len = std::hypot(dx, dy);
  const double ux = len > 0 ? dx / len : 1.0, uy = len > 0 ? dy / len : 0.0;
  const double nx = -uy * h, ny = ux * h;
  c[0] = {l.a.x - nx, l.a.y - ny};
  c[1] = {l.b.x - nx, l.b.y - ny};
  c[2] = {l.b.x + nx, l.b.y + ny};
  c[3] = {l.a.x + nx, l.a.y + ny};
}

double pointSegment(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy));
}

// The distance of two closed link rectangles: 0 when they meet (linksIntersect, the checker's
// own test), else the least vertex–edge distance (exact for disjoint convex polygons).
double rectDistance(const ArmLink& a, const ArmLink& b, double w) {
  if (linksIntersect(a, b, w)) return 0.0;
  Point2 ca[4], cb[4];
  corners(a, w / 2, ca);
  corners(b, w / 2, cb);
  double best = kInf;
  for (int i = 0; i < 4; ++i)
    for (int e = 0; e < 4; ++e) {
      best = std::min(best, pointSegment(ca[i], cb[e], cb[(e + 1) % 4]));
      best = std::min(best, pointSegment(cb[i], ca[e], ca[(e + 1) % 4]));
    }
  return best;
}

// A lower bound on rectDistance from the rectangles' circumscribed circles.
double circleBound(const ArmLink& a, const ArmLink& b, double w) {
  const double ra = 0.5 * std::hypot(std::hypot(a.b.x - a.a.x, a.b.y - a.a.y), w);
  const double rb = 0.5 * std::hypot(std::hypot(b.b.x - b.a.x, b.b.y - b.a.y), w);
  const double cx = 0.5 * (a.a.x + a.b.x - b.a.x - b.b.x),
               cy = 0.5 * (a.a.y + a.b.y - b.a.y - b.b.y);
  return std::max(0.0, std::hypot(cx, cy) - ra - rb);
}

// The largest distance of a corner of the link's rectangle from (x, y).
double farthestCorner(const ArmLink& l, double w, double x, double y) {
  Point2 c[4];
  corners(l, w / 2, c);
  double r = 0;
  for (const Point2& p : c) r = std::max(r, std::hypot(p.x - x, p.y - y));
  return r;
}

}  // namespace

// ---- the sweep -------------------------------------------------------------------------------

namespace detail {

class ArmSweep {
 public:
  /// A pair the checker checks: links i < k; joint >= 0 names the revolute link at whose node a
  /// the two meet (their parts beyond the joint clearance are compared); speed >= 0 is the
  /// pair's own bound on the change of their distance per unit t, else V_i + V_k.
  struct Pair {
    int i = 0, k = 0, joint = -1;
    double speed = -1;
  };
  /// One configuration of the motion and what has been asked of it.
  struct Conf {
    double t = 0;
    std::vector<ArmLink> links;
    std::vector<Pose2> frames;
    std::vector<double> clearance;  ///< per link; NaN: not asked
    std::vector<double> pairBound;  ///< per pair: a lower bound on its distance; NaN: not asked
    std::vector<char> pairExact;    ///< per pair: pairBound is the distance
  };
  /// A motion: how to place a configuration, the speeds on an interval, what to check.
  struct Motion {
    std::function<void(double t, Conf& c)> place;
    std::function<void(const Conf& a, const Conf& b, std::vector<double>& v)> speeds;
    std::vector<int> obstacleLinks;
    std::vector<Pair> pairs;
  };

  explicit ArmSweep(const ArmLinkChecker& checker) : body_(&checker.body()) {
    for (double L : body_->shapeLengths())
      pcc_.emplace_back(checker.obstacles(), body_->linkShape(L));
    const std::vector<double>& lengths = body_->shapeLengths();
    scale_ = body_->arm().reach() +
             (lengths.empty() ? 0.0 : *std::max_element(lengths.begin(), lengths.end())) +
             body_->options().linkWidth;
  }

  double floor() const { return kArmMotionFloor * scale_; }
  const ArmBody& body() const { return *body_; }
  std::uint64_t placed() const { return placed_.load(std::memory_order_relaxed); }

  /// The pairs among `links` that the checker checks (ArmLinkChecker::checkPlaced), less those
  /// of one rigid group: group[i] == group[k] != 1 (0: fixed, 1: deforming, 2: carried).
  std::vector<Pair> pairs(const std::vector<ArmLink>& links, const std::vector<int>& group) const {
    std::vector<Pair> out;
    if (!body_->options().selfCollision) return out;
    const double c = body_->options().jointClearance;
    for (std::size_t i = 0; i < links.size(); ++i)
      for (std::size_t k = i + 1; k < links.size(); ++k) {
        if (group[i] == group[k] && group[i] != 1) continue;
        Pair p{static_cast<int>(i), static_cast<int>(k), -1, -1};
        if (ArmBody::adjacent(links[i], links[k])) {
          // As linksCollide: only at a revolute joint (one link's node a shared by the other).
          auto sharesJointOf = [](const ArmLink& r, const ArmLink& o) {
            return r.revolute &&
                   std::find(o.nodes.begin(), o.nodes.end(), r.nodes[0]) != o.nodes.end();
          };
          if (sharesJointOf(links[i], links[k]))
            p.joint = p.i;
          else if (sharesJointOf(links[k], links[i]))
            p.joint = p.k;
          else
            continue;  // truss geometry or a rigid mount: never collide
          ArmLink pa[2], pb[2];
          const Point2 j = links[static_cast<std::size_t>(p.joint)].a;
          if (!linkPartsAwayFromJoint(links[i], j, c, pa) ||
              !linkPartsAwayFromJoint(links[k], j, c, pb))
            continue;
        }
        out.push_back(p);
      }
    return out;
  }

  /// The clearance of a placed link (the header): exact when at most `reach`, else >= reach.
  double clearance(const ArmLink& l, double reach) const {
    const std::size_t shape = static_cast<std::size_t>(l.shape);
    const double L = body_->shapeLengths()[shape];
    const double len = std::hypot(l.b.x - l.a.x, l.b.y - l.a.y);
    if (std::fabs(len - L) <= 1e-9 * std::max(1.0, L)) {
      const double c = pcc_[shape].clearance(l.pose.x, l.pose.y, l.pose.theta, reach);
      return c > 0 ? std::max(0.0, c - std::fabs(len - L)) : 0.0;  // the rounding off, 0 stays 0
    }
    if (L > len) throw std::logic_error("ArmMotionValidator: a link is shorter than its shape");
    // The copies of checkLinks: [o_k, o_k + L], o_k = k (len − L) / (n − 1), covering [0, len].
    const int n = static_cast<int>(std::ceil(len / L - 1e-12));
    const double c = std::cos(l.pose.theta), s = std::sin(l.pose.theta);
    double best = kInf;
    for (int k = 0; k < n && best > 0; ++k) {
      const double o = n > 1 ? k * (len - L) / (n - 1) : 0.0;
      best = std::min(
          best, pcc_[shape].clearance(l.pose.x + o * c, l.pose.y + o * s, l.pose.theta, reach));
    }
    return best;
  }

  /// The distance of a pair in a configuration (0: they collide, as linksCollide says).
  double pairDistance(const Pair& p, const std::vector<ArmLink>& links) const {
    const double w = body_->options().linkWidth;
    const ArmLink &a = links[static_cast<std::size_t>(p.i)],
                  &b = links[static_cast<std::size_t>(p.k)];
    if (p.joint < 0) return rectDistance(a, b, w);
    const Point2 j = links[static_cast<std::size_t>(p.joint)].a;
    const double c = body_->options().jointClearance;
    ArmLink pa[2], pb[2];
    const int na = linkPartsAwayFromJoint(a, j, c, pa), nb = linkPartsAwayFromJoint(b, j, c, pb);
    double best = kInf;
    for (int x = 0; x < na; ++x)
      for (int y = 0; y < nb; ++y) best = std::min(best, rectDistance(pa[x], pb[y], w));
    return best;
  }

  /// Proves every configuration of the motion free between its ends `a` (t = 0) and `b`
  /// (t = 1), placed by the caller (the header). `inOrder`: intervals left to right, so that
  /// `lastFree` (optional) gets the end of the longest prefix proven free; otherwise coarse to
  /// fine (a collision is found sooner).
  bool run(const Motion& m, Conf a, Conf b, bool inOrder, std::string* why,
           double* lastFree) const {
    const std::size_t nLinks = a.links.size(), nPairs = m.pairs.size();
    std::deque<Conf> confs;
    auto init = [&](Conf& c) {
      c.clearance.assign(nLinks, kNaN);
      c.pairBound.assign(nPairs, kNaN);
      c.pairExact.assign(nPairs, 0);
    };
    init(a);
    init(b);
    confs.push_back(std::move(a));
    confs.push_back(std::move(b));
    std::vector<double> v(nLinks, 0.0), reach(nLinks, 0.0);
    m.speeds(confs[0], confs[1], v);
    const double fl = floor(), abs = kAbsSlack * scale_;
    // The reach of every clearance: the link's D over the whole motion (never below the floor,
    // so that a free link never reads 0).
    for (std::size_t l = 0; l < nLinks; ++l) reach[l] = std::max(fl, v[l] * (1 + kRelSlack));
    auto clearanceAt = [&](Conf& c, int l) {
      double& x = c.clearance[static_cast<std::size_t>(l)];
      if (std::isnan(x))
        x = clearance(c.links[static_cast<std::size_t>(l)], reach[static_cast<std::size_t>(l)]);
      return x;
    };
    auto boundAt = [&](Conf& c, int p, bool exact) {
      const std::size_t k = static_cast<std::size_t>(p);
      const Pair& pr = m.pairs[k];
      if (std::isnan(c.pairBound[k])) {
        if (pr.joint < 0) {
          c.pairBound[k] =
              circleBound(c.links[static_cast<std::size_t>(pr.i)],
                          c.links[static_cast<std::size_t>(pr.k)], body_->options().linkWidth);
          if (c.pairBound[k] > 0) return c.pairBound[k];
        }
        c.pairBound[k] = pairDistance(pr, c.links);
        c.pairExact[k] = 1;
      } else if (exact && !c.pairExact[k]) {
        c.pairBound[k] = pairDistance(pr, c.links);
        c.pairExact[k] = 1;
      }
      return c.pairBound[k];
    };
    struct Interval {
      std::size_t a, b;
      int depth;
      std::vector<int> links, pairs;  // not yet proven free on [a, b]
    };
    std::vector<int> allPairs(nPairs);
    for (std::size_t p = 0; p < nPairs; ++p) allPairs[p] = static_cast<int>(p);
    std::deque<Interval> work;
    work.push_back({0, 1, 0, m.obstacleLinks, allPairs});
    double certified = 0;
    auto fail = [&](const std::string& what) {
      if (why) *why = what;
      if (lastFree) *lastFree = certified;
      return false;
    };
    auto num = [](double t) { return std::to_string(t); };
    while (!work.empty()) {
      Interval iv;
      if (inOrder) {
        iv = std::move(work.back());
        work.pop_back();
      } else {
        iv = std::move(work.front());
        work.pop_front();
      }
      Conf &A = confs[iv.a], &B = confs[iv.b];
      m.speeds(A, B, v);
      const double dt = B.t - A.t;
      std::vector<int> failL, failP;
      for (int l : iv.links) {
        const double ca = clearanceAt(A, l), cb = clearanceAt(B, l);
        const ArmLink& link = A.links[static_cast<std::size_t>(l)];
        if (ca == 0 || cb == 0)
          return fail("link " + std::to_string(l) + " (module " + std::to_string(link.module) +
                      ") hits an obstacle at t = " + num(ca == 0 ? A.t : B.t));
        const double D = v[static_cast<std::size_t>(l)] * dt;
        if (ca + cb > D * (1 + kRelSlack) + abs) continue;
        if (D <= fl || iv.depth >= kMaxSweepDepth)
          return fail("link " + std::to_string(l) + " (module " + std::to_string(link.module) +
                      ") passes within the floor " + num(fl) +
                      " m of an obstacle near t = " + num(A.t));
        failL.push_back(l);
      }
      for (int p : iv.pairs) {
        const Pair& pr = m.pairs[static_cast<std::size_t>(p)];
        const double D = (pr.speed >= 0 ? pr.speed
                                        : v[static_cast<std::size_t>(pr.i)] +
                                              v[static_cast<std::size_t>(pr.k)]) *
                         dt;
        const double need = D * (1 + kRelSlack) + abs;
        double da = boundAt(A, p, false), db = boundAt(B, p, false);
        if (da + db <= need) {
          da = boundAt(A, p, true);
          db = boundAt(B, p, true);
        }
        const std::string names =
            "links " + std::to_string(pr.i) + " and " + std::to_string(pr.k) + " (modules " +
            std::to_string(A.links[static_cast<std::size_t>(pr.i)].module) + ", " +
            std::to_string(A.links[static_cast<std::size_t>(pr.k)].module) + ")";
        if (da == 0 || db == 0)
          return fail(names + " collide" +
                      (pr.joint >= 0 ? " (folded over each other at their joint)" : "") +
                      " at t = " + num(da == 0 ? A.t : B.t));
        if (da + db > need) continue;
        if (D <= fl || iv.depth >= kMaxSweepDepth)
          return fail(names + " pass within the floor " + num(fl) +
                      " m of each other near t = " + num(A.t));
        failP.push_back(p);
      }
      if (failL.empty() && failP.empty()) {
        certified = std::max(certified, B.t);
        continue;
      }
      Conf mid;
      mid.t = 0.5 * (A.t + B.t);
      m.place(mid.t, mid);
      placed_.fetch_add(1, std::memory_order_relaxed);
      init(mid);
      const std::size_t a = iv.a, b = iv.b, c = confs.size();
      confs.push_back(std::move(mid));  // a deque: A and B stay where they are
      Interval left{a, c, iv.depth + 1, failL, failP},
          right{c, b, iv.depth + 1, std::move(failL), std::move(failP)};
      if (inOrder) {
        work.push_back(std::move(right));
        work.push_back(std::move(left));
      } else {
        work.push_back(std::move(left));
        work.push_back(std::move(right));
      }
    }
    if (why) why->clear();
    if (lastFree) *lastFree = 1;
    return true;
  }

 private:
  const ArmBody* body_;
  std::vector<PlanarCollisionChecker> pcc_;  ///< one per link shape
  double scale_ = 1;
  mutable std::atomic<std::uint64_t> placed_{0};
};

}  // namespace detail

using detail::ArmSweep;

// ---- the lattice validator ----------------------------------------------------------------

ArmMotionValidator::ArmMotionValidator(const ob::SpaceInformationPtr& si,
                                       std::shared_ptr<const ArmLinkChecker> checker,
                                       double resolution)
    : ob::MotionValidator(si),
      space_(armSpaceOf(si)),
      checker_(std::move(checker)),
      resolution_(resolution) {
  if (!checker_) throw std::invalid_argument("ArmMotionValidator: no validity checker");
  if (!(resolution_ > 0)) resolution_ = checker_->body().options().linkWidth;
  if (!std::isfinite(resolution_))
    throw std::invalid_argument("ArmMotionValidator: the resolution must be finite");
  sweep_ = std::make_shared<const ArmSweep>(*checker_);
}

double ArmMotionValidator::floor() const { return sweep_->floor(); }
std::uint64_t ArmMotionValidator::sweepConfigurations() const { return sweep_->placed(); }

double ArmMotionValidator::displacementBound(const Sample& a, const Sample& b, int moving,
                                             double width) {
  if (a.links.size() != b.links.size() || a.frames.size() != b.frames.size() || moving < 0 ||
      static_cast<std::size_t>(moving) + 1 >= a.frames.size())
    throw std::invalid_argument(
        "displacementBound: configurations of different arms or a bad module");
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
    bound = std::max(bound, std::hypot(eb.x - ea.x, eb.y - ea.y) +
                                2 * std::fabs(std::sin(dtheta / 2)) * (r + width / 2));
  }
  return bound;
}

namespace {

// The module a lattice step moves (exactly one, a revolute joint by one stop), or throws.
int stepModule(const ArmStateSpace& space, const std::vector<int>& from, const std::vector<int>& to,
               const char* who) {
  if (from.size() != to.size() || static_cast<int>(from.size()) != space.modules())
    throw std::invalid_argument(std::string(who) + ": configurations of the wrong size");
  int module = -1;
  for (int m = 0; m < space.modules(); ++m)
    if (from[static_cast<std::size_t>(m)] != to[static_cast<std::size_t>(m)]) {
      if (module >= 0)
        throw std::invalid_argument(std::string(who) + ": more than one module changes");
      module = m;
    }
  if (module < 0) throw std::invalid_argument(std::string(who) + ": no module changes");
  if (space.moduleDistance(module, from[static_cast<std::size_t>(module)],
                           to[static_cast<std::size_t>(module)]) != 1)
    throw std::invalid_argument(std::string(who) + ": a revolute joint must change by one stop");
  return module;
}

// 16·Area² of a triangle with sides x, y, z (Heron), bounded below on an interval where each
// side is linear in t: each factor is linear, so at least its smaller end value.
double heronLow(double x0, double y0, double z0, double x1, double y1, double z1) {
  const double f1 = std::min(x0 + y0 + z0, x1 + y1 + z1),
               f2 = std::min(-x0 + y0 + z0, -x1 + y1 + z1);
  const double f3 = std::min(x0 - y0 + z0, x1 - y1 + z1), f4 = std::min(x0 + y0 - z0, x1 + y1 - z1);
  if (!(f1 > 0 && f2 > 0 && f3 > 0 && f4 > 0)) return 0;
  return f1 * f2 * f3 * f4;
}

}  // namespace

std::vector<ArmMotionValidator::Sample> ArmMotionValidator::stepSamples(
    const std::vector<int>& from, const std::vector<int>& to) const {
  const int module = stepModule(*space_, from, to, "stepSamples");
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
    if (depth >= kMaxDepth)
      throw std::logic_error("ArmMotionValidator: a step's motion is not continuous");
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

bool ArmMotionValidator::checkStep(const std::vector<int>& from, const std::vector<int>& to,
                                   std::string* why) const {
  const int module = stepModule(*space_, from, to, "checkStep");
  const ArmBody& body = checker_->body();
  const double w = body.options().linkWidth;
  const int target = to[static_cast<std::size_t>(module)];
  // The segment of the module and its index there.
  std::size_t si = 0;
  int local = module;
  while (local >= body.arm().segments[si].modules()) local -= body.arm().segments[si++].modules();
  const ArmSegment& seg = body.arm().segments[si];
  (void)local;

  ArmSweep::Conf a, b;
  a.t = 0;
  b.t = 1;
  a.links = body.linksBetween(from, module, target, 0, &a.frames);
  b.links = body.linksBetween(from, module, target, 1, &b.frames);
  const std::size_t n = a.links.size();
  const std::size_t jm = static_cast<std::size_t>(module);
  // Groups: 0 fixed, 1 deforming, 2 carried rigidly (the header); rho: the carried links'
  // farthest corner from the point they turn about (o_j, or the end frame's origin).
  std::vector<int> group(n, 0);
  std::vector<double> rho(n, 0.0);
  std::vector<std::array<int, 2>> node(
      n, {{0, 0}});  // module j's link ends: 0 B_L, 1 B_R, 2 T_L, 3 T_R
  ArmSweep::Motion motion;
  motion.place = [&](double t, ArmSweep::Conf& c) {
    c.links = body.linksBetween(from, module, target, t, &c.frames);
  };
  if (seg.type() == ArmSegment::Type::Revolute) {
    const int K = seg.stops();
    const int up = ((target - from[jm]) % K + K) % K;
    const int stops = std::min(up, K - up);
    const double rate = kTwoPi * stops / K;  // |φ̇|
    const Pose2& o = a.frames[jm];           // the joint: fixed during the step
    for (std::size_t l = 0; l < n; ++l) {
      if (a.links[l].module < module) continue;
      group[l] = 2;
      rho[l] = std::max(farthestCorner(a.links[l], w, o.x, o.y),
                        farthestCorner(b.links[l], w, o.x, o.y));
    }
    motion.speeds = [&, rate](const ArmSweep::Conf&, const ArmSweep::Conf&,
                              std::vector<double>& v) {
      for (std::size_t l = 0; l < n; ++l) v[l] = group[l] ? rate * rho[l] : 0.0;
    };
  } else {
    const double s = seg.s();
    const auto qa = seg.vgtLengths(from[jm]), qb = seg.vgtLengths(target);
    auto nodesOf = [&](const std::vector<Pose2>& f) {
      const auto bl = f[jm].apply(0, s / 2), br = f[jm].apply(0, -s / 2);
      const auto tl = f[jm + 1].apply(0, s / 2), tr = f[jm + 1].apply(0, -s / 2);
      return std::array<Point2, 4>{
          {{bl[0], bl[1]}, {br[0], br[1]}, {tl[0], tl[1]}, {tr[0], tr[1]}}};
    };
    const std::array<Point2, 4> nodes = nodesOf(a.frames);
    auto nearest = [&](const Point2& p) {
      int best = 0;
      for (int k = 1; k < 4; ++k)
        if (dist(p, nodes[k].x, nodes[k].y) < dist(p, nodes[best].x, nodes[best].y)) best = k;
      return best;
    };
    const Pose2 &ea = a.frames[jm + 1], &eb = b.frames[jm + 1];
    for (std::size_t l = 0; l < n; ++l) {
      const ArmLink& link = a.links[l];
      if (link.module < module) continue;
      if (link.module == module) {
        node[l] = {{nearest(link.a), nearest(link.b)}};
        const bool fixedA = node[l][0] < 2, fixedB = node[l][1] < 2;
        group[l] = fixedA && fixedB ? 0 : !fixedA && !fixedB ? 2 : 1;
      } else {
        group[l] = 2;
      }
      if (group[l] == 2)
        rho[l] = std::max(farthestCorner(a.links[l], w, ea.x, ea.y),
                          farthestCorner(b.links[l], w, eb.x, eb.y));
    }
    motion.speeds = [&, s, qa, qb](const ArmSweep::Conf& A, const ArmSweep::Conf& B,
                                   std::vector<double>& v) {
      std::array<double, 3> q0{}, q1{}, dq{};
      for (std::size_t k = 0; k < 3; ++k) {
        q0[k] = qa[k] + A.t * (qb[k] - qa[k]);
        q1[k] = qa[k] + B.t * (qb[k] - qa[k]);
        dq[k] = std::fabs(qb[k] - qa[k]);
      }
      // sin γ1 (sides q1, q3 at T_L, opposite s) and sin γ2 (sides q2, s at T_R, opposite q3).
      const double sin1 = std::sqrt(heronLow(s, q0[0], q0[2], s, q1[0], q1[2])) /
                          (2 * std::max(q0[0], q1[0]) * std::max(q0[2], q1[2]));
      const double sin2 =
          std::sqrt(heronLow(q0[1], s, q0[2], q1[1], s, q1[2])) / (2 * std::max(q0[1], q1[1]) * s);
      const double vl = sin1 > 0 ? (dq[0] + dq[2]) / sin1 : kInf;
      const double vr = sin2 > 0 ? (dq[1] + vl) / sin2 : kInf;
      const double vo = 0.5 * (vl + vr), vtheta = (vl + vr) / s;
      const double speed[4] = {0, 0, vl, vr};
      for (std::size_t l = 0; l < n; ++l) {
        if (group[l] == 0) {
          v[l] = 0;
          continue;
        }
        double bound = kInf;
        if (group[l] == 2) bound = vo + vtheta * rho[l];
        if (A.links[l].module == module) {
          const double sa = speed[node[l][0]], sb = speed[node[l][1]];
          const double lenMin =
              std::min(
                  std::hypot(A.links[l].b.x - A.links[l].a.x, A.links[l].b.y - A.links[l].a.y),
                  std::hypot(B.links[l].b.x - B.links[l].a.x, B.links[l].b.y - B.links[l].a.y)) *
              (1 - 1e-12);
          bound = std::min(bound, std::max(sa, sb) + 0.5 * w * (sa + sb) / lenMin);
        }
        v[l] = bound;
      }
    };
  }
  for (std::size_t l = 0; l < n; ++l)
    if (group[l] != 0) motion.obstacleLinks.push_back(static_cast<int>(l));
  motion.pairs = sweep_->pairs(a.links, group);
  return sweep_->run(motion, std::move(a), std::move(b), false, why, nullptr);
}

bool ArmMotionValidator::check(const std::vector<int>& from, const std::vector<int>& to,
                               std::string* why) const {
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
  const std::vector<std::vector<int>> walk =
      space_->walk(space_->toVector(s1), space_->toVector(s2));
  ob::State* tmp = si_->allocState();
  bool ok = true;
  // Through si's validity checker, so the lattice points count as checks and respect bounds.
  for (std::size_t i = 1; ok && i < walk.size(); ++i) {
    space_->fromVector(walk[i], tmp);
    ok = si_->isValid(tmp);
  }
  si_->freeState(tmp);
  for (std::size_t i = 1; ok && i < walk.size(); ++i) ok = checkStep(walk[i - 1], walk[i]);
  detail::countMotion(ok ? valid_ : invalid_);
  return ok;
}

bool ArmMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                     std::pair<ob::State*, double>& lastValid) const {
  const std::vector<std::vector<int>> walk =
      space_->walk(space_->toVector(s1), space_->toVector(s2));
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
  detail::countMotion(failed ? invalid_ : valid_);
  return !failed;
}

// ---- the joint-angle validator ------------------------------------------------------------

ArmJointMotionValidator::ArmJointMotionValidator(const ob::SpaceInformationPtr& si,
                                                 std::shared_ptr<const ArmLinkChecker> checker)
    : ob::MotionValidator(si), checker_(std::move(checker)) {
  space_ = si ? dynamic_cast<const ArmJointStateSpace*>(si->getStateSpace().get()) : nullptr;
  if (!space_)
    throw std::invalid_argument(
        "ArmJointMotionValidator: the state space must be an ArmJointStateSpace");
  if (!checker_ || checker_->body().options().linkWidth != space_->linkWidth())
    throw std::invalid_argument(
        "ArmJointMotionValidator: the checker's link width must be the space's");
  sweep_ = std::make_shared<const ArmSweep>(*checker_);
}

double ArmJointMotionValidator::floor() const { return sweep_->floor(); }
std::uint64_t ArmJointMotionValidator::sweepConfigurations() const { return sweep_->placed(); }

bool ArmJointMotionValidator::check(const std::vector<double>& from, const std::vector<double>& to,
                                    std::string* why, double* lastFree) const {
  const ArmBody& body = checker_->body();
  const double w = body.options().linkWidth;
  ob::State *sa = si_->allocState(), *sb = si_->allocState(), *st = si_->allocState();
  space_->fromVector(from, sa);
  space_->fromVector(to, sb);
  const std::vector<double> fa = space_->toVector(sa), fb = space_->toVector(sb);  // wrapped
  const std::size_t J = fa.size();
  // |δ_i|: the short-way difference, as SO2StateSpace::interpolate turns; L_i the link lengths.
  std::vector<double> rate(J), length(J);
  for (std::size_t i = 0; i < J; ++i) {
    const double d = std::fabs(fb[i] - fa[i]);
    rate[i] = (d <= kPi ? d : kTwoPi - d) * (1 + 1e-12);
  }
  {
    std::size_t i = 0;
    for (const ArmSegment& seg : body.arm().segments)
      for (double L : seg.links()) length[i++] = L;
  }
  auto rhoOf = [&](std::size_t m) { return std::hypot(length[m], w / 2); };
  // Σ_{lo < i ≤ m} |δ_i| (Σ_{k=i}^{m−1} L_k + ρ_m): joints lo+1..m moving link m (the header).
  auto lever = [&](int lo, std::size_t m) {
    double sum = 0, arm = rhoOf(m);
    for (int i = static_cast<int>(m); i > lo; --i) {
      sum += rate[static_cast<std::size_t>(i)] * arm;
      if (i > 0) arm += length[static_cast<std::size_t>(i) - 1];
    }
    return sum;
  };
  ArmSweep::Conf a, b;
  a.t = 0;
  b.t = 1;
  a.links = body.links(space_->posture(fa));
  b.links = body.links(space_->posture(fb));
  const std::size_t n = a.links.size();
  std::vector<double> speed(n);
  for (std::size_t l = 0; l < n; ++l)
    speed[l] = lever(-1, static_cast<std::size_t>(a.links[l].module));
  ArmSweep::Motion motion;
  motion.place = [&](double t, ArmSweep::Conf& c) {
    space_->interpolate(sa, sb, t, st);
    c.links = body.links(space_->posture(space_->toVector(st)));
  };
  motion.speeds = [&](const ArmSweep::Conf&, const ArmSweep::Conf&, std::vector<double>& v) {
    v = speed;
  };
  for (std::size_t l = 0; l < n; ++l) motion.obstacleLinks.push_back(static_cast<int>(l));
  motion.pairs = sweep_->pairs(a.links, std::vector<int>(n, 1));
  for (ArmSweep::Pair& p : motion.pairs) {
    const int mi = a.links[static_cast<std::size_t>(p.i)].module,
              mk = a.links[static_cast<std::size_t>(p.k)].module;
    p.speed =
        mi < mk ? lever(mi, static_cast<std::size_t>(mk)) : lever(mk, static_cast<std::size_t>(mi));
  }
  const bool ok =
      sweep_->run(motion, std::move(a), std::move(b), lastFree != nullptr, why, lastFree);
  si_->freeState(sa);
  si_->freeState(sb);
  si_->freeState(st);
  return ok;
}

bool ArmJointMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = si_->isValid(s2) && check(space_->toVector(s1), space_->toVector(s2));
  detail::countMotion(ok ? valid_ : invalid_);
  return ok;
}

bool ArmJointMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                          std::pair<ob::State*, double>& lastValid) const {
  double lastFree = 0;
  bool ok = check(space_->toVector(s1), space_->toVector(s2), nullptr, &lastFree);
  if (ok && !si_->isValid(s2)) {
    ok = false;
    lastFree = 0;  // the sweep found s2 free where the checker does not (touching): s1
  }
  if (!ok) {
    if (lastValid.first) space_->interpolate(s1, s2, lastFree, lastValid.first);
    lastValid.second = lastFree;
  }
  detail::countMotion(ok ? valid_ : invalid_);
  return ok;
}

}  // namespace dmg
