// dmg workspace: filled in with the workspace-density issue.
#include "commands.hpp"

namespace dmg::cli {

void addWorkspaceCommand(CLI::App&, Action&) {}

}  // namespace dmg::cli
