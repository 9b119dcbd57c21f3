// Motion checks on every bundled problem: the swept check (SweptMotionValidator, sound at any
// cell) against OMPL's DiscreteMotionValidator over the same grid checker at the resolution
// planning used before (no robot point moves more than a cell between checked states), in
// one process, on the same motions.
//
// Motions as a planner makes them: from a valid state to a valid state at most RRTConnect's
// default range (0.2 × the space's extent) away, θ uniform; "near" motions start within
// r_max + 2 cells of an obstacle edge, where planners spend their checks. Printed per problem
// and set: the time per motion of each, their ratio, how many each accepts, and the motions
// the sampled check accepts that the swept one refuses (corner cuts, or motions passing
// within the subdivision floor of an obstacle). A motion the swept check accepts and the
// sampled one refuses would be a bug (every state of a proven-free sweep is free): counted,
// and the exit code is 1 when there is one.
//
// Usage: bench_motion [--quick]   (--quick: side/256 × 36 grids, 1500 motions per set)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "bench_support.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/bundled_problems.hpp"

namespace {

namespace ob = ::ompl::base;
constexpr double kPi = 3.14159265358979323846;

struct Motion {
  dmg::Pose2 a, b;
};

std::vector<dmg::Point2> edgePoints(const dmg::PolygonSet& set) {
  std::vector<dmg::Point2> pts;
  for (const dmg::Polygon& p : set) {
    for (const dmg::Point2& v : p.outer) pts.push_back(v);
    for (const dmg::Ring& h : p.holes)
      for (const dmg::Point2& v : h) pts.push_back(v);
  }
  return pts;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::size_t count = quick ? 1500 : 20000;
  std::printf("%-26s %-7s | %10s %10s %9s | %8s %8s | %10s %10s\n", "problem", "set", "sampled",
              "swept", "swept/smp", "smp ok", "swept ok", "smp-only", "swept-only");
  int bugs = 0;
  for (const std::string& path : dmg::test::bundledProblems()) {
    dmg::PlanningOptions o;
    if (quick) {
      o.grid.cellsPerSide = 256;
      o.grid.orientations = 36;
    }
    o.grid.progress = false;
    const dmg::Problem problem = dmg::loadProblem(path);
    o.gridCache = (std::filesystem::temp_directory_path() /
                   ("dmg-bench-motion-" + dmg::test::problemTestName(path) +
                    (quick ? "-quick" : "") + ".dmgc"))
                      .string();
    dmg::PlanningContext c = dmg::makePlanningContext(problem, o);
    const ob::SpaceInformationPtr si = c.setup->getSpaceInformation();
    si->setup();
    const auto swept = si->getMotionValidator();
    const auto sampled =
        std::make_shared<ob::DiscreteMotionValidator>(si.get());  // same resolution
    const double range = 0.2 * si->getMaximumExtent();
    const double reach = maxRadius(problem.robot.shape) + 2 * c.grid->spec().cell;
    const dmg::Box2& b = problem.bounds;
    const std::vector<dmg::Point2> edges = edgePoints(problem.world.obstacles);

    for (const bool near : {false, true}) {
      std::mt19937_64 rng(42);
      std::uniform_real_distribution<double> ux(b.minX, b.maxX), uy(b.minY, b.maxY), ut(-kPi, kPi),
          u(-1.0, 1.0);
      auto valid = [&](const dmg::Pose2& g) { return c.check(g.x, g.y, g.theta, nullptr); };
      std::vector<Motion> motions;
      while (motions.size() < count) {
        dmg::Pose2 a{ux(rng), uy(rng), ut(rng)};
        if (near && !edges.empty()) {
          const dmg::Point2 e = edges[rng() % edges.size()];
          a = {e.x + reach * u(rng), e.y + reach * u(rng), ut(rng)};
        }
        if (a.x < b.minX || a.x > b.maxX || a.y < b.minY || a.y > b.maxY || !valid(a)) continue;
        const double d = range * std::abs(u(rng)), phi = kPi * u(rng);
        const dmg::Pose2 g{a.x + d * std::cos(phi), a.y + d * std::sin(phi), ut(rng)};
        if (g.x < b.minX || g.x > b.maxX || g.y < b.minY || g.y > b.maxY || !valid(g)) continue;
        motions.push_back({a, g});
      }
      ob::ScopedState<ob::SE2StateSpace> sa(si), sb(si);
      auto run = [&](const ob::MotionValidator& v, std::vector<char>& ok) {
        ok.assign(motions.size(), 0);
        const auto t0 = dmg::bench::Clock::now();
        for (std::size_t i = 0; i < motions.size(); ++i) {
          sa->setXY(motions[i].a.x, motions[i].a.y);
          sa->setYaw(motions[i].a.theta);
          sb->setXY(motions[i].b.x, motions[i].b.y);
          sb->setYaw(motions[i].b.theta);
          ok[i] = v.checkMotion(sa.get(), sb.get());
        }
        return dmg::bench::secondsSince(t0) / static_cast<double>(motions.size());
      };
      std::vector<char> okSampled, okSwept;
      std::vector<double> tSampled, tSwept;
      for (int rep = 0; rep < 3; ++rep) {  // interleaved, medians: the machine is shared
        tSampled.push_back(run(*sampled, okSampled));
        tSwept.push_back(run(*swept, okSwept));
      }
      std::size_t nSampled = 0, nSwept = 0, sampledOnly = 0, sweptOnly = 0;
      for (std::size_t i = 0; i < motions.size(); ++i) {
        nSampled += okSampled[i];
        nSwept += okSwept[i];
        sampledOnly += okSampled[i] && !okSwept[i];
        sweptOnly += okSwept[i] && !okSampled[i];
      }
      bugs += static_cast<int>(sweptOnly);
      const double ms = dmg::bench::median(tSampled), mw = dmg::bench::median(tSwept);
      std::printf("%-26s %-7s | %10s %10s %9.2f | %8zu %8zu | %10zu %10zu\n",
                  dmg::test::problemTestName(path).c_str(), near ? "near" : "uniform",
                  dmg::bench::fmtTime(ms).c_str(), dmg::bench::fmtTime(mw).c_str(), mw / ms,
                  nSampled, nSwept, sampledOnly, sweptOnly);
    }
  }
  if (bugs)
    std::printf("%d motions accepted by the swept check and refused by the sampled one\n", bugs);
  return bugs ? 1 : 0;
}
