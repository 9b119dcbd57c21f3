// Consistency of the grid-first validity checker with the library's own FCL check
// (FclCollisionChecker, which answers its band) on every problem in maps/ (globbed at run
// time, so new problems are covered). This is not the truth: a reading or FCL bug shared by
// both would pass here. The truth independent of the library (its own parsers and exact
// predicates, also held against FclCollisionChecker) is tests/ompl/se2/test_soundness_raw.cpp.
// Here:
//  * >= 10^6 uniform random states in the bounds and >= 10^5 states near obstacle boundaries,
//    at least half of them within the margin of a contact (bisection, then a uniform offset);
//  * ZERO states the grid checker calls valid that FCL calls in collision (the checker's
//    promise), and ZERO states whose nearest sample is Collision (answered invalid from the
//    grid alone) that FCL calls free (the design: every non-Free, non-Collision answer goes to
//    FCL, so the checker is never wrong in either direction);
//  * the same states through 8 threads on one checker: the same answers, counters summing to
//    the state count.
// A third set, the near-contact states moved to the worst case of the margin argument (a
// cell corner, half-way between orientations), is held to the same zero counts (and against
// the raw truth in test_soundness_raw.cpp).
// Printed per problem (never asserted): band fractions, class fractions, time per grid-only
// answer and per FCL check measured in the same run.
//
// Environment: DMG_SOUNDNESS_STATES = uniform states per problem (default 1000000; the near-
// boundary count is a tenth of it, at least 100000 unless DMG_SOUNDNESS_STATES is set, e.g.
// for ThreadSanitizer runs); DMG_SOUNDNESS_RESOLUTION = cells along the longer side of the
// bounds (default 400); DMG_SOUNDNESS_PROBLEMS = an extra folder of .cfg files (OMPL.app's
// resources, say) to check besides maps/.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/bundled_problems.hpp"

namespace {

namespace fs = std::filesystem;
namespace ob = ompl::base;
using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;

using dmg::test::envLong;

std::vector<std::string> problemFiles() {
  return dmg::test::bundledProblems("DMG_SOUNDNESS_PROBLEMS");
}
std::string testName(const std::string& path) { return dmg::test::problemTestName(path); }

struct State {
  double x, y, theta;
};

/// Uniform in the bounds, θ uniform in [−π, π).
std::vector<State> uniformStates(std::mt19937_64& rng, const dmg::Box2& b, std::size_t n) {
  std::uniform_real_distribution<double> ux(b.minX, b.maxX), uy(b.minY, b.maxY), ut(-kPi, kPi);
  std::vector<State> s(n);
  for (State& st : s) st = {ux(rng), uy(rng), ut(rng)};
  return s;
}

/// A point on an obstacle edge (edges weighted by length), offset by a vector uniform in the
/// disc of radius `reach`, θ uniform; resampled until inside the bounds.
std::vector<State> nearBoundaryStates(std::mt19937_64& rng, const dmg::PolygonSet& obstacles,
                                      const dmg::Box2& b, double reach, std::size_t n) {
  struct Edge {
    dmg::Point2 a, b;
  };
  std::vector<Edge> edges;
  std::vector<double> lengths;
  auto addRing = [&](const dmg::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const dmg::Point2 p = r[i], q = r[(i + 1) % r.size()];
      edges.push_back({p, q});
      lengths.push_back(std::hypot(q.x - p.x, q.y - p.y));
    }
  };
  for (const dmg::Polygon& p : obstacles) {
    addRing(p.outer);
    for (const dmg::Ring& h : p.holes) addRing(h);
  }
  std::vector<State> s;
  if (edges.empty()) return s;
  std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
  std::uniform_real_distribution<double> u(0.0, 1.0), ut(-kPi, kPi);
  s.reserve(n);
  std::size_t attempts = 0;
  while (s.size() < n && attempts++ < 100 * n) {
    const Edge& e = edges[pick(rng)];
    const double t = u(rng), r = reach * std::sqrt(u(rng)), phi = 2 * kPi * u(rng);
    const double x = e.a.x + t * (e.b.x - e.a.x) + r * std::cos(phi);
    const double y = e.a.y + t * (e.b.y - e.a.y) + r * std::sin(phi);
    if (x < b.minX || x > b.maxX || y < b.minY || y > b.maxY) continue;
    s.push_back({x, y, ut(rng)});
  }
  return s;
}

/// Runs f(i) for i in [0, n) on `threads` threads (contiguous chunks).
template <class F>
void parallelFor(std::size_t n, unsigned threads, F f) {
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
      for (std::size_t i = lo; i < hi; ++i) f(i);
    });
  for (auto& th : pool) th.join();
}

/// States within `margin` of a contact with the obstacles: a point on an obstacle edge, a
/// state offset from it in a disc of radius `reach`; where that state is free and the pose with
/// its reference point on the edge point collides (the robot holds its reference point), the
/// contact between them by bisection (to 1e-8 m), then an offset uniform in [1e-6 m, margin]
/// back out or further in along the segment. Up to 40n candidates; 2 threads.
std::vector<State> nearContactStates(std::mt19937_64& rng, const dmg::PolygonSet& obstacles,
                                     const dmg::Box2& b, double reach, double margin,
                                     const dmg::FclCollisionChecker& fcl, std::size_t n) {
  std::vector<State> out;
  // In batches of n candidates (at most 40) until n are found: 6% (worlds/maze, narrow
  // corridors) to 15% and more of them are (measured: most disc states within r_max of a wall
  // collide). A candidate that fails costs one or two FCL checks.
  for (int batch = 0; batch < 40 && out.size() < n; ++batch) {
    const std::vector<State> disc = nearBoundaryStates(rng, obstacles, b, 0, n);  // the edge points
    std::vector<State> from(disc.size());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < disc.size(); ++i) {
      const double r = reach * std::sqrt(u(rng)), phi = 2 * kPi * u(rng);
      from[i] = {disc[i].x + r * std::cos(phi), disc[i].y + r * std::sin(phi), disc[i].theta};
    }
    std::vector<State> found(disc.size());
    std::vector<std::uint8_t> ok(disc.size(), 0);
    const std::uint64_t seed = rng();
    parallelFor(disc.size(), 2, [&](std::size_t i) {
      const State &s = from[i], &e = disc[i];
      if (s.x < b.minX || s.x > b.maxX || s.y < b.minY || s.y > b.maxY) return;
      if (fcl.inCollision(s.x, s.y, s.theta) || !fcl.inCollision(e.x, e.y, s.theta)) return;
      const double len = std::hypot(e.x - s.x, e.y - s.y), dx = (e.x - s.x) / len,
                   dy = (e.y - s.y) / len;
      double lo = 0, hi = len;  // free at lo, colliding at hi
      while (hi - lo > 1e-8) {  // far below the smallest offset, 1e-6 m
        const double mid = 0.5 * (lo + hi);
        (fcl.inCollision(s.x + mid * dx, s.y + mid * dy, s.theta) ? hi : lo) = mid;
      }
      std::mt19937_64 r(seed + 6007 * i);
      const double off = 1e-6 + std::uniform_real_distribution<double>(0, 1)(r) * (margin - 1e-6);
      const double t = r() % 2 ? lo - off : hi + off;
      const State c{s.x + t * dx, s.y + t * dy, s.theta};
      if (c.x < b.minX || c.x > b.maxX || c.y < b.minY || c.y > b.maxY) return;
      found[i] = c;
      ok[i] = 1;
    });
    for (std::size_t i = 0; i < disc.size() && out.size() < n; ++i)
      if (ok[i]) out.push_back(found[i]);
  }
  return out;
}

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class GridSoundness : public ::testing::TestWithParam<std::string> {};

TEST(GridSoundnessProblems, MapsHoldTheBundledProblems) {
  const std::vector<std::string> files = problemFiles();
  EXPECT_GE(files.size(), 4u) << "expected at least the four bundled problems in maps/";
  for (const char* p :
       {"ompl-mazes/normal.cfg", "ompl-mazes/thick.cfg", "worlds/maze.cfg", "worlds/bugtrap.cfg"})
    EXPECT_NE(std::find(files.begin(), files.end(), std::string(DMG_SOURCE_DIR) + "/maps/" + p),
              files.end())
        << p;
}

TEST_P(GridSoundness, GridCheckerIsNeverWrong) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string cfg = GetParam();
  const dmg::Problem problem = dmg::loadProblem(cfg);
  const dmg::Box2& b = problem.bounds;
  const bool custom = std::getenv("DMG_SOUNDNESS_STATES") != nullptr;
  const std::size_t nUniform = static_cast<std::size_t>(envLong("DMG_SOUNDNESS_STATES", 1000000));
  const std::size_t nNear = custom ? std::max<std::size_t>(nUniform / 10, 1)
                                   : std::max<std::size_t>(nUniform / 10, 100000);
  const long resolution = envLong("DMG_SOUNDNESS_RESOLUTION", 400);

  // ---- the grid, in memory ----
  dmg::CspaceOptions o;
  o.cell = std::max(b.maxX - b.minX, b.maxY - b.minY) / static_cast<double>(resolution);
  o.orientations = 72;
  o.storeOverlap = false;
  o.progress = false;
  o.threads = 2;
  const auto tBuild = Clock::now();
  auto grid = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(problem.world, problem.robot, b, o));
  const double buildSeconds = secondsSince(tBuild);
  const dmg::GridSpec& spec = grid->spec();
  const dmg::CspaceBuildInfo& info = grid->info();

  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(dmg::realVectorBounds(b));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto checker = std::make_shared<dmg::GridValidityChecker>(si, grid, problem.world, problem.robot);
  si->setStateValidityChecker(checker);
  si->setup();
  const dmg::FclCollisionChecker fcl(problem.world.obstacles, problem.robot.shape);

  // ---- the states ----
  std::mt19937_64 rng(0x5eed + std::hash<std::string>{}(fs::path(cfg).filename().string()));
  const double reach = dmg::maxRadius(problem.robot.shape) + 2 * spec.cell;
  std::vector<State> states = uniformStates(rng, b, nUniform);
  // Near-boundary states: half a point on an obstacle edge offset in a disc of radius
  // r_max + 2 cells; half within the margin of a contact (nearContactStates), where the band
  // lies. Without the second half most near-boundary states are deeper than 3 margins.
  std::vector<State> near =
      nearBoundaryStates(rng, problem.world.obstacles, b, reach, nNear - nNear / 2);
  const std::vector<State> nearContact =
      nearContactStates(rng, problem.world.obstacles, b, reach, info.margin, fcl, nNear / 2);
  // Up to 40 candidates per state wanted; a candidate succeeds when its disc state is free and
  // its edge pose touches (the reference point on the edge, in the robot): 6% or more do
  // (measured), so all are found.
  EXPECT_EQ(nearContact.size(), nNear / 2) << "could not draw the near-contact states";
  near.insert(near.end(), nearContact.begin(), nearContact.end());
  ASSERT_EQ(near.size(), nNear) << "could not draw the near-boundary states";
  EXPECT_GE(2 * nearContact.size(), near.size()) << "near-contact states are fewer than half";
  states.insert(states.end(), near.begin(), near.end());
  // The worst case of the margin argument: the near-contact states moved to just inside a
  // corner of their cell and half-way between two orientations, where the nearest sample is
  // farthest (displacement ~ m).
  std::uniform_int_distribution<int> sign(0, 1);
  const double step = 2 * kPi / spec.orientations, eps = 1e-7;
  std::size_t nCorner = 0;
  for (const State& s0 : nearContact) {
    auto corner = [&](double v, double origin, double h) {
      return origin + (std::floor((v - origin) / h) + 0.5 + (sign(rng) ? eps : -eps)) * h;
    };
    const State c{corner(s0.x, spec.originX, spec.cell), corner(s0.y, spec.originY, spec.cell),
                  corner(s0.theta, 0.0, step)};
    if (c.x < b.minX || c.x > b.maxX || c.y < b.minY || c.y > b.maxY) continue;
    states.push_back(c);
    ++nCorner;
  }
  const std::size_t n = states.size();
  const std::size_t firstCorner = nUniform + near.size();

  // ---- the exact reference: FCL on every state (2 threads) ----
  std::vector<std::uint8_t> collides(n);
  const auto tRef = Clock::now();
  parallelFor(n, 2, [&](std::size_t i) {
    collides[i] = fcl.inCollision(states[i].x, states[i].y, states[i].theta);
  });
  const double refSeconds = secondsSince(tRef);

  // ---- timings on one thread, same run: grid-only answers vs FCL checks ----
  const std::size_t nTime = std::min<std::size_t>(nUniform, 100000);
  volatile unsigned sink = 0;
  auto t0 = Clock::now();
  for (std::size_t i = 0; i < nUniform; ++i)
    sink = sink + static_cast<unsigned>(grid->classify(states[i].x, states[i].y, states[i].theta));
  const double gridNs = secondsSince(t0) / static_cast<double>(nUniform) * 1e9;
  t0 = Clock::now();
  for (std::size_t i = 0; i < nTime; ++i)
    sink = sink + fcl.inCollision(states[i].x, states[i].y, states[i].theta);
  const double fclNs = secondsSince(t0) / static_cast<double>(nTime) * 1e9;

  // FCL on the states the checker sends to it (band states, near obstacles: dearer than average).
  std::vector<std::size_t> bandIdx;
  for (std::size_t i = 0; i < nUniform && bandIdx.size() < nTime; ++i)
    if (grid->classify(states[i].x, states[i].y, states[i].theta) == dmg::CellClass::Band)
      bandIdx.push_back(i);
  t0 = Clock::now();
  for (std::size_t i : bandIdx)
    sink = sink + fcl.inCollision(states[i].x, states[i].y, states[i].theta);
  const double fclBandNs =
      bandIdx.empty() ? 0.0 : secondsSince(t0) / static_cast<double>(bandIdx.size()) * 1e9;

  // ---- the checker, one thread, through OMPL's isValid ----
  std::vector<std::uint8_t> valid(n), cls(n);
  checker->resetCounts();
  ob::ScopedState<ob::SE2StateSpace> st(space);
  auto runChecker = [&](std::size_t lo, std::size_t hi) {
    const auto start = Clock::now();
    for (std::size_t i = lo; i < hi; ++i) {
      st->setXY(states[i].x, states[i].y);
      st->setYaw(states[i].theta);
      valid[i] = si->isValid(st.get());
    }
    return secondsSince(start) / static_cast<double>(hi - lo) * 1e9;
  };
  const double checkerUniformNs = runChecker(0, nUniform);
  const std::uint64_t gridCountUniform = checker->gridAnswers();
  const double checkerNearNs = runChecker(nUniform, n);
  const std::uint64_t gridAnswers = checker->gridAnswers(), exactAnswers = checker->exactAnswers();
  EXPECT_EQ(gridAnswers + exactAnswers, n);
  for (std::size_t i = 0; i < n; ++i)
    cls[i] = static_cast<std::uint8_t>(grid->classify(states[i].x, states[i].y, states[i].theta));

  // ---- soundness ----
  struct Tally {
    std::size_t cls[4] = {0, 0, 0, 0};
    std::size_t validButColliding = 0, gridInvalidButFree = 0, freeButColliding = 0;
    std::size_t bandColliding = 0;
  } tally[3];
  std::vector<std::size_t> bad;
  for (std::size_t i = 0; i < n; ++i) {
    Tally& t = tally[i < nUniform ? 0 : i < firstCorner ? 1 : 2];
    ++t.cls[cls[i]];
    if (valid[i] && collides[i]) ++t.validButColliding, bad.push_back(i);
    if (cls[i] == static_cast<std::uint8_t>(dmg::CellClass::Free) && collides[i])
      ++t.freeButColliding;
    if (cls[i] == static_cast<std::uint8_t>(dmg::CellClass::Collision) && !collides[i])
      ++t.gridInvalidButFree, bad.push_back(i);
    if (cls[i] == static_cast<std::uint8_t>(dmg::CellClass::Band) && collides[i]) ++t.bandColliding;
    // Nothing in the bounds is OutOfBounds: the grid's box covers the state bounds.
    EXPECT_NE(cls[i], static_cast<std::uint8_t>(dmg::CellClass::OutOfBounds)) << "state " << i;
  }
  std::sort(bad.begin(), bad.end());
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());

  // ---- 8 threads on the same checker ----
  checker->resetCounts();
  std::vector<std::uint8_t> valid8(n, 2);
  parallelFor(n, 8, [&](std::size_t i) {
    thread_local std::unique_ptr<ob::ScopedState<ob::SE2StateSpace>> s;
    if (!s) s = std::make_unique<ob::ScopedState<ob::SE2StateSpace>>(space);
    (*s)->setXY(states[i].x, states[i].y);
    (*s)->setYaw(states[i].theta);
    valid8[i] = si->isValid(s->get());
  });
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < n; ++i) mismatches += valid8[i] != valid[i];
  EXPECT_EQ(mismatches, 0u) << "8 threads answered differently from one thread";
  EXPECT_EQ(checker->gridAnswers() + checker->exactAnswers(), n);
  EXPECT_EQ(checker->gridAnswers(), gridAnswers);
  EXPECT_EQ(checker->exactAnswers(), exactAnswers);

  // ---- report ----
  auto pct = [](std::size_t k, std::size_t of) {
    return 100.0 * static_cast<double>(k) / static_cast<double>(of);
  };
  std::printf(
      "\n[%s] %s: world %zu polygons, robot '%s' r_max %.3f; grid %s, margin %.4f, dilation %.4f, "
      "built in %.2f s (%.1f%% free / %.1f%% band / %.1f%% collision of samples)\n",
      testName(cfg).c_str(), problem.name.c_str(), problem.world.obstacles.size(),
      problem.robot.name.c_str(), info.robotMaxRadius, spec.describe().c_str(), info.margin,
      info.dilation, buildSeconds, 100 * grid->classFractions()[0], 100 * grid->classFractions()[1],
      100 * grid->classFractions()[2]);
  const char* labels[3] = {"uniform", "near-boundary", "cell-corner"};
  for (int k = 0; k < 3; ++k) {
    const Tally& t = tally[k];
    const std::size_t m = k == 0 ? nUniform : k == 1 ? near.size() : nCorner;
    if (m == 0) continue;
    std::printf(
        "  %-13s %8zu states: grid free %6.2f%%, collision %6.2f%%, band (sent to FCL) %6.2f%% "
        "[band states colliding for FCL %5.1f%%]; valid-but-colliding %zu, grid-invalid-but-free "
        "%zu\n",
        labels[k], m, pct(t.cls[0], m), pct(t.cls[2], m), pct(t.cls[1], m),
        t.cls[1] ? pct(t.bandColliding, t.cls[1]) : 0.0, t.validButColliding, t.gridInvalidButFree);
  }
  std::printf("  checker counters: %llu grid + %llu fcl = %zu (uniform part: %.2f%% grid)\n",
              static_cast<unsigned long long>(gridAnswers),
              static_cast<unsigned long long>(exactAnswers), n, pct(gridCountUniform, nUniform));
  std::printf(
      "  time per answer (1 thread, this run): grid-only (classify) %.1f ns, FCL inCollision %.0f "
      "ns "
      "(%.0fx; %.0f ns on band states); checker isValid mean %.1f ns on uniform states "
      "(FCL/checker %.1fx), %.1f ns on "
      "near-boundary states (%.1fx); reference FCL pass %.2f s on 2 threads\n",
      gridNs, fclNs, fclNs / gridNs, fclBandNs, checkerUniformNs, fclNs / checkerUniformNs,
      checkerNearNs, fclNs / checkerNearNs, refSeconds);
  std::printf("  8 threads: %zu answers differ, counters %llu + %llu\n", mismatches,
              static_cast<unsigned long long>(checker->gridAnswers()),
              static_cast<unsigned long long>(checker->exactAnswers()));
  std::fflush(stdout);

  EXPECT_GE(2 * nCorner, nearContact.size());
  for (const Tally& t : tally) {
    EXPECT_EQ(t.validButColliding, 0u) << "states valid for the grid checker, colliding for FCL";
    EXPECT_EQ(t.freeButColliding, 0u) << "Free samples whose state collides for FCL";
    EXPECT_EQ(t.gridInvalidButFree, 0u) << "Collision samples whose state is free for FCL";
  }
  for (std::size_t k = 0; k < std::min<std::size_t>(bad.size(), 10); ++k) {
    const State& s = states[bad[k]];
    const int ix = static_cast<int>(std::floor((s.x - spec.originX) / spec.cell + 0.5));
    const int iy = static_cast<int>(std::floor((s.y - spec.originY) / spec.cell + 0.5));
    double tt = std::fmod(s.theta / (2 * kPi) * spec.orientations, spec.orientations);
    if (tt < 0) tt += spec.orientations;
    const int j = static_cast<int>(std::floor(tt + 0.5)) % spec.orientations;
    ADD_FAILURE() << "state " << bad[k]
                  << (bad[k] < nUniform      ? " (uniform)"
                      : bad[k] < firstCorner ? " (near-boundary)"
                                             : " (cell-corner)")
                  << " (" << s.x << ", " << s.y << ", " << s.theta << ") [exactly "
                  << std::setprecision(17) << s.x << ", " << s.y << ", " << s.theta
                  << std::setprecision(6) << "]: class "
                  << dmg::toString(static_cast<dmg::CellClass>(cls[bad[k]])) << " at sample (" << ix
                  << ", " << iy << ", " << j << ") = (" << spec.originX + ix * spec.cell << ", "
                  << spec.originY + iy * spec.cell << ", " << 2 * kPi * j / spec.orientations
                  << "), checker " << (valid[bad[k]] ? "valid" : "invalid") << ", FCL "
                  << (collides[bad[k]] ? "collision" : "free") << ", FCL clearance "
                  << fcl.clearance(s.x, s.y, s.theta);
  }
  (void)sink;
}

INSTANTIATE_TEST_SUITE_P(Maps, GridSoundness, ::testing::ValuesIn(problemFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return testName(info.param);
                         });

}  // namespace
