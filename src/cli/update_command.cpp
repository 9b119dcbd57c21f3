// dmg update: a saved class grid brought up to date with an edited map (dmg/cspace/
// grid_update.hpp), written whole or not at all.
#include "cli_support.hpp"
#include "dmg/cspace/grid_update.hpp"
#include "dmg/io/world.hpp"

namespace dmg::cli {
namespace {

struct UpdateArgs {
  std::string grid, from, map, robot, out;
  bool unknownFree = false, json = false;
};

int runUpdate(const UpdateArgs& a) {
  const auto start = Clock::now();
  const std::string out = a.out.empty() ? a.grid : a.out;
  for (const std::string& in : {a.from, a.map, a.robot}) readsFile(in);
  // Updating in place is what the command is for: the grid is read through a memory map and
  // replaced by an atomic rename, so the map keeps reading the old file until it is dropped.
  if (out != a.grid) readsFile(a.grid);
  checkWritable(out, OutputKind::Grid, "output grid");
  WorldOptions wo;
  wo.unknownIsObstacle = !a.unknownFree;
  const World old = loadWorld(a.from, wo), now = loadWorld(a.map, wo);
  const Robot robot = loadRobot(a.robot);
  auto grid = std::make_shared<const OverlapGrid>(loadOverlapGrid(
      a.grid, ExpectedInputs{true, geometryDigest(old.obstacles), geometryDigest(robot.shape)}));
  GridUpdater updater(grid, old, robot);
  GridUpdateStats stats;
  const std::shared_ptr<const OverlapGrid> updated = updater.update(now, &stats);
  saveOverlapGrid(out, *updated);
  const auto f = updated->classFractions();
  const nlohmann::json s = {{"command", "update"},
                            {"grid", a.grid},
                            {"output", out},
                            {"from", a.from},
                            {"map", a.map},
                            {"polygons_removed", stats.polygonsRemoved},
                            {"polygons_added", stats.polygonsAdded},
                            {"changed_pixels", stats.changedPixels},
                            {"recomputed_samples", stats.recomputedSamples},
                            {"changed_samples", stats.changedSamples},
                            {"samples", updated->spec().size()},
                            {"classes", {{"free", f[0]}, {"band", f[1]}, {"collision", f[2]}}},
                            {"update_seconds", stats.seconds},
                            {"total_seconds", secondsSince(start)}};
  if (a.json) return printJson(s);
  std::cout << "grid " << updated->spec().describe() << " updated from " << a.from << " to "
            << a.map << " in " << stats.seconds << " s -> " << out << "\n"
            << stats.polygonsRemoved << " polygons removed, " << stats.polygonsAdded << " added; "
            << stats.recomputedSamples << " of " << updated->spec().size()
            << " samples recomputed, " << stats.changedSamples << " changed class\n"
            << "classes: free " << 100 * f[0] << "%, band " << 100 * f[1] << "%, collision "
            << 100 * f[2] << "%\n";
  return 0;
}

}  // namespace

void addUpdateCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<UpdateArgs>();
  CLI::App* cmd =
      command(app, action, "update",
              "Bring a saved class grid up to date with an edited map: only the samples the\n"
              "change can reach are recomputed, and the classes equal a rebuild's",
              a, runUpdate);
  cmd->add_option("grid", a->grid,
                  "grid file built (dmg cspace --no-overlap, or dmg plan's cache) for --from")
      ->required();
  cmd->add_option("--from", a->from,
                  "the map the grid was built for (the grid file holds only its digest)")
      ->required();
  cmd->add_option("--map", a->map, "the edited map (any world file: ROS map, polygon .yaml, .dae)")
      ->required();
  cmd->add_option("--robot", a->robot, "the robot the grid was built for")->required();
  cmd->add_option("-o,--output", a->out, "grid file to write (default: replace GRID)");
  cmd->add_flag("--unknown-free", a->unknownFree,
                "ROS maps: unknown cells are free (default: obstacles)");
  cmd->add_flag("--json", a->json, "print a one-line JSON summary");
  addForceFlag(cmd);
}

}  // namespace dmg::cli
