#include "dmg/core/se2.hpp"

#include <cmath>

namespace dmg {

double wrapAngle(double theta) {
  if (!std::isfinite(theta)) return theta;
  double r = std::remainder(theta, kTwoPi);  // [−π, π]
  if (r <= -kPi) r += kTwoPi;
  return r;
}

double angleInTurn(double theta) {
  double th = std::fmod(theta, kTwoPi);
  if (th < 0) th += kTwoPi;
  if (th >= kTwoPi) th -= kTwoPi;
  return th;
}

double wrapAngleSo2(double theta) {
  double v = std::fmod(theta, kTwoPi);
  if (v < -kPi)
    v += kTwoPi;
  else if (v >= kPi)
    v -= kTwoPi;
  return v;
}

Pose2 Pose2::operator*(const Pose2& b) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * b.x - s * b.y, y + s * b.x + c * b.y, theta + b.theta};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-(c * x + s * y), -(-s * x + c * y), -theta};
}

std::array<double, 2> Pose2::apply(double px, double py) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * px - s * py, y + s * px + c * py};
}

RotatedPose2 RotatedPose2::of(const Pose2& p) {
  return {p.x, p.y, std::cos(p.theta), std::sin(p.theta), p.theta};
}

}  // namespace dmg
