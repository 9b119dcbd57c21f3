// DensityLatticePlanner ("DLP"): best-first search over the actuator lattice of a discretely
// actuated arm, towards goal configurations drawn from the workspace density.
//
// The method. Ebert-Uphoff & Chirikjian, "Inverse kinematics of discretely actuated
// hyper-redundant manipulators using workspace densities", ICRA 1996, choose an arm's states
// from the base outwards with probability given by the workspace density of the rest of the arm
// at the frame still left to reach; the densities are those of Kyatkin & Chirikjian,
// "Computation of robot configuration and workspaces via the Fourier transform on the
// discrete-motion group", IJRR 18(6) 1999 (arm_ik.hpp implements both). Such a configuration
// reaches the goal frame but need not be reachable from the start among obstacles. DLP turns
// it into a motion:
//  1. it draws `goal_samples` goal configurations from the problem's GoalSampleableRegion
//     (the density-guided ArmGoalRegion: valid, end frame within tolerance);
//  2. it runs weighted A* on the lattice from the start: a step changes one module (a VGT
//     module to any of its other 7 states, a revolute joint by one stop), costs 1, and is
//     valid when the state it reaches is valid and si's motion validator accepts the step
//     (in the arm planning setup ArmMotionValidator: the continuous swing of the step, not
//     only its ends). f = g + weight · h with h = the lattice distance to the
//     nearest target — admissible for those targets, so weight 1 finds a shortest lattice path
//     to one of them — ties broken by the end frame's distance to the goal (distanceGoal), so
//     the search leans towards the goal frame. Validity is checked lazily, when a node is
//     expanded, so generated but never expanded neighbours cost no collision check: the
//     state once, the step into it (checkMotion from the parent) for every edge expanded, so
//     every edge of the returned path has been validated; an edge that fails leaves its
//     state open to other parents;
//  3. it stops at the first expanded state that satisfies the goal (a target or any other
//     state whose end frame is within tolerance) and returns the lattice path; when the
//     search runs out (max_expansions, the termination condition, or an exhausted lattice) it
//     returns the expanded state closest to the goal as an approximate solution.
//
// Requirements: an ArmStateSpace whose configuration count is below 2^64 (states are keyed by
// their mixed-radix index), and a GoalSampleableRegion goal (any: ArmGoalRegion is used
// directly, others through sampleGoal). Not multi-threaded; solve() may be called again
// (the search restarts; the targets are redrawn).
#pragma once

#include <cstdint>
#include <vector>

#include <ompl/base/Planner.h>

namespace dmg {

class ArmStateSpace;

class DensityLatticePlanner : public ::ompl::base::Planner {
 public:
  explicit DensityLatticePlanner(const ::ompl::base::SpaceInformationPtr& si);
  ~DensityLatticePlanner() override;

  void setup() override;
  ::ompl::base::PlannerStatus solve(const ::ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  /// The search tree: every expanded state, with an edge from the state it was reached from.
  void getPlannerData(::ompl::base::PlannerData& data) const override;

  // Parameters (also declared as "goal_samples", "max_expansions", "heuristic_weight").
  void setGoalSamples(int n) { goalSamples_ = n; }
  int getGoalSamples() const { return goalSamples_; }
  void setMaxExpansions(int n) { maxExpansions_ = n; }
  int getMaxExpansions() const { return maxExpansions_; }
  void setHeuristicWeight(double w) { weight_ = w; }
  double getHeuristicWeight() const { return weight_; }

  /// Statistics of the last solve().
  std::uint64_t expansions() const { return expansions_; }
  std::uint64_t generated() const { return generated_; }
  const std::vector<std::vector<int>>& targets() const { return targets_; }

 private:
  struct Node {
    int parent = -1;    ///< node it was generated from
    int module = -1;    ///< the module that changed (−1: the start)
    int value = 0;      ///< its new state
    int expanded = -1;  ///< index into expandedStates_ once expanded
  };
  void freeStates();

  const ArmStateSpace* space_ = nullptr;
  int goalSamples_ = 8;
  int maxExpansions_ = 100000;
  double weight_ = 1.5;
  std::vector<std::uint64_t> radix_;  ///< mixed-radix weight of each module
  std::vector<Node> nodes_;
  std::vector<::ompl::base::State*> expandedStates_;
  std::vector<int> expandedNode_;  ///< node of each expanded state
  std::vector<std::vector<int>> targets_;
  std::uint64_t expansions_ = 0, generated_ = 0;
  int startNode_ = -1, goalNode_ = -1;
};

}  // namespace dmg
