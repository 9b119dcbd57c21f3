// Motion validity of a discretely actuated arm: the continuous motion between lattice states,
// not only the lattice states themselves.
//
// The motion model. A motion from a to b is ArmStateSpace's walk (one module changes per lattice
// step). Physically a step moves its module continuously: a VGT module's changing actuators
// extend or retract together, linearly in length, from the old to the new lengths; a revolute
// joint turns by 2π/K the short way. Meanwhile the whole distal arm swings with the module's end
// frame (a base-module switch of the 12-module VGT swings the tip by up to ~39°), so checking the
// lattice points alone (OMPL's DiscreteMotionValidator over validSegmentCount() = the step
// count) lets the tip pass through an obstacle between two valid states.
//
// The check. For each step the validator checks configurations at parameters
// 0 = t_0 < t_1 < … < t_n = 1 (ArmBody::linksBetween) such that between consecutive ones no
// point of any link moves more than `resolution` (default: the link width). The ends are the
// lattice states, checked in full (ArmValidityChecker::isValid); the intermediate ones with
// ArmLinkChecker::checkLinks (obstacles, self-collision) with the parts that cannot have
// changed skipped. The t_i come from a uniform split by the bound over the whole step, refined
// by bisection wherever the bound between neighbours still exceeds the resolution.
//
// The bound (displacementBound), between two configurations C, C' of one step of module j. A
// point of a link is p = a + u (b − a) + v n̂ (u ∈ [0, 1], |v| ≤ w/2; a, b its nodes, n̂ its unit
// normal), and the same (u, v) names "the same point" in C'. Three kinds of links:
//  * modules before j do not move: displacement 0;
//  * links of module j (actuators, crossbars; a revolute joint's link):
//      |Δp| = |(1 − u) Δa + u Δb + v Δn̂| ≤ max(|Δa|, |Δb|) + (w/2)·2|sin(Δφ/2)|,
//    Δφ the change of the link's direction;
//  * links beyond module j move rigidly with module j's end frame E (origin o, angle θ):
//      Δp = Δo + (R(Δθ) − I)(p − o),  |Δp| ≤ |Δo| + 2|sin(Δθ/2)|·r,
//    r = max over those links of max(|a − o|, |b − o|) + w/2, which bounds |p − o| (a
//    rectangle's farthest point from o is a corner, within w/2 of a node).
// The bound is the largest of these; it holds for every link point because each of the steps
// above is the triangle inequality (|R(α) − I| = 2|sin(α/2)| ≤ |α|). This is "tip swing
// = distal distance × angle change + frame displacement", evaluated between the two checked
// configurations. It bounds the chord between consecutive checked configurations, not the
// arc in between; subdividing until every chord is at most the resolution (and by bisection,
// the chords of a smooth motion converge to its arcs) is what makes the check
// resolution-bounded: an obstacle thicker than about the resolution cannot slip between two
// checked configurations. It is not an exact sweep.
//
// lastValid (the OMPL API): the state space only holds lattice states, so lastValid is the last
// lattice state of the walk reached by fully valid steps, at t = (steps done) / (total steps) —
// the state ArmStateSpace::interpolate gives for that t.
//
// Thread safety: const methods only touch immutable geometry; the valid/invalid motion counters
// inherited from OMPL are plain integers, as in OMPL's own validators.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>

#include "dmg/ompl/arm/arm_state_space.hpp"
#include "dmg/ompl/arm/arm_validity_checker.hpp"

namespace dmg {

class ArmMotionValidator : public ::ompl::base::MotionValidator {
 public:
  /// One checked configuration of a step: its parameter, links and world frames.
  struct Sample {
    double t = 0;
    std::vector<ArmLink> links;
    std::vector<Pose2> frames;
  };

  /// si's space must be an ArmStateSpace and `checker` its validity checker (both
  /// std::invalid_argument otherwise); resolution <= 0 means the checker's link width.
  ArmMotionValidator(const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const ArmLinkChecker> checker,
                     double resolution = 0);

  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;

  /// The motion along the walk from `from` to `to`; `why` (optional) says which step fails and
  /// what collides. `from` is assumed valid (OMPL's convention).
  bool check(const std::vector<int>& from, const std::vector<int>& to, std::string* why = nullptr) const;
  /// The checked configurations of one lattice step (exactly one module differs: a VGT module
  /// in any way, a revolute joint by one stop), t = 0 and t = 1 included, in order; consecutive
  /// ones are within `resolution` by displacementBound. Throws std::invalid_argument otherwise.
  std::vector<Sample> stepSamples(const std::vector<int>& from, const std::vector<int>& to) const;
  /// The step's intermediate configurations (not its ends) against obstacles and self-collision.
  bool checkStep(const std::vector<int>& from, const std::vector<int>& to, std::string* why = nullptr) const;

  /// The bound of the header on how far any link point moves from `a` to `b`, two
  /// configurations (links and world frames, as from ArmBody::linksBetween) of one step of
  /// module `moving`, for links of width `width`.
  static double displacementBound(const Sample& a, const Sample& b, int moving, double width);

  double resolution() const { return resolution_; }
  const ArmLinkChecker& checker() const { return *checker_; }

 private:
  const ArmStateSpace* space_;
  std::shared_ptr<const ArmLinkChecker> checker_;
  double resolution_;
};

}  // namespace dmg
