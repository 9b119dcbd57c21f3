// Validity-check benchmark: the grid-first GridValidityChecker, with each of its band checks
// (--band exact, the default: the exact 2-D check of geometry/planar_collision.hpp; --band fcl:
// FCL), against three baselines, all measured in this process on the same states, for each
// problem and several grid resolutions:
//  * "fcl": dmg's FclValidityChecker, the exact check the grid falls back on (FCL on the
//    polygons' wall meshes plus containment tests, dmg/ompl/se2/fcl_world.hpp);
//  * "mesh": OMPL.app's own check, FCL mesh–mesh collision of the robot's and the world's
//    triangle meshes (dmg/ompl/se2/mesh_checker.hpp): the triangles of the .dae files when the
//    problem names them, else the polygons extruded to prisms with caps, as OMPL.app's planar
//    meshes are made. What OMPL.app users have today.
//  * "sat": a plain raster check for ROS maps (bench/raster_sat.hpp), what a user writes in an
//    afternoon: the robot cut into convex pieces, each tested by separating axes against every
//    occupied pixel square of the map's occupancy inside the placed robot's bounding box.
//    ROS-map problems only ("n/a" for polygon and COLLADA worlds). Its answers are held
//    against dmg's FCL check on every state: a disagreement farther than 1e-9 m from touching
//    is a bench bug and fails the run.
//
//   bench_validity [--quick] [--json FILE] [--levels D:N,D:N,...] [--states M] [--problems
//   NAME,...]
//
// Problems: every .cfg below maps/, and below the folder DMG_SOUNDNESS_PROBLEMS names when set
// (the soundness tests' variable: OMPL.app's resources/2D, say); --problems keeps those whose
// path contains one of the names.
//
// A level D:N is the grid cell = the bounds' longer side / D with N orientations; the default
// 450:72,900:144 halves the cell and doubles N. Three state sets per problem, the same at every
// level: uniform in the bounds; "near path" — Gaussian perturbations (σ = the robot's
// radius in x and y, 0.5 rad in θ) of a path RRTConnect found, the states a planner queries
// in narrow passages, where the band is densest; and "near obst" — a point on an obstacle
// edge (edges weighted by length) offset by up to the robot's radius, θ uniform (as the
// soundness tests draw them), where every check has the most geometry to look at. Per set: the
// share of states the grid sends to its band check (band), time per isValid for each checker
// ("grid" with the exact band check, "grid:f" with FCL's), the ratios fcl/grid, mesh/grid,
// sat/grid and grid:f/grid (time over the default grid's, this run), the cost of each band
// check on the band states alone, the grid's disagreements with FCL (both band checks; must be
// 0 both ways, grid_validity_checker.hpp), the mesh check's
// with FCL, and the SAT check's with FCL (within 1e-9 m of touching / beyond: must be 0).
// The mesh check sees only crossing surfaces, so it calls a robot free that lies wholly inside
// an obstacle mesh: those states are OMPL.app's semantics, not the grid's errors, and get
// their own column ("mesh hole": mesh free, FCL collides) beside the other direction ("mesh
// extra": mesh collides, FCL free; expected 0 but for touching). Grids are built here, timed,
// cached in a temporary folder only to load them the way planning does, and deleted.
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "dmg/core/progress.hpp"
#include "dmg/io/omplapp_meshes.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/mesh_checker.hpp"
#include "dmg/ompl/se2/planning.hpp"

#include "bench_json.hpp"
#include "bench_support.hpp"
#include "raster_sat.hpp"
#include "support/bundled_problems.hpp"

namespace {

using dmg::bench::fmtTime;
using dmg::bench::seconds;

namespace fs = std::filesystem;
namespace ob = ::ompl::base;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct Level {
  int divisor, orientations;
};

struct Options {
  bool quick = false;
  std::string json;
  std::vector<Level> levels = {{450, 72}, {900, 144}};
  std::size_t states = 100000;
  std::string only;  // problem names containing one of these (comma-separated); "" = all
};

/// OMPL states for poses, owned by the space information that allocated them.
class StateSet {
 public:
  StateSet(ob::SpaceInformationPtr si, const std::vector<dmg::Pose2>& poses) : si_(std::move(si)) {
    for (const dmg::Pose2& g : poses) {
      ob::State* s = si_->allocState();
      auto* se2 = s->as<ob::SE2StateSpace::StateType>();
      se2->setXY(g.x, g.y);
      se2->setYaw(g.theta);
      states_.push_back(s);
    }
  }
  ~StateSet() {
    for (ob::State* s : states_) si_->freeState(s);
  }
  StateSet(const StateSet&) = delete;
  StateSet& operator=(const StateSet&) = delete;
  const std::vector<ob::State*>& states() const { return states_; }

 private:
  ob::SpaceInformationPtr si_;
  std::vector<ob::State*> states_;
};

std::vector<dmg::Pose2> uniformPoses(const dmg::Box2& b, std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(b.minX, b.maxX), y(b.minY, b.maxY), t(-M_PI, M_PI);
  std::vector<dmg::Pose2> v(n);
  for (dmg::Pose2& g : v) g = {x(rng), y(rng), t(rng)};
  return v;
}

std::vector<dmg::Pose2> nearPathPoses(const std::vector<dmg::Pose2>& path, const dmg::Box2& b,
                                      double sigma, std::size_t n, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, path.size() - 1);
  std::normal_distribution<double> d(0, sigma), dt(0, 0.5);
  std::vector<dmg::Pose2> v(n);
  for (dmg::Pose2& g : v) {
    const dmg::Pose2& p = path[pick(rng)];
    g = {std::clamp(p.x + d(rng), b.minX, b.maxX), std::clamp(p.y + d(rng), b.minY, b.maxY),
         std::remainder(p.theta + dt(rng), 2 * M_PI)};
  }
  return v;
}

/// A point on an obstacle edge (edges weighted by length, holes included) offset by a vector
/// uniform in the disc of radius `reach`, θ uniform; redrawn until inside the bounds.
std::vector<dmg::Pose2> nearObstaclePoses(const dmg::PolygonSet& obstacles, const dmg::Box2& b,
                                          double reach, std::size_t n, std::mt19937_64& rng) {
  std::vector<std::pair<dmg::Point2, dmg::Point2>> edges;
  std::vector<double> lengths;
  auto addRing = [&](const dmg::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      edges.push_back({r[i], r[(i + 1) % r.size()]});
      lengths.push_back(std::hypot(edges.back().second.x - r[i].x, edges.back().second.y - r[i].y));
    }
  };
  for (const dmg::Polygon& p : obstacles) {
    addRing(p.outer);
    for (const dmg::Ring& h : p.holes) addRing(h);
  }
  std::vector<dmg::Pose2> v;
  if (edges.empty()) return v;
  std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
  std::uniform_real_distribution<double> u(0.0, 1.0), t(-M_PI, M_PI);
  for (std::size_t attempts = 0; v.size() < n && attempts < 100 * n; ++attempts) {
    const auto& [p, q] = edges[pick(rng)];
    const double a = u(rng), r = reach * std::sqrt(u(rng)), phi = 2 * M_PI * u(rng);
    const double x = p.x + a * (q.x - p.x) + r * std::cos(phi),
                 y = p.y + a * (q.y - p.y) + r * std::sin(phi);
    if (x >= b.minX && x <= b.maxX && y >= b.minY && y <= b.maxY) v.push_back({x, y, t(rng)});
  }
  return v;
}

/// The raster SAT baseline as an isValid: the space's bounds, then the SAT check.
class SatValidityChecker : public ob::StateValidityChecker {
 public:
  SatValidityChecker(const ob::SpaceInformationPtr& si, const dmg::bench::RasterSatChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override {
    if (!si_->satisfiesBounds(state)) return false;
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    return !checker_.inCollision(s->getX(), s->getY(), s->getYaw());
  }

 private:
  const dmg::bench::RasterSatChecker& checker_;
};

/// OMPL.app's isValid (its FCLStateValidityChecker): the space's bounds, then the mesh check.
class MeshValidityChecker : public ob::StateValidityChecker {
 public:
  MeshValidityChecker(const ob::SpaceInformationPtr& si, dmg::MeshCollisionChecker checker)
      : ob::StateValidityChecker(si), checker_(std::move(checker)) {}
  bool isValid(const ob::State* state) const override {
    if (!si_->satisfiesBounds(state)) return false;
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    return !checker_.inCollision(s->getX(), s->getY(), s->getYaw());
  }

 private:
  dmg::MeshCollisionChecker checker_;
};

struct Row {
  std::string set;
  double band = 0;                     // share of states the grid checker sent to its band check
  double fcl = 0, grid = 0, mesh = 0;  // seconds per isValid (grid: the exact band check)
  double gridFclBand = 0;              // seconds per isValid of the grid checker with --band fcl
  double sat = 0;                      // seconds per isValid; 0 when the world is no raster
  double fclBand = 0;       // seconds per FCL check of the band states alone (what grid:f pays)
  double exactBand = 0;     // seconds per exact 2-D check of the band states alone (what grid pays)
  double lookup = 0;        // seconds per OverlapGrid::classify alone (the grid checker's floor)
  std::size_t unsound = 0;  // grid valid, FCL in collision (either band check)
  std::size_t strict = 0;   // grid invalid, FCL free (either band check)
  // Of those, answered from the grid's Collision class (outside the band): a Collision class on
  // a free state, which the class proof (cspace.hpp) rules out; always a bug. In the band the
  // exact 2-D check may differ from FCL within ~1e-9 m of touching (grid_validity_checker.hpp).
  std::size_t strictOutsideBand = 0;
  std::size_t meshHole = 0;     // mesh free, FCL collides (OMPL.app's semantics, not an error)
  std::size_t meshExtra = 0;    // mesh collides, FCL free
  std::size_t satTouching = 0;  // SAT and FCL differ within 1e-9 m of touching (either may answer)
  std::size_t satWrong = 0;     // SAT and FCL differ farther from touching: a bug of the baseline
};

/// States within this distance of touching may be answered either way (fcl_world.hpp).
constexpr double kTouching = 1e-9;

volatile int gSink = 0;

Row measure(const std::string& name, const StateSet& set, dmg::PlanningContext& grid,
            dmg::PlanningContext& gridFcl, dmg::PlanningContext& fcl,
            const MeshValidityChecker& mesh, const SatValidityChecker* sat,
            const dmg::bench::RasterSatChecker* satRaw, int reps) {
  const std::vector<ob::State*>& states = set.states();
  const double n = static_cast<double>(states.size());
  Row r;
  r.set = name;
  // The checkers get the same treatment: `reps` passes each, the median taken, and the order
  // rotating by one between repetitions, so that none always runs on caches (FCL's structures,
  // the grid's pages, the raster) that another has just warmed.
  const ob::StateValidityChecker* checkers[5] = {fcl.fclChecker.get(), grid.gridChecker.get(),
                                                 &mesh, gridFcl.gridChecker.get(), sat};
  const int m = sat ? 5 : 4;
  std::vector<char> valid[5];
  std::vector<double> times[5];
  grid.resetCounts();
  for (int k = 0; k < reps; ++k)
    for (int j = 0; j < m; ++j) {
      const int c = (k + j) % m;
      valid[c].resize(states.size());
      times[c].push_back(seconds([&] {
        for (std::size_t i = 0; i < states.size(); ++i)
          valid[c][i] = checkers[c]->isValid(states[i]);
      }));
    }
  const std::vector<char>&fclValid = valid[0], &gridValid = valid[1], &meshValid = valid[2],
        &gridFclValid = valid[3];
  r.fcl = dmg::bench::median(times[0]) / n;
  r.grid = dmg::bench::median(times[1]) / n;
  r.mesh = dmg::bench::median(times[2]) / n;
  r.gridFclBand = dmg::bench::median(times[3]) / n;
  if (sat) r.sat = dmg::bench::median(times[4]) / n;
  r.band = 1 - grid.gridAnswers() / (n * reps);  // every other answer came from the band's check
  const dmg::FclCollisionChecker& exact = fcl.fclChecker->collisionChecker();
  for (std::size_t i = 0; i < states.size(); ++i) {
    r.unsound += (gridValid[i] && !fclValid[i]) + (gridFclValid[i] && !fclValid[i]);
    r.strict += (!gridValid[i] && fclValid[i]) + (!gridFclValid[i] && fclValid[i]);
    if (fclValid[i] && (!gridValid[i] || !gridFclValid[i])) {
      const auto* se2 = states[i]->as<ob::SE2StateSpace::StateType>();
      const bool collisionClass =
          grid.grid->classify(se2->getX(), se2->getY(), se2->getYaw()) == dmg::CellClass::Collision;
      r.strictOutsideBand += collisionClass * ((!gridValid[i]) + (!gridFclValid[i]));
    }
    r.meshHole += meshValid[i] && !fclValid[i];
    r.meshExtra += !meshValid[i] && fclValid[i];
    if (sat && valid[4][i] != fclValid[i]) {
      // Both test the bounds alike, so the two differ on collision: near touching when SAT's
      // separation is within kTouching of 0 and, where FCL calls the state free, FCL's own
      // distance too.
      const auto* se2 = states[i]->as<ob::SE2StateSpace::StateType>();
      const double x = se2->getX(), y = se2->getY(), t = se2->getYaw();
      const double sep = satRaw->separation(x, y, t);
      const double d = fclValid[i] ? exact.clearance(x, y, t) : sep;
      if (std::abs(sep) <= kTouching && std::abs(d) <= kTouching)
        ++r.satTouching;
      else
        ++r.satWrong;
    }
  }
  // Band states lie near obstacles, where FCL costs more than its average over all states:
  // this is why the grid's time is not (1 - band) of FCL's.
  std::vector<const ob::State*> band;
  for (const ob::State* s : states) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    if (grid.grid->classify(se2->getX(), se2->getY(), se2->getYaw()) == dmg::CellClass::Band)
      band.push_back(s);
  }
  std::vector<double> lookups;
  for (int k = 0; k < reps; ++k)
    lookups.push_back(seconds([&] {
      int sum = 0;
      for (const ob::State* s : states) {
        const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
        sum += static_cast<int>(grid.grid->classify(se2->getX(), se2->getY(), se2->getYaw()));
      }
      gSink = sum;  // keeps the loop from being optimised away
    }));
  std::sort(lookups.begin(), lookups.end());
  r.lookup = lookups[lookups.size() / 2] / n;
  if (!band.empty()) {
    const dmg::PlanarCollisionChecker& planar = grid.gridChecker->planarChecker();
    std::vector<double> fclTimes, exactTimes;
    char sink = 0;
    for (int k = 0; k < reps; ++k) {
      fclTimes.push_back(seconds([&] {
        for (const ob::State* s : band) sink ^= static_cast<char>(fcl.fclChecker->isValid(s));
      }));
      exactTimes.push_back(seconds([&] {
        for (const ob::State* s : band) {
          const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
          sink ^= static_cast<char>(planar.inCollision(se2->getX(), se2->getY(), se2->getYaw()));
        }
      }));
    }
    gSink = sink;
    r.fclBand = dmg::bench::median(fclTimes) / static_cast<double>(band.size());
    r.exactBand = dmg::bench::median(exactTimes) / static_cast<double>(band.size());
  }
  return r;
}

/// "12.3x", and two decimals below 1 ("0.25x": the baseline is faster).
std::string fmtRatio(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, r < 0.995 ? "%.2fx" : "%.1fx", r);
  return buf;
}

bool parseLevels(const char* text, std::vector<Level>& levels) {
  levels.clear();
  std::string s = text;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t end = std::min(s.find(',', pos), s.size());
    Level l{};
    if (std::sscanf(s.substr(pos, end - pos).c_str(), "%d:%d", &l.divisor, &l.orientations) != 2 ||
        l.divisor < 8 || l.orientations < 1)
      return false;
    levels.push_back(l);
    pos = end + 1;
  }
  return !levels.empty();
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  bool levelsGiven = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      opt.quick = true;
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      opt.json = argv[++i];
    } else if (!std::strcmp(argv[i], "--levels") && i + 1 < argc &&
               parseLevels(argv[i + 1], opt.levels)) {
      levelsGiven = true;
      ++i;
    } else if (!std::strcmp(argv[i], "--problems") && i + 1 < argc) {
      opt.only = argv[++i];
    } else if (!std::strcmp(argv[i], "--states") && i + 1 < argc && std::atol(argv[i + 1]) > 0) {
      opt.states = static_cast<std::size_t>(std::atol(argv[++i]));
    } else {
      std::fprintf(stderr,
                   "usage: %s [--quick] [--json FILE] [--levels D:N,...] [--states M] [--problems "
                   "NAME,...]\n",
                   argv[0]);
      return 2;
    }
  }
  if (opt.quick) {  // a smoke test: coarse grids, few states
    if (!levelsGiven) opt.levels = {{100, 16}, {200, 32}};
    opt.states = std::min<std::size_t>(opt.states, 2000);
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto start = Clock::now();
  std::vector<std::string> problems;
  for (const std::string& p : dmg::test::bundledProblems("DMG_SOUNDNESS_PROBLEMS")) {
    bool keep = opt.only.empty();
    std::stringstream names(opt.only);
    for (std::string n; std::getline(names, n, ',');)
      keep = keep || (!n.empty() && p.find(n) != std::string::npos);
    if (keep) problems.push_back(p);
  }
  const fs::path tmp =
      fs::temp_directory_path() / ("dmg_bench_validity_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const int reps = 3;

  struct Result {
    std::string problem;
    std::string meshes;  // where the mesh check's triangles came from
    std::size_t worldTriangles = 0, robotTriangles = 0;
    dmg::GridSpec spec;
    double buildSeconds = 0;
    std::size_t estimateBytes = 0, classBytes = 0;
    std::array<double, 3> classes{};
    std::size_t satPieces = 0, satPixels = 0;  // 0 when the world is no raster
    double satResolution = 0;
    std::vector<Row> rows;
  };
  std::vector<Result> results;
  dmg::Progress progress("bench_validity", problems.size() * (1 + opt.levels.size()));
  for (const std::string& path : problems) {
    const dmg::Problem problem = dmg::loadProblem(path);
    const dmg::ProblemMeshes meshes = dmg::omplAppMeshes(problem);
    const dmg::MeshCollisionChecker meshChecker(meshes.world, meshes.robot);
    const std::string meshSource = std::string(meshes.worldFromCollada ? "dae" : "extruded") + "/" +
                                   (meshes.robotFromCollada ? "dae" : "extruded");
    const dmg::Box2& b = problem.bounds;
    const double side = std::max(b.maxX - b.minX, b.maxY - b.minY);
    // The raster SAT baseline, for ROS maps only.
    std::optional<dmg::bench::RasterSatChecker> satChecker;
    if (std::optional<dmg::bench::OccupancyRaster> raster =
            dmg::bench::loadOccupancyRaster(problem.world))
      satChecker.emplace(std::move(*raster), problem.robot.shape);
    std::mt19937_64 rng(42);
    const std::vector<dmg::Pose2> uniform = uniformPoses(b, opt.states, rng);
    const std::vector<dmg::Pose2> nearObstacles = nearObstaclePoses(
        problem.world.obstacles, b, dmg::maxRadius(problem.robot.shape), opt.states, rng);
    std::vector<dmg::Pose2> nearPath;
    for (std::size_t li = 0; li < opt.levels.size(); ++li) {
      const Level& level = opt.levels[li];
      dmg::PlanningOptions o;
      o.grid.cell = side / level.divisor;
      o.grid.orientations = level.orientations;
      o.grid.storeOverlap = false;  // what planning uses
      o.grid.progress = false;
      Result res;
      res.problem = problem.name;
      res.meshes = meshSource;
      res.worldTriangles = meshChecker.worldTriangles();
      res.robotTriangles = meshChecker.robotTriangles();
      if (satChecker) {
        res.satPieces = satChecker->pieces().size();
        res.satPixels = satChecker->raster().occupiedCount();
        res.satResolution = satChecker->raster().resolution;
      }
      res.spec = dmg::cspaceGrid(b, o.grid);
      res.estimateBytes =
          dmg::estimateCspaceMemory(problem.world, problem.robot, b, o.grid).total();
      o.gridCache = (tmp / (problem.name + ".dmgc")).string();
      {
        dmg::OverlapGrid built;
        res.buildSeconds = seconds(
            [&] { built = dmg::buildOverlapGrid(problem.world, problem.robot, b, o.grid); });
        res.classBytes = built.classBytes();
        res.classes = built.classFractions();
        dmg::saveOverlapGrid(o.gridCache, built);
      }
      o.checker = dmg::CheckerKind::Grid;
      o.checkerOptions.band = dmg::BandCheck::Exact;
      dmg::PlanningContext grid =
          dmg::makePlanningContext(problem, o);  // loads the file just saved
      o.checkerOptions.band = dmg::BandCheck::Fcl;
      dmg::PlanningContext gridFcl = dmg::makePlanningContext(problem, o);  // the same file
      o.checker = dmg::CheckerKind::Fcl;
      dmg::PlanningContext fcl = dmg::makePlanningContext(problem, o);
      if (li == 0) {  // the path whose neighbourhood is sampled, planned once per problem
        const dmg::PlanOutcome plan = dmg::solvePlan(grid, "rrtconnect", opt.quick ? 5 : 10);
        const std::vector<dmg::Pose2> path =
            plan.solved ? plan.dense : std::vector<dmg::Pose2>{problem.start, problem.goal};
        nearPath = nearPathPoses(path, b, dmg::maxRadius(problem.robot.shape), opt.states, rng);
        progress.advance();
      }
      const ob::SpaceInformationPtr si = grid.setup->getSpaceInformation();
      const MeshValidityChecker mesh(si, meshChecker);
      std::optional<SatValidityChecker> sat;
      if (satChecker) sat.emplace(si, *satChecker);
      const SatValidityChecker* satp = sat ? &*sat : nullptr;
      const dmg::bench::RasterSatChecker* satRaw = satChecker ? &*satChecker : nullptr;
      res.rows.push_back(
          measure("uniform", StateSet(si, uniform), grid, gridFcl, fcl, mesh, satp, satRaw, reps));
      res.rows.push_back(measure("near path", StateSet(si, nearPath), grid, gridFcl, fcl, mesh,
                                 satp, satRaw, reps));
      if (!nearObstacles.empty())
        res.rows.push_back(measure("near obst", StateSet(si, nearObstacles), grid, gridFcl, fcl,
                                   mesh, satp, satRaw, reps));
      results.push_back(res);
      fs::remove(o.gridCache);
      progress.advance();
    }
  }
  progress.finish();
  fs::remove_all(tmp);
  const double runTime = std::chrono::duration<double>(Clock::now() - start).count();

  json out;
  out["machine"] = {{"hardware_concurrency", std::thread::hardware_concurrency()},
                    {"quick", opt.quick}};
  out["states_per_set"] = opt.states;
  std::printf(
      "Validity-check benchmark: grid-first checker (band check exact: grid, fcl: grid:f) vs dmg's "
      "FCL "
      "check (fcl), OMPL.app's mesh-mesh FCL check (mesh) and a plain raster SAT check (sat), %zu "
      "states per "
      "set, %u hardware threads%s\n",
      opt.states, std::thread::hardware_concurrency(), opt.quick ? ", --quick" : "");
  std::printf(
      "Per-check times are single-threaded; the grid's include its band check's calls. "
      "Build: all threads.\n\n");
  std::printf(
      "%-12s %-15s %8s %9s %8s %7s | %-9s %6s %9s %9s %9s %9s %9s %8s %9s %8s %8s %9s %9s %8s %7s "
      "%9s %9s\n",
      "problem", "grid", "cell", "build", "est.mem", "classes", "states", "band", "fcl", "mesh",
      "sat", "grid", "grid:f", "fcl/grid", "mesh/grid", "sat/grid", "g:f/grid", "fcl@band",
      "ex@band", "lookup", "wrong", "hole/xtra", "sat:t/w");
  // The smallest ratio per state set and baseline, over problems and levels.
  struct Worst {
    double fcl = 1e300, mesh = 1e300, sat = 1e300;
  };
  std::vector<std::pair<std::string, Worst>> worst;
  auto worstFor = [&](const std::string& set) -> Worst& {
    for (auto& [name, w] : worst)
      if (name == set) return w;
    worst.push_back({set, Worst{}});
    return worst.back().second;
  };
  for (const Result& r : results) {
    const std::string g = std::to_string(r.spec.nx) + "x" + std::to_string(r.spec.ny) + "x" +
                          std::to_string(r.spec.orientations);
    json jr = {{"problem", r.problem},
               {"grid", g},
               {"cell", r.spec.cell},
               {"build_seconds", r.buildSeconds},
               {"estimate_bytes", r.estimateBytes},
               {"class_bytes", r.classBytes},
               {"sample_fractions",
                {{"free", r.classes[0]}, {"band", r.classes[1]}, {"collision", r.classes[2]}}},
               {"mesh_source", r.meshes},
               {"mesh_world_triangles", r.worldTriangles},
               {"mesh_robot_triangles", r.robotTriangles}};
    if (r.satPieces)
      jr["sat"] = {{"robot_pieces", r.satPieces},
                   {"occupied_pixels", r.satPixels},
                   {"resolution", r.satResolution}};
    for (std::size_t k = 0; k < r.rows.size(); ++k) {
      const Row& w = r.rows[k];
      char head[160] = "";
      if (k == 0)
        std::snprintf(head, sizeof head, "%-12s %-15s %8.4f %9s %6.0fMB %5.1fMB", r.problem.c_str(),
                      g.c_str(), r.spec.cell, fmtTime(r.buildSeconds).c_str(),
                      r.estimateBytes / 1e6, r.classBytes / 1e6);
      const double speedup = w.fcl / w.grid, meshSpeedup = w.mesh / w.grid,
                   satSpeedup = w.sat / w.grid;
      Worst& wr = worstFor(w.set);
      wr.fcl = std::min(wr.fcl, speedup);
      wr.mesh = std::min(wr.mesh, meshSpeedup);
      char satTime[16] = "n/a", satRatio[16] = "n/a", satCount[32] = "-";
      if (r.satPieces) {
        wr.sat = std::min(wr.sat, satSpeedup);
        std::snprintf(satTime, sizeof satTime, "%s", fmtTime(w.sat).c_str());
        std::snprintf(satRatio, sizeof satRatio, "%s", fmtRatio(satSpeedup).c_str());
        std::snprintf(satCount, sizeof satCount, "%zu/%zu", w.satTouching, w.satWrong);
      }
      std::printf(
          "%-70s | %-9s %5.1f%% %9s %9s %9s %9s %9s %8s %9s %8s %8s %9s %9s %8s %3zu/%zu %4zu/%zu "
          "%9s\n",
          head, w.set.c_str(), 100 * w.band, fmtTime(w.fcl).c_str(), fmtTime(w.mesh).c_str(),
          satTime, fmtTime(w.grid).c_str(), fmtTime(w.gridFclBand).c_str(),
          fmtRatio(speedup).c_str(), fmtRatio(meshSpeedup).c_str(), satRatio,
          fmtRatio(w.gridFclBand / w.grid).c_str(), fmtTime(w.fclBand).c_str(),
          fmtTime(w.exactBand).c_str(), fmtTime(w.lookup).c_str(), w.unsound, w.strict, w.meshHole,
          w.meshExtra, satCount);
      json js = {{"states", w.set},
                 {"band", w.band},
                 {"fcl_seconds", w.fcl},
                 {"grid_seconds", w.grid},
                 {"speedup", speedup},
                 {"grid_fcl_band_seconds", w.gridFclBand},
                 {"fcl_band_seconds", w.fclBand},
                 {"exact_band_seconds", w.exactBand},
                 {"lookup_seconds", w.lookup},
                 {"grid_valid_fcl_collides", w.unsound},
                 {"grid_invalid_fcl_free", w.strict},
                 {"grid_invalid_fcl_free_outside_band", w.strictOutsideBand},
                 {"mesh_seconds", w.mesh},
                 {"speedup_vs_mesh", meshSpeedup},
                 {"mesh_free_fcl_collides", w.meshHole},
                 {"mesh_collides_fcl_free", w.meshExtra}};
      if (r.satPieces) {
        js["sat_seconds"] = w.sat;
        js["speedup_vs_sat"] = satSpeedup;
        js["sat_fcl_differ_touching"] = w.satTouching;
        js["sat_fcl_differ_beyond_touching"] = w.satWrong;
      }
      jr["sets"].push_back(js);
    }
    std::printf("%-70s |   mesh check: %s meshes (world/robot), %zu + %zu triangles\n", "",
                r.meshes.c_str(), r.worldTriangles, r.robotTriangles);
    if (r.satPieces)
      std::printf("%-70s |   sat check: robot in %zu convex piece%s, %zu occupied pixels of %g m\n",
                  "", r.satPieces, r.satPieces == 1 ? "" : "s", r.satPixels, r.satResolution);
    out["results"].push_back(jr);
  }
  std::printf(
      "\nfcl = dmg's exact FCL check (walls + containment); mesh = OMPL.app's FCL mesh-mesh "
      "collide;\n"
      "sat = the robot's convex pieces by separating axes against each occupied pixel in its box "
      "(ROS\n"
      "maps only, n/a otherwise); grid / grid:f = the grid checker with the exact 2-D / FCL band "
      "check;\n"
      "fcl@band, ex@band = FCL, the exact 2-D check per check on the band states alone; lookup =\n"
      "classify() alone; grid ~ lookup + band * ex@band, grid:f ~ lookup + band * fcl@band.\n"
      "Ratios are time / grid's time in this run.\n");
  std::printf(
      "wrong = grid valid but FCL collides / grid invalid but FCL free, both band checks (the "
      "first must\n"
      "be 0; the second only within ~1e-9 m of touching, in the band's exact 2-D check, never from "
      "the grid).\n");
  std::size_t strictOutside = 0, strictAll = 0;
  for (const Result& r : results)
    for (const Row& w : r.rows) strictOutside += w.strictOutsideBand, strictAll += w.strict;
  std::printf(
      "grid invalid but FCL free: %zu in all, %zu of them from the grid's Collision class (must be "
      "0).\n",
      strictAll, strictOutside);
  std::printf(
      "hole/xtra = mesh free but FCL collides (a robot inside an obstacle: OMPL.app's semantics, "
      "not\n"
      "an error of the grid) / mesh collides but FCL free.\n");
  std::printf(
      "sat:t/w = SAT and FCL differ within %g m of touching (either answer is right) / farther "
      "(must be 0).\n",
      kTouching);
  std::printf("Smallest ratio over problems and levels:");
  for (const auto& [set, w] : worst) {
    std::printf("  %s: fcl %s, mesh %s", set.c_str(), fmtRatio(w.fcl).c_str(),
                fmtRatio(w.mesh).c_str());
    if (w.sat < 1e300) std::printf(", sat %s", fmtRatio(w.sat).c_str());
    std::printf(";");
  }
  std::printf("\n");
  std::printf("\nRun time: %.1f s\n", runTime);
  out["run_seconds"] = runTime;
  if (!dmg::bench::writeJson(opt.json, out, "bench_validity")) return 1;
  for (const Result& r : results)
    for (const Row& w : r.rows)
      // An unsound answer, a Collision class on a free state, or a wrong baseline fails the
      // smoke test.
      if (w.unsound || w.strictOutsideBand || w.satWrong) return 1;
  return 0;
}
