// Density-guided IK (include/dmg/arm/arm_ik.hpp) on small arms: answers are real configurations
// (forward kinematics), the exact last-segment solve is exact, the sampler beats uniform
// sampling, unreachable goals are reported, the cache survives and is never trusted when
// damaged, and concurrent sampling is deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <thread>
#include <vector>

#include "dmg/arm/arm_ik.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/arm_file.hpp"

namespace dmg {
namespace {

Arm vgt(std::vector<int> split) {
  Arm a;
  a.name = "vgt";
  for (int m : split) a.segments.push_back(ArmSegment::binaryVgt(m, 0.12, 0.2, 0.2));
  return a;
}

Arm revolute22() {
  Arm a;
  a.name = "rev";
  a.segments.push_back(ArmSegment::revolute({0.3, 0.25}, 12));
  a.segments.push_back(ArmSegment::revolute({0.2, 0.15}, 12));
  return a;
}

std::vector<int> randomStates(const Arm& arm, std::mt19937_64& rng) {
  std::vector<int> s;
  for (const ArmSegment& seg : arm.segments)
    for (int m = 0; m < seg.modules(); ++m)
      s.push_back(std::uniform_int_distribution<int>(0, seg.statesPerModule() - 1)(rng));
  return s;
}

double cost(const IkSample& s, double w) { return s.positionError + w * s.orientationError; }

void expectConsistent(const Arm& arm, const Pose2& goal, const IkSample& s) {
  ASSERT_EQ(static_cast<int>(s.states.size()), arm.modules());
  const Pose2 f = arm.forward(s.states);
  EXPECT_NEAR(f.x, s.frame.x, 1e-12);
  EXPECT_NEAR(f.y, s.frame.y, 1e-12);
  EXPECT_NEAR(wrapAngle(f.theta - s.frame.theta), 0, 1e-12);
  EXPECT_NEAR(s.positionError, std::hypot(f.x - goal.x, f.y - goal.y), 1e-12);
  EXPECT_NEAR(s.orientationError, std::abs(wrapAngle(f.theta - goal.theta)), 1e-12);
}

IkOptions quiet() {
  IkOptions o;
  o.progress = false;
  return o;
}

TEST(ArmIk, SamplesAndBestAreRealConfigurations) {
  const Arm arm = vgt({3, 3});
  const DensityIkSampler ik(arm, quiet());
  std::mt19937_64 rng(5);
  for (int t = 0; t < 10; ++t) {
    const Pose2 goal = arm.forward(randomStates(arm, rng));
    expectConsistent(arm, goal, ik.sample(goal, rng));
    const std::vector<IkSample> best = ik.best(goal, 8);
    ASSERT_FALSE(best.empty());
    EXPECT_LE(best.size(), 8u);
    for (std::size_t i = 0; i < best.size(); ++i) {
      expectConsistent(arm, goal, best[i]);
      if (i) {
        EXPECT_LE(cost(best[i - 1], ik.orientationWeight()), cost(best[i], ik.orientationWeight()));
      }
    }
    EXPECT_TRUE(ik.reachable(goal, 0.05, 0.1));
  }
}

// The last segment's exact solve (buckets searched ring by ring) equals full enumeration: for a
// one-segment arm best(1) is that solve's full-enumeration twin and sample() is the solve.
TEST(ArmIk, ExactSolveMatchesFullEnumeration) {
  Arm arm;
  arm.segments.push_back(ArmSegment::revolute({0.3, 0.2, 0.25}, 24));
  const DensityIkSampler ik(arm, quiet());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 200; ++t) {
    // Goals inside, at the rim and far outside the reach (0.75), any orientation.
    const Pose2 goal{u(rng) * 1.2, u(rng) * 1.2, u(rng) * 4};
    const IkSample exact = ik.sample(goal, rng);
    const IkSample full = ik.best(goal, 1).front();
    EXPECT_NEAR(cost(exact, ik.orientationWeight()), cost(full, ik.orientationWeight()), 1e-12)
        << goal.x << "," << goal.y << "," << goal.theta;
  }
}

TEST(ArmIk, UnreachableGoalIsReported) {
  for (const Arm& arm : {vgt({3, 3}), revolute22()}) {
    const DensityIkSampler ik(arm, quiet());
    const double far = 3 * arm.reach();
    const Pose2 goal{far, 0.5 * far, 0.3};
    EXPECT_FALSE(ik.reachable(goal, 0.05, 0.1)) << arm.name;
    // The answer is still a real configuration, stretched towards the goal.
    std::mt19937_64 rng(1);
    const IkSample s = ik.sample(goal, rng);
    expectConsistent(arm, goal, s);
    EXPECT_GE(s.positionError, far * std::sqrt(1.25) - arm.reach() - 1e-9);
    EXPECT_LT(s.positionError, far * std::sqrt(1.25) - 0.5 * arm.reach()) << "not stretched";
    EXPECT_FALSE(ik.best(goal, 3).empty());
  }
  // A one-segment arm: reachable is the exact best against the tolerances.
  Arm one;
  one.segments.push_back(ArmSegment::revolute({0.3, 0.2}, 8));
  const DensityIkSampler ik(one, quiet());
  const Pose2 onStop = one.forward({1, 3});
  EXPECT_TRUE(ik.reachable(onStop, 1e-9, 1e-9));
  EXPECT_FALSE(ik.reachable({onStop.x, onStop.y, onStop.theta + 0.3}, 0.05, 0.1));
  EXPECT_THROW(ik.reachable({NAN, 0, 0}, 0.05, 0.1), std::invalid_argument);
  EXPECT_THROW(ik.reachable({0, 0, 0}, -1, 0.1), std::invalid_argument);
}

// Median over random reachable goals of the best of 10 samples' cost (position + weight ·
// orientation error): the density-guided sampler against uniform configurations. Measured:
// 0 (exact hits) against 0.27 (VGT 3+3) and 0.48 (revolute 2+2); the assertion asks for 10×.
TEST(ArmIk, BeatsUniformSampling) {
  for (const Arm& arm : {vgt({3, 3}), revolute22()}) {
    const DensityIkSampler ik(arm, quiet());
    const double w = ik.orientationWeight();
    std::mt19937_64 rng(2024);
    std::vector<double> guided, uniform;
    for (int t = 0; t < 60; ++t) {
      const Pose2 goal = arm.forward(randomStates(arm, rng));
      double g = 1e9, u = 1e9;
      for (int k = 0; k < 10; ++k) {
        g = std::min(g, cost(ik.sample(goal, rng), w));
        const Pose2 f = arm.forward(randomStates(arm, rng));
        u = std::min(u, std::hypot(f.x - goal.x, f.y - goal.y) +
                            w * std::abs(wrapAngle(f.theta - goal.theta)));
      }
      guided.push_back(g);
      uniform.push_back(u);
    }
    std::nth_element(guided.begin(), guided.begin() + 30, guided.end());
    std::nth_element(uniform.begin(), uniform.begin() + 30, uniform.end());
    EXPECT_LT(guided[30] * 10, uniform[30])
        << arm.name << ": guided " << guided[30] << ", uniform " << uniform[30];
  }
}

// README's accuracy claim on the paper's two arms (maps/arms): the median position error of
// the best (by position + weight·orientation) of 10 guided samples, over 40 reachable goals
// (end frames of random configurations). bench_arm_ik measures it on 200 goals: 1.8 mm for
// both arms, against 387 / 423 mm for the best of 10 uniform configurations. Bounds: 5 mm
// (the median of 40 goals scatters more than that of 200; about 3x) and a uniform median
// above 100 mm, so that the goals are not trivially easy.
TEST(ArmIk, PaperArmsReachTheirGoalsWithinMillimetres) {
  for (const char* file : {"vgt12.yaml", "revolute6.yaml"}) {
    const Arm arm = loadArm(std::string(DMG_SOURCE_DIR) + "/maps/arms/" + file);
    const DensityIkSampler ik(arm, quiet());
    const double w = ik.orientationWeight();
    std::mt19937_64 rng(77);
    std::vector<double> guided, uniform;
    for (int t = 0; t < 40; ++t) {
      const Pose2 goal = arm.forward(randomStates(arm, rng));
      double bestCost = 1e18, bestPosition = 0, u = 1e18;
      for (int k = 0; k < 10; ++k) {
        const IkSample sample = ik.sample(goal, rng);
        if (cost(sample, w) < bestCost)
          bestCost = cost(sample, w), bestPosition = sample.positionError;
        const Pose2 f = arm.forward(randomStates(arm, rng));
        u = std::min(u, std::hypot(f.x - goal.x, f.y - goal.y));
      }
      guided.push_back(bestPosition);
      uniform.push_back(u);
    }
    std::nth_element(guided.begin(), guided.begin() + 20, guided.end());
    std::nth_element(uniform.begin(), uniform.begin() + 20, uniform.end());
    std::printf("%s: median position error, best of 10: guided %.2f mm, uniform %.0f mm\n", file,
                1e3 * guided[20], 1e3 * uniform[20]);
    EXPECT_LT(guided[20], 5e-3) << file;
    EXPECT_GT(uniform[20], 0.1) << file;
  }
}

// A three-segment arm exercises the convolved tail (segments 2..3) and a middle segment.
TEST(ArmIk, ThreeSegmentsUseTheConvolvedTail) {
  const Arm arm = vgt({2, 2, 2});
  const DensityIkSampler ik(arm, quiet());
  std::mt19937_64 rng(3);
  std::vector<double> errors;
  for (int t = 0; t < 20; ++t) {
    const Pose2 goal = arm.forward(randomStates(arm, rng));
    double best = 1e9;
    for (int k = 0; k < 10; ++k) {
      const IkSample s = ik.sample(goal, rng);
      expectConsistent(arm, goal, s);
      best = std::min(best, s.positionError);
    }
    const std::vector<IkSample> b = ik.best(goal, 5);
    ASSERT_FALSE(b.empty());
    for (const IkSample& s : b) expectConsistent(arm, goal, s);
    EXPECT_TRUE(ik.reachable(goal, 0.05, 0.1));
    errors.push_back(best);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[10], 0.03) << "median best-of-10 position error on a 0.86 m arm";
}

std::string readBytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(ArmIk, CacheRoundTripsAndDamagedOrStaleCacheIsRebuilt) {
  const std::string dir = ::testing::TempDir() + "dmg_arm_ik_cache/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  IkOptions o = quiet();
  o.cachePath = defaultTailCachePath(dir + "arm.yaml", 0, 0);
  EXPECT_EQ(o.cachePath, dir + "arm.yaml.tails-0-0.dmgt");
  const Arm arm = vgt({3, 3});
  const Pose2 goal = arm.forward({1, 2, 3, 4, 5, 6});

  const DensityIkSampler built(arm, o);
  EXPECT_FALSE(built.loadedFromCache());
  EXPECT_EQ(built.cacheStatus(), "");
  ASSERT_TRUE(std::filesystem::exists(o.cachePath));
  const DensityIkSampler loaded(arm, o);
  EXPECT_TRUE(loaded.loadedFromCache());
  std::mt19937_64 a(9), b(9);
  for (int t = 0; t < 5; ++t)
    EXPECT_EQ(built.sample(goal, a).states, loaded.sample(goal, b).states);

  // Flip one byte in the data: refused (named), rebuilt, rewritten.
  const std::string good = readBytes(o.cachePath);
  std::string bad = good;
  bad[bad.size() - 1000] ^= 0x10;
  std::ofstream(o.cachePath, std::ios::binary | std::ios::trunc) << bad;
  const DensityIkSampler rebuilt(arm, o);
  EXPECT_FALSE(rebuilt.loadedFromCache());
  EXPECT_NE(rebuilt.cacheStatus().find(o.cachePath), std::string::npos) << rebuilt.cacheStatus();
  EXPECT_NE(rebuilt.cacheStatus().find("corrupted"), std::string::npos) << rebuilt.cacheStatus();
  EXPECT_EQ(readBytes(o.cachePath), good);

  // Truncated (a half-written file from elsewhere): refused with the file's name, rebuilt.
  std::ofstream(o.cachePath, std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 2);
  const DensityIkSampler untruncated(arm, o);
  EXPECT_FALSE(untruncated.loadedFromCache());
  EXPECT_NE(untruncated.cacheStatus().find(o.cachePath + "': truncated"), std::string::npos)
      << untruncated.cacheStatus();
  EXPECT_EQ(readBytes(o.cachePath), good);
  // Not a cache at all.
  std::ofstream(o.cachePath, std::ios::binary | std::ios::trunc) << std::string(4096, 'x');
  EXPECT_NE(DensityIkSampler(arm, o).cacheStatus().find("wrong magic"), std::string::npos);

  // Another arm (other l_max) on the same path: stale, rebuilt, and its own file afterwards.
  std::ofstream(o.cachePath, std::ios::binary | std::ios::trunc) << good;
  Arm other = arm;
  other.segments[1] = ArmSegment::binaryVgt(3, 0.12, 0.21, 0.2);
  const DensityIkSampler otherIk(other, o);
  EXPECT_FALSE(otherIk.loadedFromCache());
  EXPECT_NE(otherIk.cacheStatus().find("stale"), std::string::npos) << otherIk.cacheStatus();
  EXPECT_TRUE(DensityIkSampler(other, o).loadedFromCache());
  EXPECT_FALSE(DensityIkSampler(arm, o).loadedFromCache());  // and back

  // An unwritable cache path is not fatal; the status says why.
  IkOptions nowhere = quiet();
  nowhere.cachePath = dir + "no/such/dir/x.dmgt";
  const DensityIkSampler uncached(arm, nowhere);
  EXPECT_NE(uncached.cacheStatus().find("cannot create"), std::string::npos)
      << uncached.cacheStatus();
}

TEST(ArmIk, ConcurrentSamplingIsDeterministic) {
  const Arm arm = revolute22();
  const DensityIkSampler ik(arm, quiet());
  std::mt19937_64 g(77);
  std::vector<Pose2> goals;
  for (int t = 0; t < 8; ++t) goals.push_back(arm.forward(randomStates(arm, g)));
  auto run = [&](int t) {
    std::mt19937_64 rng(1000 + t);
    std::vector<std::vector<int>> out;
    for (int k = 0; k < 20; ++k) out.push_back(ik.sample(goals[t], rng).states);
    out.push_back(ik.best(goals[t], 3).front().states);
    return out;
  };
  std::vector<std::vector<std::vector<int>>> sequential, parallel(8);
  for (int t = 0; t < 8; ++t) sequential.push_back(run(t));
  std::vector<std::thread> pool;
  for (int t = 0; t < 8; ++t) pool.emplace_back([&, t] { parallel[t] = run(t); });
  for (auto& th : pool) th.join();
  EXPECT_EQ(parallel, sequential);
  // And independent of the sampler's own thread count.
  IkOptions one = quiet();
  one.threads = 1;
  const DensityIkSampler single(arm, one);
  std::mt19937_64 a(5), b(5);
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(single.sample(goals[0], a).states, ik.sample(goals[0], b).states);
}

// The base segment's weights are kept per thread for the last goal; two samplers at the same
// goal, interleaved on one thread, must not see each other's.
TEST(ArmIk, InterleavedSamplersDoNotShareWeights) {
  const Arm a = vgt({3, 3}), b = vgt({2, 4});
  const Pose2 goal = a.forward({1, 2, 3, 4, 5, 6});
  std::vector<std::vector<int>> aloneA, aloneB, mixedA, mixedB;
  {
    const DensityIkSampler ia(a, quiet()), ib(b, quiet());
    std::mt19937_64 ra(4), rb(5);
    for (int k = 0; k < 5; ++k) aloneA.push_back(ia.sample(goal, ra).states);
    for (int k = 0; k < 5; ++k) aloneB.push_back(ib.sample(goal, rb).states);
  }
  const DensityIkSampler ia(a, quiet()), ib(b, quiet());
  std::mt19937_64 ra(4), rb(5);
  for (int k = 0; k < 5; ++k) {
    mixedA.push_back(ia.sample(goal, ra).states);
    mixedB.push_back(ib.sample(goal, rb).states);
  }
  EXPECT_EQ(mixedA, aloneA);
  EXPECT_EQ(mixedB, aloneB);
  EXPECT_NE(aloneA, aloneB);
}

TEST(ArmIk, BadInputsAreRefused) {
  EXPECT_THROW(DensityIkSampler(Arm{}, quiet()), std::invalid_argument);
  Arm huge;
  huge.segments.push_back(ArmSegment::binaryVgt(9, 0.12, 0.2, 0.2));  // 8^9 > 2^24
  EXPECT_THROW(DensityIkSampler(huge, quiet()), std::invalid_argument);
  const DensityIkSampler ik(vgt({2, 2}), quiet());
  std::mt19937_64 rng(1);
  EXPECT_THROW(ik.sample({0, NAN, 0}, rng), std::invalid_argument);
  EXPECT_THROW(ik.best({INFINITY, 0, 0}, 2), std::invalid_argument);
  EXPECT_TRUE(ik.best({0.5, 0, 0}, 0).empty());
}

}  // namespace
}  // namespace dmg
