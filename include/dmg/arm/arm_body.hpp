// The bodies of a discretely actuated planar arm: every link is a rigid rectangle, placed from
// the arm's frames. Pure geometry (no collision checking against a map, no OMPL): the validity
// checker (dmg/ompl/arm/arm_validity_checker.hpp), the motion validator and the pictures all
// place links here, whatever the state space the configuration comes from.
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
// and are "adjacent" (ArmBody::adjacent): they always touch, so their whole rectangles are not
// checked against each other.
//
// Links folding over each other at a revolute joint. All links lie in one plane, so two links
// that meet at a revolute joint — the joint's link (ArmLink::revolute, from its joint, node a)
// and the link it turns against there: the previous revolute link, ending at the joint, or the
// top crossbar of a VGT module, whose centre the joint is — collide when they overlap away from
// the joint: when their parts farther than c = ArmBodyOptions::jointClearance (default: the
// link width w) from the joint, measured along each link's axis, share a point. A link ending
// at the joint keeps [c, L] from it (nothing when L <= c); a crossbar keeps its two halves
// beyond c from its centre. The other adjacent pairs are exempt: the links of the VGT truss
// (fixed geometry) and a VGT module's bottom crossbar on the end of a revolute link (a rigid
// mount, not a joint).
// The largest turn. Let two links of width w leave the joint at an angle α to each other
// (α = π − |φ| for a revolute joint turned by φ; straight: α = π). Their kept parts, the strips
// t ∈ [c, L], |v| <= w/2 along each, are mirror images in the bisector of α; the point of each
// nearest the bisector is its inner corner at t = c, at signed distance c·sin(α/2) − (w/2)·cos(α/2)
// from it. So they share a point (on the bisector) iff tan(α/2) <= w / (2c), whatever the
// lengths (both > c): a joint may turn by |φ| < φ_max = π − 2·atan(w / (2c)). With c = w,
// φ_max = π − 2·atan(1/2) = π − atan(4/3) ≈ 2.2143 rad (126.87°): of 60 stops (6° each) a joint
// may take stops 0..21 and 39..59, and 22..38 fold its links over each other
// (tests/ompl/arm/test_arm_fold.cpp checks this and the angle itself). A revolute link on a VGT top
// crossbar leaves it at a right angle when straight (α = π/2 − |φ| to the nearer half), so
// there |φ| < π/2 − 2·atan(w / (2c)) ≈ 36.87° (c = w, s/2 > c).
//
// Where a configuration comes from (ArmPosture). The links of a configuration depend on two
// things only: each VGT module's state (which actuators are at l_max: the shapes of its links)
// and the arm's frames (where every node is). A lattice configuration gives both through
// Arm::frames; continuous joint angles give the frames through ArmSegment::revoluteTransformAt
// and no VGT states. So ArmBody::links(ArmPosture) serves any state space, and links(states) is
// the lattice's special case, exactly.
//
// Thread safety: an ArmBody is immutable after construction; every method is const.
#pragma once

#include <array>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/geometry/geometry.hpp"

namespace dmg {

struct ArmBodyOptions {
  double linkWidth = 0.01;    ///< width of every link rectangle (m), > 0
  Pose2 base;                 ///< the arm's base frame in the world
  bool selfCollision = true;  ///< check the links against each other (the header)
  /// c (m): at a revolute joint only the parts of its two links farther than c from the joint
  /// are checked against each other (the header); <= 0: the link width. ArmBody::options()
  /// holds the value used. Throws (ArmBody) when not finite.
  double jointClearance = 0;
};

/// One placed link: a rectangle of `length` × width along the x axis of `pose`, starting at its
/// origin (body frame [0, length] × [−w/2, w/2]).
struct ArmLink {
  Point2 a, b;                             ///< the nodes it joins, in the world
  Pose2 pose;                              ///< origin a, x axis towards b
  int shape = 0;                           ///< index into ArmBody::shapeLengths()
  std::array<int, 3> nodes{{-1, -1, -1}};  ///< the node ids it touches (−1: unused)
  int module = 0;                          ///< the module it belongs to
  bool revolute = false;  ///< a revolute joint's link: it turns about node a (nodes[0])
};

/// What the links of one configuration are built from (the header), in any state space.
struct ArmPosture {
  /// One entry per module, base first: a VGT module's state (its links' shapes); a revolute
  /// joint's entry is not read (its link follows the frames).
  std::vector<int> states;
  /// modules() + 1 frames in the arm's base frame: the base (identity), then each module's end
  /// frame (as Arm::frames).
  std::vector<Pose2> frames;
};

/// The geometry of an arm's links (no collision checking).
class ArmBody {
 public:
  /// Throws std::invalid_argument for a width that is not finite and positive or a joint
  /// clearance that is not finite.
  ArmBody(const Arm& arm, const ArmBodyOptions& options);

  const Arm& arm() const { return arm_; }
  const ArmBodyOptions& options() const { return options_; }
  /// The placed links of a lattice configuration (one state per module, base first).
  std::vector<ArmLink> links(const std::vector<int>& states) const;
  /// The placed links of a posture (the header): the same links, order, shapes and node ids as
  /// links(states) for every posture of the arm. Throws std::invalid_argument for a posture of
  /// the wrong size.
  std::vector<ArmLink> links(const ArmPosture& posture) const;
  /// Distinct link lengths; ArmLink::shape indexes this.
  const std::vector<double>& shapeLengths() const { return lengths_; }
  /// The rectangle of a link of length L in its body frame.
  PolygonSet linkShape(double length) const;
  /// The world polygon of a placed link.
  Polygon polygon(const ArmLink& link) const;
  /// The links share a node (the header); says nothing about a joint between them.
  static bool adjacent(const ArmLink& a, const ArmLink& b);
  /// World frames: the base, then each module's end frame (Arm::frames moved by the base).
  std::vector<Pose2> frames(const std::vector<int>& states) const;
  /// World frames of a posture (its frames moved by the base).
  std::vector<Pose2> frames(const ArmPosture& posture) const;
  /// The placed links of a configuration between two lattice states: `states`, except that
  /// module `module` (global index) is a fraction t ∈ [0, 1] of its continuous motion towards
  /// state `target` — a VGT module's actuators change linearly in length from the old to the
  /// new lengths (ArmSegment::vgtNodesAt), a revolute joint turns the short way (a tie goes up,
  /// as ArmStateSpace::stepToward). t = 0 gives links(states) and t = 1 links(states with
  /// target), exactly; the links come in the same order and with the same nodes for every t.
  /// A VGT actuator between l_min and l_max keeps the l_min shape (the piece that
  /// ArmLinkChecker::checkLinks covers it with); its length is |b − a|. `frames`
  /// (optional) receives the world frames of the configuration. Throws std::out_of_range for
  /// a bad module, target or t.
  std::vector<ArmLink> linksBetween(const std::vector<int>& states, int module, int target,
                                    double t, std::vector<Pose2>* frames = nullptr) const;

 private:
  int shapeOf(double length);
  /// The links of `states` placed by world frames `f`; module `moving` (if >= 0) uses the
  /// given nodes and actuator lengths instead of its state's (VGT only).
  std::vector<ArmLink> build(const std::vector<int>& states, const std::vector<Pose2>& f,
                             int moving, const VgtNodes* movingNodes,
                             const std::array<double, 3>* movingLengths) const;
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
/// The self-collision of one pair (the header): non-adjacent links intersect; adjacent links
/// meeting at a revolute joint intersect away from it (joint clearance c); other adjacent pairs
/// never collide.
bool linksCollide(const ArmLink& a, const ArmLink& b, double width, double clearance);
/// The parts of `l` farther than c along its axis from `joint` (a point of its axis), as
/// linksCollide takes them: [0, s − c] and [s + c, len] (s the joint's position along l), those
/// of positive length, written to piece; returns how many.
int linkPartsAwayFromJoint(const ArmLink& l, const Point2& joint, double c, ArmLink piece[2]);

}  // namespace dmg
