// Continuous joint angles for revolute arms (see the header).
#include "dmg/ompl/arm/joint_angle_state_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SO2StateSpace.h>

#include "dmg/core/se2.hpp"
#include "dmg/ompl/arm/arm_motion_validator.hpp"
#include "dmg/ompl/arm/arm_validity_checker.hpp"

namespace dmg {

namespace ob = ::ompl::base;

namespace {

double& angleAt(ob::State* s, int joint) {
  return s->as<ob::CompoundState>()->components[joint]->as<ob::SO2StateSpace::StateType>()->value;
}
double angleAt(const ob::State* s, int joint) {
  return s->as<ob::CompoundState>()->components[joint]->as<ob::SO2StateSpace::StateType>()->value;
}

void expectCount(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw std::invalid_argument("ArmJointStateSpace: expected " + std::to_string(want) + " " +
                                what + ", got " + std::to_string(got));
}

}  // namespace

// ---- the space -----------------------------------------------------------------------------

ArmJointStateSpace::ArmJointStateSpace(const Arm& arm, double linkWidth)
    : arm_(arm), width_(linkWidth) {
  if (!(std::isfinite(linkWidth) && linkWidth > 0))
    throw std::invalid_argument("ArmJointStateSpace: link width must be finite and > 0");
  std::vector<double> lengths;
  for (std::size_t s = 0; s < arm.segments.size(); ++s) {
    const ArmSegment& seg = arm.segments[s];
    if (seg.type() != ArmSegment::Type::Revolute)
      throw std::invalid_argument(
          "ArmJointStateSpace: arm '" + arm.name + "' segment " + std::to_string(s) + " is " +
          seg.typeName() +
          "; continuous joint angles need a revolute arm (a binary VGT module has no joint "
          "angle: plan it on the lattice)");
    for (int m = 0; m < seg.modules(); ++m) {
      stops_.push_back(seg.stops());
      lengths.push_back(seg.links()[static_cast<std::size_t>(m)]);
    }
  }
  if (stops_.empty()) throw std::invalid_argument("ArmJointStateSpace: the arm has no joints");
  levers_.assign(lengths.size(), 0.0);
  double distal = 0;
  for (std::size_t i = lengths.size(); i-- > 0;) {
    distal += lengths[i];
    levers_[i] = distal + linkWidth / 2;
  }
  for (double r : levers_) addSubspace(std::make_shared<ob::SO2StateSpace>(), r);
  lock();
  setMotionResolution(linkWidth);
}

ArmJointStateSpace::ArmJointStateSpace(const Arm& arm, const ArmBodyOptions& body)
    : ArmJointStateSpace(arm, body.linkWidth) {}

void ArmJointStateSpace::setMotionResolution(double metres) {
  if (!(std::isfinite(metres) && metres > 0))
    throw std::invalid_argument("ArmJointStateSpace: motion resolution must be finite and > 0");
  resolution_ = metres;
  // StateSpace::setup() makes the longest valid segment getMaximumExtent() × fraction = metres.
  setLongestValidSegmentFraction(metres / getMaximumExtent());
}

unsigned int ArmJointStateSpace::validSegmentCount(const ob::State* a, const ob::State* b) const {
  // The base class's count, ⌈distance / longest valid segment⌉, with this space's lever-weighted
  // distance: not the compound's largest count over the joints taken one at a time.
  return std::max(1u, StateSpace::validSegmentCount(a, b));
}

bool ArmJointStateSpace::satisfiesBounds(const ob::State* state) const {
  // Closed [−π, π]: SO2's own test excludes π, which its interpolation can return.
  for (int j = 0; j < joints(); ++j) {
    const double v = angleAt(state, j);
    if (!(v >= -kPi && v <= kPi)) return false;
  }
  return true;
}

std::vector<double> ArmJointStateSpace::toVector(const ob::State* state) const {
  std::vector<double> v(stops_.size());
  for (int j = 0; j < joints(); ++j) v[static_cast<std::size_t>(j)] = angleAt(state, j);
  return v;
}

void ArmJointStateSpace::fromVector(const std::vector<double>& angles, ob::State* state) const {
  expectCount(angles.size(), stops_.size(), "joint angles");
  for (int j = 0; j < joints(); ++j) {
    const double a = angles[static_cast<std::size_t>(j)];
    if (!std::isfinite(a))
      throw std::invalid_argument("ArmJointStateSpace: joint " + std::to_string(j) +
                                  " angle is not finite");
    angleAt(state, j) = wrapAngleSo2(a);
  }
}

std::vector<double> ArmJointStateSpace::anglesOf(const std::vector<int>& stops) const {
  expectCount(stops.size(), stops_.size(), "stops");
  std::vector<double> out(stops.size());
  for (std::size_t j = 0; j < stops.size(); ++j) {
    const int K = stops_[j];
    if (stops[j] < 0 || stops[j] >= K)
      throw std::invalid_argument("ArmJointStateSpace: joint " + std::to_string(j) + " stop " +
                                  std::to_string(stops[j]) + " not in [0, " + std::to_string(K) +
                                  ")");
    out[j] =
        wrapAngleSo2(kTwoPi * stops[j] / K);  // the lattice's own angle expression (ArmSegment)
  }
  return out;
}

std::vector<int> ArmJointStateSpace::nearestStops(const std::vector<double>& angles) const {
  expectCount(angles.size(), stops_.size(), "joint angles");
  std::vector<int> out(angles.size());
  for (std::size_t j = 0; j < angles.size(); ++j) {
    const int K = stops_[j];
    const long k = std::lround(wrapAngleSo2(angles[j]) * K / kTwoPi);  // in [−K/2, K/2]
    out[j] = static_cast<int>(((k % K) + K) % K);
  }
  return out;
}

std::vector<Pose2> ArmJointStateSpace::frames(const std::vector<double>& angles) const {
  expectCount(angles.size(), stops_.size(), "joint angles");
  std::vector<Pose2> f{Pose2{}};
  f.reserve(angles.size() + 1);
  std::size_t j = 0;
  for (const ArmSegment& seg : arm_.segments)
    for (int m = 0; m < seg.modules(); ++m, ++j)
      f.push_back(f.back() * seg.revoluteTransformAt(m, angles[j]));
  return f;
}

Pose2 ArmJointStateSpace::forward(const std::vector<double>& angles) const {
  return frames(angles).back();
}

ArmPosture ArmJointStateSpace::posture(const std::vector<double>& angles) const {
  return {std::vector<int>(stops_.size(), 0), frames(angles)};
}

std::vector<double> ArmJointStateSpace::uniformConfiguration(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::vector<double> a(stops_.size());
  for (double& v : a) v = angle(rng);
  return a;
}

void ArmJointStateSpace::setOutOfBounds(ob::State* state) const {
  for (int j = 0; j < joints(); ++j) angleAt(state, j) = 4.0;
}

ob::MotionValidatorPtr ArmJointStateSpace::allocArmMotionValidator(
    const ob::SpaceInformationPtr& si, std::shared_ptr<const ArmLinkChecker> checker,
    double resolution) {
  if (!checker || checker->body().options().linkWidth != width_)
    throw std::invalid_argument(
        "ArmJointStateSpace: the checker's link width must be the space's (its levers)");
  setMotionResolution(resolution > 0 ? resolution : width_);
  // The sweep (arm_motion_validator.hpp): every configuration of the interpolation proven free.
  return std::make_shared<ArmJointMotionValidator>(si, std::move(checker));
}

}  // namespace dmg
