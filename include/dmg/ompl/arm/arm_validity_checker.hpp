// Validity of a discretely actuated arm's configuration among planar obstacles: every link is a
// rigid planar body, checked against the map (a per-link-shape overlap grid, FCL where the
// grid is unsure) and against the arm's other links.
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
// Checks (ArmValidityChecker): a state is valid iff it satisfies the space's bounds, no link
// shares a point with the obstacles (exact and closed: touching counts; each link placed by its
// pose), and, unless disabled, no two links collide (linksCollide: non-adjacent links share a
// point, or adjacent ones fold over each other at a revolute joint as above; exact
// separating-axis tests on the rectangles, after a bounding-circle cull).
//
// The obstacle check of one placed link, per distinct link shape (ArmBody::shapeLengths(): the
// rectangle [0, L] × [−w/2, w/2], reference point the link's origin a):
//   grid Free       → no collision  (grid)
//   grid Collision  → collision     (grid)
//   Band / OutOfBounds → FclCollisionChecker::inCollision, one checker per shape (fcl)
// The grid is an SE(2) overlap grid (cspace.hpp) of that shape among the obstacles, classes only
// (storeOverlap = false), built in the constructor when ArmCheckerOptions::useGrid is set.
// Sound for the same reason as GridValidityChecker's: cspace.hpp's Free and Collision classes
// hold for every pose whose nearest sample has them (the margin covers the displacement to the
// nearest sample, cell·√2/2 + 2·r_max·sin(π/2N), r_max = √(L² + w²/4)), so a grid answer is
// FCL's answer; everything the grid is unsure of — poses within about the margin of an
// obstacle, and any pose outside its box — goes to FCL. The band is about the distance to the
// obstacles, not about thinness: a link far from every obstacle is Free. Thinness only takes
// away the Collision class (a link thinner than twice the margin, ~2 cm, erodes to nothing), so
// colliding links are answered by FCL. The copies of a lattice shape that checkLinks covers a VGT actuator between
// l_min and l_max with are placed links of that shape, so they are served the same way.
//
// The grids' box: the base ± (Arm::reach() + the longest shape length) on both axes. Every
// link origin is a truss node, a frame origin (within reach of the base) or a node at most s/2
// beside one; copies start on their link; the extra length is slack for the continuous motion
// between lattice states. A pose outside the box still gets FCL's answer, never "invalid".
// Default cell: the box's side / 256 (vgt12: 0.020 m, revolute6: 0.016 m), N = 72. Measured
// (tests/ompl/arm/test_arm_grid_checker.cpp, ReportTimings with DMG_ARM_GRID_SWEEP=1; bundled arms and map, w = 0.01 m, 2
// shared cores): the grid's share of link checks hardly depends on the cell — of isValid's link
// checks on uniform configurations 98.6 / 98.5 / 98.3 / 97.7 % (vgt12) at 0.005 / 0.01 / 0.02 /
// 0.04 m, on configurations touching obstacles 96 → 94 % (vgt12) and 83 → 80 % (revolute6),
// since what the grid cannot answer is mostly the colliding links themselves — and neither does
// the time per check (the obstacle part of isValid ~6× faster at every cell), while the build
// grows as N/cell² (0.25 s for vgt12's 2 grids and 0.45 s for revolute6's 3 at the defaults,
// 0.7–2 s at 0.01 m, 5–13 s at 0.005 m; 2.4 and 3.5 MB of classes at the defaults). Per isValid
// (uniform configurations): vgt12 36 → 27 µs (the obstacle part 10.4 → 1.8 µs; the rest is
// self-collision), revolute6 3.0 → 1.5 µs. 256 per side keeps the build bounded for any arm size; the remaining band is about
// equally the cell (cell·√2/2) and the rotation step (2·r_max·sin(π/2N) ≈ 0.01–0.02 m).
// No obstacles: no grids (FCL answers at once).
//
// Thread safety: the geometry and the grids are built once and never modified; the counters
// are atomic.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/StateValidityChecker.h>

#include "dmg/arm/arm.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"

namespace dmg {

struct ArmBodyOptions {
  double linkWidth = 0.01;      ///< width of every link rectangle (m), > 0
  Pose2 base;                   ///< the arm's base frame in the world
  bool selfCollision = true;    ///< check the links against each other (the header)
  /// c (m): at a revolute joint only the parts of its two links farther than c from the joint
  /// are checked against each other (the header); <= 0: the link width. ArmBody::options()
  /// holds the value used. Throws (ArmBody) when not finite.
  double jointClearance = 0;
};

/// One placed link: a rectangle of `length` × width along the x axis of `pose`, starting at its
/// origin (body frame [0, length] × [−w/2, w/2]).
struct ArmLink {
  Point2 a, b;                 ///< the nodes it joins, in the world
  Pose2 pose;                  ///< origin a, x axis towards b
  int shape = 0;               ///< index into ArmBody::shapeLengths()
  std::array<int, 3> nodes{{-1, -1, -1}};  ///< the node ids it touches (−1: unused)
  int module = 0;              ///< the module it belongs to
  bool revolute = false;       ///< a revolute joint's link: it turns about node a (nodes[0])
};

/// The geometry of an arm's links (no collision checking).
class ArmBody {
 public:
  /// Throws std::invalid_argument for a width that is not finite and positive or a joint
  /// clearance that is not finite.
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
  /// The links share a node (the header); says nothing about a joint between them.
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

/// The overlap grids in front of FCL (see the header comment).
struct ArmCheckerOptions {
  bool useGrid = false;       ///< off: FCL only (the reference); the arm planning setup turns it on
  double gridCell = 0;        ///< grid cell (m); 0 = the grids' box side / 256 (see above)
  int gridOrientations = 72;  ///< N
  unsigned gridThreads = 0;   ///< threads of the grid build; 0 = all
};

/// Exact separating-axis test of two placed link rectangles of width w (touching counts).
bool linksIntersect(const ArmLink& a, const ArmLink& b, double width);
/// The self-collision of one pair (the header): non-adjacent links intersect; adjacent links
/// meeting at a revolute joint intersect away from it (joint clearance c); other adjacent pairs
/// never collide.
bool linksCollide(const ArmLink& a, const ArmLink& b, double width, double clearance);

class ArmValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// si's state space must be an ArmStateSpace (std::invalid_argument otherwise); `obstacles`
  /// in world coordinates (normalized, see geometry.hpp).
  /// With checker.useGrid, builds one overlap grid per link shape (cspace.hpp's exceptions for
  /// bad grid options).
  ArmValidityChecker(const ::ompl::base::SpaceInformationPtr& si, const PolygonSet& obstacles,
                     const ArmBodyOptions& options = {}, const ArmCheckerOptions& checker = {});

  bool isValid(const ::ompl::base::State* state) const override;
  /// The same answer for a configuration; `why` (optional) says what collides.
  bool check(const std::vector<int>& states, std::string* why = nullptr) const;
  /// The parts of the check, for tests and reports.
  /// Whether a link of shape `shape` placed at `pose` shares a point with the obstacles
  /// (grid first, FCL where the grid is unsure). Counted in gridAnswers()/fclAnswers().
  bool linkHitsObstacles(int shape, const Pose2& pose) const;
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
  /// The two links at the joint that turns are never such a pair — the link it turns against
  /// belongs to a lower module, the joint's link to `moving` or (after zero-length links) a
  /// higher one — so their fold is checked at every intermediate configuration.
  /// Counts as one check (checkCount).
  bool checkLinks(const std::vector<ArmLink>& links, int moving = -1, std::string* why = nullptr) const;

  const ArmBody& body() const { return body_; }
  const PolygonSet& obstacles() const { return obstacles_; }
  std::uint64_t checkCount() const { return checks_.load(std::memory_order_relaxed); }
  void resetCount() { checks_.store(0, std::memory_order_relaxed); }
  /// Link-against-obstacle answers by source (each placed link or copy is one answer).
  std::uint64_t gridAnswers() const { return grid_answers_.load(std::memory_order_relaxed); }
  std::uint64_t fclAnswers() const { return fcl_answers_.load(std::memory_order_relaxed); }
  void resetAnswerCounts();

  const ArmCheckerOptions& checkerOptions() const { return checker_; }
  /// The grid of shape `shape`, or nullptr (grid off, or no obstacles).
  const OverlapGrid* grid(int shape) const;
  /// The grids' x–y box (above), whether or not grids are used.
  Box2 gridBounds() const;
  double gridBuildSeconds() const { return grid_seconds_; }

 private:
  ArmBody body_;
  PolygonSet obstacles_;
  ArmCheckerOptions checker_;
  std::vector<FclCollisionChecker> fcl_;  ///< one per shape
  std::vector<std::shared_ptr<const OverlapGrid>> grids_;  ///< one per shape, or none
  double grid_seconds_ = 0;
  mutable std::atomic<std::uint64_t> checks_{0};
  mutable std::atomic<std::uint64_t> grid_answers_{0};
  mutable std::atomic<std::uint64_t> fcl_answers_{0};
};

}  // namespace dmg
