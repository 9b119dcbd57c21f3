// Planned paths against the raw truth (tests/support/raw_truth.hpp: its own readers of the
// .cfg, ROS map YAML + PGM, polygon and robot YAML, and its own exact predicates; it shares
// no code with the library). Every path a planner returns with the grid checker
// (GridValidityChecker, band = Exact, motions by SweptMotionValidator, as planning.hpp installs
// them) is resampled every 1 cm of translation and 0.2° of heading along each segment, with the
// space's own interpolate() between consecutive path states: for SE(2) the straight line in
// (x, y) and the short way round in θ, for Dubins and Reeds–Shepp the curve, whose length is
// si->distance() and whose heading turns at most length/ρ. Every resampled state is judged by
// the truth (touching counts as collision).
//
// Asserted, per problem, cell and space: zero colliding resampled states over all paths, and
// for SE(2) at least one solved path per problem and cell (so that the zero is not vacuous).
// Printed only (columns of the table each problem prints): runs, runs that died (below),
// solved paths, resampled states, colliding ones, paths with any, states outside the volume
// (a Dubins or Reeds–Shepp curve may leave the x–y box between the states a motion check
// evaluates: motion_validation.hpp), and paths that PathGeometric::check() refuses; and, for
// contrast, the same counts for the FCL-only baseline (CheckerKind::Fcl, whose motions OMPL's
// DiscreteMotionValidator samples one cell apart), which cuts corners at the coarse cells.
// A colliding path of the grid checker is printed whole (17 digits) with the first colliding
// state, its segment and what the motion validator says of that segment.
//
// The matrix: the bundled problems (dmg::test::bundledProblems(); read with the raw readers
// for the truth, with dmg::loadProblem for planning) × cells planningGridOptions() (side/1024
// × 144), 0.5, 1, 2 and 5 m (× 72: the coarse grids are there to make the band wide, where
// the motion check leans on the clearance sums) × SE(2), Dubins and Reeds–Shepp (ρ = 0.5 m:
// the bundled robots are ~1 m long and the narrowest corridors ~1.2 m wide) × rrtconnect and
// kpiece, one run each (the contrast: rrtconnect). Limits: 2 s per SE(2) run, 1 s per Dubins
// or Reeds–Shepp run and per contrast run; a run without a solution is counted, not failed.
// And a world built to make a corner cut likely: one convex block whose corner the straight
// start→goal motion of a 0.4 m × 0.2 m rectangle passes inside by 1 mm (far less than a
// cell), planned at cells 5 and 2 m in all three spaces, 3 runs per planner (start and goal
// headings point along the line, so the Dubins and Reeds–Shepp curve is that line too); that
// the motion collides for the truth and is refused by the grid's motion validator is asserted
// first, so the case is what it claims.
//
// Each planning run happens in a forked child (runJobs, two at a time): OMPL 1.5.2's
// DubinsStateSpace asserts on rounding in its closed-form words, and with the distribution's
// asserts on a Dubins run can abort; such a run is counted in "aborted" and the test goes on.
//
// Run time: ~125 s for `ctest -R PathSoundness` on 2 cores shared with other jobs (measured,
// ~110 s CPU; one ctest test per problem: ~28-30 s for each 45 m map, 12-18 s for the
// warehouse and the polygon maze, ~5 s for the bug trap, ~3 s for the corner world). Most of
// it is planning runs that find no path within their limit (Dubins in the 45 m mazes almost
// never does, at any cell): that is why the curve and contrast runs get 1 s, the matrix one
// run per planner, and two runs go at a time; the grid builds at the default cell take ~2 s
// per problem. DMG_PATH_SOUNDNESS_RUNS = runs per planner, space and cell
// (default 1; the corner world at least 3) scales it up for long runs.
#include <gtest/gtest.h>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/bundled_problems.hpp"
#include "support/raw_truth.hpp"
#include "support/world_files.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace dmg::test::raw;  // the truth, its readers, State and parallelFor

/// Two threads: CI runs tests on 2 cores.
constexpr unsigned kThreads = 2;
/// The resampling: 1 cm of translation, 0.2° of heading.
constexpr double kStep = 0.01, kTurnStep = 0.2 * kPi / 180;
constexpr double kTurningRadius = 0.5;

struct CellCase {
  std::string label;
  double cell;  ///< metres; 0 = planningGridOptions() (side/1024)
  int orientations;
};

const char* spaceName(dmg::SpaceKind s) {
  return s == dmg::SpaceKind::SE2 ? "SE2" : s == dmg::SpaceKind::Dubins ? "Dubins" : "ReedsShepp";
}

/// One resampled state: where on the path it lies.
struct Sample {
  State s;
  std::size_t segment;
  double t;
};

/// The path resampled with the space's interpolate(), both ends of every segment included.
std::vector<Sample> resample(const og::PathGeometric& path, bool curve, double rho) {
  const ob::SpaceInformationPtr& si = path.getSpaceInformation();
  const ob::StateSpacePtr& space = si->getStateSpace();
  std::vector<Sample> out;
  ob::State* q = si->allocState();
  auto push = [&](std::size_t segment, double t) {
    const auto* s = q->as<ob::SE2StateSpace::StateType>();
    out.push_back({{s->getX(), s->getY(), s->getYaw()}, segment, t});
  };
  if (path.getStateCount() == 1) {
    si->copyState(q, path.getState(0));
    push(0, 0);
  }
  for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    const ob::State *a = path.getState(i), *b = path.getState(i + 1);
    const auto* sa = a->as<ob::SE2StateSpace::StateType>();
    const auto* sb = b->as<ob::SE2StateSpace::StateType>();
    double length, turn;
    if (curve) {
      length = si->distance(a, b);  // the curve's length
      turn = length / rho;          // the heading turns at most 1/ρ per metre
    } else {
      length = std::hypot(sb->getX() - sa->getX(), sb->getY() - sa->getY());
      turn = std::fmod(std::abs(sb->getYaw() - sa->getYaw()), 2 * kPi);
      turn = std::min(turn, 2 * kPi - turn);  // SO(2) interpolates the short way round
    }
    const auto n = static_cast<std::size_t>(
        std::max(1.0, std::ceil(std::max(length / kStep, turn / kTurnStep))));
    for (std::size_t k = i == 0 ? 0 : 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(n);
      space->interpolate(a, b, t, q);
      push(i, t);
    }
  }
  si->freeState(q);
  return out;
}

struct Count {
  std::size_t runs = 0, solved = 0, resampled = 0, colliding = 0, collidingPaths = 0;
  std::size_t outside = 0, checkRefused = 0;
  std::size_t aborted = 0;  ///< runs killed by a signal (OMPL 1.5.2's Dubins asserts: below)
  void add(const Count& c) {
    runs += c.runs, solved += c.solved, resampled += c.resampled, colliding += c.colliding;
    collidingPaths += c.collidingPaths, outside += c.outside, checkRefused += c.checkRefused;
    aborted += c.aborted;
  }
};

/// A planning run in a forked child process. Why a child: OMPL 1.5.2's DubinsStateSpace
/// asserts that its closed-form words satisfy their equations to an absolute 2e-6
/// (dubinsLSL, dubinsRSR, ...), which fails on ordinary pairs of states a few metres apart,
/// and distribution builds keep the asserts, so a Dubins planning run can abort the process.
/// The child is forked with no other thread running, sends its Count and report text back
/// through a pipe and leaves through _exit.
struct Child {
  pid_t pid = -1;
  int fd = -1;
};

using Job = std::function<Count(std::string*)>;

Child startChild(const Job& f) {
  std::fflush(stdout);
  std::fflush(stderr);
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid > 0) {
    close(fd[1]);
    return {pid, fd[0]};
  }
  close(fd[0]);
  std::string text;
  Count c;
  try {
    c = f(&text);
  } catch (const std::exception& e) {
    text += std::string("    EXCEPTION in a planning run: ") + e.what() + "\n";
    c = Count{};
    c.runs = c.aborted = 1;
  }
  const std::uint64_t n = text.size();
  auto put = [&](const void* p, std::size_t bytes) {
    const char* b = static_cast<const char*>(p);
    while (bytes > 0) {
      const ssize_t w = write(fd[1], b, bytes);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) _exit(3);
      b += w, bytes -= static_cast<std::size_t>(w);
    }
  };
  put(&c, sizeof c);
  put(&n, sizeof n);
  put(text.data(), text.size());
  close(fd[1]);
  _exit(0);
}

/// The child's Count (its report appended to `report`), or, when it died, one aborted run.
Count finishChild(const Child& child, std::string* report) {
  std::string bytes;
  char buf[65536];
  for (ssize_t r; (r = read(child.fd, buf, sizeof buf)) != 0;) {
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    bytes.append(buf, static_cast<std::size_t>(r));
  }
  close(child.fd);
  int status = 0;
  while (waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  Count c;
  std::uint64_t n = 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && bytes.size() >= sizeof c + sizeof n) {
    std::memcpy(&c, bytes.data(), sizeof c);
    std::memcpy(&n, bytes.data() + sizeof c, sizeof n);
    if (bytes.size() == sizeof c + sizeof n + n) {
      *report += bytes.substr(sizeof c + sizeof n);
      return c;
    }
  }
  c = Count{};
  c.runs = c.aborted = 1;
  char line[128];
  std::snprintf(line, sizeof line, "    a planning run died (%s %d)\n",
                WIFSIGNALED(status) ? "signal" : "exit status",
                WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
  *report += line;
  return c;
}

/// Runs the jobs in children, kThreads at a time (a planning run is single-threaded and
/// most of the matrix's time is runs that use their whole limit), and returns their Counts
/// in order, their reports appended to `report` in order.
std::vector<Count> runJobs(const std::vector<Job>& jobs, std::string* report) {
  std::vector<Count> out;
  for (std::size_t i = 0; i < jobs.size(); i += kThreads) {
    std::vector<Child> batch;
    for (std::size_t j = i; j < std::min(jobs.size(), i + kThreads); ++j)
      batch.push_back(startChild(jobs[j]));
    for (const Child& c : batch) out.push_back(finishChild(c, report));
  }
  return out;
}

std::string poseText(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  char b[160];
  std::snprintf(b, sizeof b, "(%.17g, %.17g, %.17g)", s->getX(), s->getY(), s->getYaw());
  return b;
}

/// The path's resampled states judged by the truth; the first colliding one of a path whose
/// checker should be sound is reported with its segment (both ends at 17 digits), what the
/// space's motion validator says of that segment now, and the whole path.
Count judgePath(const og::PathGeometric& path, bool curve, double rho, const Truth& truth,
                const Box& volume, const std::string& what, std::string* report) {
  Count c;
  const std::vector<Sample> samples = resample(path, curve, rho);
  std::vector<std::uint8_t> hit(samples.size());
  parallelFor(samples.size(), kThreads, [&](std::size_t i, Truth::Scratch& scratch) {
    hit[i] = truth.collides(samples[i].s.x, samples[i].s.y, samples[i].s.theta, scratch);
  });
  c.resampled = samples.size();
  std::size_t first = samples.size();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    c.colliding += hit[i];
    c.outside += !volume.contains({samples[i].s.x, samples[i].s.y});
    if (hit[i] && first == samples.size()) first = i;
  }
  c.collidingPaths = c.colliding > 0;
  if (report != nullptr && c.colliding > 0) {
    const Sample& s = samples[first];
    const ob::State *a = path.getState(s.segment), *b = path.getState(s.segment + 1);
    const bool accepted = path.getSpaceInformation()->checkMotion(a, b);
    std::ostringstream msg;
    msg.precision(17);
    msg << "    COLLIDING PATH (" << what << "): " << c.colliding << " of " << c.resampled
        << " resampled states collide; the first at t = " << s.t << " of segment " << s.segment
        << " from " << poseText(a) << " to " << poseText(b) << ", state (" << s.s.x << ", " << s.s.y
        << ", " << s.s.theta << "); the motion validator now " << (accepted ? "accepts" : "refuses")
        << " that segment. Path states:\n";
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
      msg << "      " << poseText(path.getState(i)) << "\n";
    *report += msg.str();
  }
  return c;
}

struct Matrix {
  std::vector<CellCase> cells;
  std::vector<dmg::SpaceKind> spaces{dmg::SpaceKind::SE2, dmg::SpaceKind::Dubins,
                                     dmg::SpaceKind::ReedsShepp};
  std::vector<std::string> planners{"rrtconnect", "kpiece"};
  std::vector<std::string> contrastPlanners{"rrtconnect"};
  int runs = 1;
  /// Seconds per planning run: SE(2) with the grid checker; Dubins and Reeds–Shepp with the
  /// grid checker (in the 45 m mazes they seldom find a path in either time, and the runs
  /// that find none cost their whole limit); the FCL-only contrast.
  double limitSE2 = 2, limitCurve = 1, limitContrast = 1;
};

Matrix defaultMatrix() {
  Matrix m;
  const dmg::CspaceOptions d = dmg::planningGridOptions();
  m.cells = {{"default", 0, d.orientations},
             {"0.5 m", 0.5, 72},
             {"1 m", 1, 72},
             {"2 m", 2, 72},
             {"5 m", 5, 72}};
  m.runs = static_cast<int>(dmg::test::envLong("DMG_PATH_SOUNDNESS_RUNS", 1));
  return m;
}

std::string gridCachePath(const std::string& scratch, const CellCase& cc) {
  char file[64];
  std::snprintf(file, sizeof file, "/grid-%g-%d.dmgc", cc.cell, cc.orientations);
  return scratch + file;
}

/// Plans `cfg` over the matrix with the grid checker (asserted) and the FCL-only baseline
/// (printed), and returns the grid checker's counts over everything. Grid caches go to
/// `scratch`.
Count checkProblem(const std::string& name, const std::string& cfg, const Matrix& m,
                   const std::string& scratch) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  RawProblem raw = readRawProblem(cfg);
  if (!raw.skip.empty()) {
    ADD_FAILURE() << name << ": the truth cannot judge it: " << raw.skip;
    return {};
  }
  const Truth& truth = *raw.truth;
  const dmg::Problem problem = dmg::loadProblem(cfg);
  std::printf(
      "\n[%s] %zu raw boundary edges, robot r_max %.3f, rho %.2f m, %d run(s) per "
      "planner, limits %.1f s (SE2), %.1f s (Dubins, RS), %.1f s (FCL contrast)\n",
      name.c_str(), truth.edges().size(), truth.robotRadius(), kTurningRadius, m.runs, m.limitSE2,
      m.limitCurve, m.limitContrast);
  std::printf("  %-8s %-10s %-5s %5s %7s %5s %9s %9s %7s %7s %7s\n", "cell", "space", "check",
              "runs", "aborted", "paths", "resampled", "colliding", "c.paths", "outside",
              "refused");
  Count total;
  for (const CellCase& cc : m.cells) {
    dmg::PlanningOptions po;
    po.turningRadius = kTurningRadius;
    po.grid = dmg::planningGridOptions();
    if (cc.cell > 0) po.grid.cell = cc.cell;
    po.grid.orientations = cc.orientations;
    po.grid.progress = false;
    po.grid.threads = kThreads;
    po.gridCache = gridCachePath(scratch, cc);
    for (dmg::SpaceKind space : m.spaces) {
      po.space = space;
      const bool curve = space != dmg::SpaceKind::SE2;
      // The grid checker's runs and the contrast's, run as one batch of jobs.
      constexpr dmg::CheckerKind kinds[2] = {dmg::CheckerKind::Grid, dmg::CheckerKind::Fcl};
      std::vector<dmg::PlanningContext> contexts;
      for (dmg::CheckerKind kind : kinds) {
        po.checker = kind;
        contexts.push_back(dmg::makePlanningContext(problem, po));
      }
      std::vector<Job> jobs;
      std::vector<int> jobKind;
      for (int k = 0; k < 2; ++k) {
        const bool grid = kinds[k] == dmg::CheckerKind::Grid;
        const double limit = !grid ? m.limitContrast : curve ? m.limitCurve : m.limitSE2;
        for (const std::string& planner : grid ? m.planners : m.contrastPlanners)
          for (int run = 0; run < m.runs; ++run) {
            jobKind.push_back(k);
            jobs.push_back([&, k, grid, limit, planner](std::string* text) {
              dmg::PlanningContext& ctx = contexts[k];
              Count r;
              r.runs = 1;
              const dmg::PlanOutcome out = dmg::solvePlan(ctx, planner, limit);
              if (!out.solved) return r;
              const std::string what = name + ", cell " + cc.label + ", " + spaceName(space) +
                                       ", " + dmg::toString(kinds[k]) + ", " + planner;
              r.add(judgePath(ctx.setup->getSolutionPath(), curve, kTurningRadius, truth,
                              raw.volume, what, grid ? text : nullptr));
              r.solved = 1;
              r.checkRefused = !out.pathValid;
              return r;
            });
          }
      }
      std::string report;
      const std::vector<Count> results = runJobs(jobs, &report);
      std::printf("%s", report.c_str());
      for (int k = 0; k < 2; ++k) {
        const bool grid = kinds[k] == dmg::CheckerKind::Grid;
        Count c;
        for (std::size_t j = 0; j < results.size(); ++j)
          if (jobKind[j] == k) c.add(results[j]);
        std::printf("  %-8s %-10s %-5s %5zu %7zu %5zu %9zu %9zu %7zu %7zu %7zu%s\n",
                    cc.label.c_str(), spaceName(space), dmg::toString(kinds[k]), c.runs, c.aborted,
                    c.solved, c.resampled, c.colliding, c.collidingPaths, c.outside, c.checkRefused,
                    grid ? "" : "  (contrast, not asserted)");
        std::fflush(stdout);
        if (!grid) continue;
        EXPECT_EQ(c.colliding, 0u) << name << ", cell " << cc.label << ", " << spaceName(space)
                                   << ": resampled states of accepted paths collide";
        if (space == dmg::SpaceKind::SE2) {
          EXPECT_GE(c.solved, 1u) << name << ", cell " << cc.label
                                  << ": no SE2 path found, so the zero above says nothing";
        }
        total.add(c);
      }
    }
  }
  return total;
}

// ---- the bundled problems --------------------------------------------------------------

class RawPathSoundness : public ::testing::TestWithParam<std::string> {};

TEST_P(RawPathSoundness, NoResampledStateOfAPlannedPathCollides) {
  const Count c = checkProblem(dmg::test::problemTestName(GetParam()), GetParam(), defaultMatrix(),
                               dmg::test::scratchDir());
  EXPECT_GT(c.resampled, 0u);
}

INSTANTIATE_TEST_SUITE_P(Maps, RawPathSoundness, ::testing::ValuesIn(dmg::test::bundledProblems()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return dmg::test::problemTestName(info.param);
                         });

// ---- a corner cut ----------------------------------------------------------------------

/// A 20 m × 20 m world with one 2 m block whose bottom-right corner (10, b) points at the
/// diagonal y = x, and a 0.4 m × 0.2 m rectangle robot: going from (3, 3) to (17, 17) at
/// heading π/4, the robot's left side runs along the line y − x = 0.1·√2, and b is chosen so
/// that the corner lies `cut` inside it.
std::string writeCornerWorld(const std::string& dir, double cut) {
  const double b = 10 + std::sqrt(2.0) * (0.1 - cut);
  std::ostringstream w;
  w.precision(17);
  w << "polygons:\n  - outer: [[8, " << b << "], [10, " << b << "], [10, " << b + 2 << "], [8, "
    << b + 2 << "]]\n";
  dmg::test::writeFile(dir, "corner.yaml", w.str());
  dmg::test::writeFile(
      dir, "robot.yaml",
      "type: polygon\npoints: [[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]]\n");
  std::ostringstream cfg;
  cfg.precision(17);
  cfg << "[problem]\nrobot = robot.yaml\nworld = corner.yaml\nstart.x = 3\nstart.y = 3\n"
      << "start.theta = " << kPi / 4 << "\ngoal.x = 17\ngoal.y = 17\ngoal.theta = " << kPi / 4
      << "\nvolume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 20\nvolume.max.y = 20\n";
  return dmg::test::writeFile(dir, "corner.cfg", cfg.str());
}

TEST(RawPathSoundnessCorner, AShortcutGrazingAConvexCornerIsNotTaken) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const std::string dir = dmg::test::scratchDir();
  const std::string cfg = writeCornerWorld(dir, 1e-3);
  RawProblem raw = readRawProblem(cfg);
  ASSERT_TRUE(raw.skip.empty()) << raw.skip;
  const dmg::Problem problem = dmg::loadProblem(cfg);

  Matrix m;
  m.cells = {{"5 m", 5, 72}, {"2 m", 2, 72}};
  // The case is what it claims: in every space the straight start→goal motion (for Dubins and
  // Reeds–Shepp too: both headings point along it) collides for the truth, the robot's left
  // side passing 1 mm inside the corner, and only near the corner; the grid checker's motion
  // validator refuses it at both cells. What the sampled FCL-only check says is printed.
  for (const CellCase& cc : m.cells)
    for (dmg::SpaceKind space : m.spaces) {
      SCOPED_TRACE("cell " + cc.label + ", " + spaceName(space));
      dmg::PlanningOptions po;
      po.space = space;
      po.turningRadius = kTurningRadius;
      po.grid.cell = cc.cell;
      po.grid.orientations = cc.orientations;
      po.grid.progress = false;
      po.grid.threads = kThreads;
      po.gridCache = gridCachePath(dir, cc);
      bool sampledAccepts = false;
      for (dmg::CheckerKind kind : {dmg::CheckerKind::Grid, dmg::CheckerKind::Fcl}) {
        po.checker = kind;
        dmg::PlanningContext ctx = dmg::makePlanningContext(problem, po);
        ctx.setup->setup();
        const ob::SpaceInformationPtr& si = ctx.setup->getSpaceInformation();
        const ob::State* start = ctx.setup->getProblemDefinition()->getStartState(0);
        const ob::State* goal = ctx.setup->getGoal()->as<ob::GoalState>()->getState();
        const bool accepted = si->checkMotion(start, goal);
        if (kind == dmg::CheckerKind::Fcl) {
          sampledAccepts = accepted;
          continue;
        }
        EXPECT_FALSE(accepted) << "the grid checker's motion validator accepts the corner cut";
        const Count c = judgePath(og::PathGeometric(si, start, goal), space != dmg::SpaceKind::SE2,
                                  kTurningRadius, *raw.truth, raw.volume, "", nullptr);
        EXPECT_GT(c.colliding, 0u);
        EXPECT_LT(c.colliding, c.resampled / 10);
        std::printf(
            "straight start-goal motion, cell %s, %s: %zu of %zu resampled states "
            "collide (truth); the grid checker %s it",
            cc.label.c_str(), spaceName(space), c.colliding, c.resampled,
            accepted ? "ACCEPTS" : "refuses");
      }
      std::printf(", the sampled FCL-only check %s it\n", sampledAccepts ? "accepts" : "refuses");
    }

  m.runs = static_cast<int>(std::max<long>(3, dmg::test::envLong("DMG_PATH_SOUNDNESS_RUNS", 1)));
  m.contrastPlanners = m.planners;
  const Count c = checkProblem("corner_cut", cfg, m, dir);
  EXPECT_GT(c.solved, 0u);
}

}  // namespace
