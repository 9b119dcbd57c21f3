// What the `dmg` subcommands share (private to the tool): option checks, the one parser of
// comma-separated lists, the arm and planning options, and printing (iostream, JSON).
#pragma once

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/detail/output_file.hpp"
#include "dmg/core/number_list.hpp"
#include "dmg/core/planning_limits.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/map_problem.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace dmg::cli {

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Subcommand `name` whose action is run(*args); its callback holds `args` (CLI11 keeps one).
template <class Args>
CLI::App* command(CLI::App& app, Action& action, const std::string& name, const std::string& help,
                  const std::shared_ptr<Args>& args, int (*run)(const Args&)) {
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->final_callback([args, run, &action] { action = [args, run] { return run(*args); }; });
  return cmd;
}

/// Prints a command's one-line JSON summary (--json) and returns its exit code.
inline int printJson(const nlohmann::json& summary, int code = 0) {
  std::cout << summary.dump() << "\n";
  return code;
}

/// f(), a std::invalid_argument it throws said in terms of the options: "prefix: what suffix".
template <class F>
auto naming(const std::string& prefix, F&& f, const std::string& suffix = "") -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + ": " + e.what() + suffix);
  }
}

/// A finite number in [low, high] (CLI11's Range lets NaN through: every comparison is false).
/// The message names the range: "expected GiB in [0, 1e6], got 1e30".
inline CLI::Validator finiteIn(double low, double high, bool lowExclusive,
                               const std::string& what) {
  const std::string range = what + " in " + (lowExclusive ? "(" : "[") +
                            dmg::detail::limitText(low) + ", " + dmg::detail::limitText(high) + "]";
  auto check = [=](std::string& text) -> std::string {
    double v = 0;
    const bool ok = CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v >= low &&
                    !(lowExclusive && v == low) && v <= high;
    return ok ? "" : "expected " + range + ", got " + text;
  };
  return CLI::Validator(check, range);
}

/// The planning-time options (--runtime, --time): the library's maximum (core/planning_limits.hpp).
inline CLI::Validator planningSeconds() {
  return finiteIn(0, kMaxPlanningSeconds, true, "seconds");
}

using detail::OutputKind;

/// Every file a command writes follows core/detail/output_file.hpp's rule (docs/formats.md,
/// "Writing files"). checkWritable claims an output before the long work: it fails at once
/// for a path that is not a regular file, an input, a file of another kind (without --force)
/// or in a folder that cannot be written, and lets the write notice another writer.
inline void checkWritable(const std::string& path, OutputKind kind, const std::string& what) {
  detail::claimOutput(path, kind, what);
}

/// A file the command reads, which no output of it may be (registered before the outputs).
inline void readsFile(const std::string& path) { detail::addOutputInput(path); }

/// --force: overwrite an existing output file of another kind, or one another process wrote
/// meanwhile (never an input, a directory or a device).
inline void addForceFlag(CLI::App* cmd) {
  cmd->add_flag_function(
      "--force", [](std::int64_t) { detail::setOutputForce(true); },
      "overwrite an existing output file that dmg did not write (never an input or a "
      "non-regular file)");
}

/// The items of a comma-separated list as written: "a,,b" holds an empty one, "a,b," does not.
inline std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  return items;
}

/// `count` comma-separated finite numbers >= `min`, or an error naming the option and the form
/// (dmg/core/number_list.hpp: the one parser of number lists, its rules and messages).
inline std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                        const std::string& option, const std::string& form,
                                        double min = -HUGE_VAL) {
  return parseNumberList(text, {option, form, count, {}, min});
}

/// --arm and --split of the arm commands: the split is the loader's (dmg/io/arm_file.hpp).
struct ArmArgs {
  std::string path;
  std::vector<int> split;

  void add(CLI::App* cmd) {
    cmd->add_option("--arm", path, "arm YAML (schema: include/dmg/io/arm_file.hpp)")->required();
    cmd->add_option("--split", split,
                    "module counts of the segments, base first, e.g. 6,6 (overrides the file's)")
        ->delimiter(',');
  }
  Arm load() const { return loadArm(path, split); }
};

/// Where `dmg plan` and `dmg check` keep their grid unless --grid names one.
inline const std::string kGridBesideTheInputs =
    "beside the problem, or with --map beside the map as <map>.<robot>.<cell>-<N>.dmgc";

/// The options every planning command shares (`dmg plan`, `check`, `bench`): the problem, the
/// state space and the grid's resolution and cache. The problem is a .cfg (--problem), or for
/// plan and check a map and a robot with --start and --goal (x,y,theta) and the volume
/// defaulting to the map's extent: no hand-written .cfg needed.
struct PlanningArgs {
  std::string problem, checker = "grid", space = "se2", band = "exact";
  std::string map, robot, start, goal, volume;
  PlanningOptions o;  // the library's defaults; space and checker from their names, in options()

  /// `withChecker` false for `dmg bench`, which runs both and keeps the grid in `gridDefault`;
  /// `withMap` false for a command that needs a .cfg; `withPoses` false for one that plans
  /// nothing (`dmg check`), so that it neither shows nor takes --start and --goal.
  void add(CLI::App* cmd, bool withChecker = true,
           const std::string& gridDefault = kGridBesideTheInputs, bool withMap = true,
           bool withPoses = true) {
    auto* p = cmd->add_option("--problem", problem,
                              "problem .cfg (OMPL.app format; world and robot may be ours)");
    if (withMap) {
      auto* m = cmd->add_option(
          "--map", map, "instead of --problem: world (ROS map .yaml, polygon .yaml or .dae)");
      auto* r = cmd->add_option("--robot", robot, "with --map: robot (.yaml or .dae)");
      auto* v = cmd->add_option(
          "--volume", volume,
          "with --map: x-y bounds min_x,min_y,max_x,max_y (default: the map's extent)");
      p->excludes(m);
      for (CLI::Option* opt : {r, v}) p->excludes(opt), opt->needs(m);
      if (withPoses) {
        auto* s = cmd->add_option("--start", start, "with --map: start pose x,y,theta (m, m, rad)");
        auto* g = cmd->add_option("--goal", goal, "with --map: goal pose x,y,theta");
        for (CLI::Option* opt : {s, g}) p->excludes(opt), opt->needs(m);
      }
      m->needs(r);
    } else {
      p->required();
    }
    if (withChecker)
      cmd->add_option("--checker", checker,
                      "grid (grid first, an exact check in the band) or fcl (FCL only)")
          ->capture_default_str()
          ->check(CLI::IsMember({"grid", "fcl"}));
    cmd->add_option(
           "--band", band,
           "the grid checker's exact check in the near-collision band: exact (the 2-D check on "
           "the obstacle edges near the robot) or fcl (FCL, the reference); both are exact")
        ->capture_default_str()
        ->check(CLI::IsMember({"exact", "fcl"}));
    cmd->add_option("--space", space, "se2, dubins or reedsshepp")
        ->capture_default_str()
        ->check(CLI::IsMember({"se2", "dubins", "reedsshepp"}));
    cmd->add_option("--turning-radius", o.turningRadius, "Dubins / Reeds–Shepp turning radius (m)")
        ->capture_default_str()
        ->check(finiteIn(0, 1e6, true, "a radius in metres"));
    cmd->add_option("--cell", o.grid.cell,
                    "grid cell size in metres (0: the bounds' longer side / " +
                        std::to_string(planningGridOptions().cellsPerSide) + ")")
        ->capture_default_str()
        ->check(finiteIn(0, 1e6, false, "a cell size in metres"));
    cmd->add_option("--orientations", o.grid.orientations, "grid orientations N")
        ->capture_default_str()
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--grid", o.gridCache, "grid cache file (default: " + gridDefault + ")");
  }

  /// The files the problem is read from (none may be an output).
  std::vector<std::string> inputs() const {
    return problem.empty() ? std::vector<std::string>{map, robot}
                           : std::vector<std::string>{problem};
  }
  /// What the problem is called in outputs: the .cfg, or "MAP with ROBOT".
  std::string name() const { return problem.empty() ? map + " with " + robot : problem; }

  /// The problem: the .cfg, or the map and robot with --start, --goal and --volume. With
  /// `needPoses` false (dmg check) the poses may be left out.
  Problem load(bool needPoses = true) const {
    if (!problem.empty()) return loadProblem(problem);
    if (map.empty())
      throw std::invalid_argument("expected --problem FILE.cfg, or --map and --robot");
    if (needPoses && (start.empty() || goal.empty()))
      throw std::invalid_argument("--map: expected --start x,y,theta and --goal x,y,theta as well");
    const auto pose = [](const std::string& text, const char* option) -> std::optional<Pose2> {
      if (text.empty()) return std::nullopt;
      const std::vector<double> v =
          parseNumberList(text, poseList(option));  // θ as written: not wrapped
      return Pose2{v[0], v[1], v[2]};
    };
    std::optional<Box2> box;
    if (!volume.empty()) {
      const std::vector<double> b = parseNumbers(volume, 4, "--volume", "min_x,min_y,max_x,max_y");
      box = Box2{b[0], b[1], b[2], b[3]};
    }
    return mapPlanningProblem(map, robot, pose(start, "--start"), pose(goal, "--goal"), box);
  }

  PlanningOptions options() const {
    PlanningOptions p = o;
    p.space = space == "dubins"       ? SpaceKind::Dubins
              : space == "reedsshepp" ? SpaceKind::ReedsShepp
                                      : SpaceKind::SE2;
    p.checker = checker == "fcl" ? CheckerKind::Fcl : CheckerKind::Grid;
    p.checkerOptions.band = parseBandCheck(band);
    return p;
  }
  /// The options for `problem` as load() read it: from a map, the default grid cache sits
  /// beside the map and is named after the robot too, so two robots on one map keep two grids.
  PlanningOptions options(const Problem& p) const {
    PlanningOptions out = options();
    if (problem.empty() && out.gridCache.empty()) {
      out.gridCache =
          defaultGridCache(mapGridCacheStem(map, robot), cspaceGrid(p.bounds, out.grid));
      out.staleGrid = StaleGrid::Rebuild;  // named by us after the inputs
    }
    return out;
  }
  PlanningContext context(bool needPoses = true) const {
    Problem p = load(needPoses);
    const PlanningOptions opts = options(p);
    return makePlanningContext(std::move(p), opts);
  }
};

}  // namespace dmg::cli
