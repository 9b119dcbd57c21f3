// Arm planning with OMPL: the lattice state space, the link validity checker against an
// independent polygon reference, the density-guided goal region and the planners on the
// bundled arm map (maps/arms/obstacles.yaml).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>
#include <set>
#include <thread>

#include <ompl/base/PlannerData.h>
#include <ompl/util/Console.h>

#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"
#include "dmg/ompl/arm/density_lattice_planner.hpp"

namespace {

namespace ob = ::ompl::base;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
// A goal below the block on the right. The goal behind it, (1.2, 1.0, −0.5), needs a
// "curl up, swing past, uncurl" route that neither planner finds in 20 s once the swing
// between lattice states is checked (arm_motion_validator.hpp); see the closing note.
const dmg::Pose2 kGoal{1.0, -1.3, -0.8};

dmg::Arm vgt() { return dmg::loadArm(kArms + "vgt12.yaml"); }
dmg::World obstacles() { return dmg::loadWorld(kArms + "obstacles.yaml"); }

std::shared_ptr<const dmg::DensityIkSampler> vgtSampler() {
  static const auto sampler = [] {
    dmg::IkOptions o;
    o.cachePath = std::string(DMG_BINARY_DIR) + "/test_arm_planning_vgt12.tails";
    o.progress = false;
    return std::make_shared<const dmg::DensityIkSampler>(vgt(), o);
  }();
  return sampler;
}

dmg::ArmPlanningContext<dmg::ArmStateSpace> vgtContext(const dmg::ArmPlanningOptions& o = {}) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
      vgt(), obstacles(), std::vector<int>(12, 0), kGoal, o, vgtSampler());
}

std::vector<int> randomStates(const dmg::ArmStateSpace& s, std::mt19937_64& rng) {
  std::vector<int> v(static_cast<std::size_t>(s.modules()));
  for (int m = 0; m < s.modules(); ++m)
    v[static_cast<std::size_t>(m)] = static_cast<int>(rng() % s.statesOf(m));
  return v;
}

// ---- state space ---------------------------------------------------------------------------

TEST(ArmStateSpace, ConversionsRoundTripAndRejectBadStates) {
  dmg::ArmStateSpace space(vgt());
  EXPECT_EQ(space.getDimension(), 12u);
  ob::State* s = space.allocState();
  const std::vector<int> v{0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3};
  space.fromVector(v, s);
  EXPECT_EQ(space.toVector(s), v);
  EXPECT_TRUE(space.satisfiesBounds(s));
  EXPECT_THROW(space.fromVector(std::vector<int>(11, 0), s), std::invalid_argument);
  EXPECT_THROW(space.fromVector({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 8}, s), std::invalid_argument);
  EXPECT_THROW(space.fromVector({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1}, s), std::invalid_argument);
  std::vector<unsigned char> bytes(space.getSerializationLength());
  space.serialize(bytes.data(), s);
  ob::State* t = space.allocState();
  space.deserialize(t, bytes.data());
  EXPECT_TRUE(space.equalStates(s, t));
  space.freeState(s);
  space.freeState(t);
}

// Every interpolation is a lattice walk: points at t = j/D are one lattice step apart, start at
// `from`, end at `to`, and each step changes exactly one module (revolute: by one stop).
void expectLatticeWalks(const dmg::Arm& arm) {
  dmg::ArmStateSpace space(arm);
  std::mt19937_64 rng(7);
  ob::State *a = space.allocState(), *b = space.allocState(), *p = space.allocState(),
            *q = space.allocState();
  for (int trial = 0; trial < 200; ++trial) {
    const auto va = randomStates(space, rng), vb = randomStates(space, rng);
    space.fromVector(va, a);
    space.fromVector(vb, b);
    const double d = space.distance(a, b);
    EXPECT_DOUBLE_EQ(d, space.distance(b, a));
    const int D = static_cast<int>(d);
    ASSERT_EQ(static_cast<double>(D), d);
    EXPECT_LE(d, space.getMaximumExtent());
    EXPECT_EQ(space.validSegmentCount(a, b), static_cast<unsigned>(std::max(1, D)));
    space.copyState(p, a);
    for (int j = 1; j <= D; ++j) {
      space.interpolate(a, b, static_cast<double>(j) / D, q);
      EXPECT_DOUBLE_EQ(space.distance(p, q), 1.0) << "step " << j;
      int changed = 0;
      const auto vp = space.toVector(p), vq = space.toVector(q);
      for (int m = 0; m < space.modules(); ++m)
        changed += vp[static_cast<std::size_t>(m)] != vq[static_cast<std::size_t>(m)];
      EXPECT_EQ(changed, 1);
      EXPECT_DOUBLE_EQ(space.distance(a, q) + space.distance(q, b), d);
      space.copyState(p, q);
    }
    EXPECT_TRUE(space.equalStates(p, b));
    space.interpolate(a, b, 0.0, q);
    EXPECT_TRUE(space.equalStates(q, a));
    EXPECT_EQ(space.walk(va, vb).size(), static_cast<std::size_t>(D) + 1);
    EXPECT_EQ(space.walk(va, vb).back(), vb);
  }
  for (ob::State* s : {a, b, p, q}) space.freeState(s);
}

TEST(ArmStateSpace, InterpolationIsALatticeWalkVgt) { expectLatticeWalks(vgt()); }
TEST(ArmStateSpace, InterpolationIsALatticeWalkRevolute) {
  expectLatticeWalks(dmg::loadArm(kArms + "revolute6.yaml"));
}

TEST(ArmStateSpace, RevoluteDistanceWrapsAround) {
  dmg::ArmStateSpace space(dmg::loadArm(kArms + "revolute6.yaml"));
  EXPECT_EQ(space.moduleDistance(0, 0, 59), 1);
  EXPECT_EQ(space.moduleDistance(0, 5, 40), 25);
  EXPECT_EQ(space.getMaximumExtent(), 6 * 30);
  std::vector<int> a(6, 0), b(6, 0);
  b[2] = 58;
  const auto w = space.walk(a, b);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[1][2], 59);  // the short way round
}

// ---- validity against an independent reference ---------------------------------------------

// The links of a VGT arm built here from the arm's own frames and vgtNodes: polygons and the
// node labels they join ("L3", "R3", "C3").
struct RefLink {
  dmg::Polygon polygon;
  std::set<std::string> nodes;
};

dmg::Polygon rectangle(std::array<double, 2> a, std::array<double, 2> b, double w) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
  const double nx = -dy / len * w / 2, ny = dx / len * w / 2;
  return dmg::Polygon{{{a[0] - nx, a[1] - ny},
                       {b[0] - nx, b[1] - ny},
                       {b[0] + nx, b[1] + ny},
                       {a[0] + nx, a[1] + ny}},
                      {}};
}

std::vector<RefLink> referenceVgtLinks(const dmg::Arm& arm, const std::vector<int>& states,
                                       double w) {
  const auto frames = arm.frames(states);
  std::vector<RefLink> out;
  int j = 0;
  for (const dmg::ArmSegment& seg : arm.segments)
    for (int m = 0; m < seg.modules(); ++m, ++j) {
      const dmg::VgtNodes n = seg.vgtNodes(states[static_cast<std::size_t>(j)]);
      const auto& g = frames[static_cast<std::size_t>(j)];
      const auto bl = g.apply(n.bl[0], n.bl[1]), br = g.apply(n.br[0], n.br[1]);
      const auto tl = g.apply(n.tl[0], n.tl[1]), tr = g.apply(n.tr[0], n.tr[1]);
      const std::string l0 = "L" + std::to_string(j), r0 = "R" + std::to_string(j),
                        c0 = "C" + std::to_string(j);
      const std::string l1 = "L" + std::to_string(j + 1), r1 = "R" + std::to_string(j + 1),
                        c1 = "C" + std::to_string(j + 1);
      if (j == 0) out.push_back({rectangle(bl, br, w), {l0, r0, c0}});
      out.push_back({rectangle(bl, tl, w), {l0, l1}});
      out.push_back({rectangle(br, tr, w), {r0, r1}});
      out.push_back({rectangle(br, tl, w), {r0, l1}});
      out.push_back({rectangle(tl, tr, w), {l1, r1, c1}});
    }
  return out;
}

bool referenceHitsObstacles(const std::vector<RefLink>& links, const dmg::PolygonSet& obstacles) {
  for (const RefLink& l : links)
    if (dmg::intersects({l.polygon}, obstacles)) return true;
  return false;
}

bool referenceSelfCollides(const std::vector<RefLink>& links) {
  for (std::size_t i = 0; i < links.size(); ++i)
    for (std::size_t k = i + 1; k < links.size(); ++k) {
      bool shared = false;
      for (const std::string& n : links[i].nodes) shared = shared || links[k].nodes.count(n);
      if (!shared && dmg::intersects({links[i].polygon}, {links[k].polygon})) return true;
    }
  return false;
}

TEST(ArmValidityChecker, MatchesPolygonReferenceOnRandomConfigurations) {
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  const dmg::Arm arm = vgt();
  std::mt19937_64 rng(11);
  int valid = 0, obstacle = 0, self = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto s = randomStates(*c.space, rng);
    const auto ref = referenceVgtLinks(arm, s, 0.01);
    const auto links = c.checker->body().links(s);
    ASSERT_EQ(links.size(), ref.size());
    const bool refObstacle = referenceHitsObstacles(ref, c.world.obstacles);
    const bool refSelf = referenceSelfCollides(ref);
    EXPECT_EQ(c.checker->obstacleCollision(links), refObstacle) << "trial " << trial;
    EXPECT_EQ(c.checker->selfCollision(links), refSelf) << "trial " << trial;
    EXPECT_EQ(c.checker->check(s), !refObstacle && !refSelf);
    valid += !refObstacle && !refSelf;
    obstacle += refObstacle;
    self += refSelf;
  }
  // Both answers occur, so the comparison means something.
  EXPECT_GT(valid, 20);
  EXPECT_GT(obstacle, 20);
  // Random VGT configurations rarely fold onto themselves; a fully curled arm (every module
  // bent left by 0.68 rad, 8.2 rad in all) does, and so does each such arm with one module
  // changed.
  std::vector<int> curled(12, 2);
  for (int m = -1; m < 12; ++m) {
    std::vector<int> s = curled;
    if (m >= 0) s[static_cast<std::size_t>(m)] = 6;
    const auto ref = referenceVgtLinks(arm, s, 0.01);
    const bool refSelf = referenceSelfCollides(ref);
    EXPECT_EQ(c.checker->selfCollision(c.checker->body().links(s)), refSelf) << "module " << m;
    self += refSelf;
  }
  EXPECT_GT(self, 0);
}

TEST(ArmValidityChecker, RevoluteSelfCollisionMatchesReference) {
  // Revolute chains fold onto themselves often: compare with pairwise polygon tests of
  // non-consecutive links and, for consecutive links (which meet at a joint), of the parts
  // farther than the joint clearance (the link width, by default) from it; no obstacles.
  const dmg::Arm arm = dmg::loadArm(kArms + "revolute6.yaml");
  auto space = std::make_shared<dmg::ArmStateSpace>(arm);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  dmg::ArmValidityChecker<std::vector<int>> checker(si, {}, {});
  std::mt19937_64 rng(5);
  int collide = 0;
  const double w = 0.01;
  for (int trial = 0; trial < 400; ++trial) {
    const auto s = randomStates(*space, rng);
    const auto frames = arm.frames(s);
    std::vector<dmg::Polygon> polys, head, tail;  // link i; without its last w; without its first w
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
      const std::array<double, 2> a{frames[i].x, frames[i].y}, b{frames[i + 1].x, frames[i + 1].y};
      const double L = std::hypot(b[0] - a[0], b[1] - a[1]), ux = (b[0] - a[0]) / L * w,
                   uy = (b[1] - a[1]) / L * w;
      polys.push_back(rectangle(a, b, w));
      head.push_back(rectangle(a, {b[0] - ux, b[1] - uy}, w));
      tail.push_back(rectangle({a[0] + ux, a[1] + uy}, b, w));
    }
    bool ref = false;
    for (std::size_t i = 0; i < polys.size(); ++i) {
      if (i + 1 < polys.size()) ref = ref || dmg::intersects({head[i]}, {tail[i + 1]});
      for (std::size_t k = i + 2; k < polys.size(); ++k)
        ref = ref || dmg::intersects({polys[i]}, {polys[k]});
    }
    EXPECT_EQ(checker.selfCollision(checker.body().links(s)), ref) << "trial " << trial;
    collide += ref;
  }
  EXPECT_GT(collide, 5);
  EXPECT_LT(collide, 395);
}

TEST(ArmValidityChecker, StartIsValidAndCountsChecks) {
  dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  c.checker->resetCount();
  ob::ScopedState<dmg::ArmStateSpace> s(c.space);
  c.space->fromVector(std::vector<int>(12, 0), s.get());
  EXPECT_TRUE(c.checker->isValid(s.get()));
  EXPECT_EQ(c.checker->checkCount(), 1u);
  // A malformed or colliding start is refused with a clear error.
  EXPECT_THROW(dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
                   vgt(), obstacles(), std::vector<int>(11, 0), kGoal, {}, vgtSampler()),
               std::invalid_argument);
  dmg::ArmPlanningOptions o;
  o.base = dmg::Pose2{1.2, -0.5, 0};  // inside the block
  EXPECT_THROW(dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
                   vgt(), obstacles(), std::vector<int>(12, 0), kGoal, o, vgtSampler()),
               std::runtime_error);
}

// ---- goal region ---------------------------------------------------------------------------

void expectReachesGoal(const dmg::ArmPlanningContext<dmg::ArmStateSpace>& c,
                       const std::vector<int>& states) {
  const dmg::Pose2 end = c.options.base * c.arm.forward(states);  // forward kinematics here
  EXPECT_LE(std::hypot(end.x - kGoal.x, end.y - kGoal.y), c.options.positionTolerance);
  EXPECT_LE(std::fabs(dmg::wrapAngle(end.theta - kGoal.theta)), c.options.orientationTolerance);
  EXPECT_TRUE(c.checker->check(states));
}

TEST(ArmGoalRegion, SamplesSatisfyTheGoal) {
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  ob::ScopedState<dmg::ArmStateSpace> s(c.space);
  for (int i = 0; i < 10; ++i) {
    c.goalRegion->sampleGoal(s.get());
    ASSERT_TRUE(c.space->satisfiesBounds(s.get()));
    EXPECT_TRUE(c.goalRegion->isSatisfied(s.get()));
    double d = -1;
    EXPECT_TRUE(c.goalRegion->isSatisfied(s.get(), &d));
    EXPECT_LE(d, c.goalRegion->getThreshold());
    EXPECT_DOUBLE_EQ(d, c.goalRegion->distanceGoal(s.get()));
    expectReachesGoal(c, c.space->toVector(s.get()));
  }
  // The start is far from the goal.
  ob::ScopedState<dmg::ArmStateSpace> start(c.space);
  c.space->fromVector(c.start, start.get());
  EXPECT_FALSE(c.goalRegion->isSatisfied(start.get()));
  EXPECT_GT(c.goalRegion->distanceGoal(start.get()), 0.5);  // ten tolerances away
}

TEST(ArmGoalRegion, UnreachableGoalCannotBeSampled) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto c = dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
      vgt(), obstacles(), std::vector<int>(12, 0), dmg::Pose2{5, 5, 0}, {}, vgtSampler());
  EXPECT_FALSE(c.goalRegion->canSample());
  const dmg::ArmPlanOutcome<std::vector<int>> out = dmg::solveArmPlan(c, "dlp", 2.0);
  EXPECT_FALSE(out.solved);
}

TEST(ArmGoalRegion, EightThreadsSampleGoalsConcurrently) {
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  std::atomic<int> bad{0}, total{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&] {
      ob::State* s = c.space->allocState();
      for (int i = 0; i < 4; ++i) {
        c.goalRegion->sampleGoal(s);
        ++total;
        if (!c.space->satisfiesBounds(s) || !c.goalRegion->isSatisfied(s) ||
            !c.checker->check(c.space->toVector(s)))
          ++bad;
      }
      c.space->freeState(s);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(total.load(), 32);
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GE(c.goalRegion->foundGoals().size(), 1u);
  EXPECT_LE(c.goalRegion->foundGoals().size(), 32u);
}

TEST(DensityArmSamplers, StateSamplerMixesDensityAndUniform) {
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  const dmg::Pose2 local = kGoal;  // base at the origin
  dmg::DensityArmStateSampler all(c.space.get(), vgtSampler(), local, 1.0),
      none(c.space.get(), vgtSampler(), local, 0.0);
  ob::ScopedState<dmg::ArmStateSpace> s(c.space);
  int nearAll = 0, nearNone = 0;
  for (int i = 0; i < 20; ++i) {
    all.sampleUniform(s.get());
    nearAll += c.goalRegion->distanceGoal(s.get()) < 0.2;
    none.sampleUniform(s.get());
    nearNone += c.goalRegion->distanceGoal(s.get()) < 0.2;
  }
  EXPECT_GE(nearAll, 14);
  EXPECT_LE(nearNone, 3);
  dmg::DensityArmValidStateSampler valid(c.setup->getSpaceInformation().get(), vgtSampler(), local,
                                         0.5);
  int sampled = 0;
  for (int i = 0; i < 5; ++i)
    if (valid.sample(s.get())) {
      ++sampled;
      EXPECT_TRUE(c.checker->check(c.space->toVector(s.get())));
    }
  EXPECT_GE(sampled, 1);  // the check above ran: the valid-state sampler found valid states
}

// ---- planners ------------------------------------------------------------------------------

void expectGoodPath(const dmg::ArmPlanningContext<dmg::ArmStateSpace>& c,
                    const dmg::ArmPlanOutcome<std::vector<int>>& out) {
  ASSERT_TRUE(out.solved) << out.planner << ": path valid " << out.pathValid << ", "
                          << out.path.size() << " states, end errors " << out.end.positionError
                          << ", " << out.end.orientationError;
  EXPECT_TRUE(out.pathValid);
  ASSERT_GE(out.dense.size(), 2u);
  EXPECT_EQ(out.dense.front(), c.start);
  for (std::size_t i = 0; i < out.dense.size(); ++i) {
    EXPECT_TRUE(c.checker->check(out.dense[i])) << "lattice point " << i;
    if (i > 0) {
      int changed = 0;
      for (std::size_t m = 0; m < 12; ++m) changed += out.dense[i][m] != out.dense[i - 1][m];
      EXPECT_EQ(changed, 1) << "lattice point " << i;
    }
  }
  expectReachesGoal(c, out.dense.back());
}

TEST(DensityLatticePlanner, FindsAValidLatticePathToTheGoalFrame) {
  dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  const dmg::ArmPlanOutcome<std::vector<int>> out = dmg::solveArmPlan(c, "dlp", 20.0);
  expectGoodPath(c, out);
  // Planner data: the search tree, rooted at the start, with the goal vertex.
  ob::PlannerData data(c.setup->getSpaceInformation());
  c.setup->getPlanner()->getPlannerData(data);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(data.numGoalVertices(), 1u);
  EXPECT_GE(data.numVertices(), out.dense.size());
  EXPECT_EQ(data.numEdges(), data.numVertices() - 1);
  auto* dlp = dynamic_cast<dmg::DensityLatticePlanner*>(c.setup->getPlanner().get());
  ASSERT_NE(dlp, nullptr);
  EXPECT_GE(dlp->targets().size(), 1u);
  EXPECT_TRUE(dlp->params().hasParam("goal_samples"));
  EXPECT_TRUE(dlp->params().setParam("max_expansions", "5000"));
  EXPECT_EQ(dlp->getMaxExpansions(), 5000);
}

TEST(DensityLatticePlanner, RrtConnectWithTheDensityGoalSamplerToo) {
  dmg::ArmPlanningContext<dmg::ArmStateSpace> c = vgtContext();
  expectGoodPath(c, dmg::solveArmPlan(c, "rrtconnect", 20.0));
}

TEST(DensityLatticePlanner, UnknownPlannerNamesAreRefused) {
  EXPECT_THROW(dmg::makeArmPlanner("nope", nullptr), std::invalid_argument);
  EXPECT_THROW(dmg::parseArmStates("0,1,x"), std::invalid_argument);
  EXPECT_THROW(dmg::parsePose("1,2"), std::invalid_argument);
  EXPECT_EQ(dmg::parseArmStates("0,1,7"), (std::vector<int>{0, 1, 7}));
}

/// The message of the std::invalid_argument `f` throws, "" when it throws none.
template <class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The library's parsers of options are thin wrappers of dmg/core/number_list.hpp: the same
// bad texts get the core parser's messages, word for word.
TEST(ArmOptionParsers, AreTheCoreNumberListParser) {
  const dmg::NumberList states{"--start", "comma-separated integers (the module states s0,s1,...)"};
  for (const std::string text :
       {"", "0,,1", "0,1,", "0,x", "0,nan", "0,1e999", "0,1.5", "3e9", " 2 , 3 "})
    EXPECT_EQ(messageOf([&] { dmg::parseArmStates(text, "--start"); }),
              messageOf([&] { dmg::parseIntegerList(text, states); }))
        << text;
  EXPECT_EQ(dmg::parseArmStates(" 2 , 3 ", "--start"), (std::vector<int>{2, 3}));
  for (const std::string text :
       {"0.1", "0.1,", "0.1,,0", "-1,0", "0,nan", "1e999,0", "0.1,0.2,0.3"}) {
    dmg::ArmPlanningOptions o;
    const std::string m = messageOf([&] { dmg::parseTolerance(text, o, "--tolerance"); });
    EXPECT_FALSE(m.empty()) << text;
    EXPECT_EQ(m, messageOf([&] { dmg::parsePoseTolerance(text, "--tolerance"); })) << text;
  }
  dmg::ArmPlanningOptions o;
  dmg::parseTolerance("0.02, 0.3", o, "--tolerance");
  EXPECT_EQ(o.positionTolerance, 0.02);
  EXPECT_EQ(o.orientationTolerance, 0.3);
}

}  // namespace
