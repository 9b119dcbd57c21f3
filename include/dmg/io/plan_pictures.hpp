// Pictures of plans, for people who would rather look than read: `dmg plan --png`,
// `dmg plan-arm --png` and the demos draw with these. They take scene types and poses only,
// so the planning layers need no writer (ompl/se2/planning.hpp and ompl/arm/arm_planning.hpp
// give the poses and links to draw).
#pragma once

#include <string>
#include <vector>

#include "dmg/arm/arm_body.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/scene/problem.hpp"

namespace dmg {

/// The picture of the problem's world, the path `dense` (red; PlanOutcome::dense) and the robot
/// drawn along it about one robot radius apart, start green, goal red: the problem's bounds,
/// `maxPixels` along the longer side. In memory, for callers that show it themselves (the
/// Python module's PlanResult.picture()).
RgbImage planPicture(const Problem& problem, const std::vector<Pose2>& dense, int maxPixels = 900);
/// planPicture() written as a PNG.
void drawPlan(const Problem& problem, const std::vector<Pose2>& dense, const std::string& pngPath,
              int maxPixels = 900);

/// The picture of an arm's motion, from placed links: the map around the arm's reach, the arm
/// at `start` (green), at up to six configurations of `path` (blue, translucent) and at its
/// last (orange; `path` empty: no motion), the tip's `trace` (red) and the goal frame (a red
/// arrow). Links are drawn at least two pixels wide.
void drawArmMotion(const ArmBody& body, const World& world, const std::vector<ArmLink>& start,
                   const std::vector<std::vector<ArmLink>>& path, const std::vector<Point2>& trace,
                   const Pose2& goal, const std::string& pngPath, int maxPixels = 900);

}  // namespace dmg
