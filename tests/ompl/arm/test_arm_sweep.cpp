// The arm motion checks are sound sweeps (dmg/ompl/arm/arm_motion_validator.hpp): held against an
// independent dense resampling of the motion — configurations at most 1 mm apart for every link
// point, each checked exactly with Boost.Geometry (dmg::intersects) on the link rectangles
// against the obstacles and with the arm's own self-collision rule (ArmLinkChecker::
// selfCollision, the separating-axis tests of arm_body.hpp) — on random motions of the bundled
// arms among maps/arms/obstacles.yaml, on the lattice and in continuous joint angles; and a
// corner cut built on purpose, which the old resolution sampling accepted and the sweep refuses.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_motion_validator.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"

namespace {

namespace ob = ::ompl::base;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
constexpr double kDense = 1e-3;  // the resampling: no link point moves more than this (m)

dmg::Arm loadArmFile(const std::string& name) { return dmg::loadArm(kArms + name); }
dmg::PolygonSet mapObstacles() { return dmg::loadWorld(kArms + "obstacles.yaml").obstacles; }

// ---- the independent truth -----------------------------------------------------------------

struct Truth {
  dmg::PolygonSet obstacles;
  std::vector<dmg::Box2> boxes;
  double width;

  Truth(const dmg::PolygonSet& o, double w) : obstacles(o), width(w) {
    for (const dmg::Polygon& p : obstacles) boxes.push_back(dmg::bounds({p}));
  }
  // The link's rectangle from node a to node b, width w (its actual length).
  dmg::Polygon rectangle(const dmg::ArmLink& l) const {
    const double dx = l.b.x - l.a.x, dy = l.b.y - l.a.y, len = std::hypot(dx, dy);
    const double nx = -dy / len * width / 2, ny = dx / len * width / 2;
    return dmg::Polygon{{{l.a.x - nx, l.a.y - ny},
                         {l.b.x - nx, l.b.y - ny},
                         {l.b.x + nx, l.b.y + ny},
                         {l.a.x + nx, l.a.y + ny}},
                        {}};
  }
  bool hitsObstacles(const std::vector<dmg::ArmLink>& links) const {
    for (const dmg::ArmLink& l : links) {
      const dmg::Polygon r = rectangle(l);
      const dmg::Box2 b = dmg::bounds({r});
      for (std::size_t o = 0; o < obstacles.size(); ++o)
        if (b.minX <= boxes[o].maxX && boxes[o].minX <= b.maxX && b.minY <= boxes[o].maxY &&
            boxes[o].minY <= b.maxY && dmg::intersects({r}, {obstacles[o]}))
          return true;
    }
    return false;
  }
};

bool configurationCollides(const Truth& truth, const dmg::ArmLinkChecker& checker,
                           const std::vector<dmg::ArmLink>& links) {
  return truth.hitsObstacles(links) || checker.selfCollision(links);
}

// ---- rigs ----------------------------------------------------------------------------------

struct LatticeRig {
  std::shared_ptr<dmg::ArmStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::ArmValidityChecker<std::vector<int>>> checker;
  std::shared_ptr<dmg::ArmMotionValidator> validator;  ///< the sweep
  std::shared_ptr<dmg::ArmMotionValidator> dense;      ///< its stepSamples at 1 mm: the resampling
};

LatticeRig latticeRig(const dmg::Arm& arm, const dmg::PolygonSet& obstacles) {
  LatticeRig r;
  r.space = std::make_shared<dmg::ArmStateSpace>(arm);
  r.si = std::make_shared<ob::SpaceInformation>(r.space);
  r.checker =
      std::make_shared<dmg::ArmValidityChecker<std::vector<int>>>(r.si, dmg::normalize(obstacles));
  r.si->setStateValidityChecker(r.checker);
  r.validator = std::make_shared<dmg::ArmMotionValidator>(r.si, r.checker);
  r.dense = std::make_shared<dmg::ArmMotionValidator>(r.si, r.checker, kDense);
  r.si->setMotionValidator(r.validator);
  r.si->setup();
  return r;
}

int movingModule(const std::vector<int>& a, const std::vector<int>& b) {
  int m = 0;
  while (a[static_cast<std::size_t>(m)] == b[static_cast<std::size_t>(m)]) ++m;
  return m;
}

// The old check (before the sweep): the step's configurations at the link-width resolution,
// intermediate ones through checkLinks.
bool oldCheckStep(const LatticeRig& r, const std::vector<int>& a, const std::vector<int>& b) {
  const auto samples = r.validator->stepSamples(a, b);
  const int m = movingModule(a, b);
  for (std::size_t i = 1; i + 1 < samples.size(); ++i)
    if (!r.checker->checkLinks(samples[i].links, m)) return false;
  return true;
}

// The truth of a step whose ends are valid: some configuration of the 1 mm resampling collides.
bool denseStepCollides(const LatticeRig& r, const Truth& truth, const std::vector<int>& a,
                       const std::vector<int>& b) {
  for (const auto& s : r.dense->stepSamples(a, b))
    if (configurationCollides(truth, *r.checker, s.links)) return true;
  return false;
}

struct Tally {
  int motions = 0, denseFree = 0, denseHit = 0, accepted = 0, acceptedButHit = 0, refusedFree = 0;
  int oldAccepted = 0, oldAcceptedButHit = 0;
  double sweepSeconds = 0, oldSeconds = 0;
  void print(const char* what) const {
    std::printf(
        "%s: %d motions, %d free by the 1 mm resampling, %d colliding; sweep accepts %d (%d of "
        "them "
        "colliding), refuses %d free ones; old check accepts %d (%d colliding); %.1f us/motion "
        "sweep, %.1f "
        "us old\n",
        what, motions, denseFree, denseHit, accepted, acceptedButHit, refusedFree, oldAccepted,
        oldAcceptedButHit, 1e6 * sweepSeconds / std::max(1, motions),
        1e6 * oldSeconds / std::max(1, motions));
  }
};

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Whether some link's box comes within `margin` of some obstacle's box.
bool nearObstacles(const Truth& truth, const std::vector<dmg::ArmLink>& links, double margin) {
  for (const dmg::ArmLink& l : links) {
    const dmg::Box2 b = dmg::bounds({truth.rectangle(l)});
    for (const dmg::Box2& o : truth.boxes)
      if (b.minX - margin <= o.maxX && o.minX <= b.maxX + margin && b.minY - margin <= o.maxY &&
          o.minY <= b.maxY + margin)
        return true;
  }
  return false;
}

// `count` random lattice steps between valid states, most of them (3 in 4) from a state with a
// link near an obstacle (boxes within `near`), so that the resampling finds collisions to miss.
Tally latticeTrial(const dmg::Arm& arm, unsigned seed, int count,
                   const dmg::PolygonSet& obstacles = mapObstacles(), double near = 0.05) {
  const LatticeRig r = latticeRig(arm, obstacles);
  const Truth truth(r.checker->obstacles(), r.checker->body().options().linkWidth);
  std::mt19937_64 rng(seed);
  Tally t;
  for (int attempts = 0; t.motions < count && attempts < 1000 * count; ++attempts) {
    std::vector<int> at(static_cast<std::size_t>(r.space->modules()));
    for (int m = 0; m < r.space->modules(); ++m)
      at[static_cast<std::size_t>(m)] =
          static_cast<int>(rng() % static_cast<unsigned>(r.space->statesOf(m)));
    if (t.motions % 4 != 3 && !nearObstacles(truth, r.checker->links(at), near)) continue;
    if (!r.checker->check(at)) continue;
    std::vector<int> to = at;
    const int m = static_cast<int>(rng() % static_cast<unsigned>(r.space->modules()));
    const int K = r.space->statesOf(m);
    int& v = to[static_cast<std::size_t>(m)];
    v = r.space->wraps(m) ? (v + (rng() % 2 ? 1 : K - 1)) % K
                          : (v + 1 + static_cast<int>(rng() % static_cast<unsigned>(K - 1))) % K;
    if (!r.checker->check(to)) continue;
    ++t.motions;
    const bool hit = denseStepCollides(r, truth, at, to);
    auto t0 = std::chrono::steady_clock::now();
    const bool ok = r.validator->checkStep(at, to);
    t.sweepSeconds += seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const bool old = oldCheckStep(r, at, to);
    t.oldSeconds += seconds(t0);
    (hit ? t.denseHit : t.denseFree)++;
    t.accepted += ok;
    t.acceptedButHit += ok && hit;
    t.refusedFree += !ok && !hit;
    t.oldAccepted += old;
    t.oldAcceptedButHit += old && hit;
    EXPECT_FALSE(ok && hit) << "accepted a step whose resampling collides: "
                            << ::testing::PrintToString(at) << " -> "
                            << ::testing::PrintToString(to);
  }
  return t;
}

void expectSoundAndUseful(const Tally& t, int minHits) {
  EXPECT_EQ(t.acceptedButHit, 0);
  EXPECT_GE(t.denseHit, minHits)
      << "too few motions collide between valid ends: the trial tests little";
  // Not vacuous: the sweep accepts most of what the resampling finds free.
  EXPECT_GE(t.accepted, 0.9 * t.denseFree);
}

// Small squares (1-4 cm) scattered over the arm's reach, besides the map's obstacles: thin
// obstacles that a one-stop swing can pass over with both ends free.
dmg::PolygonSet scattered(double reach, unsigned seed, int count) {
  dmg::PolygonSet out = mapObstacles();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-reach, reach), size(0.005, 0.02);
  for (int i = 0; i < count; ++i) {
    const double x = pos(rng), y = pos(rng), h = size(rng);
    out.push_back(
        dmg::Polygon{{{x - h, y - h}, {x + h, y - h}, {x + h, y + h}, {x - h, y + h}}, {}});
  }
  return dmg::normalize(out);
}

TEST(ArmSweep, LatticeStepsOfVgt12AreNeverAcceptedThroughACollision) {
  const dmg::Arm arm = loadArmFile("vgt12.yaml");
  const Tally map = latticeTrial(arm, 11, 150);
  map.print("vgt12 lattice steps, map");
  expectSoundAndUseful(map, 1);
  const Tally small = latticeTrial(arm, 21, 150, scattered(arm.reach(), 31, 60), 0.02);
  small.print("vgt12 lattice steps, map + 60 small squares");
  expectSoundAndUseful(small, 10);
}

TEST(ArmSweep, LatticeStepsOfRevolute6AreNeverAcceptedThroughACollision) {
  const dmg::Arm arm = loadArmFile("revolute6.yaml");
  const Tally map = latticeTrial(arm, 12, 1000, mapObstacles(), 0.01);
  map.print("revolute6 lattice steps, map");
  expectSoundAndUseful(map, 0);  // one-stop swings rarely pass a map obstacle with both ends free
  const Tally small = latticeTrial(arm, 22, 1000, scattered(arm.reach(), 32, 60), 0.01);
  small.print("revolute6 lattice steps, map + 60 small squares");
  expectSoundAndUseful(small, 10);
}

TEST(ArmSweep, WalksThroughCheckAgreeWithTheirSteps) {
  // check() over a multi-step walk is its lattice points and its steps.
  const LatticeRig r = latticeRig(loadArmFile("vgt12.yaml"), mapObstacles());
  std::mt19937_64 rng(13);
  int agreed = 0;
  for (int i = 0; i < 40; ++i) {
    std::vector<int> a(12, 0), b(12, 0);
    for (int m = 0; m < 12; ++m)
      b[static_cast<std::size_t>(m)] = static_cast<int>(rng() % 8) * (rng() % 3 == 0);
    if (!r.checker->check(b)) continue;
    const auto walk = r.space->walk(a, b);
    bool steps = true;
    for (std::size_t k = 1; k < walk.size() && steps; ++k)
      steps = r.checker->check(walk[k]) && r.validator->checkStep(walk[k - 1], walk[k]);
    EXPECT_EQ(r.validator->check(a, b), steps);
    ob::ScopedState<dmg::ArmStateSpace> sa(r.space), sb(r.space);
    r.space->fromVector(a, sa.get());
    r.space->fromVector(b, sb.get());
    EXPECT_EQ(r.si->checkMotion(sa.get(), sb.get()), steps);
    ++agreed;
  }
  EXPECT_GT(agreed, 10);
}

// ---- continuous joint angles ---------------------------------------------------------------

struct JointRig {
  std::shared_ptr<dmg::ArmJointStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::ArmValidityChecker<std::vector<double>>> checker;
  ob::MotionValidatorPtr validator;
};

JointRig jointRig(const dmg::Arm& arm, const dmg::PolygonSet& obstacles) {
  JointRig r;
  r.space = std::make_shared<dmg::ArmJointStateSpace>(arm);
  r.si = std::make_shared<ob::SpaceInformation>(r.space);
  r.checker = std::make_shared<dmg::ArmValidityChecker<std::vector<double>>>(
      r.si, dmg::normalize(obstacles));
  r.si->setStateValidityChecker(r.checker);
  r.validator = r.space->allocArmMotionValidator(r.si, r.checker, 0);
  r.si->setMotionValidator(r.validator);
  r.si->setup();
  return r;
}

TEST(ArmSweep, TheJointSpaceInstallsTheSweep) {
  const JointRig r = jointRig(loadArmFile("revolute6.yaml"), mapObstacles());
  EXPECT_NE(dynamic_cast<const dmg::ArmJointMotionValidator*>(r.validator.get()), nullptr);
}

TEST(ArmSweep, JointAngleMotionsAreNeverAcceptedThroughACollision) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const JointRig r = jointRig(loadArmFile("revolute6.yaml"), mapObstacles());
  const auto& sweep = dynamic_cast<const dmg::ArmJointMotionValidator&>(*r.validator);
  const Truth truth(r.checker->obstacles(), r.checker->body().options().linkWidth);
  ob::DiscreteMotionValidator old(r.si);  // what the space used before: states at the link width
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> angle(-dmg::kPi, dmg::kPi), small(-0.4, 0.4);
  ob::ScopedState<> a(r.space), b(r.space), s(r.space), last(r.space);
  Tally t;
  std::vector<double> va(6);
  for (double& x : va) x = angle(rng);
  while (!r.checker->check(va))
    for (double& x : va) x = angle(rng);
  int lastValidChecked = 0;
  for (int attempts = 0; t.motions < 300 && attempts < 100000; ++attempts) {
    std::vector<double> vb = va;
    if (rng() % 5 == 0) {
      for (double& x : vb) x = angle(rng);  // a long motion
    } else {
      for (double& x : vb)
        x += small(rng);  // planner-sized: RRT's range is a fraction of the extent
    }
    r.space->fromVector(va, a.get());
    r.space->fromVector(vb, b.get());
    if (!r.si->isValid(b.get())) continue;
    ++t.motions;
    // The resampling: ⌈d / 1 mm⌉ segments (d bounds every link point's travel, the space's claim).
    const double d = r.space->distance(a.get(), b.get());
    const int n = std::max(1, static_cast<int>(std::ceil(d / kDense)));
    bool hit = false;
    for (int k = 1; k < n && !hit; ++k) {
      r.space->interpolate(a.get(), b.get(), static_cast<double>(k) / n, s.get());
      hit = configurationCollides(truth, *r.checker, r.checker->links(r.space->toVector(s.get())));
    }
    auto t0 = std::chrono::steady_clock::now();
    const bool ok = r.validator->checkMotion(a.get(), b.get());
    t.sweepSeconds += seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const bool was = old.checkMotion(a.get(), b.get());
    t.oldSeconds += seconds(t0);
    (hit ? t.denseHit : t.denseFree)++;
    t.accepted += ok;
    t.acceptedButHit += ok && hit;
    t.refusedFree += !ok && !hit;
    t.oldAccepted += was;
    t.oldAcceptedButHit += was && hit;
    EXPECT_FALSE(ok && hit) << "accepted a joint motion whose resampling collides";
    if (!ok) {
      // lastValid: a state proven free, on the motion, before the failure.
      std::pair<ob::State*, double> lv{last.get(), -1.0};
      EXPECT_FALSE(r.validator->checkMotion(a.get(), b.get(), lv));
      ASSERT_GE(lv.second, 0.0);
      ASSERT_LT(lv.second, 1.0);
      EXPECT_TRUE(r.checker->check(r.space->toVector(last.get())));
      double lastFree = -1;
      EXPECT_FALSE(sweep.check(va, vb, nullptr, &lastFree));
      EXPECT_EQ(lastFree, lv.second);
      ++lastValidChecked;
    }
    if (ok || rng() % 4 == 0) va = r.space->toVector(b.get());
  }
  t.print("revolute6 joint-angle motions");
  EXPECT_EQ(t.acceptedButHit, 0);
  EXPECT_GT(t.denseHit, 0);
  EXPECT_GE(t.accepted, 0.9 * t.denseFree);
  EXPECT_GT(lastValidChecked, 0);
}

// ---- a corner cut on purpose ---------------------------------------------------------------

// Searches lattice steps of `arm` for a link corner whose position halfway between two of the old
// check's consecutive configurations lies outside the link rectangles of every one of them
// (the triangle that a link moving along and across itself leaves between two placements). A
// small square obstacle around that corner collides with the arm there, yet meets none of the
// old configurations: the old check accepts the step, the sweep must not.
void expectCornerCutRefused(const dmg::Arm& arm, const std::vector<int>& start, unsigned seed) {
  const LatticeRig empty = latticeRig(arm, {});
  const double w = empty.checker->body().options().linkWidth, half = 0.0004;  // a 0.8 mm square
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<int> from = start;
    for (int k = 0; k < 3; ++k) {  // a few random changes, then one step
      const int m = static_cast<int>(rng() % static_cast<unsigned>(empty.space->modules()));
      from[static_cast<std::size_t>(m)] =
          static_cast<int>(rng() % static_cast<unsigned>(empty.space->statesOf(m)));
    }
    std::vector<int> to = from;
    const int m = static_cast<int>(rng() % static_cast<unsigned>(empty.space->modules()));
    const int K = empty.space->statesOf(m);
    to[static_cast<std::size_t>(m)] =
        empty.space->wraps(m)
            ? (from[static_cast<std::size_t>(m)] + 1) % K
            : (from[static_cast<std::size_t>(m)] + 1 + static_cast<int>(rng() % 7)) % K;
    if (!empty.checker->check(from) || !empty.checker->check(to)) continue;
    const auto samples = empty.validator->stepSamples(from, to);
    if (samples.size() < 4) continue;
    const Truth none({}, w);
    const std::size_t k = 1 + static_cast<std::size_t>(rng() % (samples.size() - 2));
    const double tMid = 0.5 * (samples[k - 1].t + samples[k].t);
    const auto mid =
        empty.checker->body().linksBetween(from, m, to[static_cast<std::size_t>(m)], tMid);
    for (std::size_t l = 0; l < mid.size(); ++l) {
      if (mid[l].module < m) continue;
      const dmg::Polygon rect = none.rectangle(mid[l]);
      for (const dmg::Point2& c : rect.outer) {
        // The square's centre just inside the rectangle from its corner, so it overlaps it.
        const double cx = 0.5 * (rect.outer[0].x + rect.outer[2].x),
                     cy = 0.5 * (rect.outer[0].y + rect.outer[2].y);
        const double dx = cx - c.x, dy = cy - c.y, dn = std::hypot(dx, dy);
        const dmg::Point2 p{c.x + dx / dn * 0.5 * half, c.y + dy / dn * 0.5 * half};
        const dmg::PolygonSet obstacle{dmg::Polygon{{{p.x - half, p.y - half},
                                                     {p.x + half, p.y - half},
                                                     {p.x + half, p.y + half},
                                                     {p.x - half, p.y + half}},
                                                    {}}};
        const Truth truth(obstacle, w);
        if (!truth.hitsObstacles(mid)) continue;
        bool missed = true;
        for (const auto& s : samples) missed = missed && !truth.hitsObstacles(s.links);
        if (!missed) continue;
        // Found: the old configurations all miss the square, the arm at tMid hits it.
        const LatticeRig r = latticeRig(arm, obstacle);
        ASSERT_TRUE(r.checker->check(from));
        ASSERT_TRUE(r.checker->check(to));
        EXPECT_TRUE(oldCheckStep(r, from, to)) << "the old check saw the square after all";
        std::string why;
        EXPECT_FALSE(r.validator->checkStep(from, to, &why));
        EXPECT_FALSE(r.validator->check(from, to));
        EXPECT_TRUE(denseStepCollides(r, Truth(r.checker->obstacles(), w), from, to));
        std::printf(
            "%s: corner cut of link %zu between old configurations %zu and %zu of %zu (t = %.4f): "
            "the old "
            "check accepts, the sweep refuses: %s\n",
            arm.name.c_str(), l, k - 1, k, samples.size(), tMid, why.c_str());
        return;
      }
    }
  }
  FAIL() << "no corner cut found for " << arm.name;
}

TEST(ArmSweep, ACornerCutTheOldCheckAcceptedIsRefusedRevolute) {
  expectCornerCutRefused(loadArmFile("revolute6.yaml"), {15, 0, 0, 0, 0, 0}, 15);
}

TEST(ArmSweep, ACornerCutTheOldCheckAcceptedIsRefusedVgt) {
  expectCornerCutRefused(loadArmFile("vgt12.yaml"), std::vector<int>(12, 0), 16);
}

}  // namespace
