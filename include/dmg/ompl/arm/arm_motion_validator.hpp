// Motion validity of a discretely actuated arm: every configuration of the continuous motion
// between two states is free of the obstacles and of self-collision, not only the states.
//
// The motion model. On the lattice (ArmMotionValidator) a motion from a to b is ArmStateSpace's
// walk (one module changes per lattice step). Physically a step moves its module continuously:
// a VGT module's changing actuators extend or retract together, linearly in length, from the
// old to the new lengths; a revolute joint turns by 2π/K the short way. Meanwhile the whole
// distal arm swings rigidly with the module's end frame (a base-module switch of the 12-module
// VGT swings the tip by up to ~39°), so checking the lattice points alone (OMPL's
// DiscreteMotionValidator over validSegmentCount() = the step count) lets the tip pass through
// an obstacle between two valid states. In continuous joint angles (ArmJointMotionValidator,
// for ArmJointStateSpace) a motion is OMPL's interpolation: every joint turns at a constant rate
// the short way, all at once.
//
// ---- Why it is sound: clearance sums ---------------------------------------------------------
// A motion (a lattice step, or a joint-space motion) is a path C(t), t ∈ [0, 1], of placed links
// (ArmBody::linksBetween; ArmBody::links of the interpolated angles). Let V_ℓ bound the speed of
// every point of link ℓ (metres per unit of t) on an interval [t_a, t_b]. Then D_ℓ(t_a, t_b) =
// V_ℓ·(t_b − t_a) bounds how far any point of the link travels from t_a to any t in between, and
// from t to t_b, and the two add up to D_ℓ: the bound is additive along t (a speed, an arc, not
// the chord between two configurations).
//  * Obstacles. If c_ℓ(t_a) + c_ℓ(t_b) > D_ℓ(t_a, t_b), c the clearance of the link's
//    rectangle, the link is free at every t in between: its rectangle at t lies within
//    V_ℓ(t − t_a) of its rectangle at t_a, so it misses the obstacles if V_ℓ(t − t_a) < c_ℓ(t_a);
//    otherwise V_ℓ(t_b − t) = D_ℓ − V_ℓ(t − t_a) ≤ D_ℓ − c_ℓ(t_a) < c_ℓ(t_b), and the same holds
//    from t_b.
//  * Self-collision, for each pair (i, k) that ArmLinkChecker checks: non-adjacent links by
//    their rectangles; adjacent links meeting at a revolute joint by their parts beyond the
//    joint clearance (linksCollide), which are sub-rectangles riding on their links; other
//    adjacent pairs never collide and are not checked. With d_ik the distance between the two
//    (sets of) rectangles, d_ik(t_a) + d_ik(t_b) > D_ik(t_a, t_b) proves the pair apart in
//    between by the same argument, D_ik bounding how much the distance can change: D_i + D_k on
//    the lattice; in joint angles the relative speed of link k in link i's frame, below.
//    A pair whose links move rigidly together (both before the moving module, or both carried
//    by it) keeps its distance and is not checked, as links before the moving module are not
//    checked against the obstacles: they are as at the motion's ends.
// The ends are checked in full by the caller (ArmValidityChecker, OMPL's convention for the
// first state). An interval where some link or pair falls short is halved — only those are
// asked again at the midpoint; every other one is already proven free on the whole interval —
// until each passes, until a configuration collides (a clearance or distance of 0: invalid),
// or until a failing link's or pair's D is at most the floor kArmMotionFloor × (arm reach +
// longest link + w), below which the motion is called invalid: a motion that passes within
// about the floor (~2.4e-6 m for vgt12) of an obstacle or of itself may be refused, never
// accepted through one. The sums carry a relative slack of 1e-9 and an absolute one of
// 1e-12 × that scale for rounding; the floor is far above the exact check's ~1e-9 m touching
// tolerance, so a clearance rounded near 0 certifies nothing.
//
// Clearances: PlanarCollisionChecker::clearance (the exact 2-D distance, planar_collision.hpp),
// one checker per link shape [0, L] × [−w/2, w/2] (ArmBody::shapeLengths), built at
// construction. An actuator between l_min and l_max is the union of the ⌈len/L⌉ overlapping
// copies of its l_min shape that checkLinks places (their union is its rectangle exactly), so its
// clearance is their least; a lattice-length link whose length differs from its shape's by
// rounding has the difference taken off. The reach asked is the link's D over the whole motion:
// a clearance at least that certifies every sub-interval whose other end is free.
// Pair distances: the exact distance of closed rectangles (0 when linksIntersect says they
// meet; otherwise the least vertex–edge distance, exact for disjoint convex polygons), asked
// only when a bounding-circle lower bound does not already pass.
//
// ---- The speeds V (derivation) ----------------------------------------------------------------
// A link point is p = a + u (b − a) + v n̂ (u ∈ [0, 1], |v| ≤ w/2; a, b its nodes, n̂ its unit
// normal), the same (u, v) naming the same point at every t; every step below is the triangle
// inequality on velocities.
//  * Revolute lattice step of joint j (φ linear in t, |φ̇| = 2π·|stops moved|/K): links before
//    j are fixed (V = 0); every link from j on turns rigidly about the joint's origin o_j, which
//    is fixed, so |ṗ| = |φ̇|·|p − o_j| ≤ |φ̇|·ρ_ℓ, ρ_ℓ the largest distance of a corner of the
//    rectangle from o_j (the farthest point of a convex polygon is a vertex; constant in a
//    rigid turn about o_j). This is r·|Δφ|, the arc, not the chord 2r·|sin(Δφ/2)|.
//  * VGT lattice step of module j (q(t) = q_a + t (q_b − q_a), q̇ constant). B_L, B_R are fixed.
//    T_L keeps |T_L − B_L| = q1, |T_L − B_R| = q3, so e1·Ṫ_L = q̇1 and e3·Ṫ_L = q̇3, e1, e3 the
//    unit vectors from B_L and B_R to T_L, at the triangle's angle γ1 at T_L; solving the 2×2
//    system, |Ṫ_L| = √(q̇1² + q̇3² − 2 q̇1 q̇3 cos γ1)/sin γ1 ≤ (|q̇1| + |q̇3|)/sin γ1. T_R keeps
//    |T_R − B_R| = q2 and |T_R − T_L| = s, so e2·Ṫ_R = q̇2 and e_s·Ṫ_R = e_s·Ṫ_L, whence
//    |Ṫ_R| ≤ (|q̇2| + |Ṫ_L|)/sin γ2, γ2 the angle at T_R of the triangle B_R T_L T_R (sides q2,
//    s; opposite q3). On [t_a, t_b]: sin γ = 2·Area / (product of the two sides at γ), and
//    16·Area² = (x+y+z)(−x+y+z)(x−y+z)(x+y−z) (Heron) is a product of four factors linear in t
//    and positive (the triangle exists throughout, ArmSegment::vgtNodesAt), so at least the
//    product of each factor's smaller end value; each side is at most its larger end value.
//    That gives V_L ≥ |Ṫ_L| and V_R ≥ |Ṫ_R| on the interval. Then
//     - module j's links: |ṗ| ≤ (1 − u)|ȧ| + u|ḃ| + |v|·|dn̂/dt| ≤ max(|ȧ|, |ḃ|) +
//       (w/2)(|ȧ| + |ḃ|)/len_min, the node speeds 0 (B), V_L or V_R (T) and len_min the smaller
//       end length (a length is linear in t); the bottom crossbar has both nodes fixed (V = 0);
//     - links beyond j ride rigidly on the end frame E (origin o the midpoint of T_L T_R, y axis
//       along T_R → T_L): ṗ = ȯ + θ̇ × (p − o), |ȯ| ≤ (V_L + V_R)/2, |θ̇| ≤ (V_L + V_R)/s (T_L − T_R
//       has the fixed length s), |p − o| ≤ ρ_ℓ, the farthest corner from o (constant: rigid).
//       Module j's top crossbar T_L T_R is rigid with E too, so it and the links beyond j are
//       one rigid group (their pairs are skipped).
//  * Joint angles (every joint i turning at the constant rate δ_i, |δ_i| the short-way
//    difference of OMPL's SO2 interpolation): a point of link m moves with velocity
//    Σ_{i ≤ m} δ_i × (p − o_i), and |p − o_i| ≤ Σ_{k=i}^{m−1} L_k + ρ_m (ρ_m = √(L_m² + w²/4), the
//    farthest corner of link m from its joint o_m), so V_m = Σ_{i ≤ m} |δ_i|·(Σ_{k=i}^{m−1} L_k +
//    ρ_m). Relative to link i (a rigid frame), link m > i moves only by the joints i < i' ≤ m
//    about the joints' positions in that frame: the pair's distance changes at most at
//    Σ_{i < i' ≤ m} |δ_i'|·(Σ_{k=i'}^{m−1} L_k + ρ_m).
//
// ---- The resolution sampling (stepSamples, displacementBound) ---------------------------------
// They are kept as the resolution sampling of a lattice step: configurations at parameters
// 0 = t_0 < … < t_n = 1 such that the chord bound below between consecutive ones is at most
// `resolution` (default: the link width). They no longer decide validity; pictures draw them
// (ArmStateSpace::checkedEndFrames). The chord bound, between two configurations C, C' of one
// step of module j, for the same (u, v): modules before j do not move (0); links of module j:
// |Δp| ≤ max(|Δa|, |Δb|) + (w/2)·2|sin(Δφ/2)| (Δφ the change of the link's direction); links
// beyond module j move rigidly with module j's end frame E (origin o, angle θ):
// |Δp| ≤ |Δo| + 2|sin(Δθ/2)|·r, r = max over those links of max(|a − o|, |b − o|) + w/2. It bounds
// the chord between the two configurations, not the path between them: sampling at it leaves
// the corner cuts that the clearance sums close.
//
// lastValid (the OMPL API). On the lattice the state space only holds lattice states, so
// lastValid is the last lattice state of the walk reached by fully valid steps, at t = (steps
// done) / (total steps) — the state ArmStateSpace::interpolate gives for that t. In joint angles
// it is the end of the longest prefix [0, t] proven free (the interval search then runs left to
// right) and the interpolated state there.
//
// Thread safety: const methods only touch immutable geometry (PlanarCollisionChecker is
// thread-safe); the counters are relaxed atomics, and the valid/invalid motion counters
// inherited from OMPL (plain integers) are incremented atomically
// (src/ompl/se2/detail/motion_count.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>

#include "dmg/ompl/arm/arm_validity_checker.hpp"
#include "dmg/ompl/arm/lattice_state_space.hpp"

namespace dmg {

class ArmJointStateSpace;

/// The floor of the bisection, as a fraction of the arm's size (the header).
constexpr double kArmMotionFloor = 1e-6;

namespace detail {
class ArmSweep;  // the clearance-sum machinery shared by the two validators (the .cpp)
}

class ArmMotionValidator : public ::ompl::base::MotionValidator {
 public:
  /// One configuration of a step: its parameter, links and world frames.
  struct Sample {
    double t = 0;
    std::vector<ArmLink> links;
    std::vector<Pose2> frames;
  };

  /// si's space must be an ArmStateSpace and `checker` its validity checker (both
  /// std::invalid_argument otherwise); resolution <= 0 means the checker's link width (it only
  /// sets stepSamples' spacing, see the header). Builds one PlanarCollisionChecker per link shape.
  ArmMotionValidator(const ::ompl::base::SpaceInformationPtr& si,
                     std::shared_ptr<const ArmLinkChecker> checker, double resolution = 0);

  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;

  /// The motion along the walk from `from` to `to`; `why` (optional) says which step fails and
  /// what collides. `from` is assumed valid (OMPL's convention).
  bool check(const std::vector<int>& from, const std::vector<int>& to,
             std::string* why = nullptr) const;
  /// The resolution sampling of one lattice step (exactly one module differs: a VGT module in
  /// any way, a revolute joint by one stop), t = 0 and t = 1 included, in order; consecutive
  /// ones are within `resolution` by displacementBound. Throws std::invalid_argument otherwise.
  std::vector<Sample> stepSamples(const std::vector<int>& from, const std::vector<int>& to) const;
  /// Every configuration of one lattice step strictly between its ends against obstacles and
  /// self-collision, by the clearance sums of the header (the ends are the caller's: a link or
  /// pair colliding at an end makes it false too). Throws as stepSamples for a bad step.
  bool checkStep(const std::vector<int>& from, const std::vector<int>& to,
                 std::string* why = nullptr) const;

  /// The chord bound of the header on how far any link point moves from `a` to `b`, two
  /// configurations (links and world frames, as from ArmBody::linksBetween) of one step of
  /// module `moving`, for links of width `width`.
  static double displacementBound(const Sample& a, const Sample& b, int moving, double width);

  double resolution() const { return resolution_; }
  const ArmLinkChecker& checker() const { return *checker_; }
  /// The floor of the bisection in metres (the header).
  double floor() const;
  /// Configurations placed by checkStep beyond the steps' ends, over all checks so far.
  std::uint64_t sweepConfigurations() const;

 private:
  const ArmStateSpace* space_;
  std::shared_ptr<const ArmLinkChecker> checker_;
  double resolution_;
  std::shared_ptr<const detail::ArmSweep> sweep_;
};

/// The motion validator of ArmJointStateSpace (what its allocArmMotionValidator returns):
/// OMPL's interpolation between two joint-angle states, proven free by the clearance sums of
/// the header.
class ArmJointMotionValidator : public ::ompl::base::MotionValidator {
 public:
  /// si's space must be an ArmJointStateSpace whose link width is the checker's (both
  /// std::invalid_argument otherwise).
  ArmJointMotionValidator(const ::ompl::base::SpaceInformationPtr& si,
                          std::shared_ptr<const ArmLinkChecker> checker);

  /// s2 through si's validity checker (s1 is assumed valid), then the motion in between.
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;
  /// The configurations strictly between `from` and `to` (joint angles, OMPL's interpolation);
  /// `why` (optional) says what collides or cannot be certified. `lastFree` (optional) receives
  /// the end of the longest prefix [0, t] proven free (1 when valid).
  bool check(const std::vector<double>& from, const std::vector<double>& to,
             std::string* why = nullptr, double* lastFree = nullptr) const;

  const ArmLinkChecker& checker() const { return *checker_; }
  double floor() const;
  /// Configurations placed strictly between the motions' ends, over all checks so far.
  std::uint64_t sweepConfigurations() const;

 private:
  const ArmJointStateSpace* space_;
  std::shared_ptr<const ArmLinkChecker> checker_;
  std::shared_ptr<const detail::ArmSweep> sweep_;
};

}  // namespace dmg
