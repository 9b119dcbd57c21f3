// SE(2), the planar rigid motions, and the angle helpers every layer shares.
//
// Conventions (docs/conventions.md §1): a pose g = (x, y, θ) rotates by θ, then translates by
// (x, y); composition is the product of homogeneous matrices, g⁻¹ = (−R(θ)ᵀ(x, y), −θ).
// Angles are radians. Three ranges are used, each named by its helper: (−π, π] for poses and
// differences (wrapAngle), [0, 2π) for the orientation index of a grid (angleInTurn), and
// OMPL's SO(2) range [−π, π) for states handed to OMPL (wrapAngleSo2).
#pragma once

#include <array>

namespace dmg {

constexpr double kPi = 3.141592653589793238462643383279;
constexpr double kTwoPi = 6.283185307179586476925286766559;

/// The angle reduced to (−π, π]; non-finite angles are returned as they are.
double wrapAngle(double theta);

/// The angle reduced to [0, 2π).
double angleInTurn(double theta);

/// The angle reduced to [−π, π), the range of OMPL's SO2StateSpace (its satisfiesBounds and
/// enforceBounds), which the joint-angle arm space stores.
double wrapAngleSo2(double theta);

/// |a − b| on the circle, in [0, π], for a and b already in (−π, π]: one branch instead of a
/// remainder, since inverse kinematics calls it once per candidate configuration.
inline double angularDistance(double a, double b) {
  double d = a - b;
  if (d > kPi)
    d -= kTwoPi;
  else if (d < -kPi)
    d += kTwoPi;
  return d < 0 ? -d : d;
}

/// An element of SE(2): rotate by theta, then translate by (x, y). theta is not wrapped by
/// composition (it is the sum of the factors' angles); use wrapAngle() to reduce it.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  static Pose2 identity() { return {}; }
  /// Composition a·b (apply b in a's frame): (p_a + R(θ_a) p_b, θ_a + θ_b).
  Pose2 operator*(const Pose2& b) const;
  /// (−R(θ)ᵀ(x, y), −θ).
  Pose2 inverse() const;
  /// The world image R(θ)(px, py) + (x, y) of a point given in this frame.
  std::array<double, 2> apply(double px, double py) const;
};

inline Pose2 compose(const Pose2& a, const Pose2& b) { return a * b; }
inline Pose2 inverse(const Pose2& g) { return g.inverse(); }

/// The same element of SE(2) with the cosine and sine of its rotation kept beside θ, for the
/// loops that compose or invert the same frames millions of times (workspace enumeration,
/// inverse kinematics): a product then costs multiplications only, no cos/sin.
struct RotatedPose2 {
  double x = 0.0, y = 0.0;
  double c = 1.0, s = 0.0;  ///< cos θ, sin θ
  double theta = 0.0;       ///< as given; composition adds the angles without wrapping

  /// p with c, s computed from p.theta.
  static RotatedPose2 of(const Pose2& p);
  Pose2 pose() const { return {x, y, theta}; }
  /// this · b.
  RotatedPose2 operator*(const RotatedPose2& b) const {
    return {x + c * b.x - s * b.y, y + s * b.x + c * b.y, c * b.c - s * b.s, s * b.c + c * b.s,
            theta + b.theta};
  }
  /// this⁻¹ · q: q expressed in this frame (θ not wrapped).
  Pose2 inverseTimes(const Pose2& q) const {
    const double dx = q.x - x, dy = q.y - y;
    return {c * dx + s * dy, -s * dx + c * dy, q.theta - theta};
  }
};

}  // namespace dmg
