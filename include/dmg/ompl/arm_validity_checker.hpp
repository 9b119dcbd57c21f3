// Validity of a discretely actuated arm's configuration among planar obstacles: every link is a
// rigid planar body, checked against the map with FCL and against the arm's other links.
//
// The bodies (ArmBody). Links are thin rectangles of width w (ArmBodyOptions::linkWidth,
// 0.01 m by default) from one node to another:
//  * a binary_vgt module: its three actuators B_L→T_L, B_R→T_R, B_R→T_L and its top crossbar
//    T_L→T_R (ArmSegment::vgtNodes in the module's base frame from Arm::frames); the first
//    module of the arm (or after a revolute segment, or after a VGT of another crossbar
//    length) also has its bottom crossbar (the others share the previous module's top one);
//  * a revolute joint: its link from the joint's frame origin to the next frame's origin (zero
//    length links have no body).
// Each link names the truss nodes it joins — left, right and centre (frame origin) of each
// level; a crossbar holds all three of its level. Two links that share a node are joined there
// and are "adjacent": they always touch and are not checked against each other.
//
// Checks (ArmValidityChecker): a state is valid iff it satisfies the space's bounds, no link
// shares a point with the obstacles (FclCollisionChecker, exact and closed: touching counts;
// one checker per distinct link length, each link placed by its pose), and, unless disabled, no
// two non-adjacent links share a point (exact separating-axis test on the rectangles, after a
// bounding-circle cull). A per-link-shape overlap grid (cspace.hpp) in front of FCL is not
// used: the links are thin, so almost every placed link would fall in the grid's band anyway.
//
// Thread safety: the geometry is built once and never modified; the check counter is atomic.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <ompl/base/StateValidityChecker.h>

#include "dmg/arm.hpp"
#include "dmg/geometry.hpp"
#include "dmg/ompl/fcl_world.hpp"

namespace dmg {

struct ArmBodyOptions {
  double linkWidth = 0.01;      ///< width of every link rectangle (m), > 0
  Pose2 base;                   ///< the arm's base frame in the world
  bool selfCollision = true;    ///< check non-adjacent links against each other
};

/// One placed link: a rectangle of `length` × width along the x axis of `pose`, starting at its
/// origin (body frame [0, length] × [−w/2, w/2]).
struct ArmLink {
  Point2 a, b;                 ///< the nodes it joins, in the world
  Pose2 pose;                  ///< origin a, x axis towards b
  int shape = 0;               ///< index into ArmBody::shapeLengths()
  std::array<int, 3> nodes{{-1, -1, -1}};  ///< the node ids it touches (−1: unused)
  int module = 0;              ///< the module it belongs to
};

/// The geometry of an arm's links (no collision checking).
class ArmBody {
 public:
  /// Throws std::invalid_argument for a width that is not finite and positive.
  ArmBody(const Arm& arm, const ArmBodyOptions& options);

  const Arm& arm() const { return arm_; }
  const ArmBodyOptions& options() const { return options_; }
  /// The placed links of a configuration (one state per module, base first).
  std::vector<ArmLink> links(const std::vector<int>& states) const;
  /// Distinct link lengths; ArmLink::shape indexes this.
  const std::vector<double>& shapeLengths() const { return lengths_; }
  /// The rectangle of a link of length L in its body frame.
  PolygonSet linkShape(double length) const;
  /// The world polygon of a placed link.
  Polygon polygon(const ArmLink& link) const;
  static bool adjacent(const ArmLink& a, const ArmLink& b);
  /// World frames: the base, then each module's end frame (Arm::frames moved by the base).
  std::vector<Pose2> frames(const std::vector<int>& states) const;
  /// The placed links of a configuration between two lattice states: `states`, except that
  /// module `module` (global index) is a fraction t ∈ [0, 1] of its continuous motion towards
  /// state `target` — a VGT module's actuators change linearly in length from the old to the
  /// new lengths (ArmSegment::vgtNodesAt), a revolute joint turns the short way (a tie goes up,
  /// as ArmStateSpace::stepToward). t = 0 gives links(states) and t = 1 links(states with
  /// target), exactly; the links come in the same order and with the same nodes for every t.
  /// A VGT actuator between l_min and l_max keeps the l_min shape (the piece that
  /// ArmValidityChecker::checkLinks covers it with); its length is |b − a|. `frames`
  /// (optional) receives the world frames of the configuration. Throws std::out_of_range for
  /// a bad module, target or t.
  std::vector<ArmLink> linksBetween(const std::vector<int>& states, int module, int target, double t,
                                    std::vector<Pose2>* frames = nullptr) const;

 private:
  int shapeOf(double length);
  /// The links of `states` placed by world frames `f`; module `moving` (if >= 0) uses the
  /// given nodes and actuator lengths instead of its state's (VGT only).
  std::vector<ArmLink> build(const std::vector<int>& states, const std::vector<Pose2>& f, int moving,
                             const VgtNodes* movingNodes, const std::array<double, 3>* movingLengths) const;
  Arm arm_;
  ArmBodyOptions options_;
  std::vector<double> lengths_;
  /// Per VGT segment, the nodes of each of the 8 states (empty for revolute segments).
  std::vector<std::vector<VgtNodes>> nodes_;
  /// Per segment: shape of l_min, l_max, s (VGT) or of each link (revolute).
  std::vector<std::vector<int>> shapes_;
};

/// Exact separating-axis test of two placed link rectangles of width w (touching counts).
bool linksIntersect(const ArmLink& a, const ArmLink& b, double width);

class ArmValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// si's state space must be an ArmStateSpace (std::invalid_argument otherwise); `obstacles`
  /// in world coordinates (normalized, see geometry.hpp).
  ArmValidityChecker(const ::ompl::base::SpaceInformationPtr& si, const PolygonSet& obstacles,
                     const ArmBodyOptions& options = {});

  bool isValid(const ::ompl::base::State* state) const override;
  /// The same answer for a configuration; `why` (optional) says what collides.
  bool check(const std::vector<int>& states, std::string* why = nullptr) const;
  /// The parts of the check, for tests and reports.
  bool obstacleCollision(const std::vector<ArmLink>& links, int* which = nullptr) const;
  bool selfCollision(const std::vector<ArmLink>& links, int* first = nullptr, int* second = nullptr) const;
  /// The check of an explicit list of placed links, e.g. an intermediate configuration from
  /// ArmBody::linksBetween: obstacles, then (unless disabled) self-collision. A link's length
  /// is |b − a|; when that is not its shape's length (an actuator between l_min and l_max) the
  /// link is covered exactly by ⌈|b − a| / L⌉ overlapping copies of its shape of length L ≤
  /// |b − a| (std::logic_error if longer), so the FCL checkers of the lattice shapes serve.
  /// `moving` >= 0 names the one module that moves in a lattice step: links of lower modules
  /// are fixed and links of higher ones move rigidly together, so fixed links are not checked
  /// against the obstacles, and pairs of two fixed or two rigid links are not checked against
  /// each other — both are as at the step's lattice ends, which the caller checks in full.
  /// Counts as one check (checkCount).
  bool checkLinks(const std::vector<ArmLink>& links, int moving = -1, std::string* why = nullptr) const;

  const ArmBody& body() const { return body_; }
  const PolygonSet& obstacles() const { return obstacles_; }
  std::uint64_t checkCount() const { return checks_.load(std::memory_order_relaxed); }
  void resetCount() { checks_.store(0, std::memory_order_relaxed); }

 private:
  ArmBody body_;
  PolygonSet obstacles_;
  std::vector<FclCollisionChecker> fcl_;  ///< one per shape
  mutable std::atomic<std::uint64_t> checks_{0};
};

}  // namespace dmg
