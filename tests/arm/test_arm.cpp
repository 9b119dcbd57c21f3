// Arms: SE(2) poses, VGT and revolute forward kinematics, arm files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/io/arm_file.hpp"

using dmg::Arm;
using dmg::ArmSegment;
using dmg::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;

void expectPoseNear(const Pose2& a, const Pose2& b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(dmg::wrapAngle(a.theta - b.theta), 0.0, tol) << what;
}

struct P {
  double x, y;
};

// One VGT module solved from scratch, written out independently of the library: subtracting
// the circle equations x² + (y − s/2)² = q1² and x² + (y + s/2)² = q3² gives T_L's height.
struct HandModule {
  P tl, tr;
  Pose2 frame;
};

HandModule handVgt(double q1, double q2, double q3, double s) {
  HandModule m;
  const double yl = (q3 * q3 - q1 * q1) / (2 * s);
  m.tl = {std::sqrt(q1 * q1 - (yl - s / 2) * (yl - s / 2)), yl};  // x > 0
  // In coordinates centred on B_R, with D = T_L − B_R (|D| = q3): |X|² = q2², |X − D|² = s²
  // give X·D = (q2² + q3² − s²)/2. T_R is on the right of B_R → T_L (B_L is on its left).
  const P d{m.tl.x, m.tl.y + s / 2};
  const double along = (q2 * q2 + q3 * q3 - s * s) / (2 * q3);
  const double across = std::sqrt(q2 * q2 - along * along);
  const P u{d.x / q3, d.y / q3};
  const P right{u.y, -u.x};
  m.tr = {along * u.x + across * right.x, -s / 2 + along * u.y + across * right.y};
  const P yaxis{m.tl.x - m.tr.x, m.tl.y - m.tr.y};
  m.frame = {(m.tl.x + m.tr.x) / 2, (m.tl.y + m.tr.y) / 2, std::atan2(-yaxis.x, yaxis.y)};
  return m;
}

double dist(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

}  // namespace

// ---- Pose2 ---------------------------------------------------------------------------------

GTEST_TEST(ArmPose, ComposeRotatesThenTranslates) {
  const Pose2 a{1.0, 2.0, kPi / 2};
  const Pose2 b{3.0, 0.5, kPi / 4};
  // a·b: (1, 2) + R(90°)(3, 0.5) = (1 − 0.5, 2 + 3), θ = 3π/4.
  expectPoseNear(a * b, Pose2{0.5, 5.0, 3 * kPi / 4}, 1e-12);
  const auto p = a.apply(3.0, 0.5);
  EXPECT_NEAR(p[0], 0.5, 1e-12);
  EXPECT_NEAR(p[1], 5.0, 1e-12);
  expectPoseNear(dmg::compose(a, b), a * b, 0);
}

GTEST_TEST(ArmPose, InverseAndAssociativity) {
  const Pose2 a{0.3, -1.2, 2.1}, b{-0.7, 0.4, -0.9}, c{1.5, 0.2, 0.35};
  expectPoseNear(a * a.inverse(), Pose2{}, 1e-12);
  expectPoseNear(a.inverse() * a, Pose2{}, 1e-12);
  expectPoseNear((a * b) * c, a * (b * c), 1e-12);
  expectPoseNear((a * b).inverse(), b.inverse() * a.inverse(), 1e-12);
  // docs/conventions.md §1: g⁻¹ = (−R(θ)ᵀ(x, y), −θ).
  const Pose2 ai = dmg::inverse(a);
  EXPECT_NEAR(ai.x, -(std::cos(2.1) * 0.3 + std::sin(2.1) * -1.2), 1e-12);
  EXPECT_NEAR(ai.y, -(-std::sin(2.1) * 0.3 + std::cos(2.1) * -1.2), 1e-12);
  EXPECT_DOUBLE_EQ(ai.theta, -2.1);
}

GTEST_TEST(ArmPose, WrapAngle) {
  EXPECT_NEAR(dmg::wrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(dmg::wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(dmg::wrapAngle(kPi), kPi, 1e-12);
  EXPECT_NEAR(dmg::wrapAngle(7 * kPi), kPi, 1e-12);
  EXPECT_NEAR(dmg::wrapAngle(0.25), 0.25, 0);
}

// ---- binary VGT ----------------------------------------------------------------------------

GTEST_TEST(Vgt, AllActuatorsEqualToTheCrossbarMakeAParallelogram) {
  // q1 = q2 = q3 = s = 0.2 (state 7 with l_max = s): two equilateral triangles.
  // T_L = (s√3/2, 0), T_R = (s√3/2, −s): the top crossbar is parallel to the bottom one,
  // shifted by (s√3/2, −s/2); the end frame is a pure translation.
  const double s = 0.2;
  const ArmSegment seg = ArmSegment::binaryVgt(1, 0.15, 0.2, s);
  const double h = s * std::sqrt(3.0) / 2;
  const dmg::VgtNodes n = seg.vgtNodes(7);
  EXPECT_NEAR(n.tl[0], h, 1e-12);
  EXPECT_NEAR(n.tl[1], 0.0, 1e-12);
  EXPECT_NEAR(n.tr[0], h, 1e-12);
  EXPECT_NEAR(n.tr[1], -s, 1e-12);
  expectPoseNear(seg.moduleTransform(0, 7), Pose2{h, -s / 2, 0.0}, 1e-12);
}

GTEST_TEST(Vgt, EqualActuatorsMatchHandComputedCircles) {
  // q1 = q2 = q3 = L for a crossbar s ≠ L: state 0 (all l_min) and state 7 (all l_max).
  const double s = 0.2;
  const ArmSegment seg = ArmSegment::binaryVgt(1, 0.12, 0.25, s);
  for (int state : {0, 7}) {
    const double L = state ? 0.25 : 0.12;
    const HandModule hand = handVgt(L, L, L, s);
    const dmg::VgtNodes n = seg.vgtNodes(state);
    EXPECT_NEAR(n.tl[0], hand.tl.x, 1e-12) << state;
    EXPECT_NEAR(n.tl[1], hand.tl.y, 1e-12) << state;
    EXPECT_NEAR(n.tr[0], hand.tr.x, 1e-12) << state;
    EXPECT_NEAR(n.tr[1], hand.tr.y, 1e-12) << state;
    expectPoseNear(seg.moduleTransform(0, state), hand.frame, 1e-12, std::to_string(state));
    // Isosceles: T_L lies on the bisector y = 0 of the bottom crossbar.
    EXPECT_NEAR(n.tl[1], 0.0, 1e-12);
  }
}

GTEST_TEST(Vgt, RectangleIsAPureTranslationAlongX) {
  // q1 = q2 = 0.4 with the consistent diagonal q3 = √(0.4² + 0.3²) = 0.5 and s = 0.3:
  // the module is a 0.4 × 0.3 rectangle and its end frame is (0.4, 0, 0).
  const ArmSegment seg = ArmSegment::binaryVgt(1, 0.4, 0.5, 0.3);
  const int state = 4;  // q1 = l_min, q2 = l_min, q3 = l_max
  const dmg::VgtNodes n = seg.vgtNodes(state);
  EXPECT_NEAR(n.tl[0], 0.4, 1e-12);
  EXPECT_NEAR(n.tl[1], 0.15, 1e-12);
  EXPECT_NEAR(n.tr[0], 0.4, 1e-12);
  EXPECT_NEAR(n.tr[1], -0.15, 1e-12);
  expectPoseNear(seg.moduleTransform(0, state), Pose2{0.4, 0.0, 0.0}, 1e-12);
}

GTEST_TEST(Vgt, AllStatesMatchHandComputationAndBarLengths) {
  const double lMin = 0.12, lMax = 0.2, s = 0.2;  // the paper's module
  const ArmSegment seg = ArmSegment::binaryVgt(1, lMin, lMax, s);
  for (int st = 0; st < 8; ++st) {
    const double q1 = (st & 1) ? lMax : lMin, q2 = (st & 2) ? lMax : lMin,
                 q3 = (st & 4) ? lMax : lMin;
    const HandModule hand = handVgt(q1, q2, q3, s);
    expectPoseNear(seg.moduleTransform(0, st), hand.frame, 1e-12, std::to_string(st));
    const dmg::VgtNodes n = seg.vgtNodes(st);
    EXPECT_NEAR(dist(n.bl, n.tl), q1, 1e-12);
    EXPECT_NEAR(dist(n.br, n.tr), q2, 1e-12);
    EXPECT_NEAR(dist(n.br, n.tl), q3, 1e-12);
    EXPECT_NEAR(dist(n.tl, n.tr), s, 1e-12);
    EXPECT_GT(n.tl[0], 0.0);
    // T_R and B_L on opposite sides of the line B_R → T_L.
    const double dx = n.tl[0] - n.br[0], dy = n.tl[1] - n.br[1];
    const double sideL = dx * (n.bl[1] - n.br[1]) - dy * (n.bl[0] - n.br[0]);
    const double sideR = dx * (n.tr[1] - n.br[1]) - dy * (n.tr[0] - n.br[0]);
    EXPECT_LT(sideL * sideR, 0.0) << st;
    // The end frame: origin at the midpoint of the top crossbar, y axis along T_R → T_L.
    const Pose2 f = seg.moduleTransform(0, st);
    EXPECT_NEAR(f.x, (n.tl[0] + n.tr[0]) / 2, 1e-12);
    EXPECT_NEAR(f.y, (n.tl[1] + n.tr[1]) / 2, 1e-12);
    EXPECT_NEAR(-std::sin(f.theta) * s, n.tl[0] - n.tr[0], 1e-12);
    EXPECT_NEAR(std::cos(f.theta) * s, n.tl[1] - n.tr[1], 1e-12);
  }
}

GTEST_TEST(Vgt, PaperModuleHasEightDistinctFrames) {
  const ArmSegment seg = ArmSegment::binaryVgt(1, 0.12, 0.2, 0.2);
  EXPECT_EQ(seg.statesPerModule(), 8);
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b) {
      const Pose2 &fa = seg.moduleTransform(0, a), &fb = seg.moduleTransform(0, b);
      const double d =
          std::hypot(fa.x - fb.x, fa.y - fb.y) + std::abs(dmg::wrapAngle(fa.theta - fb.theta));
      EXPECT_GT(d, 1e-3) << a << " vs " << b;
    }
}

GTEST_TEST(Vgt, ImpossibleParametersAreRefused) {
  auto message = [](double lMin, double lMax, double s) -> std::string {
    try {
      (void)ArmSegment::binaryVgt(3, lMin, lMax, s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(0.2, 0.12, 0.2).find("l_min < l_max"), std::string::npos);
  EXPECT_NE(message(0.2, 0.2, 0.2).find("l_min"), std::string::npos);
  EXPECT_NE(message(-0.1, 0.2, 0.2).find("l_min"), std::string::npos);
  EXPECT_NE(message(0.12, 0.2, 0.0).find("'s'"), std::string::npos);
  // Bars too short to span the crossbar: |q1 − q3| < s < q1 + q3 fails.
  EXPECT_NE(message(0.05, 0.08, 0.2).find("do not intersect"), std::string::npos);
  EXPECT_THROW((void)ArmSegment::binaryVgt(0, 0.12, 0.2, 0.2), std::invalid_argument);
}

// ---- revolute ------------------------------------------------------------------------------

GTEST_TEST(Revolute, TwoLinksFourStopsByHand) {
  const double L1 = 0.5, L2 = 0.25;
  const ArmSegment seg = ArmSegment::revolute({L1, L2}, 4);
  EXPECT_EQ(seg.statesPerModule(), 4);
  EXPECT_EQ(seg.stops(), 4);
  // (1, 1): up along y, then another quarter turn to face −x.
  expectPoseNear(seg.forward({1, 1}), Pose2{-0.25, 0.5, kPi}, 1e-12);
  // (0, 3): along x, then a quarter turn clockwise.
  expectPoseNear(seg.forward({0, 3}), Pose2{0.5, -0.25, -kPi / 2}, 1e-12);
  // (2, 0): both links along −x.
  expectPoseNear(seg.forward({2, 0}), Pose2{-0.75, 0.0, kPi}, 1e-12);
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      const double p1 = kPi / 2 * a, p2 = kPi / 2 * (a + b);
      expectPoseNear(
          seg.forward({a, b}),
          Pose2{L1 * std::cos(p1) + L2 * std::cos(p2), L1 * std::sin(p1) + L2 * std::sin(p2), p2},
          1e-12);
    }
  // Quarter turns are exact.
  EXPECT_EQ(seg.moduleTransform(0, 1).x, 0.0);
  EXPECT_EQ(seg.moduleTransform(1, 2).y, 0.0);
}

GTEST_TEST(Revolute, FramesOfEachLink) {
  const ArmSegment seg = ArmSegment::revolute({0.2, 0.3, 0.4}, 60);
  const std::vector<int> st{5, 50, 17};
  const auto f = seg.frames(st);
  ASSERT_EQ(f.size(), 4u);
  expectPoseNear(f[0], Pose2{}, 0);
  double phi = 0, x = 0, y = 0;
  const double L[3] = {0.2, 0.3, 0.4};
  for (int i = 0; i < 3; ++i) {
    phi += 2 * kPi * st[i] / 60;
    x += L[i] * std::cos(phi);
    y += L[i] * std::sin(phi);
    expectPoseNear(f[i + 1], Pose2{x, y, phi}, 1e-12, std::to_string(i));
  }
  expectPoseNear(f.back(), seg.forward(st), 1e-15);
  EXPECT_NEAR(seg.reach(), 0.9, 1e-12);
}

GTEST_TEST(Revolute, BadParametersAreRefused) {
  EXPECT_THROW((void)ArmSegment::revolute({0.2, -0.1}, 4), std::invalid_argument);
  EXPECT_THROW((void)ArmSegment::revolute({0.2}, 0), std::invalid_argument);
  EXPECT_THROW((void)ArmSegment::revolute({}, 4), std::invalid_argument);
  EXPECT_NO_THROW((void)ArmSegment::revolute({0.2, 0.0}, 1));
  const ArmSegment seg = ArmSegment::revolute({0.2, 0.3}, 4);
  EXPECT_THROW((void)seg.forward({1}), std::invalid_argument);
  EXPECT_THROW((void)seg.forward({1, 4}), std::invalid_argument);
  EXPECT_THROW((void)seg.moduleTransform(2, 0), std::out_of_range);
  EXPECT_THROW((void)seg.vgtNodes(0), std::logic_error);
}

// ---- composition ---------------------------------------------------------------------------

GTEST_TEST(ArmComposition, TwoModuleVgtIsTheProductOfItsModules) {
  const ArmSegment two = ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2);
  const ArmSegment one = ArmSegment::binaryVgt(1, 0.12, 0.2, 0.2);
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      const Pose2 expected = one.forward({a}) * one.forward({b});
      expectPoseNear(two.forward({a, b}), expected, 1e-12);
      const auto f = two.frames({a, b});
      ASSERT_EQ(f.size(), 3u);
      expectPoseNear(f[1], one.forward({a}), 1e-15);
      expectPoseNear(f[2], expected, 1e-12);
    }
}

GTEST_TEST(ArmComposition, ArmIsTheProductOfItsSegments) {
  Arm arm;
  arm.segments.push_back(ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2));
  arm.segments.push_back(ArmSegment::revolute({0.2, 0.3}, 12));
  EXPECT_EQ(arm.modules(), 4);
  EXPECT_EQ(arm.configurationCount(), 64.0L * 144.0L);
  EXPECT_NEAR(arm.reach(), arm.segments[0].reach() + 0.5, 1e-12);
  const std::vector<int> st{3, 6, 5, 11};
  const Pose2 expected = arm.segments[0].forward({3, 6}) * arm.segments[1].forward({5, 11});
  expectPoseNear(arm.forward(st), expected, 1e-12);
  const auto f = arm.frames(st);
  ASSERT_EQ(f.size(), 5u);
  expectPoseNear(f[2], arm.segments[0].forward({3, 6}), 1e-12);
  expectPoseNear(f[4], expected, 1e-12);
  EXPECT_THROW((void)arm.forward({1, 2, 3}), std::invalid_argument);
}

GTEST_TEST(ArmComposition, ConfigurationIndexIsMixedRadix) {
  const ArmSegment seg = ArmSegment::revolute({0.1, 0.1, 0.1}, 5);
  EXPECT_EQ(seg.configuration(0), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(seg.configuration(1), (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(seg.configuration(5 * 5 * 2 + 5 * 3 + 4), (std::vector<int>{2, 3, 4}));
  EXPECT_THROW((void)seg.configuration(125), std::out_of_range);
}

GTEST_TEST(ArmComposition, ConfigurationCounts) {
  EXPECT_EQ(ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2).configurationCount(), 262144.0L);
  EXPECT_EQ(ArmSegment::revolute({0.2, 0.3, 0.3}, 60).configurationCount(), 216000.0L);
  const ArmSegment vgt12 = ArmSegment::binaryVgt(12, 0.12, 0.2, 0.2);
  EXPECT_EQ(vgt12.configurationCount(), 68719476736.0L);  // 8^12 = 2^36
  EXPECT_FALSE(vgt12.bruteForceFeasible());
  EXPECT_TRUE(ArmSegment::binaryVgt(10, 0.12, 0.2, 0.2).bruteForceFeasible());
  Arm arm;
  arm.segments.assign(2, ArmSegment::revolute({0.2, 0.3, 0.3}, 60));
  EXPECT_EQ(dmg::configurationCount(arm), 46656000000.0L);  // 60^6
}

// ---- arm files -----------------------------------------------------------------------------

GTEST_TEST(ArmYaml, LoadsThePaperVgt) {
  const Arm arm = dmg::loadArm(std::string(DMG_SOURCE_DIR) + "/maps/arms/vgt12.yaml");
  EXPECT_EQ(arm.name, "vgt12");
  ASSERT_EQ(arm.segments.size(), 2u);
  for (const auto& seg : arm.segments) {
    EXPECT_EQ(seg.type(), ArmSegment::Type::BinaryVgt);
    EXPECT_EQ(seg.modules(), 6);
    EXPECT_DOUBLE_EQ(seg.lMin(), 0.12);
    EXPECT_DOUBLE_EQ(seg.lMax(), 0.2);
    EXPECT_DOUBLE_EQ(seg.s(), 0.2);
  }
  EXPECT_EQ(arm.modules(), 12);
  EXPECT_EQ(arm.configurationCount(), 68719476736.0L);
}

GTEST_TEST(ArmYaml, LoadsThePaperRevolute) {
  const Arm arm = dmg::loadArm(std::string(DMG_SOURCE_DIR) + "/maps/arms/revolute6.yaml");
  ASSERT_EQ(arm.segments.size(), 2u);
  EXPECT_EQ(arm.segments[0].links(), (std::vector<double>{0.2, 0.3, 0.3}));
  EXPECT_EQ(arm.segments[1].links(), (std::vector<double>{0.2, 0.3, 0.4}));
  for (const auto& seg : arm.segments) {
    EXPECT_EQ(seg.type(), ArmSegment::Type::Revolute);
    EXPECT_EQ(seg.stops(), 60);
  }
  EXPECT_NEAR(arm.reach(), 1.7, 1e-12);
}

GTEST_TEST(ArmYaml, SegmentsListAndDefaults) {
  const Arm arm = dmg::parseArm(
      "segments:\n"
      "  - {type: binary_vgt, modules: 4, l_min: 0.12, l_max: 0.2, s: 0.2, split: [1, 3]}\n"
      "  - type: revolute\n"
      "    stops: 12\n"
      "    links: [0.2, 0.3]\n",
      "inline");
  ASSERT_EQ(arm.segments.size(), 3u);
  EXPECT_EQ(arm.segments[0].modules(), 1);
  EXPECT_EQ(arm.segments[1].modules(), 3);
  EXPECT_EQ(arm.segments[2].type(), ArmSegment::Type::Revolute);
  EXPECT_EQ(arm.segments[2].stops(), 12);
  EXPECT_TRUE(arm.name.empty());
}

namespace {

// Writes `text` to a file in the test's temporary directory and returns loadArm's error.
std::string loadError(const std::string& name, const std::string& text,
                      std::string* path = nullptr) {
  const std::string file = ::testing::TempDir() + "dmg_arm_" + name + ".yaml";
  {
    std::ofstream out(file);
    out << text;
  }
  if (path) *path = file;
  try {
    (void)dmg::loadArm(file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << name;
  return "";
}

void expectError(const std::string& name, const std::string& text,
                 const std::vector<std::string>& fragments) {
  std::string file;
  const std::string msg = loadError(name, text, &file);
  EXPECT_NE(msg.find(file), std::string::npos) << "file not named: " << msg;
  for (const auto& f : fragments)
    EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
}

const std::string kVgt = "type: binary_vgt\nl_min: 0.12\nl_max: 0.2\ns: 0.2\n";

}  // namespace

GTEST_TEST(ArmYaml, ErrorsNameFileFieldAndExpectation) {
  expectError("missing", "type: binary_vgt\nmodules: 6\nl_min: 0.12\ns: 0.2\n",
              {"'l_max'", "missing"});
  expectError("wrongtype", kVgt + "modules: six\n", {"'modules'", "expected an integer", "six"});
  expectError("fractional", kVgt + "modules: 2.5\n", {"'modules'", "expected an integer"});
  expectError("notnumber", "type: binary_vgt\nmodules: 2\nl_min: [1]\nl_max: 0.2\ns: 0.2\n",
              {"'l_min'", "expected a number"});
  expectError("negative", "type: revolute\nstops: 4\nlinks: [0.2, -0.1]\n",
              {"'links[1]'", ">= 0", "line 3"});
  expectError("negvgt", "type: binary_vgt\nmodules: 2\nl_min: -0.12\nl_max: 0.2\ns: 0.2\n",
              {"'l_min'", "> 0"});
  expectError("order", "type: binary_vgt\nmodules: 2\nl_min: 0.2\nl_max: 0.12\ns: 0.2\n",
              {"'l_min'", "l_min < l_max"});
  expectError("geometry", "type: binary_vgt\nmodules: 2\nl_min: 0.05\nl_max: 0.08\ns: 0.2\n",
              {"'l_min', 'l_max', 's'", "do not intersect"});
  expectError("stops", "type: revolute\nstops: 0\nlinks: [0.2]\n", {"'stops'", "K in [1"});
  expectError("split", kVgt + "modules: 12\nsplit: [6, 5]\n",
              {"'split'", "summing to 12", "sum of 11"});
  expectError("splitzero", kVgt + "modules: 12\nsplit: [12, 0]\n", {"'split[1]'", "positive"});
  expectError("toolarge", kVgt + "modules: 12\n", {"'modules'", "brute-force limit 2^32", "split"});
  expectError("toolargesplit", kVgt + "modules: 12\nsplit: [11, 1]\n",
              {"'split'", "brute-force limit"});
  expectError("revtoolarge", "type: revolute\nstops: 60\nlinks: [1, 1, 1, 1, 1, 1]\n",
              {"'links'", "60^6"});
  expectError("unknown", kVgt + "modules: 2\nlmax: 0.3\n", {"'lmax'", "unknown key"});
  expectError("type", "type: prismatic\n", {"'type'", "binary_vgt or revolute", "prismatic"});
  expectError("notype", "modules: 3\n", {"'type'", "missing"});
  expectError("segments", "segments:\n  - type: revolute\n    stops: 4\n    links: 0.3\n",
              {"'segments[0].links'", "list of link lengths"});
  expectError("segmentsgeom",
              "segments:\n  - {type: revolute, stops: 4, links: [1]}\n"
              "  - {type: binary_vgt, modules: 1, l_min: 0.01, l_max: 0.02, s: 1}\n",
              {"segments[1]", "do not intersect"});
  expectError("syntax", "type: [binary_vgt\nmodules: 2\n", {"YAML syntax error", "line"});
  expectError("scalar", "just a string\n", {"expected a mapping"});
  expectError("empty", "", {"expected a mapping"});
}

GTEST_TEST(ArmYaml, MissingFileIsNamed) {
  const std::string path = ::testing::TempDir() + "dmg_arm_does_not_exist.yaml";
  try {
    (void)dmg::loadArm(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}
