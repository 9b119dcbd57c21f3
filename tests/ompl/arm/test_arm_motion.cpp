// The continuous motion of discretely actuated arms between lattice states: VGT geometry at
// intermediate actuator lengths, the arm motion validator (a swing through an obstacle between
// two valid states is rejected; the displacement bound holds), and planned paths re-checked
// densely by an exact reference that shares no code with the library (its own kinematics and
// polygon tests, tests/support/arm_reference.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/util/Console.h>

#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_motion_validator.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"
#include "support/arm_reference.hpp"

namespace {

namespace ob = ::ompl::base;
namespace armref = dmg::test::armref;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
// Below the block, reachable from the start without passing it. test_arm_planning.cpp's goal
// behind the block (1.2, 1.0, -0.5) was reached by paths that jumped the arm across the block
// between two lattice states; with the swing checked, DLP does not reach it within a minute and
// RRTConnect only sometimes (see dmg/ompl/arm/arm_motion_validator.hpp).
const dmg::Pose2 kGoal{1.0, -1.3, -0.8};

dmg::Arm vgt() { return dmg::loadArm(kArms + "vgt12.yaml"); }
dmg::Arm revolute() { return dmg::loadArm(kArms + "revolute6.yaml"); }

dmg::Polygon square(double cx, double cy, double half) {
  return dmg::Polygon{{{cx - half, cy - half},
                       {cx + half, cy - half},
                       {cx + half, cy + half},
                       {cx - half, cy + half}},
                      {}};
}

// A bare space + checker + validator for `arm` among `obstacles`.
struct Rig {
  std::shared_ptr<dmg::ArmStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::ArmValidityChecker<std::vector<int>>> checker;
  std::shared_ptr<dmg::ArmMotionValidator> validator;
};

Rig rig(const dmg::Arm& arm, const dmg::PolygonSet& obstacles, double resolution = 0) {
  Rig r;
  r.space = std::make_shared<dmg::ArmStateSpace>(arm);
  r.si = std::make_shared<ob::SpaceInformation>(r.space);
  r.checker =
      std::make_shared<dmg::ArmValidityChecker<std::vector<int>>>(r.si, dmg::normalize(obstacles));
  r.si->setStateValidityChecker(r.checker);
  r.validator = std::make_shared<dmg::ArmMotionValidator>(r.si, r.checker, resolution);
  r.si->setMotionValidator(r.validator);
  r.si->setup();
  return r;
}

std::vector<int> randomStates(const dmg::ArmStateSpace& s, std::mt19937_64& rng) {
  std::vector<int> v(static_cast<std::size_t>(s.modules()));
  for (int m = 0; m < s.modules(); ++m)
    v[static_cast<std::size_t>(m)] = static_cast<int>(rng() % s.statesOf(m));
  return v;
}

// A random lattice step from `from`: one module, a VGT to another state, a revolute joint ±1.
std::vector<int> randomStep(const dmg::ArmStateSpace& s, const std::vector<int>& from,
                            std::mt19937_64& rng) {
  std::vector<int> to = from;
  const int m = static_cast<int>(rng() % s.modules());
  const int K = s.statesOf(m);
  int& v = to[static_cast<std::size_t>(m)];
  v = s.wraps(m) ? (v + (rng() % 2 ? 1 : K - 1)) % K
                 : (v + 1 + static_cast<int>(rng() % (K - 1))) % K;
  return to;
}

// ---- geometry at intermediate lengths ------------------------------------------------------

TEST(ArmSegmentAt, LatticeLengthsReproduceTheStatesExactly) {
  const dmg::ArmSegment seg = vgt().segments[0];
  for (int st = 0; st < 8; ++st) {
    const auto q = seg.vgtLengths(st);
    const dmg::VgtNodes a = seg.vgtNodesAt(q[0], q[1], q[2]), b = seg.vgtNodes(st);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(a.bl[k], b.bl[k], 1e-12);
      EXPECT_NEAR(a.br[k], b.br[k], 1e-12);
      EXPECT_NEAR(a.tl[k], b.tl[k], 1e-12);
      EXPECT_NEAR(a.tr[k], b.tr[k], 1e-12);
    }
    const dmg::Pose2 g = seg.vgtTransformAt(q[0], q[1], q[2]), h = seg.moduleTransform(3, st);
    EXPECT_NEAR(g.x, h.x, 1e-12);
    EXPECT_NEAR(g.y, h.y, 1e-12);
    EXPECT_NEAR(g.theta, h.theta, 1e-12);
  }
  const dmg::ArmSegment rev = revolute().segments[1];
  for (int k : {0, 1, 15, 29, 30, 59}) {
    const dmg::Pose2 g = rev.revoluteTransformAt(2, dmg::kTwoPi * k / 60),
                     h = rev.moduleTransform(2, k);
    EXPECT_NEAR(g.x, h.x, 1e-12);
    EXPECT_NEAR(g.y, h.y, 1e-12);
    EXPECT_NEAR(g.theta, h.theta, 1e-12);
  }
}

TEST(ArmSegmentAt, IntermediateLengthsKeepTheTrussAndImpossibleOnesThrow) {
  const dmg::ArmSegment seg = vgt().segments[0];
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> len(seg.lMin(), seg.lMax());
  auto d = [](const std::array<double, 2>& p, const std::array<double, 2>& q) {
    return std::hypot(p[0] - q[0], p[1] - q[1]);
  };
  for (int i = 0; i < 100; ++i) {
    const double q1 = len(rng), q2 = len(rng), q3 = len(rng);
    const dmg::VgtNodes n = seg.vgtNodesAt(q1, q2, q3);
    EXPECT_NEAR(d(n.bl, n.tl), q1, 1e-12);
    EXPECT_NEAR(d(n.br, n.tr), q2, 1e-12);
    EXPECT_NEAR(d(n.br, n.tl), q3, 1e-12);
    EXPECT_NEAR(d(n.tl, n.tr), seg.s(), 1e-12);
    EXPECT_GT(n.tl[0], 0);
  }
  EXPECT_THROW(seg.vgtNodesAt(0.05, 0.12, 0.05), std::invalid_argument);  // q1 + q3 < s
  EXPECT_THROW(seg.vgtNodesAt(0.12, 0.12, NAN), std::invalid_argument);
  EXPECT_THROW(revolute().segments[0].vgtNodesAt(0.1, 0.1, 0.1), std::logic_error);
}

TEST(ArmBodyBetween, EndsAreTheLatticeLinks) {
  const Rig r = rig(vgt(), {});
  std::mt19937_64 rng(4);
  for (int i = 0; i < 20; ++i) {
    const auto a = randomStates(*r.space, rng), b = randomStep(*r.space, a, rng);
    int m = 0;
    while (a[static_cast<std::size_t>(m)] == b[static_cast<std::size_t>(m)]) ++m;
    const auto& body = r.checker->body();
    const auto l0 = body.linksBetween(a, m, b[static_cast<std::size_t>(m)], 0),
               l1 = body.linksBetween(a, m, b[static_cast<std::size_t>(m)], 1);
    const auto e0 = body.links(a), e1 = body.links(b);
    ASSERT_EQ(l0.size(), e0.size());
    for (std::size_t k = 0; k < e0.size(); ++k) {
      EXPECT_EQ(l0[k].a.x, e0[k].a.x);
      EXPECT_EQ(l0[k].b.y, e0[k].b.y);
      EXPECT_EQ(l1[k].a.x, e1[k].a.x);
      EXPECT_EQ(l1[k].b.y, e1[k].b.y);
      EXPECT_EQ(l1[k].shape, e1[k].shape);
    }
  }
}

// ---- the validator -------------------------------------------------------------------------

// The step of the VGT's base module from all-0 whose tip swings farthest, and its tip halfway.
struct Swing {
  std::vector<int> from, to;
  dmg::Pose2 mid;
};

Swing baseSwing(const Rig& r) {
  Swing s;
  s.from.assign(12, 0);
  double best = -1;
  const dmg::Pose2 tip0 = r.space->arm().forward(s.from);
  for (int st = 1; st < 8; ++st) {
    std::vector<int> to = s.from;
    to[0] = st;
    const dmg::Pose2 tip = r.space->arm().forward(to);
    const double d = std::hypot(tip.x - tip0.x, tip.y - tip0.y);
    if (d > best) {
      best = d;
      s.to = to;
    }
  }
  std::vector<dmg::Pose2> frames;
  (void)r.checker->body().linksBetween(s.from, 0, s.to[0], 0.5, &frames);
  s.mid = frames.back();
  return s;
}

TEST(ArmMotionValidator, RejectsAVgtSwingThroughASmallObstacle) {
  const Rig freeRig = rig(vgt(), {});
  const Swing s = baseSwing(freeRig);
  // The free swing is accepted.
  EXPECT_TRUE(freeRig.validator->check(s.from, s.to));
  const Rig r = rig(vgt(), {square(s.mid.x, s.mid.y, 0.02)});
  std::string why;
  ASSERT_TRUE(r.checker->check(s.from, &why)) << why;
  ASSERT_TRUE(r.checker->check(s.to, &why)) << why;
  // Lattice points only (OMPL's discrete validator over this space) let it through ...
  ob::ScopedState<dmg::ArmStateSpace> a(r.space), b(r.space);
  r.space->fromVector(s.from, a.get());
  r.space->fromVector(s.to, b.get());
  EXPECT_TRUE(ob::DiscreteMotionValidator(r.si).checkMotion(a.get(), b.get()));
  // ... the continuous check does not, in both directions and through OMPL's interface.
  EXPECT_FALSE(r.validator->check(s.from, s.to, &why));
  EXPECT_NE(why.find("obstacle"), std::string::npos) << why;
  EXPECT_FALSE(r.validator->check(s.to, s.from));
  EXPECT_FALSE(r.si->checkMotion(a.get(), b.get()));
  EXPECT_FALSE(r.si->checkMotion(b.get(), a.get()));
}

TEST(ArmMotionValidator, RevoluteSwingAndLastValid) {
  // The straight revolute arm turning its base joint: the tip (1.7 m out) moves 0.18 m per stop.
  const dmg::Arm arm = revolute();
  const double L = 1.7, phi = dmg::kTwoPi * 1.5 / 60;  // halfway through the second stop
  const Rig r = rig(arm, {square(L * std::cos(phi), L * std::sin(phi), 0.01)});
  std::vector<int> from(6, 0), to(6, 0), one(6, 0), two(6, 0);
  to[0] = 3;
  one[0] = 1;
  two[0] = 2;
  for (const auto& v : {from, one, two, to}) EXPECT_TRUE(r.checker->check(v));
  EXPECT_TRUE(r.validator->check(from, one));
  EXPECT_FALSE(r.validator->check(one, two));
  EXPECT_TRUE(r.validator->check(two, to));
  ob::ScopedState<dmg::ArmStateSpace> a(r.space), b(r.space), last(r.space);
  r.space->fromVector(from, a.get());
  r.space->fromVector(to, b.get());
  std::pair<ob::State*, double> lv{last.get(), -1.0};
  EXPECT_FALSE(r.validator->checkMotion(a.get(), b.get(), lv));
  EXPECT_EQ(r.space->toVector(last.get()), one);
  EXPECT_DOUBLE_EQ(lv.second, 1.0 / 3.0);
  // A valid motion leaves lastValid alone.
  std::pair<ob::State*, double> untouched{nullptr, -1.0};
  r.space->fromVector(one, b.get());
  EXPECT_TRUE(r.validator->checkMotion(a.get(), b.get(), untouched));
  EXPECT_EQ(untouched.second, -1.0);
}

// The largest displacement of sampled link points (u along, v across) from configuration a to b.
double measuredDisplacement(const std::vector<dmg::ArmLink>& a, const std::vector<dmg::ArmLink>& b,
                            double w) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (double u : {0.0, 0.25, 0.5, 0.75, 1.0})
      for (double v : {-w / 2, 0.0, w / 2}) {
        auto point = [&](const dmg::ArmLink& l) {
          const double c = std::cos(l.pose.theta), s = std::sin(l.pose.theta);
          return std::array<double, 2>{l.a.x + u * (l.b.x - l.a.x) - v * s,
                                       l.a.y + u * (l.b.y - l.a.y) + v * c};
        };
        const auto p = point(a[i]), q = point(b[i]);
        worst = std::max(worst, std::hypot(p[0] - q[0], p[1] - q[1]));
      }
  return worst;
}

void expectBoundHolds(const dmg::Arm& arm, unsigned seed) {
  const Rig r = rig(arm, {});
  const double w = r.checker->body().options().linkWidth, res = r.validator->resolution();
  EXPECT_EQ(res, w);
  std::mt19937_64 rng(seed);
  double worstRatio = 0, worstArc = 0;
  std::size_t samples = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const auto from = randomStates(*r.space, rng), to = randomStep(*r.space, from, rng);
    int m = 0;
    while (from[static_cast<std::size_t>(m)] == to[static_cast<std::size_t>(m)]) ++m;
    const auto steps = r.validator->stepSamples(from, to);
    ASSERT_GE(steps.size(), 2u);
    EXPECT_EQ(steps.front().t, 0.0);
    EXPECT_EQ(steps.back().t, 1.0);
    samples += steps.size();
    for (std::size_t i = 1; i < steps.size(); ++i) {
      ASSERT_LT(steps[i - 1].t, steps[i].t);
      const double bound = dmg::ArmMotionValidator::displacementBound(steps[i - 1], steps[i], m, w);
      const double actual = measuredDisplacement(steps[i - 1].links, steps[i].links, w);
      EXPECT_LE(bound, res);
      EXPECT_LE(actual, bound + 1e-12) << "trial " << trial << " sample " << i;
      worstRatio = std::max(worstRatio, actual / res);
      // Between the two: the motion stays within the resolution of the earlier one too (the
      // chord bound is a bound on the arc for these smooth swings, up to curvature).
      for (double f : {0.25, 0.5, 0.75}) {
        const double t = steps[i - 1].t + f * (steps[i].t - steps[i - 1].t);
        const auto mid =
            r.checker->body().linksBetween(from, m, to[static_cast<std::size_t>(m)], t);
        worstArc = std::max(worstArc, measuredDisplacement(steps[i - 1].links, mid, w) / res);
      }
    }
  }
  EXPECT_LE(worstArc, 1.01);
  EXPECT_GT(worstRatio, 0.3);  // the subdivision is not wastefully fine
  std::printf(
      "%s: %zu samples in 60 steps, worst measured displacement %.3f x resolution (within a "
      "chord %.3f x)\n",
      arm.name.c_str(), samples, worstRatio, worstArc);
}

TEST(ArmMotionValidator, DisplacementBoundHoldsOnRandomStepsVgt) { expectBoundHolds(vgt(), 21); }
TEST(ArmMotionValidator, DisplacementBoundHoldsOnRandomStepsRevolute) {
  expectBoundHolds(revolute(), 22);
}

// ---- planned paths, re-checked densely -----------------------------------------------------

// The VGT links at a configuration between `from` and `to` (one module differing): actuator
// lengths interpolated linearly, placed and checked by the exact reference that shares no
// code with the library (tests/support/arm_reference.hpp: its own reading of vgt12.yaml and
// obstacles.yaml, its own kinematics and polygon tests).
std::vector<std::array<double, 3>> refLengths(const armref::VgtArm& arm,
                                              const std::vector<int>& from,
                                              const std::vector<int>& to, double t) {
  std::vector<std::array<double, 3>> q = arm.lengthsOf(from);
  const std::vector<std::array<double, 3>> qb = arm.lengthsOf(to);
  for (std::size_t j = 0; j < q.size(); ++j)
    for (int k = 0; k < 3; ++k) q[j][k] = (1 - t) * q[j][k] + t * qb[j][k];
  return q;
}

// Every step of the dense path at 1/10 of the resolution: the largest node displacement between
// consecutive re-checked configurations is at most resolution / 10 (doubling the split until it
// is), each configuration checked with polygon intersection against the map and itself.
// Returns the first collision found ("" when none).
// The lattice setup's motion validator, an ArmMotionValidator.
const dmg::ArmMotionValidator& swing(const dmg::ArmPlanningContext<dmg::ArmStateSpace>& c) {
  return dynamic_cast<const dmg::ArmMotionValidator&>(*c.motionValidator);
}

std::string denseRecheck(const dmg::ArmPlanningContext<dmg::ArmStateSpace>& c,
                         const dmg::ArmPlanOutcome<std::vector<int>>& out,
                         std::size_t* count = nullptr) {
  const double w = c.options.linkWidth, fine = swing(c).resolution() / 10;
  const armref::VgtArm arm(kArms + "vgt12.yaml");
  const std::vector<armref::Ring> obstacles = armref::readObstacles(kArms + "obstacles.yaml");
  std::size_t configurations = 0;
  for (std::size_t i = 1; i < out.dense.size(); ++i) {
    const auto& a = out.dense[i - 1];
    const auto& b = out.dense[i];
    std::vector<std::vector<armref::Link>> placed;
    for (int n = 8;; n *= 2) {
      placed.clear();
      double worst = 0;
      for (int k = 0; k <= n; ++k) {
        placed.push_back(arm.links(refLengths(arm, a, b, static_cast<double>(k) / n), w));
        if (k > 0)
          for (std::size_t l = 0; l < placed[k].size(); ++l) {
            const armref::Link &p = placed[k][l], &q = placed[k - 1][l];
            worst = std::max({worst, std::hypot(p.a.x - q.a.x, p.a.y - q.a.y),
                              std::hypot(p.b.x - q.b.x, p.b.y - q.b.y)});
          }
      }
      if (worst <= fine || n >= (1 << 16)) break;
    }
    for (std::size_t k = 0; k < placed.size(); ++k) {
      ++configurations;
      const armref::Verdict v = arm.check(
          refLengths(arm, a, b, static_cast<double>(k) / (placed.size() - 1)), obstacles, w);
      const std::string at = out.planner + " step " + std::to_string(i) + ": ";
      if (v.obstacle) return at + "a link hits an obstacle";
      if (v.self) return at + "two links collide";
    }
  }
  if (count) *count = configurations;
  return "";
}

void expectDenseRecheck(const dmg::ArmPlanningContext<dmg::ArmStateSpace>& c,
                        const dmg::ArmPlanOutcome<std::vector<int>>& out) {
  ASSERT_TRUE(out.solved) << out.planner;
  for (std::size_t i = 1; i < out.dense.size(); ++i)
    EXPECT_TRUE(swing(c).check(out.dense[i - 1], out.dense[i])) << out.planner << " step " << i;
  std::size_t n = 0;
  EXPECT_EQ(denseRecheck(c, out, &n), "");
  std::printf("%s: %zu lattice steps re-checked at %zu configurations\n", out.planner.c_str(),
              out.dense.size() - 1, n);
}

std::shared_ptr<const dmg::DensityIkSampler> vgtSampler() {
  static const auto sampler = [] {
    dmg::IkOptions o;
    o.cachePath = std::string(DMG_BINARY_DIR) + "/test_arm_motion_vgt12.tails";
    o.progress = false;
    return std::make_shared<const dmg::DensityIkSampler>(vgt(), o);
  }();
  return sampler;
}

dmg::ArmPlanningContext<dmg::ArmStateSpace> vgtContext() {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
      vgt(), dmg::loadWorld(kArms + "obstacles.yaml"), std::vector<int>(12, 0), kGoal, {},
      vgtSampler());
}

// The reference of the dense re-check is itself held against the library's checker on random
// lattice states of vgt12 among the bundled obstacles: the same answer on every one, each kind
// of answer occurring (so the re-check's "no collision" is a statement about the same bodies).
TEST(ArmMotionPlanning, TheDenseRecheckReferenceAgreesWithTheChecker) {
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  const armref::VgtArm arm(kArms + "vgt12.yaml");
  const std::vector<armref::Ring> obstacles = armref::readObstacles(kArms + "obstacles.yaml");
  std::mt19937_64 rng(29);
  int valid = 0, obstacle = 0, self = 0, differ = 0;
  for (int t = 0; t < 20000; ++t) {
    // Half uniform (self-collision is rare there: 4 in 10^4), half curled: every module in
    // one state, a quarter of them redrawn, so that the arm winds into itself.
    std::vector<int> q = randomStates(*c.space, rng);
    if (t % 2) {
      const int k = static_cast<int>(rng() % 8);
      for (int& m : q)
        if (rng() % 4) m = k;
    }
    const armref::Verdict v = arm.check(arm.lengthsOf(q), obstacles, c.options.linkWidth);
    differ += v.valid() != c.checker->check(q);
    valid += v.valid();
    obstacle += v.obstacle;
    self += !v.obstacle && v.self;
  }
  std::printf(
      "20000 vgt12 lattice states, half curled (reference): %d valid, %d hit obstacles, %d "
      "self-collide only; %d differ\n",
      valid, obstacle, self, differ);
  EXPECT_EQ(differ, 0);
  EXPECT_GT(valid, 1000);
  EXPECT_GT(obstacle, 100);
  EXPECT_GT(self, 100);
}

TEST(ArmMotionPlanning, TheSetupInstallsTheValidator) {
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  EXPECT_EQ(c.setup->getSpaceInformation()->getMotionValidator().get(), c.motionValidator.get());
  EXPECT_EQ(swing(c).resolution(), c.options.linkWidth);
}

TEST(ArmMotionPlanning, DlpPathPassesADenseRecheck) {
  dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  expectDenseRecheck(c, dmg::solveArmPlan(c, "dlp", 60.0));
}

TEST(ArmMotionPlanning, RrtConnectPathPassesADenseRecheck) {
  dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  expectDenseRecheck(c, dmg::solveArmPlan(c, "rrtconnect", 60.0));
}

// The re-check sees the gap this validator closes: with lattice points only (OMPL's discrete
// validator), DLP's path to the goal behind the block jumps the arm across it.
TEST(ArmMotionPlanning, LatticeOnlyPathsFailTheDenseRecheck) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  dmg::ArmPlanningContext<dmg::ArmStateSpace> c = dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
      vgt(), dmg::loadWorld(kArms + "obstacles.yaml"), std::vector<int>(12, 0),
      dmg::Pose2{1.2, 1.0, -0.5}, {}, vgtSampler());
  const ob::SpaceInformationPtr si = c.setup->getSpaceInformation();
  si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  const dmg::ArmPlanOutcome<std::vector<int>> out = dmg::solveArmPlan(c, "dlp", 20.0);
  ASSERT_TRUE(out.solved);
  const std::string hit = denseRecheck(c, out);
  EXPECT_NE(hit, "");
  std::printf("lattice-only DLP path: %s\n", hit.c_str());
}

}  // namespace
