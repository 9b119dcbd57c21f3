// The exact 2-D band check (PlanarCollisionChecker) held against FCL (FclCollisionChecker, the
// reference exact check) on every bundled problem, on the states where they matter: those the
// grid sends to the band, and those within a cell of contact.
//
// Per problem (DMG_BAND_STATES, default 10^6, split in two halves):
//  * band states: uniform states whose nearest sample on the side/400 × 72 grid is Band;
//  * near-contact states: a contact found by bisection (30 halvings, decided by the 2-D check)
//    between a free and a colliding state on a random short ray, offset along the ray by ±ε,
//    ε log-uniform in [1e-7 m, one cell]: half of them free, half colliding, all within a cell
//    of touching.
// Asserted: 0 states on which the two disagree unless the state is within 1e-9 m of touching
// by the distance of the check that says "free" (both headers document that tolerance). And
// on 20,000 free states per problem, the 2-D clearance equals FCL's distance within 1e-9 m
// when it is within the reach (exact there), and is a lower bound of it beyond.
// The truth independent of both (own readers, own predicates) is test_soundness_raw.cpp,
// which holds both band checks against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/planar_collision.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "support/bundled_problems.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTouching = 1e-9;  // metres: both checks' documented tolerance

struct State {
  double x, y, theta;
};

template <class F>
void parallelFor(std::size_t n, F f) {
  const unsigned threads = std::max(2u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t i = n * t / threads; i < n * (t + 1) / threads; ++i) f(i);
    });
  for (auto& th : pool) th.join();
}

class BandCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(BandCheck, TwoDimensionalCheckEqualsFcl) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const dmg::Problem p = dmg::loadProblem(GetParam());
  const dmg::PlanarCollisionChecker planar(p.world.obstacles, p.robot.shape);
  const dmg::FclCollisionChecker fcl(p.world.obstacles, p.robot.shape);
  dmg::CspaceOptions options;
  options.cellsPerSide = 400;
  options.storeOverlap = false;
  options.progress = false;
  const dmg::OverlapGrid grid = dmg::buildOverlapGrid(p.world, p.robot, p.bounds, options);
  const double cell = grid.spec().cell;
  const std::size_t total =
      static_cast<std::size_t>(dmg::test::envLong("DMG_BAND_STATES", 1000000));

  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> ux(p.bounds.minX, p.bounds.maxX),
      uy(p.bounds.minY, p.bounds.maxY), ut(-kPi, kPi), u01(0.0, 1.0);
  std::vector<State> states;
  states.reserve(total);
  for (std::size_t tries = 0; states.size() < total / 2 && tries < 200 * total; ++tries) {
    const State s{ux(rng), uy(rng), ut(rng)};
    if (grid.classify(s.x, s.y, s.theta) == dmg::CellClass::Band) states.push_back(s);
  }
  const std::size_t band = states.size();
  // Near contact: rays of length 2 r_max from band states, bisected where they change.
  const double rmax = planar.robotRadius();
  for (std::size_t tries = 0; states.size() < total && tries < 50 * total; ++tries) {
    const State a = states[tries % band];
    const double phi = 2 * kPi * u01(rng), len = 2 * rmax;
    const State b{a.x + len * std::cos(phi), a.y + len * std::sin(phi),
                  a.theta + 0.5 * (u01(rng) - 0.5)};
    const bool ca = planar.inCollision(a.x, a.y, a.theta),
               cb = planar.inCollision(b.x, b.y, b.theta);
    if (ca == cb) continue;
    double lo = 0, hi = 1;  // lo on a's side
    for (int k = 0; k < 30; ++k) {
      const double m = 0.5 * (lo + hi);
      const bool cm = planar.inCollision(a.x + m * (b.x - a.x), a.y + m * (b.y - a.y),
                                         a.theta + m * (b.theta - a.theta));
      (cm == ca ? lo : hi) = m;
    }
    const double eps =
        std::exp(std::log(1e-7) + u01(rng) * (std::log(cell) - std::log(1e-7))) / len;
    for (double t : {lo - eps, hi + eps})
      states.push_back(
          {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * (b.theta - a.theta)});
  }
  ASSERT_GE(band, total / 4) << "too few band states";
  ASSERT_GE(states.size() - band, total / 4) << "too few near-contact states";

  std::vector<std::uint8_t> planarHit(states.size()), fclHit(states.size());
  parallelFor(states.size(), [&](std::size_t i) {
    const State& s = states[i];
    planarHit[i] = planar.inCollision(s.x, s.y, s.theta);
    fclHit[i] = fcl.inCollision(s.x, s.y, s.theta);
  });
  std::size_t disagree = 0, tolerated = 0, colliding = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    colliding += fclHit[i];
    if (planarHit[i] == fclHit[i]) continue;
    const State& s = states[i];
    // The check that says "free" measures how far from touching the state is.
    const double d =
        planarHit[i] ? fcl.clearance(s.x, s.y, s.theta) : planar.clearance(s.x, s.y, s.theta);
    if (d <= kTouching) {
      ++tolerated;
      continue;
    }
    if (++disagree <= 10)
      ADD_FAILURE() << "state (" << s.x << ", " << s.y << ", " << s.theta << "): 2-D "
                    << int(planarHit[i]) << ", FCL " << int(fclHit[i]) << ", distance " << d;
  }
  EXPECT_EQ(disagree, 0u);
  // Both outcomes populated, so the zero is not vacuous.
  EXPECT_GT(colliding, states.size() / 10);
  EXPECT_LT(colliding, states.size() * 9 / 10);

  // Clearance against FCL's distance on free states (a subsample: FCL's distance is slow).
  const double reach = 2 * rmax;
  std::size_t compared = 0, exactCompared = 0;
  double worst = 0;
  for (std::size_t i = 0; i < states.size() && compared < 20000; i += 7) {
    if (fclHit[i] || planarHit[i]) continue;
    const State& s = states[i];
    const double ours = planar.clearance(s.x, s.y, s.theta, reach);
    const double ref = fcl.clearance(s.x, s.y, s.theta);
    ++compared;
    if (ours < reach) {
      ++exactCompared;
      worst = std::max(worst, std::abs(ours - ref));
      EXPECT_NEAR(ours, ref, 1e-9) << "state (" << s.x << ", " << s.y << ", " << s.theta << ")";
    } else {
      EXPECT_LE(ours, ref + 1e-9);
    }
    const double unbounded = planar.clearance(s.x, s.y, s.theta);
    EXPECT_NEAR(unbounded, ref, 1e-9);
  }
  EXPECT_GT(exactCompared, compared / 2);

  // Timing (printed, never asserted): median of the per-state cost over the band states.
  auto perState = [&](auto&& check) {
    const std::size_t n = std::min<std::size_t>(band, 200000);
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t hits = 0;
    for (std::size_t i = 0; i < n; ++i) hits += check(states[i]);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::make_pair(s / n * 1e9, hits);
  };
  const auto f = perState([&](const State& s) { return fcl.inCollision(s.x, s.y, s.theta); });
  const auto q = perState([&](const State& s) { return planar.inCollision(s.x, s.y, s.theta); });
  const auto qc =
      perState([&](const State& s) { return planar.clearance(s.x, s.y, s.theta, reach) > 0; });
  const std::size_t nDistance = std::min<std::size_t>(band, 5000);
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0;
  for (std::size_t i = 0; i < nDistance; ++i)
    sink += fcl.clearance(states[i].x, states[i].y, states[i].theta);
  const double fc = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                    nDistance * 1e9;
  std::printf(
      "%s: %zu band + %zu near-contact states, %zu colliding, %zu within %.0e m of touching "
      "answered "
      "differently; per band state FCL %.0f ns, 2-D %.0f ns (%.1fx); clearance FCL %.0f ns, 2-D "
      "%.0f ns "
      "(%.1fx), worst |2-D - FCL| %.2e m over %zu states%s\n",
      GetParam().c_str(), band, states.size() - band, colliding, tolerated, kTouching, f.first,
      q.first, f.first / q.first, fc, qc.first, fc / qc.first, worst, exactCompared,
      sink < 0 ? "" : "");
}

INSTANTIATE_TEST_SUITE_P(Maps, BandCheck, ::testing::ValuesIn(dmg::test::bundledProblems()),
                         [](const auto& info) { return dmg::test::problemTestName(info.param); });

}  // namespace
