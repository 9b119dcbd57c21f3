// The merged IK answers of `dmg ik` (include/dmg/arm/ik_search.hpp): real configurations of the
// arm, best first by the sampler's own cost, each once, and no more than asked for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "dmg/arm/ik_search.hpp"

namespace dmg {
namespace {

TEST(IkSearch, RanksDistinctConfigurationsBestFirst) {
  Arm arm;
  arm.segments = {ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2),
                  ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2)};
  IkOptions o;
  o.progress = false;
  const DensityIkSampler ik(arm, o);
  const Pose2 goal = arm.forward({1, 2, 3, 4, 5, 6});
  const IkSearch s = searchIk(ik, goal, 30, 4, 1);
  ASSERT_FALSE(s.results.empty());
  EXPECT_LE(s.results.size(), 4u);
  std::set<std::vector<int>> seen;
  double previous = -1;
  for (const IkSample& r : s.results) {
    EXPECT_TRUE(seen.insert(r.states).second) << "a configuration twice";
    // The frame is the configuration's (forward kinematics, same products: 1e-12 for rounding).
    const Pose2 f = arm.forward(r.states);
    EXPECT_NEAR(f.x, r.frame.x, 1e-12);
    EXPECT_NEAR(f.y, r.frame.y, 1e-12);
    const double cost = r.positionError + ik.orientationWeight() * r.orientationError;
    EXPECT_GE(cost, previous);
    previous = cost;
  }
  // The goal is a configuration of the arm: the last segment's exact solve finds it.
  EXPECT_LT(s.results.front().positionError, 1e-9);
  EXPECT_EQ(searchIk(ik, goal, 30, 4, 1).results.front().states,
            s.results.front().states);  // seeded

  // The table: a header, then a line a result, its states last.
  const std::string table = s.table();
  EXPECT_EQ(static_cast<std::size_t>(std::count(table.begin(), table.end(), '\n')),
            s.results.size() + 1);
  EXPECT_EQ(table.rfind("  #  position error", 0), 0u);
  EXPECT_NE(table.find("\n  1  "), std::string::npos);
  std::string states;
  for (int v : s.results.front().states) states += (states.empty() ? "" : ",") + std::to_string(v);
  EXPECT_NE(table.find(states + "\n"), std::string::npos) << table;
  // Each frame's heading is printed in [−π, π], the same direction as the frame's.
  std::size_t at = 0;
  for (const IkSample& r : s.results) {
    at = table.find('(', table.find('\n', at) + 1);
    double x = 0, y = 0, theta = 0;
    ASSERT_EQ(std::sscanf(table.c_str() + at, "(%lf, %lf, %lf)", &x, &y, &theta), 3) << table;
    EXPECT_LE(std::abs(theta), 3.14160) << table;
    EXPECT_NEAR(std::cos(theta), std::cos(r.frame.theta), 1e-4) << table;
    EXPECT_NEAR(std::sin(theta), std::sin(r.frame.theta), 1e-4) << table;
  }
}

}  // namespace
}  // namespace dmg
