// The arm validity checker with per-link-shape overlap grids in front of FCL
// (arm_validity_checker.hpp): the same answers as the FCL-only checker on uniform and
// near-obstacle configurations and on the continuous motion between lattice states, the same
// answers from 8 threads as from one, and (printed, not asserted) the grid's share of link
// checks and the time per isValid.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>

#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"

namespace {

namespace ob = ::ompl::base;
using Config = std::vector<int>;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";

dmg::World obstacles() { return dmg::loadWorld(kArms + "obstacles.yaml"); }

// A space with two checkers on the same map: FCL only (the reference) and grid first.
struct Rig {
  std::shared_ptr<dmg::ArmStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::ArmValidityChecker<std::vector<int>>> fcl, grid;
};

Rig rig(const std::string& armFile, double cell = 0, int orientations = 72) {
  Rig r;
  r.space = std::make_shared<dmg::ArmStateSpace>(dmg::loadArm(kArms + armFile));
  r.si = std::make_shared<ob::SpaceInformation>(r.space);
  const dmg::World w = obstacles();
  r.fcl = std::make_shared<dmg::ArmValidityChecker<std::vector<int>>>(r.si, w.obstacles);
  dmg::ArmCheckerOptions g;
  g.useGrid = true;
  g.gridCell = cell;
  g.gridOrientations = orientations;
  r.grid = std::make_shared<dmg::ArmValidityChecker<std::vector<int>>>(r.si, w.obstacles,
                                                                       dmg::ArmBodyOptions{}, g);
  r.si->setStateValidityChecker(r.grid);
  r.si->setup();
  return r;
}

Config randomConfig(const dmg::ArmStateSpace& s, std::mt19937_64& rng) {
  Config v(static_cast<std::size_t>(s.modules()));
  for (int m = 0; m < s.modules(); ++m)
    v[static_cast<std::size_t>(m)] = static_cast<int>(rng() % s.statesOf(m));
  return v;
}

// A lattice neighbour: one module one step away (a VGT module to another state, a revolute
// joint one stop either way).
Config neighbour(const dmg::ArmStateSpace& s, Config c, std::mt19937_64& rng) {
  const auto m = static_cast<std::size_t>(rng() % c.size());
  const int K = s.statesOf(static_cast<int>(m));
  c[m] = s.wraps(static_cast<int>(m)) ? (c[m] + (rng() % 2 ? 1 : K - 1)) % K
                                      : (c[m] + 1 + static_cast<int>(rng() % (K - 1))) % K;
  return c;
}

// Configurations that touch the obstacles: ones the FCL checker finds hitting them, each with
// `around` lattice neighbours (which straddle the obstacles' boundary), `count` in all.
std::vector<Config> nearObstacleConfigs(const Rig& r, int count, int around, std::mt19937_64& rng) {
  std::vector<Config> out;
  while (static_cast<int>(out.size()) < count) {
    const Config c = randomConfig(*r.space, rng);
    if (!r.fcl->obstacleCollision(r.fcl->body().links(c))) continue;
    out.push_back(c);
    for (int k = 0; k < around; ++k) out.push_back(neighbour(*r.space, c, rng));
  }
  return out;
}

// ---- an exact reference that shares no code with the checkers ---------------------------
// The obstacles read from the YAML file by the test itself (each "- outer: [[x, y], ...]" line
// of maps/arms/obstacles.yaml), and a link rectangle against them decided by closed-set
// predicates written here: two closed polygons meet iff an edge of one meets an edge of the
// other or a vertex of one lies in the other.
using Pt = std::array<double, 2>;
using Poly = std::vector<Pt>;

std::vector<Poly> rawObstacles() {
  std::ifstream in(kArms + "obstacles.yaml");
  std::vector<Poly> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find("outer:");
    if (at == std::string::npos || line.find('#') < at) continue;
    std::vector<double> v;
    std::string number;
    for (char ch : line.substr(at + 6) + " ") {
      if (std::isdigit(static_cast<unsigned char>(ch)) || ch == '-' || ch == '.' || ch == 'e') {
        number += ch;
      } else if (!number.empty()) {
        v.push_back(std::stod(number));
        number.clear();
      }
    }
    Poly p;
    for (std::size_t k = 0; k + 1 < v.size(); k += 2) p.push_back({v[k], v[k + 1]});
    out.push_back(p);
  }
  return out;
}

double cross(const Pt& o, const Pt& a, const Pt& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}
bool onSegment(const Pt& p, const Pt& a, const Pt& b) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) &&
         std::min(a[1], b[1]) <= p[1] && p[1] <= std::max(a[1], b[1]);
}
bool segmentsMeet(const Pt& a, const Pt& b, const Pt& c, const Pt& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && onSegment(a, c, d)) || (d2 == 0 && onSegment(b, c, d)) ||
         (d3 == 0 && onSegment(c, a, b)) || (d4 == 0 && onSegment(d, a, b));
}
bool inside(const Pt& p,
            const Poly& poly) {  // crossing number; boundary points are caught by the edges
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i][1] > p[1]) != (poly[j][1] > p[1]) &&
        p[0] < (poly[j][0] - poly[i][0]) * (p[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) +
                   poly[i][0])
      in = !in;
  return in;
}
bool polygonsMeet(const Poly& a, const Poly& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segmentsMeet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return inside(a[0], b) || inside(b[0], a);
}
// The smallest distance from a vertex of one to an edge of the other, over every obstacle:
// near 0 when the two touch (how close a disagreement is to a tie).
double gap(const Poly& rect, const std::vector<Poly>& obstacles) {
  double best = 1e300;
  auto vertexToEdges = [&](const Poly& from, const Poly& to) {
    for (const Pt& v : from)
      for (std::size_t e = 0; e < to.size(); ++e) {
        const Pt& a = to[e];
        const Pt& b = to[(e + 1) % to.size()];
        const double dx = b[0] - a[0], dy = b[1] - a[1];
        const double t =
            std::clamp(((v[0] - a[0]) * dx + (v[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
        best = std::min(best, std::hypot(v[0] - a[0] - t * dx, v[1] - a[1] - t * dy));
      }
  };
  for (const Poly& o : obstacles) {
    vertexToEdges(rect, o);
    vertexToEdges(o, rect);
  }
  return best;
}

// The link's rectangle [0, length] × [−w/2, w/2] in its pose's frame (arm_body.hpp).
Poly linkRectangle(const dmg::Pose2& pose, double length, double width) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta), h = width / 2;
  Poly r;
  for (const auto& [u, v] : {Pt{0, -h}, Pt{length, -h}, Pt{length, h}, Pt{0, h}})
    r.push_back({pose.x + c * u - s * v, pose.y + s * u + c * v});
  return r;
}

double share(const dmg::ArmValidityChecker<std::vector<int>>& c) {
  const double g = static_cast<double>(c.gridAnswers()), f = static_cast<double>(c.fclAnswers());
  return g + f > 0 ? g / (g + f) : 0;
}

// Both checkers on every configuration: the same check() answer, and the same answer for
// every link (not only up to the first hit), as each other and as the exact rectangle-polygon
// test above. Prints the grid's shares.
void expectSameAnswers(const Rig& r, const std::vector<Config>& configs, const char* what) {
  r.grid->resetAnswerCounts();
  int differ = 0, invalid = 0;
  for (const Config& c : configs) {
    const bool valid = r.fcl->check(c);
    differ += r.grid->check(c) != valid;
    invalid += !valid;
  }
  const double checkShare = share(*r.grid);
  r.grid->resetAnswerCounts();
  static const std::vector<Poly> raw = rawObstacles();
  const dmg::ArmBody& body = r.fcl->body();
  long linkDiffer = 0, exactDiffer = 0, ties = 0, hits = 0, fclHits = 0, fclFree = 0;
  for (const Config& c : configs)
    for (const dmg::ArmLink& l : body.links(c)) {
      const bool hit = r.fcl->linkHitsObstacles(l.shape, l.pose);
      const std::uint64_t fcl0 = r.grid->fclAnswers();
      const bool gridHit = r.grid->linkHitsObstacles(l.shape, l.pose);
      linkDiffer += gridHit != hit;
      const Poly rect = linkRectangle(
          l.pose, body.shapeLengths()[static_cast<std::size_t>(l.shape)], body.options().linkWidth);
      bool exact = false;
      for (const Poly& o : raw) exact = exact || polygonsMeet(rect, o);
      if (gridHit != exact) {
        // A tie at exact contact (the VGT lattice puts link ends exactly on the block's edge)
        // is decided by rounding; anything farther apart is a wrong answer.
        (gap(rect, raw) < 1e-9 ? ties : exactDiffer) += 1;
      }
      hits += hit;
      const bool byFcl = r.grid->fclAnswers() > fcl0;
      fclHits += byFcl && hit;
      fclFree += byFcl && !hit;
    }
  EXPECT_EQ(differ, 0) << what;
  EXPECT_EQ(linkDiffer, 0) << what;
  EXPECT_EQ(exactDiffer, 0) << what << ": against the exact rectangle-polygon test";
  std::printf(
      "[ exact    ] %-34s %ld links touch an obstacle to within 1e-9 m and got the other answer\n",
      what, ties);
  EXPECT_EQ(raw.size(), 2u);  // the file's two obstacles were read
  EXPECT_GT(fclFree, 0) << what << ": the band's free side was exercised";
  std::printf(
      "[ grid     ] %-34s %zu configs (%d invalid): grid answers %.1f%% of the link checks of "
      "check(), "
      "%.1f%% of all links (%ld hit: %ld answered by FCL; %ld free links answered by FCL)\n",
      what, configs.size(), invalid, 100 * checkShare, 100 * share(*r.grid), hits, fclHits,
      fclFree);
}

void soundness(const std::string& armFile) {
  const Rig r = rig(armFile);
  std::mt19937_64 rng(2024);
  std::vector<Config> uniform(100000);
  for (Config& c : uniform) c = randomConfig(*r.space, rng);
  expectSameAnswers(r, uniform, (armFile + ", uniform").c_str());
  const std::vector<Config> near = nearObstacleConfigs(r, 20000, 3, rng);
  expectSameAnswers(r, near, (armFile + ", near obstacles").c_str());
}

TEST(ArmGridChecker, SameAnswersAsFclVgt12) { soundness("vgt12.yaml"); }
TEST(ArmGridChecker, SameAnswersAsFclRevolute6) { soundness("revolute6.yaml"); }

// checkLinks on the continuous motion of a step (ArmBody::linksBetween): actuators between
// l_min and l_max are covered by copies of the l_min shape, which the grid serves too.
void motionSoundness(const std::string& armFile) {
  const Rig r = rig(armFile);
  std::mt19937_64 rng(99);
  const std::vector<Config> near = nearObstacleConfigs(r, 2000, 0, rng);
  r.grid->resetAnswerCounts();
  int differ = 0, invalid = 0, steps = 0;
  for (const Config& c : near) {
    const Config to = neighbour(*r.space, c, rng);
    int module = 0;
    while (c[static_cast<std::size_t>(module)] == to[static_cast<std::size_t>(module)]) ++module;
    for (double t : {0.25, 0.5, 0.75}) {
      const auto links =
          r.fcl->body().linksBetween(c, module, to[static_cast<std::size_t>(module)], t);
      const bool valid = r.fcl->checkLinks(links, module);
      differ += r.grid->checkLinks(links, module) != valid;
      invalid += !valid;
      ++steps;
    }
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(r.grid->gridAnswers(), 0u);
  EXPECT_GT(invalid, 0);
  EXPECT_LT(invalid, steps);
  std::printf(
      "[ grid     ] %s motion: %d intermediate configurations (%d invalid), grid answers %.1f%%\n",
      armFile.c_str(), steps, invalid, 100 * share(*r.grid));
}

TEST(ArmGridChecker, SameAnswersOnStepMotionsVgt12) { motionSoundness("vgt12.yaml"); }
TEST(ArmGridChecker, SameAnswersOnStepMotionsRevolute6) { motionSoundness("revolute6.yaml"); }

TEST(ArmGridChecker, OptionsAndFallbacks) {
  const Rig r = rig("revolute6.yaml");
  ASSERT_EQ(r.fcl->grid(0), nullptr);
  // The box: the base ± (reach 1.7 m + the longest link 0.4 m).
  const dmg::Box2 box = r.grid->gridBounds();
  EXPECT_DOUBLE_EQ(box.maxX, 2.1);
  EXPECT_DOUBLE_EQ(box.minY, -2.1);
  for (int k = 0; k < static_cast<int>(r.grid->body().shapeLengths().size()); ++k) {
    ASSERT_NE(r.grid->grid(k), nullptr);
    EXPECT_FALSE(r.grid->grid(k)->hasOverlap());
    EXPECT_EQ(r.grid->grid(k)->spec().orientations, 72);
    EXPECT_DOUBLE_EQ(r.grid->grid(k)->spec().cell, (box.maxX - box.minX) / 256);
  }
  // Outside the grid's box: FCL's answer, not "invalid".
  r.grid->resetAnswerCounts();
  EXPECT_FALSE(r.grid->linkHitsObstacles(0, dmg::Pose2{box.maxX + 1, 0, 0}));
  EXPECT_EQ(r.grid->fclAnswers(), 1u);
  // Far from the obstacles: the grid; on an obstacle: FCL (a thin link is never Collision).
  EXPECT_FALSE(r.grid->linkHitsObstacles(0, dmg::Pose2{-1, -1, 0.3}));
  EXPECT_EQ(r.grid->gridAnswers(), 1u);
  EXPECT_TRUE(r.grid->linkHitsObstacles(0, dmg::Pose2{1.1, 0, 0}));
  // The planning setup uses the grid by default (the start: the arm straight down).
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto c = dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
      r.space->arm(), obstacles(), Config{45, 0, 0, 0, 0, 0}, dmg::Pose2{0.5, 0.5, 0},
      [] {
        dmg::ArmPlanningOptions o;
        o.goalProposal = dmg::GoalProposal::Uniform;
        return o;
      }(),
      nullptr);
  EXPECT_TRUE(c.checker->checkerOptions().useGrid);
  EXPECT_NE(c.checker->grid(0), nullptr);
}

// ---- threads -------------------------------------------------------------------------------

template <class Body>
void inThreads(int n, Body body) {
  std::vector<std::thread> threads;
  for (int t = 0; t < n; ++t) threads.emplace_back(body, t);
  for (std::thread& t : threads) t.join();
}

TEST(ArmGridChecker, EightThreadsGiveTheAnswersOfOne) {
  for (const char* armFile : {"vgt12.yaml", "revolute6.yaml"}) {
    const Rig r = rig(armFile);
    std::mt19937_64 rng(5);
    std::vector<Config> configs = nearObstacleConfigs(r, 10000, 3, rng);
    for (int i = 0; i < 10000; ++i) configs.push_back(randomConfig(*r.space, rng));
    std::vector<char> one(configs.size());
    ob::State* s = r.space->allocState();
    for (std::size_t i = 0; i < configs.size(); ++i) {
      r.space->fromVector(configs[i], s);
      one[i] = r.grid->isValid(s);
    }
    r.space->freeState(s);
    // Each thread checks every configuration, starting at a different place.
    std::vector<std::vector<char>> many(8, std::vector<char>(configs.size()));
    inThreads(8, [&](int t) {
      ob::State* st = r.space->allocState();
      for (std::size_t k = 0; k < configs.size(); ++k) {
        const std::size_t i =
            (k + static_cast<std::size_t>(t) * configs.size() / 8) % configs.size();
        r.space->fromVector(configs[i], st);
        many[static_cast<std::size_t>(t)][i] = r.grid->isValid(st);
      }
      r.space->freeState(st);
    });
    for (int t = 0; t < 8; ++t)
      EXPECT_EQ(many[static_cast<std::size_t>(t)], one) << armFile << " thread " << t;
  }
}

std::shared_ptr<const dmg::DensityIkSampler> vgtSampler() {
  dmg::IkOptions o;
  o.cachePath = std::string(DMG_BINARY_DIR) + "/test_arm_grid_checker_vgt12.tails";
  o.progress = false;
  return std::make_shared<const dmg::DensityIkSampler>(dmg::loadArm(kArms + "vgt12.yaml"), o);
}

TEST(ArmGridChecker, EightThreadsSampleGoalsAndStates) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto sampler = vgtSampler();
  const dmg::Pose2 goal{1.0, -1.3, -0.8};
  dmg::ArmPlanningOptions o;  // useGrid: on
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c =
      dmg::makeArmPlanningContext<dmg::ArmStateSpace>(dmg::loadArm(kArms + "vgt12.yaml"),
                                                      obstacles(), Config(12, 0), goal, o, sampler);
  const auto& space = *c.space;
  dmg::ArmValidityChecker<std::vector<int>> fcl(c.setup->getSpaceInformation(), c.world.obstacles);
  ASSERT_TRUE(c.checker->checkerOptions().useGrid);

  // ArmGoalRegion::propose with fixed seeds: 8 threads on the shared region give one thread's
  // proposals exactly.
  constexpr int kSeeds = 64;
  std::vector<Config> one(kSeeds), many(kSeeds);
  std::vector<char> foundOne(kSeeds), foundMany(kSeeds);
  for (int i = 0; i < kSeeds; ++i) {
    std::mt19937_64 rng(1000 + i);
    foundOne[i] = c.goalRegion->propose(one[i], rng);
  }
  inThreads(8, [&](int t) {
    for (int i = t; i < kSeeds; i += 8) {
      std::mt19937_64 rng(1000 + i);
      foundMany[i] = c.goalRegion->propose(many[i], rng);
    }
  });
  EXPECT_EQ(foundMany, foundOne);
  EXPECT_EQ(many, one);
  int found = 0;
  for (int i = 0; i < kSeeds; ++i) found += foundOne[i];
  EXPECT_GT(found, 0);

  // sampleGoal (thread-local generators) on the shared region and DensityArmStateSampler (one
  // instance per thread: OMPL samplers own their generator): each answer given in a thread is
  // the one-thread answer of the grid checker and of the FCL-only checker.
  std::vector<std::vector<std::pair<Config, bool>>> goals(8), states(8);
  inThreads(8, [&](int t) {
    dmg::DensityArmStateSampler stateSampler(&space, sampler, goal, 0.5);
    ob::State* st = space.allocState();
    for (int i = 0; i < 8; ++i) {
      c.goalRegion->sampleGoal(st);
      goals[static_cast<std::size_t>(t)].emplace_back(space.toVector(st), c.checker->isValid(st));
    }
    for (int i = 0; i < 200; ++i) {
      stateSampler.sampleUniform(st);
      states[static_cast<std::size_t>(t)].emplace_back(space.toVector(st), c.checker->isValid(st));
    }
    space.freeState(st);
  });
  ob::State* st = space.allocState();
  int goalsValid = 0, statesValid = 0, statesInvalid = 0;
  for (int t = 0; t < 8; ++t) {
    for (const auto& [config, valid] : goals[static_cast<std::size_t>(t)]) {
      space.fromVector(config, st);
      EXPECT_EQ(c.checker->isValid(st), valid);
      EXPECT_EQ(fcl.isValid(st), valid);
      // sampleGoal returns valid goals (or, with none found yet, a state out of bounds).
      if (space.satisfiesBounds(st)) {
        EXPECT_TRUE(valid);
        EXPECT_TRUE(c.goalRegion->isSatisfied(st));
        ++goalsValid;
      }
    }
    for (const auto& [config, valid] : states[static_cast<std::size_t>(t)]) {
      space.fromVector(config, st);
      EXPECT_EQ(c.checker->isValid(st), valid);
      EXPECT_EQ(fcl.isValid(st), valid);
      (valid ? statesValid : statesInvalid) += 1;
    }
  }
  space.freeState(st);
  EXPECT_GT(goalsValid, 0);
  EXPECT_GT(statesValid, 0);
  EXPECT_GT(statesInvalid, 0);
}

// ---- measurements (printed, not asserted) ------------------------------------------------

volatile int gSink = 0;

double microsecondsPerIsValid(const dmg::ArmValidityChecker<std::vector<int>>& checker,
                              const dmg::ArmStateSpace& space, const std::vector<Config>& configs) {
  ob::State* s = space.allocState();
  int valid = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const Config& c : configs) {
    space.fromVector(c, s);
    valid += checker.isValid(s);
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  space.freeState(s);
  gSink = valid;  // keeps the timed loop from being optimised away (a measurement: no assertion)
  return us / static_cast<double>(configs.size());
}

// The obstacle part alone (links placed beforehand), to separate it from self-collision.
double microsecondsPerObstacleCheck(const dmg::ArmValidityChecker<std::vector<int>>& checker,
                                    const std::vector<std::vector<dmg::ArmLink>>& links) {
  int hits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& l : links) hits += checker.obstacleCollision(l);
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  gSink = hits;
  return us / static_cast<double>(links.size());
}

/// Prints timings and shares for one arm and grid; returns the grid's share of link checks on
/// uniformly random configurations.
double report(const std::string& armFile, double cell, int orientations) {
  const Rig r = rig(armFile, cell, orientations);
  std::size_t bytes = 0;
  for (std::size_t k = 0; k < r.grid->body().shapeLengths().size(); ++k)
    bytes += r.grid->grid(static_cast<int>(k))->classBytes();
  std::mt19937_64 rng(77);
  std::vector<Config> uniform(20000);
  for (Config& c : uniform) c = randomConfig(*r.space, rng);
  const std::vector<Config> near = nearObstacleConfigs(r, 5000, 3, rng);
  double fclUs = 0, gridUs = 0, fclNear = 0, gridNear = 0;
  for (int rep = 0; rep < 2; ++rep) {  // the second round, warm
    fclUs = microsecondsPerIsValid(*r.fcl, *r.space, uniform);
    r.grid->resetAnswerCounts();
    gridUs = microsecondsPerIsValid(*r.grid, *r.space, uniform);
  }
  const double uniformShare = share(*r.grid);
  fclNear = microsecondsPerIsValid(*r.fcl, *r.space, near);
  r.grid->resetAnswerCounts();
  gridNear = microsecondsPerIsValid(*r.grid, *r.space, near);
  const double nearShare = share(*r.grid);
  std::vector<std::vector<dmg::ArmLink>> links;
  for (const Config& c : uniform) links.push_back(r.fcl->body().links(c));
  const double fclObstacle = microsecondsPerObstacleCheck(*r.fcl, links);
  const double gridObstacle = microsecondsPerObstacleCheck(*r.grid, links);
  const auto& spec = r.grid->grid(0)->spec();
  std::printf(
      "[ grid     ] %-15s cell %.4f N %3d: obstacle part of isValid, uniform: %.2f us FCL / %.2f "
      "us grid\n",
      armFile.c_str(), spec.cell, orientations, fclObstacle, gridObstacle);
  std::printf(
      "[ grid     ] %-15s cell %.4f N %3d (%dx%d): %zu grids %.2f MB, built in %.2f s; isValid "
      "uniform "
      "%.2f us FCL / %.2f us grid (grid share %.1f%%), near obstacles %.2f / %.2f us (%.1f%%)\n",
      armFile.c_str(), spec.cell, orientations, spec.nx, spec.ny,
      r.grid->body().shapeLengths().size(), bytes / 1e6, r.grid->gridBuildSeconds(), fclUs, gridUs,
      100 * uniformShare, fclNear, gridNear, 100 * nearShare);
  return uniformShare;
}

// Prints the timings behind the header's table (not asserted: wall-clock), and asserts what is
// deterministic: the grid answers most link checks of uniformly random configurations.
// DMG_ARM_GRID_SWEEP=1 also prints the cell and orientation sweep behind the defaults.
TEST(ArmGridChecker, ReportTimings) {
  for (const char* armFile : {"vgt12.yaml", "revolute6.yaml"})
    EXPECT_GT(report(armFile, 0, 72), 0.9) << armFile;
  if (std::getenv("DMG_ARM_GRID_SWEEP"))
    for (const char* armFile : {"vgt12.yaml", "revolute6.yaml"})
      for (double cell : {0.005, 0.01, 0.02, 0.04})
        for (int n : {36, 72, 144})
          if (!(cell < 0.01 && n > 72)) report(armFile, cell, n);  // not the slowest build
}

}  // namespace
