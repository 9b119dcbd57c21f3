#include "dmg/arm/ik_search.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

namespace dmg {

IkSearch searchIk(const DensityIkSampler& ik, const Pose2& goal, int samples, int top,
                  std::uint64_t seed) {
  using Clock = std::chrono::steady_clock;
  IkSearch out;
  std::mt19937_64 rng(seed);
  std::vector<IkSample> found;
  const auto t0 = Clock::now();
  for (int k = 0; k < samples; ++k) found.push_back(ik.sample(goal, rng));
  out.sampleSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto t1 = Clock::now();
  const std::vector<IkSample> beam = ik.best(goal, top);
  out.beamSeconds = std::chrono::duration<double>(Clock::now() - t1).count();
  found.insert(found.end(), beam.begin(), beam.end());
  const double w = ik.orientationWeight();
  std::stable_sort(found.begin(), found.end(), [&](const IkSample& a, const IkSample& b) {
    return a.positionError + w * a.orientationError < b.positionError + w * b.orientationError;
  });
  for (const IkSample& s : found) {
    if (static_cast<int>(out.results.size()) == top) break;
    const bool seen = std::any_of(out.results.begin(), out.results.end(),
                                  [&](const IkSample& r) { return r.states == s.states; });
    if (!seen) out.results.push_back(s);
  }
  return out;
}

std::string IkSearch::table() const {
  std::string text =
      "  #  position error  orientation error  frame (x, y, theta)             states\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const IkSample& s = results[i];
    char line[160];
    std::snprintf(line, sizeof line, "%3zu  %14.6f  %17.6f  (%8.5f, %8.5f, %8.5f)  ", i + 1,
                  s.positionError, s.orientationError, s.frame.x, s.frame.y,
                  wrapAngleSo2(s.frame.theta));  // the sum of the joint angles, as a heading
    text += line;
    for (std::size_t m = 0; m < s.states.size(); ++m)
      text += (m ? "," : "") + std::to_string(s.states[m]);
    text += "\n";
  }
  return text;
}

}  // namespace dmg
