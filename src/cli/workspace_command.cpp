// dmg workspace --arm ARM.yaml -o W.npy: the workspace density of a discretely actuated arm
// (dmg/arm/arm_workspace.hpp), grey-level PNG slices with the workspace boundary, and a JSON
// summary; the files all or nothing (dmg/io/workspace_files.hpp).

#include "cli_support.hpp"
#include "dmg/arm/arm_split.hpp"
#include "dmg/arm/arm_workspace.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/workspace_files.hpp"

namespace dmg::cli {
namespace {

struct WorkspaceArgs {
  ArmArgs arm;
  ArmDensityOptions options;  // --pad; the rest the library's defaults
  std::string out, png, method = "convolve";
  double cell = 0;
  int orientations = 0;
  bool boundary = false, json = false;
};

int runWorkspace(const WorkspaceArgs& a) {
  const auto start = Clock::now();
  readsFile(a.arm.path);
  const Arm arm = a.arm.load();
  const GridSpec grid =
      naming("--cell/--orientations", [&] { return reachGrid(arm, a.cell, a.orientations); });
  const bool brute = a.method == "brute";
  if (brute)  // before the outputs are reserved
    naming(
        "--method brute: " + a.arm.path, [&] { return bruteForceArm(arm); },
        "; use --method convolve");
  const WorkspaceFiles files = WorkspaceFiles::named(a.out, a.png, a.boundary);
  const ArmWorkspace w = writeWorkspace(files, [&] {
    return armWorkspace(arm, grid, brute ? WorkspaceMethod::Brute : WorkspaceMethod::Convolve,
                        a.boundary, a.options);
  });
  const double seconds = secondsSince(start);
  nlohmann::json s = {
      {"command", "workspace"},
      {"arm", arm.name},
      {"method", a.method},
      {"mass", w.density.mass()},
      {"grid",
       {{"cell", grid.cell},
        {"N", grid.orientations},
        {"nx", grid.nx},
        {"ny", grid.ny},
        {"originX", grid.originX},
        {"originY", grid.originY}}},
      {"configurations", static_cast<double>(w.stats.configurations)},
      {"dropped", static_cast<double>(w.stats.dropped)},
      {"convolutions", w.stats.convolutions},
      {"time", seconds},
      {"output", a.out},
      {"padding", brute ? nlohmann::json(nullptr) : nlohmann::json(a.options.fourier.padding)},
      {"boundary",
       {{"mode", toString(w.reachMode)},
        {"threshold", brute ? 0.0 : a.options.boundaryThreshold},
        {"reachable_samples", w.reachable}}},
      {"seconds",
       {{"brute_force", w.stats.bruteForceSeconds + w.boundary.bruteForceSeconds},
        {"convolution", w.stats.convolutionSeconds + w.boundary.convolutionSeconds},
        {"total", seconds}}}};
  for (const ArmSegment& seg : arm.segments)
    s["segments"].push_back({{"type", seg.typeName()},
                             {"modules", seg.modules()},
                             {"configurations", static_cast<double>(seg.configurationCount())}});
  if (a.boundary && !brute) s["boundary"]["noise"] = w.boundary.noise;
  if (a.boundary) s["reachable"] = files.reachable;
  if (!a.png.empty()) s["png"] = {a.png, files.logPng};
  if (a.json) return printJson(s);
  std::cout << "workspace of " << arm.describe() << "\non " << grid.describe() << " by " << a.method
            << " in " << seconds << " s -> " << a.out << "\nmass " << w.density.mass() << " of "
            << countText(w.stats.configurations) << " configurations ("
            << countText(w.stats.dropped) << " dropped), " << w.reachable << " reachable samples ("
            << toString(w.reachMode) << ")\n";
  if (!a.png.empty()) std::cout << "slices: " << a.png << ", " << files.logPng << "\n";
  return 0;
}

}  // namespace

void addWorkspaceCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<WorkspaceArgs>();
  CLI::App* cmd = command(
      app, action, "workspace",
      "Workspace density of a discretely actuated arm (configurations per unit volume of\n"
      "SE(2), mass = the number of configurations): each segment by brute force, the whole\n"
      "arm by convolution on G_N (or --method brute). Writes (N, ny, nx) float32 .npy on a grid\n"
      "centred on the base (cell (nx/2, ny/2) at the origin); --json states the grid.",
      a, runWorkspace);
  a->arm.add(cmd);
  cmd->add_option("--cell", a->cell, "cell size in metres (0: the arm's reach / 62)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "a cell size in metres (0: automatic)"));
  cmd->add_option("--orientations", a->orientations,
                  "N (0: the common stop count of revolute arms, else 10)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--method", a->method, "convolve (segments by brute force) or brute (whole arm)")
      ->capture_default_str()
      ->check(CLI::IsMember({"convolve", "brute"}));
  cmd->add_flag("--boundary", a->boundary,
                "also compute the reachable set by the paper's boundary mode (writes "
                "W-reachable.npy beside W.npy; the PNG contour follows it)");
  cmd->add_option("--pad", a->options.fourier.padding,
                  "zero-padding factor of the FFT frame (>= 2)")
      ->capture_default_str()
      ->check(finiteIn(2, 16, false, "a padding factor"));
  cmd->add_option("-o,--output", a->out, "output .npy (float32)")->required();
  addForceFlag(cmd);
  cmd->add_option("--png", a->png, "PNG slices, linear scale; the log scale goes to *-log.png");
  cmd->add_flag("--json", a->json, "print a one-line JSON summary");
}

}  // namespace dmg::cli
