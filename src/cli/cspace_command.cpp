// dmg cspace | query | render | export: the SE(2) overlap grid for people who do not write C++.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli_support.hpp"
#include "commands.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/io/world.hpp"

namespace dmg::cli {
namespace {

/// --problem, or --map with --robot: what every grid is built from.
struct Inputs {
  std::string problem, map, robot;
  bool unknownFree = false;

  void add(CLI::App* cmd, bool required) {
    auto* p = cmd->add_option("--problem", problem, "OMPL.app-style problem .cfg (world, robot, bounds)");
    auto* m = cmd->add_option("--map", map, "world: ROS map .yaml, polygon .yaml or .dae");
    auto* r = cmd->add_option("--robot", robot, "robot: .yaml (polygon, circle, ellipse) or .dae");
    p->excludes(m)->excludes(r);
    m->needs(r);
    r->needs(m);
    cmd->add_flag("--unknown-free", unknownFree, "ROS maps: unknown cells are free (default: obstacles)");
    if (required)
      cmd->callback([this] {
        if (problem.empty() && map.empty())
          throw CLI::RequiredError("--problem or --map with --robot");
      });
  }
  bool given() const { return !problem.empty() || !map.empty(); }

  void load(World& world, Robot& robot, Box2& bounds) const {
    WorldOptions wo;
    wo.unknownIsObstacle = !unknownFree;
    if (!problem.empty()) {
      Problem p = loadProblem(problem, wo);
      world = std::move(p.world);
      robot = std::move(p.robot);
      bounds = p.bounds;
    } else {
      world = loadWorld(map, wo);
      robot = loadRobot(this->robot);
      bounds = world.extent;
    }
  }
};

struct CspaceArgs {
  Inputs inputs;
  std::string out, rim, method = "rotate";
  double cell = 0, margin = 0, memoryGiB = 0;
  int orientations = 72, nphi = 0;
  bool noOverlap = false, json = false;
};

void parseRim(const std::string& text, CspaceOptions& o) {
  if (text.empty()) return;
  std::istringstream in(text);
  char comma = 0;
  double v = 0, k = 0;
  if (!(in >> v >> comma >> k) || comma != ',' || !(in >> std::ws).eof())
    throw std::invalid_argument("--rim '" + text + "': expected V,k (e.g. 10,1.1)");
  o.rimValue = v;
  o.rimScale = k;
}

int runCspace(const CspaceArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  checkWritable(a.out, "output grid");
  World world;
  Robot robot;
  Box2 bounds;
  a.inputs.load(world, robot, bounds);
  CspaceOptions o;
  o.cell = a.cell;
  o.orientations = a.orientations;
  o.method = parseOverlapMethod(a.method);
  o.nphi = a.nphi;
  parseRim(a.rim, o);
  o.margin = a.margin;
  o.storeOverlap = !a.noOverlap;
  o.memoryLimit = static_cast<std::size_t>(a.memoryGiB * 1073741824.0);
  const MemoryEstimate need = estimateCspaceMemory(world, robot, bounds, o);
  const GridSpec spec = cspaceGrid(bounds, o);
  if (!a.json)
    std::cerr << "building " << spec.describe() << " (" << toString(o.method) << "), needs "
              << need.total() / 1048576.0 << " MiB\n";
  const auto buildStart = std::chrono::steady_clock::now();
  const OverlapGrid grid = buildOverlapGrid(world, robot, bounds, o);
  const double buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - buildStart).count();
  saveOverlapGrid(a.out, grid);
  const auto fractions = grid.classFractions();
  const CspaceBuildInfo& info = grid.info();
  nlohmann::json s;
  s["command"] = "cspace";
  s["output"] = a.out;
  s["method"] = toString(info.method);
  s["grid"] = {{"nx", spec.nx}, {"ny", spec.ny}, {"orientations", spec.orientations},
               {"cell", spec.cell}, {"origin", {spec.originX, spec.originY}}};
  s["nphi"] = info.nphi;
  s["margin"] = info.margin;
  s["displacement"] = info.displacement;
  s["dilation"] = info.dilation;
  // What was read, so that a user can compare it with what the file should hold.
  s["world"] = {{"polygons", world.obstacles.size()}, {"area", area(world.obstacles)},
                {"source", world.source}};
  s["robot"] = {{"area", info.robotArea}, {"max_radius", info.robotMaxRadius},
                {"source", robot.source}};
  s["classes"] = {{"free", fractions[0]}, {"band", fractions[1]}, {"collision", fractions[2]}};
  s["memory_bytes"] = need.total();
  s["build_seconds"] = buildSeconds;
  s["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    std::cout << s.dump() << "\n";
  } else {
    std::cout << "C-space grid " << spec.describe() << " by " << toString(info.method) << " in "
              << buildSeconds << " s -> " << a.out << "\n"
              << "world: " << world.obstacles.size() << " polygons, " << area(world.obstacles)
              << " m^2 of obstacles, from " << world.source << "\n"
              << "classes: free " << 100 * fractions[0] << "%, band " << 100 * fractions[1]
              << "%, collision " << 100 * fractions[2] << "% (margin " << info.margin << " m)\n";
  }
  return 0;
}

/// Loads a grid; with inputs given, refuses a grid built for other ones.
OverlapGrid openGrid(const std::string& path, const Inputs& inputs, World* worldOut = nullptr) {
  ExpectedInputs expected;
  if (inputs.given()) {
    World world;
    Robot robot;
    Box2 bounds;
    inputs.load(world, robot, bounds);
    expected = {true, geometryDigest(world.obstacles), geometryDigest(robot.shape)};
    if (worldOut) *worldOut = std::move(world);
  }
  return loadOverlapGrid(path, expected);
}

struct QueryArgs {
  std::string grid, states, out;
  bool json = false;
};

int runQuery(const QueryArgs& a) {
  const OverlapGrid grid = loadOverlapGrid(a.grid);
  if (!a.out.empty()) checkWritable(a.out, "output");
  // Answers are collected first, so a malformed line leaves no half-written output file.
  if (a.json && a.out.empty()) throw std::invalid_argument("--json needs -o: stdout carries the summary");
  std::ostringstream out;
  out << "x,y,theta,overlap,class\n";
  std::size_t counts[4] = {0, 0, 0, 0};
  forEachState(a.states, [&](double x, double y, double theta) {
    const CellClass c = grid.classify(x, y, theta);
    ++counts[static_cast<int>(c)];
    out << x << ',' << y << ',' << theta << ',';
    if (grid.hasOverlap()) out << grid.overlap(x, y, theta);
    out << ',' << toString(c) << '\n';
  });
  if (a.out.empty()) {
    std::cout << out.str();
  } else if (!(std::ofstream(a.out) << out.str())) {
    throw std::runtime_error("output '" + a.out + "': write failed");
  }
  if (a.json)
    std::cout << nlohmann::json{{"command", "query"}, {"grid", a.grid}, {"output", a.out},
                                {"states", counts[0] + counts[1] + counts[2] + counts[3]},
                                {"free", counts[0]}, {"band", counts[1]}, {"collision", counts[2]},
                                {"out_of_bounds", counts[3]}}.dump()
              << "\n";
  return 0;
}

struct RenderArgs {
  std::string grid, out;
  Inputs inputs;
  double theta = 0, epsilon = 0.03;
  int zoom = 2;
  bool json = false;
};

/// The paper's Figs. 3–4: C-obstacle grey levels, the contour c = ε (red), the band (amber),
/// the obstacles themselves (blue) when the map is given.
int runRender(const RenderArgs& a) {
  World world;
  const OverlapGrid grid = openGrid(a.grid, a.inputs, &world);
  const GridSpec& g = grid.spec();
  double t = std::fmod(a.theta / kTwoPi * g.orientations, g.orientations);
  if (t < 0) t += g.orientations;
  const int j = static_cast<int>(std::floor(t + 0.5)) % g.orientations;
  std::vector<double> obstacles;
  if (a.inputs.given())
    obstacles = rasterizeCoverage(world.obstacles, PixelFrame{g.nx, g.ny, g.cell, g.originX, g.originY});
  const float* c = grid.hasOverlap() ? grid.overlapData() + g.sliceSize() * j : nullptr;
  auto value = [&](int ix, int iy) { return c ? c[static_cast<std::size_t>(iy) * g.nx + ix] : 0.0f; };
  RgbImage image(g.nx * a.zoom, g.ny * a.zoom);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const CellClass cls = grid.classAt(ix, iy, j);
      double r, gr, b;
      if (c) {
        const double grey = 255 * (1 - 0.8 * std::min(1.0f, value(ix, iy)));
        r = gr = b = grey;
      } else {
        r = gr = b = cls == CellClass::Collision ? 80 : 255;
      }
      if (cls == CellClass::Band) {  // amber tint
        r = 0.5 * r + 0.5 * 255;
        gr = 0.5 * gr + 0.5 * 190;
        b = 0.5 * b + 0.5 * 60;
      }
      if (!obstacles.empty()) {
        // Semi-transparent, so the C-obstacle's grey levels show inside the obstacles too.
        const double o = 0.6 * obstacles[static_cast<std::size_t>(iy) * g.nx + ix];
        r = (1 - o) * r + o * 40;
        gr = (1 - o) * gr + o * 70;
        b = (1 - o) * b + o * 200;
      }
      bool contour = false;
      if (c && value(ix, iy) >= a.epsilon) {
        const int nx[4] = {ix - 1, ix + 1, ix, ix}, ny[4] = {iy, iy, iy - 1, iy + 1};
        for (int k = 0; k < 4; ++k)
          if (nx[k] >= 0 && nx[k] < g.nx && ny[k] >= 0 && ny[k] < g.ny && value(nx[k], ny[k]) < a.epsilon) contour = true;
      }
      if (contour) r = 220, gr = 20, b = 20;
      for (int dy = 0; dy < a.zoom; ++dy)
        for (int dx = 0; dx < a.zoom; ++dx)
          image.set(ix * a.zoom + dx, (g.ny - 1 - iy) * a.zoom + dy, static_cast<std::uint8_t>(r),
                    static_cast<std::uint8_t>(gr), static_cast<std::uint8_t>(b));
    }
  writePng(a.out, image);
  if (a.json)
    std::cout << nlohmann::json{{"command", "render"}, {"grid", a.grid}, {"output", a.out}, {"slice", j},
                                {"theta", g.theta(j)}, {"epsilon", a.epsilon}, {"width", image.width},
                                {"height", image.height}}.dump()
              << "\n";
  else
    std::cout << "slice θ = " << g.theta(j) << " (j = " << j << ") -> " << a.out << "\n";
  return 0;
}

struct ExportArgs {
  std::string grid, out;
  bool classes = false, json = false;
};

int runExport(const ExportArgs& a) {
  const OverlapGrid grid = loadOverlapGrid(a.grid);
  const GridSpec& g = grid.spec();
  const std::vector<std::size_t> shape{static_cast<std::size_t>(g.orientations),
                                       static_cast<std::size_t>(g.ny), static_cast<std::size_t>(g.nx)};
  if (a.classes || !grid.hasOverlap()) {
    std::vector<float> values(g.size());
    for (int j = 0; j < g.orientations; ++j)
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) values[g.index(ix, iy, j)] = static_cast<float>(grid.classAt(ix, iy, j));
    writeNpy(a.out, shape, values.data());
  } else {
    writeNpy(a.out, shape, grid.overlapData());
  }
  const bool classes = a.classes || !grid.hasOverlap();
  if (a.json)
    std::cout << nlohmann::json{{"command", "export"}, {"grid", a.grid}, {"output", a.out},
                                {"values", classes ? "classes" : "overlap"},
                                {"shape", shape}}.dump()
              << "\n";
  else
    std::cout << (classes ? "classes (0 free, 1 band, 2 collision) -> " : "overlap c -> ") << a.out << "\n";
  return 0;
}

}  // namespace

void addCspaceCommands(CLI::App& app, Action& action) {
  {
    auto a = std::make_shared<CspaceArgs>();
    CLI::App* cmd = app.add_subcommand(
        "cspace",
        "Precompute the overlap c(x, y, θ) of a robot with a map's obstacles on an SE(2) grid\n"
        "(Kyatkin & Chirikjian eq. 1) and the free / band / collision class of every sample.");
    a->inputs.add(cmd, true);
    cmd->add_option("--cell", a->cell, "cell size h in metres (0: the longer side / 512)")
        ->capture_default_str()->check(finiteIn(0, 1e6, false, "a cell size in metres, 0 to 1e6"));
    cmd->add_option("--orientations", a->orientations, "N, orientations")->capture_default_str()->check(CLI::Range(1, 4096));
    cmd->add_option("--method", a->method, "dmg (paper), rotate (Kavraki 1995), direct (sum)")
        ->capture_default_str()->check(CLI::IsMember({"dmg", "rotate", "direct"}));
    cmd->add_option("--nphi", a->nphi, "dmg: polar angles per rotation step (0: automatic)")->capture_default_str()->check(CLI::Range(0, 100000));
    cmd->add_option("--rim", a->rim, "rim weighting V,k: weight V between the robot and its copy scaled by 1/k");
    cmd->add_option("--margin", a->margin, "band margin in metres (0: the worst-case displacement)")
        ->capture_default_str()->check(finiteIn(0, 1e6, false, "a margin in metres >= 0"));
    cmd->add_option("--memory-limit", a->memoryGiB, "GiB the build may use (0: 80% of available)")
        ->capture_default_str()->check(finiteIn(0, 1e6, false, "GiB >= 0"));
    cmd->add_flag("--no-overlap", a->noOverlap, "store only the 2-bit classes, not c");
    cmd->add_option("-o,--output", a->out, "grid file to write")->required();
    cmd->add_flag("--json", a->json, "print a one-line JSON summary");
    cmd->final_callback([a, &action] { action = [a] { return runCspace(*a); }; });
  }
  {
    auto a = std::make_shared<QueryArgs>();
    CLI::App* cmd = app.add_subcommand("query", "Look states up in a grid: lines x,y,theta -> x,y,theta,overlap,class");
    cmd->add_option("grid", a->grid, "grid file")->required();
    cmd->add_option("--states", a->states, "CSV of x,y,theta lines")->required();
    cmd->add_option("-o,--output", a->out, "output CSV (default: stdout)");
    cmd->add_flag("--json", a->json, "with -o: print a one-line JSON summary (class counts)");
    cmd->callback([a, &action] { action = [a] { return runQuery(*a); }; });
  }
  {
    auto a = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand("render", "PNG of one orientation slice: C-obstacle grey levels, contour c = ε, band");
    cmd->add_option("grid", a->grid, "grid file")->required();
    a->inputs.add(cmd, false);
    cmd->add_option("--theta", a->theta, "orientation in radians (nearest slice)")->capture_default_str()
        ->check(finiteIn(-1e6, 1e6, false, "an angle in radians"));
    cmd->add_option("--epsilon", a->epsilon, "contour level ε of c")->capture_default_str()
        ->check(finiteIn(0, 1, false, "a level in [0, 1]"));
    cmd->add_option("--zoom", a->zoom, "pixels per cell")->capture_default_str()->check(CLI::Range(1, 16));
    cmd->add_option("-o,--output", a->out, "PNG to write")->required();
    cmd->add_flag("--json", a->json, "print a one-line JSON summary");
    cmd->callback([a, &action] { action = [a] { return runRender(*a); }; });
  }
  {
    auto a = std::make_shared<ExportArgs>();
    CLI::App* cmd = app.add_subcommand("export", "Write a grid's overlap values (or classes) as .npy (N, ny, nx) float32");
    cmd->add_option("grid", a->grid, "grid file")->required();
    cmd->add_flag("--classes", a->classes, "export the classes (0 free, 1 band, 2 collision)");
    cmd->add_option("-o,--output", a->out, ".npy to write")->required();
    cmd->add_flag("--json", a->json, "print a one-line JSON summary");
    cmd->callback([a, &action] { action = [a] { return runExport(*a); }; });
  }
}

}  // namespace dmg::cli
