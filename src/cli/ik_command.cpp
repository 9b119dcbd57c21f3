// dmg ik --arm ARM.yaml --goal x,y,theta: density-guided inverse kinematics of a discretely
// actuated arm (include/dmg/arm/arm_ik.hpp). Prints the best configurations found among the
// density-guided samples and the beam search, their frames and errors, the time per sample,
// and whether the goal is reachable within the tolerances (exit code 3 when it is not).
//
// The tail densities are cached beside the arm file (defaultTailCachePath) unless --no-cache;
// a damaged or stale cache is rebuilt, never trusted, and an unwritable one only costs time.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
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
#include "dmg/arm/arm_ik.hpp"

namespace dmg::cli {
namespace {

struct IkArgs {
  std::string arm, goal, tolerance = "0.05,0.1", cache;
  std::vector<int> split;
  int samples = 100, top = 5, orientations = 0;
  double cell = 0;
  std::uint64_t seed = 1;
  bool noCache = false, json = false;
};

/// `count` comma-separated finite numbers, or an error naming the option and the form.
std::vector<double> parseNumbers(const std::string& text, std::size_t count, const std::string& option,
                                 const std::string& form) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string part;
  auto fail = [&] {
    throw std::invalid_argument(option + ": expected " + form + ", got '" + text + "'");
  };
  while (std::getline(in, part, ',')) {
    const char* begin = part.c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0' || !std::isfinite(v)) fail();
    out.push_back(v);
  }
  if (out.size() != count || (!text.empty() && text.back() == ',')) fail();
  return out;
}

std::string statesText(const std::vector<int>& s) {
  std::string t;
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? "," : "") + std::to_string(s[i]);
  return t;
}

int runIk(const IkArgs& args) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const std::vector<double> g = parseNumbers(args.goal, 3, "--goal", "x,y,theta (three finite numbers; theta in radians)");
  const std::vector<double> tol = parseNumbers(args.tolerance, 2, "--tolerance", "POS,ANG (metres, radians)");
  if (tol[0] < 0 || tol[1] < 0)
    throw std::invalid_argument("--tolerance: expected non-negative POS,ANG, got '" + args.tolerance + "'");
  const Pose2 goal{g[0], g[1], g[2]};

  const Arm arm = loadArmWithSplit(args.arm, args.split);  // --split before the segments exist
  std::string cacheBase = args.arm;
  if (!args.split.empty()) {
    cacheBase += ".split";
    for (int p : args.split) cacheBase += "-" + std::to_string(p);
  }
  for (std::size_t i = 0; i < arm.segments.size(); ++i)
    if (arm.segments[i].configurationCount() > kMaxIkSegmentConfigurations) {
      std::ostringstream o;
      o << (args.split.empty() ? args.arm : "--split") << ": segment " << i << " has "
        << static_cast<double>(arm.segments[i].configurationCount())
        << " configurations; each segment is enumerated per sample, so at most 2^24 = 16777216 (split the arm)";
      throw std::invalid_argument(o.str());
    }

  IkOptions options;
  options.cell = args.cell;
  options.orientations = args.orientations;
  if (!args.noCache)
    options.cachePath = args.cache.empty() ? defaultTailCachePath(cacheBase, args.cell, args.orientations) : args.cache;
  const DensityIkSampler ik = [&] {
    try {
      return DensityIkSampler(arm, options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--cell/--orientations: ") + e.what());
    }
  }();

  // Candidates: the density-guided samples and the beam search, best first, each once.
  std::mt19937_64 rng(args.seed);
  std::vector<IkSample> found;
  const auto t0 = Clock::now();
  for (int k = 0; k < args.samples; ++k) found.push_back(ik.sample(goal, rng));
  const double sampleSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto t1 = Clock::now();
  const std::vector<IkSample> beam = ik.best(goal, args.top);
  const double beamSeconds = std::chrono::duration<double>(Clock::now() - t1).count();
  found.insert(found.end(), beam.begin(), beam.end());
  const double w = ik.orientationWeight();
  std::stable_sort(found.begin(), found.end(), [&](const IkSample& a, const IkSample& b) {
    return a.positionError + w * a.orientationError < b.positionError + w * b.orientationError;
  });
  std::vector<IkSample> results;
  for (const IkSample& s : found) {
    bool seen = false;
    for (const IkSample& r : results) seen = seen || r.states == s.states;
    if (!seen) results.push_back(s);
    if (static_cast<int>(results.size()) == args.top) break;
  }
  const bool reachable = ik.reachable(goal, tol[0], tol[1]);
  const double perSample = args.samples > 0 ? sampleSeconds / args.samples : 0;
  const double total = std::chrono::duration<double>(Clock::now() - start).count();

  if (args.json) {
    nlohmann::json j;
    j["command"] = "ik";
    j["arm"] = arm.name;
    j["goal"] = {goal.x, goal.y, goal.theta};
    j["reachable"] = reachable;
    j["tolerance"] = {{"position", tol[0]}, {"orientation", tol[1]}};
    j["orientation_weight"] = w;
    j["samples"] = args.samples;
    j["results"] = nlohmann::json::array();
    for (const IkSample& s : results)
      j["results"].push_back({{"states", s.states},
                              {"frame", {s.frame.x, s.frame.y, s.frame.theta}},
                              {"position_error", s.positionError},
                              {"orientation_error", s.orientationError}});
    j["seconds"] = {{"tails", ik.tailSeconds()}, {"per_sample", perSample}, {"beam", beamSeconds}, {"total", total}};
    j["cache"] = {{"path", options.cachePath}, {"loaded", ik.loadedFromCache()}, {"status", ik.cacheStatus()}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "ik for " << arm.describe() << "\ngoal (" << goal.x << ", " << goal.y << ", " << goal.theta << ")\n";
    if (options.cachePath.empty())
      std::cout << "tails computed in " << ik.tailSeconds() << " s (no cache)\n";
    else
      std::cout << "tails " << (ik.loadedFromCache() ? "loaded from " : "computed in " + std::to_string(ik.tailSeconds()) + " s, cached in ")
                << options.cachePath << "\n";
    if (!ik.cacheStatus().empty()) std::cout << "cache: " << ik.cacheStatus() << "\n";
    std::cout << "  #  position error  orientation error  frame (x, y, theta)             states\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const IkSample& s = results[i];
      char line[160];
      std::snprintf(line, sizeof line, "%3zu  %14.6f  %17.6f  (%8.5f, %8.5f, %8.5f)  ", i + 1, s.positionError,
                    s.orientationError, s.frame.x, s.frame.y, s.frame.theta);
      std::cout << line << statesText(s.states) << "\n";
    }
    std::cout << args.samples << " samples, " << perSample * 1e3 << " ms per sample; beam search best(" << args.top
              << ") " << beamSeconds * 1e3 << " ms\n";
    if (reachable)
      std::cout << "reachable within " << tol[0] << " m and " << tol[1] << " rad\n";
    else
      std::cout << "unreachable: no configuration of the arm comes within " << tol[0] << " m and " << tol[1]
                << " rad of the goal (best effort above)\n";
  }
  return reachable ? 0 : 3;
}

}  // namespace

void addIkCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<IkArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ik",
      "Inverse kinematics of a discretely actuated arm by workspace densities (Ebert-Uphoff &\n"
      "Chirikjian 1996): segments chosen base first in proportion to the density of the rest of\n"
      "the arm at the frame still to reach, the last one solved exactly. Exit code 3 when the\n"
      "goal is unreachable within --tolerance.");
  cmd->add_option("--arm", args->arm, "arm YAML (schema: include/dmg/arm/arm.hpp)")->required();
  cmd->add_option("--goal", args->goal, "goal frame x,y,theta (metres, radians; --goal=-1,0,0 for negatives)")
      ->required();
  cmd->add_option("--samples", args->samples, "density-guided samples to draw")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--top", args->top, "configurations to print (and beam width)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--tolerance", args->tolerance, "POS,ANG: reachable within these (metres, radians)")
      ->capture_default_str();
  cmd->add_option("--split", args->split, "module counts of the segments, base first, e.g. 6,6 (overrides the file's)")
      ->delimiter(',');
  cmd->add_option("--cell", args->cell, "tail-density cell in metres (0: each tail's reach / 62)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "a cell size in metres, 0 (automatic) to 1e6"));
  cmd->add_option("--orientations", args->orientations, "tail-density N (0: the common stop count of revolute arms, else 10)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--seed", args->seed, "random seed of the samples")->capture_default_str();
  cmd->add_option("--cache", args->cache, "tail cache file (default: beside the arm file)");
  cmd->add_flag("--no-cache", args->noCache, "neither read nor write a tail cache");
  cmd->add_flag("--json", args->json, "print a one-line JSON summary");
  cmd->callback([args, &action] { action = [args] { return runIk(*args); }; });
}

}  // namespace dmg::cli
