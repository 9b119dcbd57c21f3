// dmg cspace | query | render | export: the SE(2) overlap grid (dmg/cspace/cspace.hpp) for
// people who do not write C++; query, render and export are dmg/io/cspace_export.hpp's.

#include "cli_support.hpp"
#include "dmg/io/cspace_export.hpp"
#include "dmg/io/map_problem.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/world.hpp"

namespace dmg::cli {
namespace {

/// --problem, or --map with --robot: what every grid is built from.
struct Inputs {
  std::string problem, map, robot;
  bool unknownFree = false;

  void add(CLI::App* cmd) {
    auto* p =
        cmd->add_option("--problem", problem, "OMPL.app-style problem .cfg (world, robot, bounds)");
    auto* m = cmd->add_option("--map", map, "world: ROS map .yaml, polygon .yaml or .dae");
    auto* r = cmd->add_option("--robot", robot, "robot: .yaml (polygon, circle, ellipse) or .dae");
    p->excludes(m)->excludes(r);
    m->needs(r);
    r->needs(m);
    cmd->add_flag("--unknown-free", unknownFree,
                  "ROS maps: unknown cells are free (default: obstacles)");
  }
  bool given() const { return !problem.empty() || !map.empty(); }
  /// World, robot and bounds (a map's extent when there is no problem).
  Problem load() const {
    WorldOptions wo;
    wo.unknownIsObstacle = !unknownFree;
    return problem.empty() ? problemFromMap(map, robot, wo) : loadProblem(problem, wo);
  }
};

/// The options of the four commands (a grid built, or a grid file read).
struct CspaceArgs {
  Inputs inputs;
  CspaceOptions o;  // the defaults are the library's
  std::string out, rim, method = "rotate", grid, states;
  double memoryGiB = 0, theta = 0, epsilon = 0.03;
  int zoom = 2;
  bool noOverlap = false, classes = false, json = false;
};

int runCspace(const CspaceArgs& a) {
  const auto start = Clock::now();
  for (const std::string& in : {a.inputs.problem, a.inputs.map, a.inputs.robot}) readsFile(in);
  checkWritable(a.out, OutputKind::Grid, "output grid");
  const Problem in = a.inputs.load();
  CspaceOptions o = a.o;
  o.method = parseOverlapMethod(a.method);
  const std::vector<double> rim = a.rim.empty()
                                      ? std::vector<double>{o.rimValue, o.rimScale}
                                      : parseNumbers(a.rim, 2, "--rim", "V,k (e.g. 10,1.1)");
  o.rimValue = rim[0], o.rimScale = rim[1];
  o.storeOverlap = !a.noOverlap;
  o.memoryLimit = memoryLimitFromGiB(a.memoryGiB);
  const MemoryEstimate need = estimateCspaceMemory(in.world, in.robot, in.bounds, o);
  const GridSpec spec = cspaceGrid(in.bounds, o);
  if (!a.json)
    std::cerr << "building " << spec.describe() << " (" << toString(o.method) << "), needs "
              << need.total() / 1048576.0 << " MiB\n";
  const auto buildStart = Clock::now();
  const OverlapGrid grid = buildOverlapGrid(in.world, in.robot, in.bounds, o);
  const double buildSeconds = secondsSince(buildStart);
  saveOverlapGrid(a.out, grid);
  const auto f = grid.classFractions();
  const CspaceBuildInfo& info = grid.info();
  const nlohmann::json s = {
      {"command", "cspace"},
      {"output", a.out},
      {"method", toString(info.method)},
      {"nphi", info.nphi},
      {"grid",
       {{"nx", spec.nx},
        {"ny", spec.ny},
        {"orientations", spec.orientations},
        {"cell", spec.cell},
        {"origin", {spec.originX, spec.originY}}}},
      {"margin", info.margin},
      {"displacement", info.displacement},
      {"dilation", info.dilation},
      // What was read, so that a user can compare it with what the file should hold.
      {"world",
       {{"polygons", in.world.obstacles.size()},
        {"area", area(in.world.obstacles)},
        {"source", in.world.source}}},
      {"robot",
       {{"area", info.robotArea},
        {"max_radius", info.robotMaxRadius},
        {"source", in.robot.source}}},
      {"classes", {{"free", f[0]}, {"band", f[1]}, {"collision", f[2]}}},
      {"memory_bytes", need.total()},
      {"build_seconds", buildSeconds},
      {"total_seconds", secondsSince(start)}};
  if (a.json) return printJson(s);
  std::cout << "C-space grid " << spec.describe() << " by " << toString(info.method) << " in "
            << buildSeconds << " s -> " << a.out << "\nworld: " << in.world.obstacles.size()
            << " polygons, " << area(in.world.obstacles) << " m^2 of obstacles, from "
            << in.world.source << "\nclasses: free " << 100 * f[0] << "%, band " << 100 * f[1]
            << "%, collision " << 100 * f[2] << "% (margin " << info.margin << " m)\n";
  const GridSpec planning = cspaceGrid(in.bounds, planningGridOptions());
  if (spec != planning)  // so that nobody wonders why plan builds another
    std::cout << "dmg plan --grid " << a.out << " uses this grid as it is; plan's own default is "
              << planning.describe() << ", classes only\n";
  return 0;
}

int runQuery(const CspaceArgs& a) {
  readsFile(a.grid);
  readsFile(a.states);
  if (!a.out.empty()) checkWritable(a.out, OutputKind::Csv, "output");
  const OverlapGrid grid = loadOverlapGrid(a.grid);
  if (a.json && a.out.empty())
    throw std::invalid_argument("--json needs -o: stdout carries the summary");
  std::array<std::size_t, 4> n;
  const std::string csv = queryStatesCsv(grid, a.states, n);
  if (a.out.empty())
    std::cout << csv;
  else  // whole or not at all, like every file dmg writes
    detail::writeOutput(a.out, OutputKind::Csv, "output", [&](std::ostream& file) { file << csv; });
  if (a.json)
    printJson({{"command", "query"},
               {"grid", a.grid},
               {"output", a.out},
               {"states", n[0] + n[1] + n[2] + n[3]},
               {"free", n[0]},
               {"band", n[1]},
               {"collision", n[2]},
               {"out_of_bounds", n[3]}});
  return 0;
}

int runRender(const CspaceArgs& a) {
  for (const std::string& in : {a.grid, a.inputs.problem, a.inputs.map, a.inputs.robot})
    readsFile(in);
  checkWritable(a.out, OutputKind::Png, "output");
  PolygonSet obstacles;
  ExpectedInputs expected;  // with inputs given, a grid built for other ones is refused
  if (a.inputs.given()) {
    const Problem in = a.inputs.load();
    expected = {true, geometryDigest(in.world.obstacles), geometryDigest(in.robot.shape)};
    obstacles = in.world.obstacles;
  }
  const OverlapGrid grid = loadOverlapGrid(a.grid, expected);
  const int j = nearestSlice(grid.spec(), a.theta);
  const RgbImage image = cspaceSliceImage(grid, j, a.epsilon, a.zoom, obstacles);
  writePng(a.out, image);
  if (a.json)
    return printJson({{"command", "render"},
                      {"grid", a.grid},
                      {"output", a.out},
                      {"slice", j},
                      {"theta", grid.spec().theta(j)},
                      {"epsilon", a.epsilon},
                      {"width", image.width},
                      {"height", image.height}});
  std::cout << "slice θ = " << grid.spec().theta(j) << " (j = " << j << ") -> " << a.out << "\n";
  return 0;
}

int runExport(const CspaceArgs& a) {
  readsFile(a.grid);  // the grid is memory-mapped: never written while it is read
  checkWritable(a.out, OutputKind::Npy, "output");
  const OverlapGrid grid = loadOverlapGrid(a.grid);
  const GridSpec& g = grid.spec();
  const std::vector<std::size_t> shape{static_cast<std::size_t>(g.orientations),
                                       static_cast<std::size_t>(g.ny),
                                       static_cast<std::size_t>(g.nx)};
  const bool classes = a.classes || !grid.hasOverlap();
  writeNpy(a.out, shape, classes ? classValues(grid).data() : grid.overlapData());
  if (a.json)
    return printJson({{"command", "export"},
                      {"grid", a.grid},
                      {"output", a.out},
                      {"values", classes ? "classes" : "overlap"},
                      {"shape", shape}});
  std::cout << (classes ? "classes (0 free, 1 band, 2 collision) -> " : "overlap c -> ") << a.out
            << "\n";
  return 0;
}

}  // namespace

void addCspaceCommands(CLI::App& app, Action& action) {
  auto c = std::make_shared<CspaceArgs>();
  CLI::App* cmd = command(
      app, action, "cspace",
      "Precompute the overlap c(x, y, θ) of a robot with a map's obstacles on an SE(2) grid\n"
      "(Kyatkin & Chirikjian eq. 1) and the free / band / collision class of every sample.\n"
      "The default here (the longer side / 512, 72 orientations, with c) is for looking at\n"
      "C-space; `dmg plan` builds its own by default (the longer side / 1024, 144\n"
      "orientations, classes only: --cell <side/1024> --orientations 144 --no-overlap).\n"
      "`plan --grid FILE` uses any grid of the same map and robot that covers its volume.",
      c, runCspace);
  c->inputs.add(cmd);
  cmd->add_option("--cell", c->o.cell, "cell size h in metres (0: the longer side / 512)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "a cell size in metres (0: automatic)"));
  cmd->add_option("--orientations", c->o.orientations, "N, orientations")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--method", c->method, "dmg (paper), rotate (Kavraki 1995), direct (sum)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dmg", "rotate", "direct"}));
  cmd->add_option("--nphi", c->o.nphi, "dmg: polar angles per rotation step (0: automatic)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--rim", c->rim,
                  "rim weighting V,k: weight V between the robot and its copy scaled by 1/k");
  cmd->add_option("--margin", c->o.margin, "band margin in metres (0: the worst-case displacement)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "a margin in metres"));
  cmd->add_option("--memory-limit", c->memoryGiB, "GiB the build may use (0: 80% of available)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e6, false, "GiB (0: 80% of available)"));
  cmd->add_flag("--no-overlap", c->noOverlap, "store only the 2-bit classes, not c");
  cmd->add_option("-o,--output", c->out, "grid file to write")->required();
  addForceFlag(cmd);
  cmd->add_flag("--json", c->json, "print a one-line JSON summary");

  // query, render, export: a grid file, -o and --json.
  auto gridCommand = [&](const char* name, const char* help, auto run, const char* output) {
    auto g = std::make_shared<CspaceArgs>();
    CLI::App* sub = command(app, action, name, help, g, +run);
    sub->add_option("grid", g->grid, "grid file")->required();
    const bool query = run == runQuery;  // to stdout without -o, which its --json then needs
    sub->add_option("-o,--output", g->out, output)->required(!query);
    addForceFlag(sub);
    sub->add_flag("--json", g->json,
                  query ? "with -o: print a one-line JSON summary (class counts)"
                        : "print a one-line JSON summary");
    return std::make_pair(sub, g);
  };
  auto [query, q] =
      gridCommand("query", "Look states up in a grid: lines x,y,theta -> x,y,theta,overlap,class",
                  runQuery, "output CSV (default: stdout)");
  query->add_option("--states", q->states, "CSV of x,y,theta lines")->required();
  auto [render, r] = gridCommand(
      "render",
      "PNG of one orientation slice with a legend: C-obstacle grey levels, contour c = ε,\n"
      "band; a grid without c (--no-overlap) is drawn by its classes",
      runRender, "PNG to write");
  r->inputs.add(render);
  render->add_option("--theta", r->theta, "orientation in radians (nearest slice)")
      ->capture_default_str()
      ->check(finiteIn(-1e6, 1e6, false, "an angle in radians"));
  render->add_option("--epsilon", r->epsilon, "contour level ε of c")
      ->capture_default_str()
      ->check(finiteIn(0, 1, false, "a level"));
  render->add_option("--zoom", r->zoom, "pixels per cell")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  auto [exportCmd, e] = gridCommand(
      "export", "Write a grid's overlap values (or classes) as .npy (N, ny, nx) float32", runExport,
      ".npy to write");
  exportCmd->add_flag("--classes", e->classes, "export the classes (0 free, 1 band, 2 collision)");
}

}  // namespace dmg::cli
