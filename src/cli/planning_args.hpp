// The options every planning command shares (`dmg plan`, `check`, `bench`): the problem, the
// state space and the grid's resolution and cache. Private to the tool.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "cli_support.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace dmg::cli {

struct PlanningArgs {
  std::string problem, checker = "grid", space = "se2", gridCache;
  double cell = 0, turningRadius = 1;
  int orientations = planningGridOptions().orientations;

  /// `withChecker` false for commands that run both checkers (`dmg bench`), which also keep
  /// the grid elsewhere (`gridDefault`).
  void add(CLI::App* cmd, bool withChecker = true, const std::string& gridDefault = "beside the problem") {
    cmd->add_option("--problem", problem, "problem .cfg (OMPL.app format; world and robot may be ours)")->required();
    if (withChecker)
      cmd->add_option("--checker", checker, "grid (grid first, FCL in the band) or fcl (FCL only)")
          ->capture_default_str()->check(CLI::IsMember({"grid", "fcl"}));
    cmd->add_option("--space", space, "se2, dubins or reedsshepp")->capture_default_str()
        ->check(CLI::IsMember({"se2", "dubins", "reedsshepp"}));
    cmd->add_option("--turning-radius", turningRadius, "Dubins / Reeds–Shepp turning radius (m)")
        ->capture_default_str()->check(finiteIn(0, 1e6, true, "a radius in metres > 0"));
    cmd->add_option("--cell", cell, "grid cell size in metres (0: the bounds' longer side / " +
                                      std::to_string(planningGridOptions().cellsPerSide) + ")")
        ->capture_default_str()->check(finiteIn(0, 1e6, false, "a cell size in metres >= 0"));
    cmd->add_option("--orientations", orientations, "grid orientations N")->capture_default_str()->check(CLI::Range(1, 4096));
    cmd->add_option("--grid", gridCache, "grid cache file (default: " + gridDefault + ")");
  }

  PlanningOptions options() const {
    PlanningOptions o;
    o.space = space == "dubins" ? SpaceKind::Dubins : space == "reedsshepp" ? SpaceKind::ReedsShepp : SpaceKind::SE2;
    o.turningRadius = turningRadius;
    o.checker = checker == "fcl" ? CheckerKind::Fcl : CheckerKind::Grid;
    o.grid.cell = cell;
    o.grid.orientations = orientations;
    o.gridCache = gridCache;
    return o;
  }

  PlanningContext context() const { return makePlanningContext(loadProblem(problem), options()); }
};

}  // namespace dmg::cli
