// dmg: every capability of the library for people who do not write C++.
// `dmg <command> --help` documents each command.
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace dmg::cli;
  CLI::App app{"dmg: Fourier transform on the discrete motion group for motion planning"};
  app.require_subcommand(1);
  Action action;
  for (auto add : {addConvolveCommand, addWorkspaceCommand, addCspaceCommands, addPlanCommands, addBenchCommand,
                   addIkCommand, addPlanArmCommand})
    add(app, action);
  CLI11_PARSE(app, argc, argv);
  try {
    return action ? action() : 1;
  } catch (const std::exception& e) {
    std::cerr << "dmg " << app.get_subcommands().front()->get_name() << ": " << e.what() << "\n";
    return 1;
  }
}
