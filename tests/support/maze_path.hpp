// A fixed path through maps/worlds/maze.yaml for pictures that must be repeatable (a planner's
// path is random): tests/io/test_world_image.cpp and bench/bench_plan_picture.cpp draw it.
#pragma once

#include <cmath>
#include <vector>

#include "dmg/core/se2.hpp"
#include "dmg/geometry/geometry.hpp"

namespace dmg::test {

/// The maze's serpentine, start to goal, every 2 cm, heading along the path.
inline std::vector<Pose2> mazePath() {
  const std::vector<Point2> w = {{2, 2},  {2, 3.2}, {18, 3.2}, {18, 7},  {2, 7},  {2, 11},
                                 {8, 11}, {12, 9},  {18, 9},   {18, 13}, {2, 13}, {2, 18}};
  std::vector<Pose2> dense;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double dx = w[i + 1].x - w[i].x, dy = w[i + 1].y - w[i].y;
    const int steps = static_cast<int>(std::ceil(std::hypot(dx, dy) / 0.02));
    for (int s = 0; s < steps; ++s)
      dense.push_back({w[i].x + dx * s / steps, w[i].y + dy * s / steps, std::atan2(dy, dx)});
  }
  dense.push_back({w.back().x, w.back().y, M_PI});
  return dense;
}

}  // namespace dmg::test
