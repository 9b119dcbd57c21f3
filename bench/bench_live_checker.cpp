// What following a live map costs a query: the grid-first checker over a fixed scene against
// the same checker over a LiveGrid (one atomic load and a thread-local compare more per
// query, published_scene.hpp), on the warehouse's planning grid, single-threaded and with
// every hardware thread, interleaved rounds in one process (the machine is shared: the ratio
// is what counts). Also the cost of a query right after an update (the thread's cache misses
// once). Prints a table.
//
//   bench_live_checker [--quick]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/live_grid.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace ob = ompl::base;

namespace {

struct Pose {
  double x, y, t;
};

/// ns per check over `poses`, split over `threads` threads; `valid` counts the valid answers.
double nsPerCheck(const dmg::GridValidityChecker& c, const std::vector<Pose>& poses,
                  unsigned threads, std::size_t& valid) {
  std::atomic<std::size_t> count{0};
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      std::size_t n = 0;
      for (std::size_t i = t; i < poses.size(); i += threads)
        n += c.check(poses[i].x, poses[i].y, poses[i].t);
      count += n;
    });
  for (std::thread& th : pool) th.join();
  valid = count.load();
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start)
             .count() /
         static_cast<double>(poses.size()) * threads;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const dmg::Problem p =
      dmg::loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/warehouse/warehouse.cfg");
  dmg::CspaceOptions o = dmg::planningGridOptions();
  if (quick) o.cellsPerSide = 256, o.orientations = 36;
  o.progress = true;
  auto grid = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(p.world, p.robot, p.bounds, o));
  auto live = std::make_shared<dmg::LiveGrid>(grid, p.world, p.robot);
  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(dmg::realVectorBounds(p.bounds));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const dmg::GridValidityChecker fixed(si, grid, p.world, p.robot), follows(si, live);

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(p.bounds.minX, p.bounds.maxX),
      uy(p.bounds.minY, p.bounds.maxY), ut(-3.14159, 3.14159);
  std::vector<Pose> poses(quick ? 200000 : 2000000);
  for (Pose& q : poses) q = {ux(rng), uy(rng), ut(rng)};
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int rounds = quick ? 3 : 7;
  std::printf("grid %s, %zu uniform states per round, %d interleaved rounds (medians)\n\n",
              grid->spec().describe().c_str(), poses.size(), rounds);
  std::printf("%-10s %14s %14s %8s\n", "threads", "fixed ns", "live ns", "live/fixed");
  bool same = true;
  for (unsigned threads : {1u, hw}) {
    std::vector<double> a, b;
    for (int r = 0; r < rounds; ++r) {
      std::size_t va = 0, vb = 0;
      a.push_back(nsPerCheck(fixed, poses, threads, va));
      b.push_back(nsPerCheck(follows, poses, threads, vb));
      same = same && va == vb;
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const double ma = a[a.size() / 2], mb = b[b.size() / 2];
    std::printf("%-10u %14.1f %14.1f %8.2f\n", threads, ma, mb, mb / ma);
  }
  // The first query of a thread after an update takes the mutex once; the rest are the fast path.
  dmg::World same_world = p.world;
  same_world.obstacles.push_back(
      dmg::Polygon{{{20.0, 12.0}, {20.5, 12.0}, {20.5, 12.5}, {20.0, 12.5}}, {}});
  const auto report = live->update(same_world);
  // FCL's trees for the new world, built on first use (grid_scene.hpp): what the update saved.
  const auto fclStart = std::chrono::steady_clock::now();
  const std::size_t triangles = live->scene()->fclChecker().worldTriangles();
  const double fclMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fclStart)
          .count();
  std::printf(
      "\nupdate (a 0.5 m box): grid %.1f ms, exact (planar index) %.1f ms, total %.1f ms; "
      "FCL's trees on first use %.1f ms (%zu triangles)\n",
      1e3 * report.gridSeconds, 1e3 * report.exactSeconds, 1e3 * report.totalSeconds, fclMs,
      triangles);
  if (!same) {
    std::printf("FAILED: the fixed and the live checker disagreed on a state of the same world\n");
    return 1;
  }
  return 0;
}
