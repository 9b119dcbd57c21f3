// dmg ik --arm ARM.yaml --goal x,y,theta: density-guided inverse kinematics of a discretely
// actuated arm (dmg/arm/ik_search.hpp): the best configurations found, their frames and
// errors, the time per sample, and whether the goal is reachable within the tolerances (exit
// code 3 when it is not). The tail densities are cached beside the arm file unless --no-cache
// (arm_ik.hpp: a damaged or stale cache is rebuilt, an unwritable one only costs time).

#include "cli_support.hpp"
#include "dmg/arm/ik_search.hpp"
#include "dmg/core/number_list.hpp"

namespace dmg::cli {
namespace {

struct IkArgs {
  ArmArgs arm;
  IkOptions options;  // the tail grid from the command line, the rest the library's defaults
  std::string goal, tolerance = "0.05,0.1", cache;
  int samples = 100, top = 5;
  std::uint64_t seed = 1;
  bool noCache = false, json = false;
};

int runIk(const IkArgs& a) {
  const auto start = Clock::now();
  const Pose2 goal = parsePose(a.goal, "--goal");  // as plan-arm's: θ + 2πk is the same frame
  const PoseTolerance tol = parsePoseTolerance(a.tolerance, "--tolerance");
  readsFile(a.arm.path);
  const Arm arm = a.arm.load();
  IkOptions options = a.options;
  if (!a.noCache)
    options.cachePath = a.cache.empty() ? defaultTailCachePath(a.arm.path, options.cell,
                                                               options.orientations, a.arm.split)
                                        : a.cache;
  detail::checkCachePath(options.cachePath, OutputKind::TailCache,
                         "tail cache");  // never rebuilt over a user's file
  const DensityIkSampler ik =
      naming(a.arm.path, [&] { return DensityIkSampler(arm, options); });  // names the file
  const IkSearch found = searchIk(ik, goal, a.samples, a.top, a.seed);
  const bool reachable = ik.reachable(goal, tol.position, tol.orientation);
  const double perSample = a.samples > 0 ? found.sampleSeconds / a.samples : 0;
  if (a.json) {
    nlohmann::json j = {
        {"command", "ik"},
        {"arm", arm.name},
        {"goal", {goal.x, goal.y, goal.theta}},
        {"reachable", reachable},
        {"tolerance", {{"position", tol.position}, {"orientation", tol.orientation}}},
        {"samples", a.samples},
        {"orientation_weight", ik.orientationWeight()},
        {"results", nlohmann::json::array()},
        {"seconds",
         {{"tails", ik.tailSeconds()},
          {"per_sample", perSample},
          {"beam", found.beamSeconds},
          {"total", secondsSince(start)}}},
        {"cache",
         {{"path", options.cachePath},
          {"loaded", ik.loadedFromCache()},
          {"status", ik.cacheStatus()}}}};
    for (const IkSample& s : found.results)
      j["results"].push_back({{"states", s.states},
                              {"frame", {s.frame.x, s.frame.y, s.frame.theta}},
                              {"position_error", s.positionError},
                              {"orientation_error", s.orientationError}});
    return printJson(j, reachable ? 0 : 3);
  }
  std::cout << "ik for " << arm.describe() << "\ngoal (" << shortestNumber(goal.x) << ", "
            << shortestNumber(goal.y) << ", " << shortestNumber(goal.theta) << ")\n";
  if (options.cachePath.empty())
    std::cout << "tails computed in " << ik.tailSeconds() << " s (no cache)\n";
  else
    std::cout << "tails "
              << (ik.loadedFromCache()
                      ? "loaded from "
                      : "computed in " + std::to_string(ik.tailSeconds()) + " s, cached in ")
              << options.cachePath << "\n";
  if (!ik.cacheStatus().empty()) std::cout << "cache: " << ik.cacheStatus() << "\n";
  std::cout << found.table() << a.samples << " samples, " << perSample * 1e3
            << " ms per sample; beam search best(" << a.top << ") " << found.beamSeconds * 1e3
            << " ms\n";
  std::cout << (reachable ? "reachable within "
                          : "unreachable: no configuration of the arm comes within ")
            << tol.position << " m and " << tol.orientation
            << (reachable ? " rad\n" : " rad of the goal (best effort above)\n");
  return reachable ? 0 : 3;
}

}  // namespace

void addIkCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<IkArgs>();
  CLI::App* cmd = command(
      app, action, "ik",
      "Inverse kinematics of a discretely actuated arm by workspace densities (Ebert-Uphoff &\n"
      "Chirikjian 1996): segments chosen base first in proportion to the density of the rest of\n"
      "the arm at the frame still to reach, the last one solved exactly. Exit code 3 when the\n"
      "goal is unreachable within --tolerance.",
      a, runIk);
  a->arm.add(cmd);
  cmd->add_option("--goal", a->goal,
                  "goal frame x,y,theta (metres, radians; --goal=-1,0,0 for negatives)")
      ->required();
  cmd->add_option("--samples", a->samples, "density-guided samples to draw")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--top", a->top, "configurations to print (and beam width)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--tolerance", a->tolerance, "POS,ANG: reachable within these (metres, radians)")
      ->capture_default_str();
  cmd->add_option("--cell", a->options.cell,
                  "tail-density cell in metres (0: each tail's reach / 62)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "a cell size in metres (0: automatic)"));
  cmd->add_option("--orientations", a->options.orientations,
                  "tail-density N (0: the common stop count of revolute arms, else 10)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--seed", a->seed, "random seed of the samples")->capture_default_str();
  cmd->add_option("--cache", a->cache, "tail cache file (default: beside the arm file)");
  cmd->add_flag("--no-cache", a->noCache, "neither read nor write a tail cache");
  addForceFlag(cmd);
  cmd->add_flag("--json", a->json, "print a one-line JSON summary");
}

}  // namespace dmg::cli
