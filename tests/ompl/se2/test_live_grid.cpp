// A map that changes while planners ask about it (dmg/ompl/se2/live_grid.hpp): the scene after
// each update equals a full rebuild, and checker threads running beside a stream of updates
// each answer wholly for one world, never a stale one once update() returned, and always the
// truth of that world.
//
// The truth is independent of the library: tests/support/raw_truth.hpp's own exact predicates
// on the boxes this test places (it shares no code with the grid, the union, the rasterizer or
// either exact checker). Random states in continuous space touch a box exactly with
// probability zero, so the closed-set conventions of the two cannot differ on them.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/live_grid.hpp"
#include "support/raw_truth.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace raw = dmg::test::raw;

struct Rect {
  double x0, y0, x1, y1;
};

const Rect kRoom{0, 0, 12, 8};
/// The fixed walls and shelves of the room, disjoint.
const std::vector<Rect> kFixed = {{0, 0, 12, 0.2},      {0, 7.8, 12, 8}, {0, 0.2, 0.2, 7.8},
                                  {11.8, 0.2, 12, 7.8}, {3, 2, 3.4, 6},  {6, 0.2, 6.4, 4},
                                  {8, 5, 10, 5.5}};

dmg::Polygon polygonOf(const Rect& r) {
  dmg::Polygon p;
  p.outer = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
  return p;
}

bool apart(const Rect& a, const Rect& b, double gap) {
  return a.x1 + gap < b.x0 || b.x1 + gap < a.x0 || a.y1 + gap < b.y0 || b.y1 + gap < a.y0;
}

/// One world of the stream: the fixed boxes and the moving ones.
struct Edit {
  std::vector<Rect> boxes;
  dmg::World world;
  std::unique_ptr<raw::Truth> truth;
};

dmg::Robot testRobot() {
  dmg::Robot robot;
  dmg::Polygon p;
  p.outer = {
      {-0.35, -0.2}, {0.35, -0.2}, {0.45, 0.0}, {0.35, 0.2}, {-0.35, 0.2}};  // a pointed cart
  robot.shape = {p};
  robot.name = "cart";
  robot.source = "test cart";
  return robot;
}

raw::RawRobot rawRobot(const dmg::Robot& robot) {
  raw::RawRobot r;
  for (const dmg::Point2& q : robot.shape[0].outer) {
    r.points.push_back({q.x, q.y});
    r.radius = std::max(r.radius, std::hypot(q.x, q.y));
  }
  return r;
}

Edit makeEdit(std::vector<Rect> boxes, const dmg::Robot& robot) {
  Edit e;
  e.boxes = std::move(boxes);
  e.world.source = "live test room";
  e.world.extent = dmg::Box2{kRoom.x0, kRoom.y0, kRoom.x1, kRoom.y1};
  std::vector<raw::RawPolygon> rawBoxes;
  for (const Rect& r : e.boxes) {
    e.world.obstacles.push_back(polygonOf(r));
    raw::RawPolygon rp;
    rp.outer = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
    for (const raw::Pt& p : rp.outer) rp.box.add(p);
    rawBoxes.push_back(rp);
  }
  e.truth = std::make_unique<raw::Truth>(std::move(rawBoxes), nullptr, rawRobot(robot));
  return e;
}

/// Worlds 0..n: the fixed boxes, and one to three moving boxes placed at random (apart from
/// everything else), so each update adds, moves and removes obstacles.
std::vector<Edit> makeStream(int n, const dmg::Robot& robot, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.5, 11.0), uy(0.5, 7.0), side(0.3, 1.2);
  std::uniform_int_distribution<int> count(1, 3);
  std::vector<Edit> stream;
  for (int k = 0; k <= n; ++k) {
    std::vector<Rect> boxes = kFixed;
    const int moving = k == 0 ? 0 : count(rng);
    for (int m = 0; m < moving;) {
      const double x = ux(rng), y = uy(rng);
      const Rect r{x, y, std::min(x + side(rng), 11.7), std::min(y + side(rng), 7.7)};
      bool ok = true;
      for (const Rect& b : boxes) ok = ok && apart(r, b, 0.05);
      if (ok) {
        boxes.push_back(r);
        ++m;
      }
    }
    stream.push_back(makeEdit(std::move(boxes), robot));
  }
  return stream;
}

dmg::CspaceOptions gridOptions() {
  dmg::CspaceOptions o;
  o.cell = 0.08;
  o.orientations = 24;
  o.storeOverlap = false;
  o.progress = false;
  return o;
}

const dmg::Box2 kBounds{0.0, 0.0, 12.0, 8.0};

ob::SpaceInformationPtr roomSpace() {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0, kBounds.minX), b.setHigh(0, kBounds.maxX), b.setLow(1, kBounds.minY),
      b.setHigh(1, kBounds.maxY);
  space->setBounds(b);
  return std::make_shared<ob::SpaceInformation>(space);
}

std::vector<std::uint8_t> classBytes(const dmg::OverlapGrid& g) {
  return std::vector<std::uint8_t>(g.classData(), g.classData() + g.classBytes());
}

TEST(LiveGrid, EachUpdateEqualsARebuildAndTheCheckerFollows) {
  const dmg::Robot robot = testRobot();
  const std::vector<Edit> stream = makeStream(6, robot, 7);
  auto grid = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(stream[0].world, robot, kBounds, gridOptions()));
  auto live = std::make_shared<dmg::LiveGrid>(grid, stream[0].world, robot);
  const auto si = roomSpace();
  dmg::GridValidityChecker checker(si, live);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 12.0), uy(0.0, 8.0), ut(-3.14159, 3.14159);
  raw::Truth::Scratch scratch;
  for (std::size_t k = 1; k < stream.size(); ++k) {
    const dmg::LiveGrid::UpdateReport report = live->update(stream[k].world);
    EXPECT_EQ(report.version, k);
    EXPECT_EQ(live->version(), k);
    const dmg::OverlapGrid rebuilt =
        dmg::buildOverlapGrid(stream[k].world, robot, kBounds, gridOptions());
    ASSERT_EQ(classBytes(live->scene()->grid()), classBytes(rebuilt)) << "update " << k;
    EXPECT_EQ(live->scene()->grid().classFractions(), rebuilt.classFractions());
    // The checker answers for the new world at once, from the grid and from its exact check.
    int exact = 0;
    for (int i = 0; i < 3000; ++i) {
      const double x = ux(rng), y = uy(rng), t = ut(rng);
      dmg::GridValidityChecker::Source src;
      std::uint64_t version = 0;
      const bool valid = checker.check(x, y, t, &src, &version);
      ASSERT_EQ(version, k);
      ASSERT_EQ(valid, !stream[k].truth->collides(x, y, t, scratch)) << x << " " << y << " " << t;
      exact += src == dmg::GridValidityChecker::Source::Exact;
    }
    EXPECT_GT(exact, 0) << "no state reached the band's exact check of world " << k;
  }
}

TEST(LiveGrid, AnUpdateThatCannotBeCheckedLeavesTheSceneInPlace) {
  const dmg::Robot robot = testRobot();
  const std::vector<Edit> stream = makeStream(1, robot, 11);
  auto grid = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(stream[0].world, robot, kBounds, gridOptions()));
  dmg::LiveGrid live(grid, stream[0].world, robot);
  dmg::World bad = stream[1].world;
  bad.obstacles.back().outer[0].x = std::nan("");
  EXPECT_ANY_THROW(live.update(bad));
  EXPECT_EQ(live.version(), 0u);
  EXPECT_EQ(classBytes(live.scene()->grid()), classBytes(*grid));
  // And the live grid still follows a good edit afterwards.
  live.update(stream[1].world);
  const dmg::OverlapGrid rebuilt =
      dmg::buildOverlapGrid(stream[1].world, robot, kBounds, gridOptions());
  EXPECT_EQ(classBytes(live.scene()->grid()), classBytes(rebuilt));
}

/// Planner threads and checker threads beside a stream of updates: every answer is recorded
/// with the version of the scene that gave it and the last version whose update() had
/// returned before the query began, then held against that world's truth.
struct Answer {
  double x, y, theta;
  bool valid;
  std::uint64_t version, publishedBefore;
};

/// A validity checker for the planner that records what the live checker answered.
class RecordingChecker : public ob::StateValidityChecker {
 public:
  RecordingChecker(const ob::SpaceInformationPtr& si,
                   std::shared_ptr<const dmg::GridValidityChecker> inner,
                   const std::atomic<std::uint64_t>& published, std::vector<Answer>& out)
      : ob::StateValidityChecker(si), inner_(std::move(inner)), published_(published), out_(out) {}
  bool isValid(const ob::State* state) const override {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    Answer a{s->getX(), s->getY(), s->getYaw(), false, 0, published_.load()};
    a.valid = inner_->check(a.x, a.y, a.theta, nullptr, &a.version);
    out_.push_back(a);  // RRTConnect checks from its one thread
    return a.valid;
  }

 private:
  std::shared_ptr<const dmg::GridValidityChecker> inner_;
  const std::atomic<std::uint64_t>& published_;
  std::vector<Answer>& out_;
};

TEST(LiveGrid, ThreadsBesideUpdatesAnswerForOneWholeWorldAndNeverAStaleOne) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const dmg::Robot robot = testRobot();
  constexpr int kUpdates = 12;
  const std::vector<Edit> stream = makeStream(kUpdates, robot, 19);
  auto grid = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(stream[0].world, robot, kBounds, gridOptions()));
  auto live = std::make_shared<dmg::LiveGrid>(grid, stream[0].world, robot);
  const auto si = roomSpace();
  auto checker = std::make_shared<const dmg::GridValidityChecker>(si, live);

  std::atomic<std::uint64_t> published{0};
  std::atomic<bool> done{false};
  constexpr int kCheckers = 4;
  std::vector<std::vector<Answer>> answers(kCheckers + 1);
  std::vector<std::thread> threads;
  for (int t = 0; t < kCheckers; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng(100 + t);
      std::uniform_real_distribution<double> ux(0.0, 12.0), uy(0.0, 8.0), ut(-3.14159, 3.14159);
      while (!done.load()) {
        Answer a{ux(rng), uy(rng), ut(rng), false, 0, published.load()};
        a.valid = checker->check(a.x, a.y, a.theta, nullptr, &a.version);
        answers[t].push_back(a);
        // Paced, so that the truth can check every answer afterwards in a second or two.
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    });
  threads.emplace_back([&] {  // a planner, replanning across the room while the map changes
    og::SimpleSetup ss(si);
    ss.setStateValidityChecker(
        std::make_shared<RecordingChecker>(si, checker, published, answers[kCheckers]));
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    ob::ScopedState<ob::SE2StateSpace> start(si->getStateSpace()), goal(si->getStateSpace());
    start->setXY(1.0, 1.0), start->setYaw(0.0);
    goal->setXY(11.0, 7.0), goal->setYaw(0.0);
    ss.setStartAndGoalStates(start, goal);
    while (!done.load()) {
      ss.clear();
      ss.solve(0.05);
    }
  });
  for (int k = 1; k <= kUpdates; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
    live->update(stream[k].world);
    published.store(static_cast<std::uint64_t>(k));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(15));
  done.store(true);
  for (std::thread& t : threads) t.join();

  std::size_t total = 0, wrong = 0, stale = 0;
  std::vector<std::size_t> perVersion(kUpdates + 1, 0);
  raw::Truth::Scratch scratch;
  for (const std::vector<Answer>& list : answers)
    for (const Answer& a : list) {
      ++total;
      ASSERT_LE(a.version, static_cast<std::uint64_t>(kUpdates));
      ++perVersion[a.version];
      stale += a.version < a.publishedBefore;
      const bool inBounds = a.x >= 0 && a.x <= 12 && a.y >= 0 && a.y <= 8;
      if (inBounds)
        wrong += a.valid == stream[a.version].truth->collides(a.x, a.y, a.theta, scratch);
    }
  EXPECT_EQ(stale, 0u) << "answers from a scene older than one whose update() had returned";
  EXPECT_EQ(wrong, 0u) << "of " << total << " answers";
  EXPECT_GT(answers[kCheckers].size(), 0u) << "the planner asked nothing";
  // The answers spread over the stream: most versions were asked about (the updates are 15 ms
  // apart and each thread asks thousands of times per millisecond).
  int asked = 0;
  for (std::size_t n : perVersion) asked += n > 0;
  EXPECT_GE(asked, kUpdates / 2) << "answers came from too few of the " << kUpdates + 1
                                 << " worlds";
  std::printf("%zu answers over %d of %d worlds, 0 wrong required, %zu wrong\n", total, asked,
              kUpdates + 1, wrong);
}

}  // namespace
