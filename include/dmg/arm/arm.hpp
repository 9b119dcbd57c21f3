// Discretely actuated planar arms: arm descriptions and forward kinematics (Kyatkin &
// Chirikjian 1999, §1.2, §4.2–4.3). SE(2) poses live in dmg/core/se2.hpp, the arm files in
// dmg/io/arm_file.hpp.
//
// Conventions (docs/conventions.md §1): a pose g = (x, y, θ) rotates by θ, then translates by
// (x, y); composition is the product of homogeneous matrices, g⁻¹ = (−R(θ)ᵀ(x, y), −θ).
//
// An arm is a sequence of segments mounted one on the end frame of the previous one, the
// first on the world origin. A segment is a chain of m identical-kind modules, each with a
// finite number of states:
//
//  * binary_vgt (variable-geometry truss), 8 states per module. In a module's base frame
//    (x along the arm, y to the left) the bottom crossbar is B_L = (0, s/2), B_R = (0, −s/2).
//    Three binary actuators q1 = |B_L T_L|, q2 = |B_R T_R|, q3 = |B_R T_L| (the diagonal) are
//    each l_min or l_max; the top crossbar |T_L T_R| = s is fixed. T_L is the intersection of
//    the circles (B_L, q1) and (B_R, q3) with x > 0; T_R is the intersection of the circles
//    (T_L, s) and (B_R, q2) on the other side of the line B_R–T_L from B_L. The module's end
//    frame has its origin at the midpoint of T_L T_R and its y axis along T_R → T_L; it is
//    the next module's base frame. State bit k (k = 0, 1, 2) is set when q_{k+1} = l_max.
//  * revolute, K states ("stops") per joint: joint i turns by 2πk/K (k = 0..K−1) relative to
//    the previous link, then link i translates L_i along its own x axis, i.e. the link's
//    relative transform is (L_i cos φ, L_i sin φ, φ) with φ = 2πk/K.
//
// A configuration of a segment is one state per module, base first. Configurations are
// numbered in mixed radix with module 0 the most significant digit (the enumeration order of
// the brute-force density).
//
// Arm files (YAML), their schema and reader: dmg/io/arm_file.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dmg/core/se2.hpp"

namespace dmg {

/// Brute force refuses segments with more configurations than this (2^32).
constexpr double kMaxBruteForceConfigurations = 4294967296.0;

/// The four truss nodes of one VGT module, in the module's base frame.
struct VgtNodes {
  std::array<double, 2> bl, br, tl, tr;
};

/// One segment of an arm: a binary VGT of m modules, or a revolute chain of m links.
class ArmSegment {
 public:
  enum class Type { BinaryVgt, Revolute };

  /// Throw std::invalid_argument naming the field when the parameters are unusable
  /// (modules < 1, non-positive or non-finite lengths, l_min >= l_max, impossible geometry;
  /// stops < 1 or > 2^20, empty links, negative or non-finite link lengths).
  static ArmSegment binaryVgt(int modules, double lMin, double lMax, double s);
  static ArmSegment revolute(std::vector<double> links, int stops);

  Type type() const { return type_; }
  const char* typeName() const;             ///< "binary_vgt" or "revolute", as in the YAML files
  int modules() const { return modules_; }  ///< m: modules (VGT) or joints (revolute)
  int statesPerModule() const { return states_; }  ///< 8 (VGT) or K (revolute)
  /// K^m, exact for every count below 2^64 (long double has a 64-bit mantissa).
  long double configurationCount() const;
  /// configurationCount() <= kMaxBruteForceConfigurations.
  bool bruteForceFeasible() const;

  // Parameters (the VGT ones are 0 for a revolute segment and vice versa).
  double lMin() const { return lMin_; }
  double lMax() const { return lMax_; }
  double s() const { return s_; }
  int stops() const { return type_ == Type::Revolute ? states_ : 0; }
  const std::vector<double>& links() const { return links_; }

  /// The end frame of module `module` in its own base frame, in state `state`.
  /// Precomputed: no circle is intersected here.
  const Pose2& moduleTransform(int module, int state) const;
  /// The end frame of the segment in its base frame; `states` holds one state per module.
  Pose2 forward(const std::vector<int>& states) const;
  /// The frames of the chain in the segment's base frame: m + 1 poses, the base (identity)
  /// followed by the end frame of each module (= the base frame of the next one).
  std::vector<Pose2> frames(const std::vector<int>& states) const;
  /// The truss nodes of a VGT module in state `state`, in the module's base frame.
  /// Throws std::logic_error for a revolute segment.
  VgtNodes vgtNodes(int state) const;
  /// The truss nodes of a VGT module at any actuator lengths q1, q2, q3 (not only l_min or
  /// l_max: the continuous motion between two states), in the module's base frame, by the same
  /// circle intersections as the states (at the lattice lengths the result is vgtNodes(state)
  /// bit for bit). Throws std::invalid_argument when the circles do not meet in two points,
  /// std::logic_error for a revolute segment. Linear interpolation between two of the 8 states
  /// always stays possible: each condition (|q1 − q3| < s < q1 + q3, |s − q2| < q3 < s + q2)
  /// is convex in the lengths, so holding at both ends it holds in between.
  VgtNodes vgtNodesAt(double q1, double q2, double q3) const;
  /// The end frame of a VGT module at actuator lengths q1, q2, q3, in its base frame (at the
  /// lattice lengths: moduleTransform(module, state) bit for bit). Throws as vgtNodesAt.
  Pose2 vgtTransformAt(double q1, double q2, double q3) const;
  /// The actuator lengths (q1, q2, q3) of VGT state `state` (bit k set: q_{k+1} = l_max).
  std::array<double, 3> vgtLengths(int state) const;
  /// The transform of revolute joint `module` at any joint angle phi: (L cos φ, L sin φ, φ).
  Pose2 revoluteTransformAt(int module, double phi) const;
  /// The configuration numbered `index` (mixed radix, module 0 most significant).
  std::vector<int> configuration(std::uint64_t index) const;

  /// A bound on the distance of any end frame from the base: the sum over modules of each
  /// module's largest translation.
  double reach() const;
  std::string describe() const;  ///< e.g. "binary_vgt, 6 modules, l_min 0.12, ..."

 private:
  ArmSegment() = default;
  void buildTables();
  void checkStates(const std::vector<int>& states) const;

  Type type_ = Type::Revolute;
  int modules_ = 0;
  int states_ = 0;
  double lMin_ = 0, lMax_ = 0, s_ = 0;
  std::vector<double> links_;
  std::vector<Pose2> table_;  ///< [module * states_ + state]
};

/// An arm: segments mounted base first. A configuration of the arm concatenates one state
/// vector per segment.
struct Arm {
  std::string name;
  std::vector<ArmSegment> segments;

  int modules() const;                     ///< Σ modules over segments
  long double configurationCount() const;  ///< Π over segments (8^12 = 2^36, 60^6 ≈ 4.7e10)
  double reach() const;                    ///< Σ segment reaches
  Pose2 forward(const std::vector<int>& states) const;
  /// modules() + 1 frames in the world: the base, then each module's end frame.
  std::vector<Pose2> frames(const std::vector<int>& states) const;
  std::string describe() const;
};

inline long double configurationCount(const Arm& arm) { return arm.configurationCount(); }

}  // namespace dmg
