// The `dmg` tool's subcommands. Each registers itself on the app and runs through `run()`
// when chosen; errors are exceptions, turned into one line on stderr and exit code 1 by main.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace dmg::cli {

/// A chosen subcommand's body; returns the process exit code.
using Action = std::function<int()>;

void addConvolveCommand(CLI::App& app, Action& action);
void addWorkspaceCommand(CLI::App& app, Action& action);
void addCspaceCommands(CLI::App& app, Action& action);  ///< cspace, query, render, export
void addPlanCommands(CLI::App& app, Action& action);    ///< plan, check
void addBenchCommand(CLI::App& app, Action& action);
void addUpdateCommand(CLI::App& app, Action& action);   ///< update (grid_update.hpp)
void addIkCommand(CLI::App& app, Action& action);       ///< ik (arm_ik.hpp)
void addPlanArmCommand(CLI::App& app, Action& action);  ///< plan-arm (arm_planning.hpp)

}  // namespace dmg::cli
