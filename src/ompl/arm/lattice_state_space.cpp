// The lattice state space of a discretely actuated arm (see the header).
#include "dmg/ompl/arm/lattice_state_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "dmg/ompl/arm/arm_motion_validator.hpp"

namespace dmg {

namespace ob = ::ompl::base;

namespace {
const int* vals(const ob::State* s) { return s->as<ArmStateSpace::StateType>()->values; }
int* vals(ob::State* s) { return s->as<ArmStateSpace::StateType>()->values; }
}  // namespace

ArmStateSpace::ArmStateSpace(const Arm& arm) : arm_(arm) {
  setName("Arm" + getName());
  for (const ArmSegment& seg : arm.segments)
    for (int m = 0; m < seg.modules(); ++m) {
      states_.push_back(seg.statesPerModule());
      wraps_.push_back(seg.type() == ArmSegment::Type::Revolute);
    }
  if (states_.empty()) throw std::invalid_argument("ArmStateSpace: the arm has no modules");
}

ArmStateSpace::ArmStateSpace(const Arm& arm, const ArmBodyOptions&) : ArmStateSpace(arm) {}

ArmPosture ArmStateSpace::posture(const std::vector<int>& values) const {
  return {values, arm_.frames(values)};
}

Pose2 ArmStateSpace::endFrame(const std::vector<int>& values) const { return arm_.forward(values); }

std::vector<int> ArmStateSpace::uniformConfiguration(std::mt19937_64& rng) const {
  std::vector<int> v(states_.size());
  for (int m = 0; m < modules(); ++m)
    v[static_cast<std::size_t>(m)] = std::uniform_int_distribution<int>(0, statesOf(m) - 1)(rng);
  return v;
}

void ArmStateSpace::setOutOfBounds(ob::State* state) const {
  std::fill(vals(state), vals(state) + states_.size(), -1);
}

std::vector<Pose2> ArmStateSpace::checkedEndFrames(const ob::MotionValidator& validator,
                                                   const ArmBody& body,
                                                   const std::vector<int>& from,
                                                   const std::vector<int>& to) const {
  const auto* swing = dynamic_cast<const ArmMotionValidator*>(&validator);
  if (!swing) return ArmSpace::checkedEndFrames(validator, body, from, to);
  std::vector<Pose2> out;
  const std::vector<std::vector<int>> w = walk(from, to);
  for (std::size_t i = 1; i < w.size(); ++i)
    for (const ArmMotionValidator::Sample& s : swing->stepSamples(w[i - 1], w[i]))
      out.push_back(s.frames.back());
  return out;
}

ob::MotionValidatorPtr ArmStateSpace::allocArmMotionValidator(
    const ob::SpaceInformationPtr& si, std::shared_ptr<const ArmLinkChecker> checker,
    double resolution) {
  return std::make_shared<ArmMotionValidator>(si, std::move(checker), resolution);
}

std::vector<int> ArmStateSpace::toVector(const ob::State* state) const {
  const int* v = vals(state);
  return std::vector<int>(v, v + states_.size());
}

void ArmStateSpace::fromVector(const std::vector<int>& values, ob::State* state) const {
  if (values.size() != states_.size())
    throw std::invalid_argument("arm state: expected " + std::to_string(states_.size()) +
                                " module states, got " + std::to_string(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] < 0 || values[i] >= states_[i])
      throw std::invalid_argument("arm state: module " + std::to_string(i) + " state " +
                                  std::to_string(values[i]) + " not in [0, " +
                                  std::to_string(states_[i]) + ")");
  std::copy(values.begin(), values.end(), vals(state));
}

int ArmStateSpace::moduleDistance(int module, int a, int b) const {
  if (a == b) return 0;
  if (!wraps(module)) return 1;
  const int d = std::abs(a - b);
  return std::min(d, statesOf(module) - d);
}

void ArmStateSpace::stepToward(int* values, int module, int target) const {
  int& v = values[module];
  if (v == target) return;
  if (!wraps(module)) {
    v = target;
    return;
  }
  const int K = statesOf(module);
  const int up = ((target - v) % K + K) % K;  // stops going up
  // The short way round; a tie (half a turn) goes up, so the walk is deterministic.
  v = up <= K - up ? (v + 1) % K : (v + K - 1) % K;
}

std::vector<std::vector<int>> ArmStateSpace::walk(const std::vector<int>& from,
                                                  const std::vector<int>& to) const {
  std::vector<std::vector<int>> out{from};
  std::vector<int> cur = from;
  for (int m = 0; m < modules(); ++m)
    while (cur[m] != to[m]) {
      stepToward(cur.data(), m, to[m]);
      out.push_back(cur);
    }
  return out;
}

unsigned int ArmStateSpace::getDimension() const {
  return static_cast<unsigned int>(states_.size());
}

double ArmStateSpace::getMaximumExtent() const {
  double e = 0;
  for (int m = 0; m < modules(); ++m) e += wraps(m) ? statesOf(m) / 2 : (statesOf(m) > 1 ? 1 : 0);
  return e;
}

double ArmStateSpace::getMeasure() const { return static_cast<double>(arm_.configurationCount()); }

void ArmStateSpace::enforceBounds(ob::State* state) const {
  int* v = vals(state);
  for (int m = 0; m < modules(); ++m) {
    if (wraps(m))
      v[m] = ((v[m] % statesOf(m)) + statesOf(m)) % statesOf(m);
    else
      v[m] = std::clamp(v[m], 0, statesOf(m) - 1);
  }
}

bool ArmStateSpace::satisfiesBounds(const ob::State* state) const {
  const int* v = vals(state);
  for (int m = 0; m < modules(); ++m)
    if (v[m] < 0 || v[m] >= statesOf(m)) return false;
  return true;
}

void ArmStateSpace::copyState(ob::State* destination, const ob::State* source) const {
  std::memcpy(vals(destination), vals(source), states_.size() * sizeof(int));
}

double ArmStateSpace::distance(const ob::State* a, const ob::State* b) const {
  const int *va = vals(a), *vb = vals(b);
  int d = 0;
  for (int m = 0; m < modules(); ++m) d += moduleDistance(m, va[m], vb[m]);
  return d;
}

unsigned int ArmStateSpace::validSegmentCount(const ob::State* a, const ob::State* b) const {
  // One segment per lattice step: the motion validator then visits every lattice point.
  return std::max(1u, static_cast<unsigned int>(distance(a, b)));
}

unsigned int ArmStateSpace::getSerializationLength() const {
  return static_cast<unsigned int>(states_.size() * sizeof(int));
}

void ArmStateSpace::serialize(void* serialization, const ob::State* state) const {
  std::memcpy(serialization, vals(state), getSerializationLength());
}

void ArmStateSpace::deserialize(ob::State* state, const void* serialization) const {
  std::memcpy(vals(state), serialization, getSerializationLength());
}

bool ArmStateSpace::equalStates(const ob::State* a, const ob::State* b) const {
  return std::memcmp(vals(a), vals(b), states_.size() * sizeof(int)) == 0;
}

void ArmStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                ob::State* state) const {
  const double total = distance(from, to);
  const int steps = static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * total));
  // `state` may alias `from` or `to`: read the target first.
  std::vector<int> target(vals(to), vals(to) + states_.size());
  if (state != from) copyState(state, from);
  int* v = vals(state);
  int done = 0;
  for (int m = 0; m < modules() && done < steps; ++m)
    while (v[m] != target[m] && done < steps) {
      stepToward(v, m, target[m]);
      ++done;
    }
}

ob::StateSamplerPtr ArmStateSpace::allocDefaultStateSampler() const {
  return std::make_shared<ArmUniformStateSampler>(this);
}

ob::State* ArmStateSpace::allocState() const {
  auto* s = new StateType;
  s->values = new int[states_.size()]();
  return s;
}

void ArmStateSpace::freeState(ob::State* state) const {
  auto* s = state->as<StateType>();
  delete[] s->values;
  delete s;
}

void ArmStateSpace::printState(const ob::State* state, std::ostream& out) const {
  out << "ArmState [";
  for (int m = 0; m < modules(); ++m) out << (m ? "," : "") << vals(state)[m];
  out << "]\n";
}

void ArmStateSpace::printSettings(std::ostream& out) const {
  out << "Arm state space '" << getName() << "': " << arm_.describe() << "\n";
}

// ---- uniform sampler ---------------------------------------------------------------------

ArmUniformStateSampler::ArmUniformStateSampler(const ArmStateSpace* space)
    : ob::StateSampler(space), arm_(space) {}

void ArmUniformStateSampler::sampleUniform(ob::State* state) {
  int* v = vals(state);
  for (int m = 0; m < arm_->modules(); ++m) v[m] = rng_.uniformInt(0, arm_->statesOf(m) - 1);
}

void ArmUniformStateSampler::randomWalk(ob::State* state, const ob::State* from, int steps) {
  if (state != from) arm_->copyState(state, from);
  int* v = vals(state);
  for (int k = 0; k < steps; ++k) {
    const int m = rng_.uniformInt(0, arm_->modules() - 1);
    const int K = arm_->statesOf(m);
    if (K < 2) continue;
    if (arm_->wraps(m))
      v[m] = (v[m] + (rng_.uniformBool() ? 1 : K - 1)) % K;
    else
      v[m] = (v[m] + rng_.uniformInt(1, K - 1)) % K;  // any other state of the module
  }
}

void ArmUniformStateSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                               double distance) {
  const int maxSteps = static_cast<int>(std::floor(std::max(0.0, distance)));
  randomWalk(state, near, rng_.uniformInt(0, maxSteps));
}

void ArmUniformStateSampler::sampleGaussian(ob::State* state, const ob::State* mean,
                                            double stdDev) {
  randomWalk(state, mean, static_cast<int>(std::lround(std::fabs(rng_.gaussian(0.0, stdDev)))));
}

}  // namespace dmg
