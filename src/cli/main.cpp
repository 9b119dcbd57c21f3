// dmg: every capability of the library for people who do not write C++.
// `dmg <command> --help` documents each command.
#include <iostream>
#include <string>

#include "commands.hpp"

namespace {

/// The subcommands' names, "convolve, workspace, ...", for the message of an unknown one.
std::string commandNames(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dmg::cli;
  CLI::App app{"dmg: Fourier transform on the discrete motion group for motion planning"};
  app.require_subcommand(1);
  Action action;
  for (auto add : {addConvolveCommand, addWorkspaceCommand, addCspaceCommands, addUpdateCommand,
                   addPlanCommands, addBenchCommand, addIkCommand, addPlanArmCommand})
    add(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 says only "A subcommand is required" for `dmg frobnicate`: name the word and the
    // commands there are (a word that is no option and chose no subcommand).
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-' && e.get_exit_code() != 0) {
      std::cerr << "dmg: unknown command '" << argv[1]
                << "'; expected one of: " << commandNames(app)
                << "\nRun with --help for more information.\n";
      return static_cast<int>(CLI::ExitCodes::ExtrasError);
    }
    return app.exit(e);
  }
  try {
    return action ? action() : 1;
  } catch (const std::exception& e) {
    std::cerr << "dmg " << app.get_subcommands().front()->get_name() << ": " << e.what() << "\n";
    return 1;
  }
}
