// The picture of an arm's motion (drawArmMotion, arm_planning.hpp): the map around the arm's
// reach, the arm at its start (green), at up to six configurations along the path (blue,
// translucent) and at its end (orange), the tip's trace (red) and the goal frame as an arrow.
// Private.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dmg/arm/arm_body.hpp"
#include "dmg/io/world_image.hpp"
#include "dmg/scene/world.hpp"

namespace dmg::detail {

class ArmPicture {
 public:
  /// A canvas over the base ± 1.05 · reach and the world's extent, obstacles drawn.
  ArmPicture(const Arm& arm, const ArmBodyOptions& body, const World& world, int maxPixels);

  /// `path` holds the placed links of the configurations along the motion (start first; empty:
  /// no motion, only `start` is drawn); `trace` the tip's path.
  void drawMotion(const std::vector<ArmLink>& start, const std::vector<std::vector<ArmLink>>& path,
                  const std::vector<Point2>& trace);
  void drawGoal(const Pose2& goal, double reach);
  void write(const std::string& pngPath) const;

 private:
  WorldCanvas canvas;
  /// The arm's body with links at least two pixels wide, so thin links stay visible (the same
  /// arm, so the same shape indices as the checker's).
  ArmBody wideBody;

  void drawArm(const std::vector<ArmLink>& links, const std::array<std::uint8_t, 3>& rgb,
               double opacity);
};

}  // namespace dmg::detail
