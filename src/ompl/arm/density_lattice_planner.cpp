// DensityLatticePlanner: weighted A* on the actuator lattice towards density-guided goal
// configurations (see include/dmg/ompl/arm/density_lattice_planner.hpp).
#include "dmg/ompl/arm/density_lattice_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <unordered_map>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "dmg/ompl/arm/arm_sampling.hpp"
#include "dmg/ompl/arm/lattice_state_space.hpp"

namespace dmg {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

DensityLatticePlanner::DensityLatticePlanner(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "DLP") {
  specs_.approximateSolutions = true;
  specs_.directed = true;
  declareParam<int>("goal_samples", this, &DensityLatticePlanner::setGoalSamples,
                    &DensityLatticePlanner::getGoalSamples, "1:1:1000");
  declareParam<int>("max_expansions", this, &DensityLatticePlanner::setMaxExpansions,
                    &DensityLatticePlanner::getMaxExpansions, "1:1:100000000");
  declareParam<double>("heuristic_weight", this, &DensityLatticePlanner::setHeuristicWeight,
                       &DensityLatticePlanner::getHeuristicWeight, "1.:0.1:10.");
}

DensityLatticePlanner::~DensityLatticePlanner() { freeStates(); }

void DensityLatticePlanner::freeStates() {
  for (ob::State* s : expandedStates_) si_->freeState(s);
  expandedStates_.clear();
  expandedNode_.clear();
}

void DensityLatticePlanner::setup() {
  ob::Planner::setup();
  space_ = dynamic_cast<const ArmStateSpace*>(si_->getStateSpace().get());
  if (!space_) throw ::ompl::Exception(getName(), "the state space must be an ArmStateSpace");
  if (!(space_->arm().configurationCount() < 18446744073709551616.0L))
    throw ::ompl::Exception(getName(), "the arm has 2^64 configurations or more");
  radix_.assign(static_cast<std::size_t>(space_->modules()), 1);
  for (int m = space_->modules() - 2; m >= 0; --m)
    radix_[static_cast<std::size_t>(m)] = radix_[static_cast<std::size_t>(m) + 1] *
                                          static_cast<std::uint64_t>(space_->statesOf(m + 1));
}

void DensityLatticePlanner::clear() {
  ob::Planner::clear();
  freeStates();
  nodes_.clear();
  targets_.clear();
  expansions_ = generated_ = 0;
  startNode_ = goalNode_ = -1;
}

ob::PlannerStatus DensityLatticePlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (!goal) {
    OMPL_ERROR("%s: the goal must be a GoalSampleableRegion", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  const ob::State* start = pis_.nextStart();
  if (!start) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  // A new search each time: the tree of a previous solve() is dropped.
  freeStates();
  nodes_.clear();
  targets_.clear();
  expansions_ = generated_ = 0;
  goalNode_ = -1;

  // 1. Goal configurations.
  const auto* armGoal = dynamic_cast<const ArmGoalRegion<std::vector<int>>*>(goal);
  ob::State* tmp = si_->allocState();
  for (int tries = 0;
       static_cast<int>(targets_.size()) < goalSamples_ && tries < 4 * goalSamples_ && !ptc;
       ++tries) {
    std::vector<int> c;
    if (armGoal) {
      if (!armGoal->propose(c, armSamplerRng())) continue;
    } else {
      goal->sampleGoal(tmp);
      if (!si_->satisfiesBounds(tmp) || !si_->isValid(tmp) || !goal->isSatisfied(tmp)) continue;
      c = space_->toVector(tmp);
    }
    if (std::find(targets_.begin(), targets_.end(), c) == targets_.end())
      targets_.push_back(std::move(c));
  }
  if (targets_.empty()) {
    si_->freeState(tmp);
    OMPL_WARN("%s: no goal configuration found", getName().c_str());
    return ptc ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::INVALID_GOAL;
  }

  // 2. Weighted A*.
  const int M = space_->modules();
  const std::size_t T = targets_.size();
  auto key = [&](const std::vector<int>& v) {
    std::uint64_t k = 0;
    for (int m = 0; m < M; ++m)
      k += radix_[static_cast<std::size_t>(m)] *
           static_cast<std::uint64_t>(v[static_cast<std::size_t>(m)]);
    return k;
  };
  struct Entry {
    double f, tie;
    int node;
    double g;
    bool operator<(const Entry& o) const { return f != o.f ? f > o.f : tie > o.tie; }  // min-heap
  };
  std::priority_queue<Entry> open;
  std::unordered_map<std::uint64_t, double> bestG;     // lowest g pushed per state
  std::unordered_map<std::uint64_t, bool> closed;      // expanded (true) or an invalid state
  std::unordered_map<std::uint64_t, bool> stateValid;  // isValid per state, checked once
  std::vector<std::uint64_t> nodeKey;

  std::vector<int> cur = space_->toVector(start);
  auto targetDistances = [&](const std::vector<int>& v, std::vector<int>& d) {
    d.assign(T, 0);
    for (std::size_t t = 0; t < T; ++t)
      for (int m = 0; m < M; ++m)
        d[t] += space_->moduleDistance(m, v[static_cast<std::size_t>(m)],
                                       targets_[t][static_cast<std::size_t>(m)]);
  };
  auto goalDistance = [&](const std::vector<int>& v) {
    space_->fromVector(v, tmp);
    return goal->distanceGoal(tmp);
  };
  std::vector<int> dist;
  targetDistances(cur, dist);
  nodes_.push_back(Node{});
  nodeKey.push_back(key(cur));
  startNode_ = 0;
  open.push(
      Entry{weight_ * *std::min_element(dist.begin(), dist.end()), goalDistance(cur), 0, 0.0});
  bestG[nodeKey[0]] = 0;

  int bestNode = -1;
  double bestDistance = std::numeric_limits<double>::infinity();
  std::vector<int> neighbour;
  while (!open.empty() && !ptc && expansions_ < static_cast<std::uint64_t>(maxExpansions_)) {
    const Entry e = open.top();
    open.pop();
    const std::uint64_t k = nodeKey[static_cast<std::size_t>(e.node)];
    if (closed.count(k)) continue;
    // The state: its parent's, with one module changed.
    const Node n = nodes_[static_cast<std::size_t>(e.node)];
    if (n.parent >= 0) {
      const int pe = nodes_[static_cast<std::size_t>(n.parent)].expanded;
      cur = space_->toVector(expandedStates_[static_cast<std::size_t>(pe)]);
      cur[static_cast<std::size_t>(n.module)] = n.value;
    }
    space_->fromVector(cur, tmp);
    if (n.parent >= 0) {  // the start was checked by pis_
      // The state once (cached), then the motion of this edge into it: a state valid on its
      // own may still be reached only through a swing that hits an obstacle.
      auto sv = stateValid.find(k);
      if (sv == stateValid.end()) sv = stateValid.emplace(k, si_->isValid(tmp)).first;
      if (!sv->second) {
        closed[k] = false;
        continue;
      }
      const int pe = nodes_[static_cast<std::size_t>(n.parent)].expanded;
      if (!si_->checkMotion(expandedStates_[static_cast<std::size_t>(pe)], tmp)) {
        bestG.erase(k);  // the edge fails, not the state: other parents may still push it
        continue;
      }
    }
    closed[k] = true;
    ++expansions_;
    nodes_[static_cast<std::size_t>(e.node)].expanded = static_cast<int>(expandedStates_.size());
    expandedStates_.push_back(si_->cloneState(tmp));
    expandedNode_.push_back(e.node);
    double d = 0;
    if (goal->isSatisfied(tmp, &d)) {
      goalNode_ = e.node;
      break;
    }
    if (d < bestDistance) {
      bestDistance = d;
      bestNode = e.node;
    }
    targetDistances(cur, dist);
    neighbour = cur;
    const double g = e.g + 1;
    for (int m = 0; m < M; ++m) {
      const int K = space_->statesOf(m), v0 = cur[static_cast<std::size_t>(m)];
      // VGT modules: every other state; revolute joints: one stop either way.
      std::vector<int> values;
      if (space_->wraps(m)) {
        if (K > 1) values.push_back((v0 + 1) % K);
        if (K > 2) values.push_back((v0 + K - 1) % K);
      } else {
        for (int v = 0; v < K; ++v)
          if (v != v0) values.push_back(v);
      }
      for (int v : values) {
        const std::uint64_t nk =
            k - radix_[static_cast<std::size_t>(m)] * static_cast<std::uint64_t>(v0) +
            radix_[static_cast<std::size_t>(m)] * static_cast<std::uint64_t>(v);
        if (closed.count(nk)) continue;
        auto it = bestG.find(nk);
        if (it != bestG.end() && it->second <= g) continue;
        bestG[nk] = g;
        int h = std::numeric_limits<int>::max();
        for (std::size_t t = 0; t < T; ++t) {
          const int tm = targets_[t][static_cast<std::size_t>(m)];
          h = std::min(
              h, dist[t] - space_->moduleDistance(m, v0, tm) + space_->moduleDistance(m, v, tm));
        }
        neighbour[static_cast<std::size_t>(m)] = v;
        const double tie = goalDistance(neighbour);
        neighbour[static_cast<std::size_t>(m)] = v0;
        nodes_.push_back(Node{e.node, m, v, -1});
        nodeKey.push_back(nk);
        ++generated_;
        open.push(Entry{g + weight_ * h, tie, static_cast<int>(nodes_.size()) - 1, g});
      }
    }
  }
  si_->freeState(tmp);

  // 3. The path.
  const bool exact = goalNode_ >= 0;
  const int last = exact ? goalNode_ : bestNode;
  if (last < 0) return ptc ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;
  std::vector<const ob::State*> chain;
  for (int i = last; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent)
    chain.push_back(
        expandedStates_[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(i)].expanded)]);
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) path->append(*it);
  pdef_->addSolutionPath(path, !exact, exact ? 0.0 : bestDistance, getName());
  OMPL_INFORM("%s: %s after %llu expansions (%llu generated, %zu targets)", getName().c_str(),
              exact ? "solved" : "approximate solution",
              static_cast<unsigned long long>(expansions_),
              static_cast<unsigned long long>(generated_), targets_.size());
  return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

void DensityLatticePlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  for (std::size_t i = 0; i < expandedStates_.size(); ++i) {
    const Node& n = nodes_[static_cast<std::size_t>(expandedNode_[i])];
    const ob::PlannerDataVertex v(expandedStates_[i]);
    if (n.parent < 0) {
      data.addStartVertex(v);
      continue;
    }
    const ob::State* parent = expandedStates_[static_cast<std::size_t>(
        nodes_[static_cast<std::size_t>(n.parent)].expanded)];
    if (expandedNode_[i] == goalNode_) data.addGoalVertex(v);
    data.addEdge(ob::PlannerDataVertex(parent), v);
  }
}

}  // namespace dmg
