// The split rule (include/dmg/arm/arm_split.hpp) against the chain it cuts: the pieces compose
// to the whole chain's forward kinematics, and every refusal says which part and why.
#include <gtest/gtest.h>

#include <climits>
#include <random>
#include <string>
#include <vector>

#include "dmg/arm/arm_split.hpp"

namespace dmg {
namespace {

void expectSplitError(const ArmSegment& whole, const std::vector<long long>& parts,
                      SplitError::Kind kind, std::size_t part,
                      const std::vector<std::string>& needles) {
  try {
    (void)splitSegment(whole, parts);
    ADD_FAILURE() << "no SplitError";
  } catch (const SplitError& e) {
    EXPECT_EQ(e.kind, kind) << e.what();
    EXPECT_EQ(e.part, part) << e.what();
    for (const std::string& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

// The same module transforms in the same order, only grouped differently: the products agree
// to rounding, a few ulp of the ~1 m reach per module, far below the 1e-12 m tolerance.
TEST(SplitSegment, PiecesComposeToTheWholeChain) {
  const std::vector<std::pair<ArmSegment, std::vector<long long>>> cases = {
      {ArmSegment::binaryVgt(7, 0.12, 0.2, 0.2), {3, 1, 3}},
      {ArmSegment::revolute({0.2, 0.3, 0.1, 0.4, 0.25}, 12), {2, 3}}};
  std::mt19937 rng(7);
  for (const auto& [whole, parts] : cases) {
    Arm arm;
    arm.segments = splitSegment(whole, parts);
    ASSERT_EQ(arm.segments.size(), parts.size());
    for (std::size_t i = 0; i < parts.size(); ++i) EXPECT_EQ(arm.segments[i].modules(), parts[i]);
    for (int k = 0; k < 50; ++k) {
      std::vector<int> states(whole.modules());
      for (int& s : states)
        s = std::uniform_int_distribution<int>(0, whole.statesPerModule() - 1)(rng);
      const Pose2 a = whole.forward(states), b = arm.forward(states);
      EXPECT_NEAR(a.x, b.x, 1e-12);
      EXPECT_NEAR(a.y, b.y, 1e-12);
      EXPECT_NEAR(a.theta, b.theta, 1e-12);
    }
  }
}

TEST(SplitSegment, NoPartsKeepTheChain) {
  const ArmSegment whole = ArmSegment::revolute({0.2, 0.3}, 60);
  const std::vector<ArmSegment> out = splitSegment(whole, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].modules(), 2);
  EXPECT_EQ(out[0].stops(), 60);
}

TEST(SplitSegment, RefusalsNameThePartAndTheRule) {
  const ArmSegment vgt6 = ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2);
  expectSplitError(vgt6, {2, 0, 4}, SplitError::Kind::NotPositive, 1, {"positive integer, got 0"});
  expectSplitError(vgt6, {2, 3}, SplitError::Kind::WrongSum, 2,
                   {"summing to 6 ('modules')", "sum of 5"});
  expectSplitError(vgt6, {LLONG_MAX, LLONG_MAX}, SplitError::Kind::WrongSum, 2,
                   {"summing to 6"});  // no overflow
  expectSplitError(ArmSegment::revolute({0.1, 0.2, 0.3}, 4), {1, 1}, SplitError::Kind::WrongSum, 2,
                   {"the number of 'links'"});
  const ArmSegment vgt12 = ArmSegment::binaryVgt(12, 0.12, 0.2, 0.2);
  expectSplitError(
      vgt12, {}, SplitError::Kind::TooLarge, 0,
      {"8^12 = 68719476736 configurations", "brute-force limit 2^32", "expected a 'split'"});
  expectSplitError(vgt12, {1, 11}, SplitError::Kind::TooLarge, 1,
                   {"segment of 11 modules", "smaller parts"});
  EXPECT_EQ(splitSegment(vgt12, {6, 6}).size(), 2u);  // 8^6 each
}

TEST(ResplitArm, JoinsTheSegmentsThenCuts) {
  Arm arm;
  arm.name = "two";
  arm.segments = {ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2),
                  ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2)};
  const Arm cut = resplitArm(arm, {1, 4});
  EXPECT_EQ(cut.name, "two");
  ASSERT_EQ(cut.segments.size(), 2u);
  EXPECT_EQ(cut.segments[0].modules(), 1);
  EXPECT_EQ(cut.segments[1].modules(), 4);
  arm.segments.push_back(ArmSegment::revolute({0.2}, 4));
  EXPECT_THROW((void)resplitArm(arm, {6}), std::invalid_argument);  // different kinds
}

TEST(CountText, EveryDigitBelow1e15) {
  EXPECT_EQ(countText(68719476736.0L), "68719476736");
  EXPECT_EQ(countText(999999999999999.0L), "999999999999999");
  EXPECT_EQ(countText(4.7e20L), "4.7e+20");
}

}  // namespace
}  // namespace dmg
