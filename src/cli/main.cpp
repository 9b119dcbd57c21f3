// dmg: every capability of the library for people who do not write C++.
// `dmg <command> --help` documents each command.
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dmg: Fourier transform on the discrete motion group for motion planning"};
  app.require_subcommand(1);
  dmg::cli::Action action;
  dmg::cli::addConvolveCommand(app, action);
  dmg::cli::addWorkspaceCommand(app, action);
  dmg::cli::addCspaceCommands(app, action);
  dmg::cli::addPlanCommands(app, action);
  dmg::cli::addBenchCommand(app, action);
  dmg::cli::addIkCommand(app, action);
  dmg::cli::addPlanArmCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 1;
  } catch (const std::exception& e) {
    std::cerr << "dmg " << app.get_subcommands().front()->get_name() << ": " << e.what() << "\n";
    return 1;
  }
}
