// The workspace as `dmg workspace` computes it (include/dmg/arm/arm_workspace.hpp), against the
// functions it composes: brute force of the joined arm and its support, the convolved density
// and its threshold, and the refusals of brute force. The accuracy of the convolution itself is
// tests/arm/test_convolved_density.cpp's.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "dmg/arm/arm_workspace.hpp"
#include "dmg/arm/segment_density.hpp"

namespace dmg {
namespace {

Arm vgt22() {
  Arm a;
  a.segments = {ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2), ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2)};
  return a;
}

ArmDensityOptions quiet() {
  ArmDensityOptions o;
  o.progress = false;
  return o;
}

std::size_t setSamples(const Field<float>& f) {
  return static_cast<std::size_t>(
      std::count_if(f.values().begin(), f.values().end(), [](float v) { return v > 0; }));
}

TEST(ArmWorkspace, BruteIsTheJoinedArmsBruteForceAndItsSupport) {
  const Arm arm = vgt22();
  const GridSpec g = reachGrid(arm, 0.02, 8);
  const ArmWorkspace w = armWorkspace(arm, g, WorkspaceMethod::Brute, false, quiet());
  const Field<float> expected = bruteForceDensity<float>(joinedSegment(arm), g);
  EXPECT_EQ(w.density.values(), expected.values());
  EXPECT_EQ(w.reach.values(), supportIndicator(expected).values());
  EXPECT_EQ(w.reachMode, ReachMode::Support);
  EXPECT_STREQ(toString(w.reachMode), "support");
  EXPECT_EQ(w.reachable, setSamples(w.reach));
  EXPECT_EQ(static_cast<double>(w.stats.configurations), 4096.0);  // 8^4
}

TEST(ArmWorkspace, ConvolveThresholdsTheDensity) {
  const Arm arm = vgt22();
  const GridSpec g = reachGrid(arm, 0.02, 8);
  const ArmDensityOptions o = quiet();
  const ArmWorkspace w = armWorkspace(arm, g, WorkspaceMethod::Convolve, false, o);
  EXPECT_EQ(w.density.values(), armDensity<float>(arm, g, o).values());
  const float maxValue = *std::max_element(w.density.values().begin(), w.density.values().end());
  for (std::size_t i = 0; i < w.density.size(); ++i)
    ASSERT_EQ(w.reach.data()[i], w.density.data()[i] > o.boundaryThreshold * maxValue ? 1.0f : 0.0f)
        << i;
  EXPECT_EQ(w.reachMode, ReachMode::Threshold);
  const ArmWorkspace b = armWorkspace(arm, g, WorkspaceMethod::Convolve, true, o);
  EXPECT_EQ(b.reach.values(), armReachableSet<float>(arm, g, o).values());
  EXPECT_EQ(b.reachMode, ReachMode::Boundary);
}

TEST(ArmWorkspace, BruteRefusesWhatItCannotEnumerate) {
  Arm big;
  big.segments = {ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2),
                  ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2)};
  try {
    (void)bruteForceArm(big);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("8^12 = 68719476736"), std::string::npos) << e.what();
  }
  Arm mixed = vgt22();
  mixed.segments.push_back(ArmSegment::revolute({0.2}, 4));
  EXPECT_THROW((void)armWorkspace(mixed, reachGrid(mixed, 0.05, 4), WorkspaceMethod::Brute),
               std::invalid_argument);
}

}  // namespace
}  // namespace dmg
