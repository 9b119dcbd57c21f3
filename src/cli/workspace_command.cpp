// dmg workspace --arm ARM.yaml -o W.npy: the workspace density of a discretely actuated arm
// (brute force per segment, convolution on G_N for the whole arm; include/dmg/arm/arm_density.hpp),
// grey-level PNG slices with the workspace boundary, and a JSON summary.
//
// Outputs are written to temporary files beside their targets and renamed at the end, so a
// failing run leaves no partial file; the temporaries are created before any computation,
// so an unwritable path fails at once instead of after minutes of work.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm_split.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_density.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/arm/workspace.hpp"

namespace dmg::cli {
namespace {

struct WorkspaceArgs {
  std::string arm, out, png;
  std::vector<int> split;
  double cell = 0;
  int orientations = 0;
  double padding = 3;
  std::string method = "convolve";
  bool boundary = false;
  bool json = false;
};

/// Output files written under temporary names and renamed into place by commit(); removed
/// on destruction otherwise.
class AtomicOutputs {
 public:
  ~AtomicOutputs() {
    for (const auto& f : files_) std::remove(f.temp.c_str());
  }
  /// Reserves `path`: creates its temporary now, so an unwritable path fails before work.
  std::string add(const std::string& path) {
    const std::string temp = path + ".part" + std::to_string(::getpid());
    if (!std::ofstream(temp, std::ios::binary))
      throw std::runtime_error(path + ": cannot open for writing");
    files_.push_back({path, temp});
    return temp;
  }
  void commit() {
    for (const auto& f : files_) {
      std::error_code ec;
      std::filesystem::rename(f.temp, f.path, ec);
      if (ec) throw std::runtime_error(f.path + ": cannot write: " + ec.message());
    }
    files_.clear();
  }

 private:
  struct File {
    std::string path, temp;
  };
  std::vector<File> files_;
};

/// "W.png" → "W-log.png" (the suffix goes before the extension, or at the end).
std::string withSuffix(const std::string& path, const std::string& suffix) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot == slash + 1)
    return path + suffix;
  return path.substr(0, dot) + suffix + path.substr(dot);
}

/// Grey slices (tiled, θ_0 first) with the boundary of `reach` (cells of the set with a
/// 4-neighbour outside it) in red.
RgbImage slicesWithContour(const Field<float>& w, const Field<float>& reach, GreyScale scale) {
  const GridSpec& g = w.spec();
  const int zoom = g.nx < 200 ? 2 : 1;
  float maxValue = 0;  // one scale for every slice, so slices compare
  for (float v : w.values()) maxValue = std::max(maxValue, v);
  std::vector<RgbImage> tiles;
  for (int j = 0; j < g.orientations; ++j) {
    RgbImage im = sliceImage(w, j, scale, maxValue, zoom);
    auto in = [&](int ix, int iy) {
      return ix >= 0 && iy >= 0 && ix < g.nx && iy < g.ny && reach(ix, iy, j) > 0;
    };
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        if (!in(ix, iy) || (in(ix - 1, iy) && in(ix + 1, iy) && in(ix, iy - 1) && in(ix, iy + 1)))
          continue;
        const int top = (g.ny - 1 - iy) * zoom;  // as sliceImage: y up
        for (int dy = 0; dy < zoom; ++dy)
          for (int dx = 0; dx < zoom; ++dx) im.set(ix * zoom + dx, top + dy, 220, 0, 0);
      }
    tiles.push_back(std::move(im));
  }
  return tileImages(tiles, g.orientations <= 10 ? 5 : 10);
}

std::string countText(long double n) {
  std::ostringstream o;
  o.precision(n < 1e15L ? 15 : 6);
  o << static_cast<double>(n);
  return o.str();
}

int runWorkspace(const WorkspaceArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const Arm arm = loadArmWithSplit(args.arm, args.split);  // --split before the segments exist
  const GridSpec grid = [&] {
    try {
      return reachGrid(arm, args.cell, args.orientations);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--cell/--orientations: ") + e.what());
    }
  }();
  const bool brute = args.method == "brute";
  ArmSegment joined = arm.segments.front();
  if (brute) {
    try {
      joined = joinedSegment(arm);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--method brute: " + args.arm + ": " + e.what());
    }
    if (!joined.bruteForceFeasible())
      throw std::invalid_argument(
          "--method brute: " + args.arm + ": the whole arm has " +
          std::to_string(joined.statesPerModule()) + "^" + std::to_string(joined.modules()) +
          " = " + countText(joined.configurationCount()) +
          " configurations, more than the brute-force limit 2^32 = 4294967296; use "
          "--method convolve");
  }

  // Reserve every output before computing.
  AtomicOutputs outputs;
  const std::string npyTemp = outputs.add(args.out);
  const std::string reachPath = withSuffix(args.out, "-reachable");
  const std::string reachTemp = args.boundary ? outputs.add(reachPath) : "";
  const std::string logPng = args.png.empty() ? "" : withSuffix(args.png, "-log");
  const std::string pngTemp = args.png.empty() ? "" : outputs.add(args.png);
  const std::string logTemp = args.png.empty() ? "" : outputs.add(logPng);

  ArmDensityOptions options;
  options.fourier.padding = args.padding;
  ArmDensityStats stats;
  ArmDensityStats boundaryStats;
  Field<float> density, reach;
  std::string boundaryMode;
  if (brute) {
    BinningStats bs;
    const auto t0 = std::chrono::steady_clock::now();
    density = bruteForceDensity<float>(joined, grid, 0, &bs);
    stats.bruteForceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.configurations = bs.configurations;
    stats.dropped = bs.dropped;
    stats.bruteForceSegments = 1;
    reach = supportIndicator(density);  // exact: brute force has no noise
    boundaryMode = "support";
  } else {
    density = armDensity<float>(arm, grid, options, &stats);
    if (args.boundary) {
      reach = armReachableSet<float>(arm, grid, options, &boundaryStats);
      boundaryMode = "boundary";
    } else {  // the density's support above the boundary mode's noise threshold
      float maxValue = 0;
      for (float v : density.values()) maxValue = std::max(maxValue, v);
      reach = Field<float>(grid);
      for (std::size_t i = 0; i < density.size(); ++i)
        reach.data()[i] = density.data()[i] > options.boundaryThreshold * maxValue ? 1.0f : 0.0f;
      boundaryMode = "threshold";
    }
  }

  writeFieldNpy(npyTemp, density);
  if (args.boundary) writeFieldNpy(reachTemp, reach);
  if (!args.png.empty()) {
    writePng(pngTemp, slicesWithContour(density, reach, GreyScale::Linear));
    writePng(logTemp, slicesWithContour(density, reach, GreyScale::Log));
  }
  outputs.commit();

  std::size_t reachable = 0;
  for (float v : reach.values()) reachable += v > 0;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json summary;
  summary["command"] = "workspace";
  summary["arm"] = arm.name;
  summary["method"] = args.method;
  summary["grid"] = {{"cell", grid.cell}, {"N", grid.orientations}, {"nx", grid.nx},
                     {"ny", grid.ny},     {"originX", grid.originX}, {"originY", grid.originY}};
  for (const ArmSegment& s : arm.segments)
    summary["segments"].push_back({{"type", s.typeName()},
                                   {"modules", s.modules()},
                                   {"configurations", static_cast<double>(s.configurationCount())}});
  summary["mass"] = density.mass();
  summary["configurations"] = static_cast<double>(stats.configurations);
  summary["dropped"] = static_cast<double>(stats.dropped);
  summary["convolutions"] = stats.convolutions;
  summary["padding"] = brute ? nlohmann::json(nullptr) : nlohmann::json(args.padding);
  summary["boundary"] = {{"mode", boundaryMode},
                         {"threshold", brute ? 0.0 : options.boundaryThreshold},
                         {"reachable_samples", reachable}};
  if (args.boundary && !brute) summary["boundary"]["noise"] = boundaryStats.noise;
  summary["time"] = seconds;
  summary["seconds"] = {{"brute_force", stats.bruteForceSeconds + boundaryStats.bruteForceSeconds},
                        {"convolution", stats.convolutionSeconds + boundaryStats.convolutionSeconds},
                        {"total", seconds}};
  summary["output"] = args.out;
  if (args.boundary) summary["reachable"] = reachPath;
  if (!args.png.empty()) summary["png"] = {args.png, logPng};
  if (args.json) {
    std::cout << summary.dump() << "\n";
  } else {
    std::cout << "workspace of " << arm.describe() << "\non " << grid.describe() << " by "
              << args.method << " in " << seconds << " s -> " << args.out << "\n"
              << "mass " << density.mass() << " of " << countText(stats.configurations)
              << " configurations (" << countText(stats.dropped) << " dropped), " << reachable
              << " reachable samples (" << boundaryMode << ")\n";
    if (!args.png.empty()) std::cout << "slices: " << args.png << ", " << logPng << "\n";
  }
  return 0;
}

}  // namespace

void addWorkspaceCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<WorkspaceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "workspace",
      "Workspace density of a discretely actuated arm (configurations per unit volume of\n"
      "SE(2), mass = the number of configurations): each segment by brute force, the whole\n"
      "arm by convolution on G_N (or --method brute). Writes (N, ny, nx) float32 .npy on a grid\n"
      "centred on the base (cell (nx/2, ny/2) at the origin); --json states the grid.");
  cmd->add_option("--arm", args->arm, "arm YAML (schema: include/dmg/arm/arm.hpp)")->required();
  cmd->add_option("--split", args->split,
                  "module counts of the segments, base first, e.g. 6,6 (overrides the file's)")
      ->delimiter(',');
  cmd->add_option("--cell", args->cell, "cell size in metres (0: the arm's reach / 62)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "a cell size in metres, 0 (automatic) to 1e6"));
  cmd->add_option("--orientations", args->orientations,
                  "N (0: the common stop count of revolute arms, else 10)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--method", args->method, "convolve (segments by brute force) or brute (whole arm)")
      ->capture_default_str()
      ->check(CLI::IsMember({"convolve", "brute"}));
  cmd->add_flag("--boundary", args->boundary,
                "also compute the reachable set by the paper's boundary mode (writes "
                "W-reachable.npy beside W.npy; the PNG contour follows it)");
  cmd->add_option("--pad", args->padding, "zero-padding factor of the FFT frame (>= 2)")
      ->capture_default_str()
      ->check(finiteIn(2, 16, false, "a padding factor from 2 to 16"));
  cmd->add_option("-o,--output", args->out, "output .npy (float32)")->required();
  cmd->add_option("--png", args->png, "PNG slices, linear scale; the log scale goes to *-log.png");
  cmd->add_flag("--json", args->json, "print a one-line JSON summary");
  cmd->callback([args, &action] { action = [args] { return runWorkspace(*args); }; });
}

}  // namespace dmg::cli
