// Links folding over each other at a revolute joint (dmg/arm/arm_body.hpp, "Links folding
// over each other"): the stops of a 60-stop joint against the derived largest turn
// φ_max = π − 2·atan(w / (2c)), the angle itself found by bisection, the joint clearance, the
// exempt VGT pairs and a link turning against a VGT crossbar, an independent Boost.Geometry
// reference (geometry.hpp) on 10^4 random revolute6 configurations, continuous joint angles, and
// the intermediate configurations of a lattice step of the folding joint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include "dmg/core/grid.hpp"  // kTwoPi
#include "dmg/io/arm_file.hpp"
#include "dmg/ompl/arm/arm_validity_checker.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"
#include "dmg/ompl/arm/lattice_state_space.hpp"

namespace {

namespace ob = ::ompl::base;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
constexpr double kWidth = 0.01;  // ArmBodyOptions' default link width (and joint clearance)

// The header's derivation: two links of width w, each without its part within c of the joint,
// first touch when the joint has turned by this much.
double largestTurn(double w, double c) { return M_PI - 2 * std::atan(w / (2 * c)); }

// A lattice checker without obstacles; keeps its SpaceInformation alive.
struct Lattice {
  std::shared_ptr<dmg::ArmStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::ArmValidityChecker<std::vector<int>>> checker;
};

Lattice lattice(const dmg::Arm& arm, const dmg::ArmBodyOptions& o = {}) {
  Lattice r;
  r.space = std::make_shared<dmg::ArmStateSpace>(arm);
  r.si = std::make_shared<ob::SpaceInformation>(r.space);
  r.checker =
      std::make_shared<dmg::ArmValidityChecker<std::vector<int>>>(r.si, dmg::PolygonSet{}, o);
  return r;
}

struct Joints {
  std::shared_ptr<dmg::ArmJointStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::ArmValidityChecker<std::vector<double>>> checker;
};

Joints joints(const dmg::Arm& arm, const dmg::ArmBodyOptions& o = {}) {
  Joints r;
  r.space = std::make_shared<dmg::ArmJointStateSpace>(arm, o.linkWidth);
  r.si = std::make_shared<ob::SpaceInformation>(r.space);
  r.checker =
      std::make_shared<dmg::ArmValidityChecker<std::vector<double>>>(r.si, dmg::PolygonSet{}, o);
  return r;
}

dmg::Arm revoluteArm(std::vector<double> links, int stops = 60) {
  dmg::Arm a;
  a.name = "revolute";
  a.segments.push_back(dmg::ArmSegment::revolute(std::move(links), stops));
  return a;
}

// ---- the stops of one joint ----------------------------------------------------------------

TEST(ArmFold, MiddleJointStopsFollowTheLargestTurn) {
  const double phiMax = largestTurn(kWidth, kWidth);
  EXPECT_NEAR(phiMax, M_PI - std::atan(4.0 / 3.0), 1e-15);
  EXPECT_NEAR(phiMax * 180 / M_PI, 126.87, 0.005);
  // The expected valid stops from the formula: |wrapped 2πk/K| < φ_max (no stop is within
  // 0.8° of it, so rounding cannot matter).
  const int K = 60;
  std::vector<bool> expected(K);
  for (int k = 0; k < K; ++k) expected[k] = std::fabs(dmg::wrapAngle(dmg::kTwoPi * k / K)) < phiMax;
  for (int k = 0; k < K; ++k)
    EXPECT_EQ(expected[k], k <= 21 || k >= 39) << "stop " << k;  // the header's numbers
  // A three-link arm turning its middle joint, and revolute6 turning joint 2 (both links 0.3 m).
  struct Case {
    dmg::Arm arm;
    std::size_t joint;
  };
  for (const Case& c :
       {Case{revoluteArm({0.3, 0.3, 0.3}), 1}, Case{dmg::loadArm(kArms + "revolute6.yaml"), 2}}) {
    const Lattice r = lattice(c.arm);
    std::vector<int> s(static_cast<std::size_t>(r.space->modules()), 0);
    EXPECT_TRUE(r.checker->check(s)) << c.arm.name << ": straight";
    for (int k = 0; k < K; ++k) {
      s[c.joint] = k;
      std::string why;
      EXPECT_EQ(r.checker->check(s, &why), expected[k])
          << c.arm.name << " stop " << k << ": " << why;
    }
    // Stop 30 lays the links onto each other; stop 22 (132°) only just folds them, which no
    // non-adjacent pair notices: the reason is the fold at the joint. The two links stay
    // "adjacent" (sharing the joint node).
    s[c.joint] = 30;
    EXPECT_FALSE(r.checker->check(s));
    s[c.joint] = 22;
    std::string why;
    EXPECT_FALSE(r.checker->check(s, &why));
    EXPECT_NE(why.find("folded over each other"), std::string::npos) << why;
    const auto links = r.checker->body().links(s);
    EXPECT_TRUE(dmg::ArmBody::adjacent(links[c.joint - 1], links[c.joint]));
  }
}

// The angle itself: bisection on the continuous angle of the second joint of a two-link arm,
// for several clearances and unequal lengths, in both directions.
TEST(ArmFold, TheLargestTurnIsWhereTheShortenedLinksFirstTouch) {
  for (double c : {0.0 /* default: w */, 0.5 * kWidth, 2 * kWidth, 0.05}) {
    for (const std::vector<double>& lengths :
         {std::vector<double>{0.3, 0.3}, std::vector<double>{0.12, 0.4}}) {
      dmg::ArmBodyOptions o;
      o.jointClearance = c;
      const Joints r = joints(revoluteArm(lengths), o);
      const double cUsed = r.checker->body().options().jointClearance;
      EXPECT_EQ(cUsed, c > 0 ? c : kWidth);
      for (double sign : {1.0, -1.0}) {
        double lo = 0, hi = M_PI;  // valid at lo, invalid at hi
        ASSERT_TRUE(r.checker->check({0.0, 0.0}));
        ASSERT_FALSE(r.checker->check({0.0, sign * M_PI}));
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          (r.checker->check({0.0, sign * mid}) ? lo : hi) = mid;
        }
        EXPECT_NEAR(lo, largestTurn(kWidth, cUsed), 1e-12)
            << "c " << cUsed << ", L " << lengths[0] << ", sign " << sign;
      }
    }
  }
}

TEST(ArmFold, LinksNoLongerThanTheClearanceNeverFold) {
  // c = 0.35 m is longer than both links: nothing of them is away from the joint.
  dmg::ArmBodyOptions o;
  o.jointClearance = 0.35;
  const Lattice r = lattice(revoluteArm({0.3, 0.3}), o);
  for (int k = 0; k < 60; ++k) EXPECT_TRUE(r.checker->check({0, k})) << "stop " << k;
  // Options: the default clearance is the link width; a non-finite one is refused.
  dmg::ArmBodyOptions wide;
  wide.linkWidth = 0.02;
  EXPECT_EQ(lattice(revoluteArm({0.3}), wide).checker->body().options().jointClearance, 0.02);
  dmg::ArmBodyOptions bad;
  bad.jointClearance = NAN;
  EXPECT_THROW(dmg::ArmBody(revoluteArm({0.3}), bad), std::invalid_argument);
}

// ---- VGT modules ---------------------------------------------------------------------------

TEST(ArmFold, VgtPairsStayExemptAndALinkOnACrossbarTurnsAgainstIt) {
  const dmg::ArmSegment vgt = dmg::ArmSegment::binaryVgt(1, 0.12, 0.2, 0.2);
  // A VGT module alone: its truss links touch at their nodes in every state, and stay valid.
  dmg::Arm truss;
  truss.name = "vgt1";
  truss.segments.push_back(vgt);
  const Lattice t = lattice(truss);
  for (int st = 0; st < 8; ++st) EXPECT_TRUE(t.checker->check({st})) << "state " << st;
  // A revolute link mounted on the module's top frame turns against the crossbar's halves: it
  // leaves them at a right angle when straight, so it may turn |φ| < π/2 − 2·atan(w / (2c)).
  dmg::Arm onTop;
  onTop.name = "vgt1 + link";
  onTop.segments = {vgt, dmg::ArmSegment::revolute({0.3}, 60)};
  const Lattice r = lattice(onTop);
  const double limit = M_PI / 2 - 2 * std::atan(0.5);
  int valid = 0;
  for (int st = 0; st < 8; ++st)
    for (int k = 0; k < 60; ++k) {
      const double phi = dmg::wrapAngle(dmg::kTwoPi * k / 60);
      if (std::fabs(phi) > M_PI / 2) continue;  // pointing back into the module
      std::string why;
      const bool ok = r.checker->check({st, k}, &why);
      EXPECT_EQ(ok, std::fabs(phi) < limit) << "state " << st << " stop " << k << ": " << why;
      valid += ok;
    }
  EXPECT_EQ(valid, 8 * 13);  // stops −6..6 (36° < 36.87°)
  // A VGT module on the end of a revolute link is a rigid mount, not a joint: its bottom
  // crossbar lies across the link's end (a T) and is exempt.
  dmg::Arm below;
  below.name = "link + vgt1";
  below.segments = {dmg::ArmSegment::revolute({0.3}, 60), vgt};
  const Lattice b = lattice(below);
  for (int st = 0; st < 8; ++st) EXPECT_TRUE(b.checker->check({0, st})) << "state " << st;
}

// ---- an independent reference --------------------------------------------------------------

dmg::Polygon rectangle(const dmg::Point2& a, const dmg::Point2& b, double w) {
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
  const double nx = -dy / len * w / 2, ny = dx / len * w / 2;
  return dmg::Polygon{
      {{a.x - nx, a.y - ny}, {b.x - nx, b.y - ny}, {b.x + nx, b.y + ny}, {a.x + nx, a.y + ny}}, {}};
}

struct Reference {
  bool nonConsecutive = false;  ///< the old rule: links at least two apart share a point
  bool fold = false;            ///< consecutive links overlap farther than c from their joint
};

// Polygon tests (Boost.Geometry) on rectangles built here from Arm::frames: link i joins frame
// origins i and i + 1; consecutive links meet at a joint, where each loses its part within c.
Reference reference(const dmg::Arm& arm, const std::vector<int>& s, double w, double c) {
  const std::vector<dmg::Pose2> f = arm.frames(s);
  const std::size_t n = f.size() - 1;
  std::vector<dmg::Polygon> whole, head, tail;  // link i; without its last c; without its first c
  std::vector<double> len;
  for (std::size_t i = 0; i < n; ++i) {
    const dmg::Point2 a{f[i].x, f[i].y}, b{f[i + 1].x, f[i + 1].y};
    const double L = std::hypot(b.x - a.x, b.y - a.y), ux = (b.x - a.x) / L, uy = (b.y - a.y) / L;
    len.push_back(L);
    whole.push_back(rectangle(a, b, w));
    head.push_back(rectangle(a, {b.x - c * ux, b.y - c * uy}, w));
    tail.push_back(rectangle({a.x + c * ux, a.y + c * uy}, b, w));
  }
  Reference r;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n; ++k) {
      if (k == i + 1)
        r.fold = r.fold || (len[i] > c && len[k] > c && dmg::intersects({head[i]}, {tail[k]}));
      else
        r.nonConsecutive = r.nonConsecutive || dmg::intersects({whole[i]}, {whole[k]});
    }
  return r;
}

TEST(ArmFold, MatchesAPolygonReferenceOnRandomRevolute6Configurations) {
  const dmg::Arm arm = dmg::loadArm(kArms + "revolute6.yaml");
  const Lattice r = lattice(arm);
  const Joints j = joints(arm);
  std::mt19937_64 rng(2718);
  const int trials = 10000;
  int differ = 0, differJoint = 0, valid = 0, oldValid = 0, becameInvalid = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<int> s(6);
    for (int& v : s) v = static_cast<int>(rng() % 60);
    const Reference ref = reference(arm, s, kWidth, kWidth);
    const bool expected = !ref.nonConsecutive && !ref.fold;
    const bool got = r.checker->check(s);
    differ += got != expected;
    EXPECT_EQ(r.checker->selfCollision(r.checker->body().links(s)), !expected) << "trial " << t;
    differJoint += j.checker->check(j.space->anglesOf(s)) != expected;  // continuous angles too
    valid += expected;
    oldValid += !ref.nonConsecutive;
    becameInvalid += !ref.nonConsecutive && ref.fold;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(differJoint, 0);
  // Five joints between two links, each folding on 17 stops of 60: most configurations fold
  // somewhere (1 − (43/60)^5 ≈ 81%), and the comparison has both answers.
  EXPECT_GT(becameInvalid, trials / 4);
  EXPECT_GT(valid, trials / 20);
  std::printf(
      "[ info ] %d random revolute6 configurations: %d valid without the fold rule, %d with it "
      "(%d changed from valid to invalid)\n",
      trials, oldValid, valid, becameInvalid);
}

// ---- continuous angles and lattice steps ---------------------------------------------------

TEST(ArmFold, ContinuousJointAnglesRejectAFoldBack) {
  const Joints j = joints(dmg::loadArm(kArms + "revolute6.yaml"));
  const double phiMax = largestTurn(kWidth, kWidth);
  std::string why;
  EXPECT_TRUE(j.checker->check({0, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(j.checker->check({0, 0, M_PI, 0, 0, 0}));  // links 3.. lie back on links 1 and 0 too
  EXPECT_FALSE(j.checker->check({0, 0, 2.5, 0, 0, 0}, &why));  // only links 1 and 2 overlap
  EXPECT_NE(why.find("folded over each other"), std::string::npos) << why;
  for (double sign : {1.0, -1.0}) {
    EXPECT_TRUE(j.checker->check({0, 0, sign * (phiMax - 1e-6), 0, 0, 0}));
    EXPECT_FALSE(j.checker->check({0, 0, sign * (phiMax + 1e-6), 0, 0, 0}));
  }
  // Through OMPL's interface as well.
  ob::ScopedState<> st(j.space);
  j.space->fromVector({0, 0, 0, 0, 3.0, 0}, st.get());
  EXPECT_FALSE(j.checker->isValid(st.get()));
}

// The configurations between two lattice states of the folding joint are checked with the
// step's `moving` optimisation: the two links at the turning joint change their relative pose,
// so their fold is found between stop 21 (126°, valid) and stop 22 (132°): at 126° + 6°·t it
// starts at t = (φ_max − 126°) / 6° ≈ 0.145.
TEST(ArmFold, StepMotionsCheckTheTurningJoint) {
  const Lattice r = lattice(dmg::loadArm(kArms + "revolute6.yaml"));
  const std::vector<int> s21{0, 0, 21, 0, 0, 0};
  const double tFold = (largestTurn(kWidth, kWidth) - dmg::kTwoPi * 21 / 60) / (dmg::kTwoPi / 60);
  EXPECT_NEAR(tFold, 0.145, 0.001);
  for (double t : {0.0, 0.1, 0.14})
    EXPECT_TRUE(r.checker->checkLinks(r.checker->body().linksBetween(s21, 2, 22, t), 2)) << t;
  for (double t : {0.15, 0.5, 1.0}) {
    std::string why;
    EXPECT_FALSE(r.checker->checkLinks(r.checker->body().linksBetween(s21, 2, 22, t), 2, &why))
        << t;
    EXPECT_NE(why.find("folded over each other"), std::string::npos) << why;
  }
  // Turning a joint nearer the base leaves a folded pair's relative pose alone: links 2 and 3,
  // folded at joint 3, are carried rigidly by joint 1 and skipped there (the step's lattice
  // ends are checked in full), while a check without `moving` finds them.
  const std::vector<int> folded{0, 0, 0, 25, 0, 0};
  EXPECT_FALSE(r.checker->check(folded));
  EXPECT_TRUE(r.checker->checkLinks(r.checker->body().linksBetween(folded, 1, 1, 0.5), 1));
  EXPECT_FALSE(r.checker->checkLinks(r.checker->body().linksBetween(folded, 1, 1, 0.5), -1));
}

}  // namespace
