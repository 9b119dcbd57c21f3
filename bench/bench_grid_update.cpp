// The C-space grid update (include/dmg/cspace/grid_update.hpp) against a full rebuild, in one
// process, on the planning default grid of the warehouse map (what `dmg plan --map
// maps/warehouse/warehouse.yaml --robot maps/robots/car.yaml` builds: the longer side / 1024
// cells × 144 orientations, classes only). A square box of side s is added at a point of the
// map (a pallet dropped) and removed again; each update is compared BYTE FOR BYTE with a
// rebuild of the same world (which is also the rebuild that is timed), so a wrong update fails
// the run. The update's cost grows as (s + 2·reach)², reach the robot's dilated radius.
//   bench_grid_update [--quick] [--robot PATH] [--map PATH]
// --quick: the longer side / 256 cells × 36 orientations, one box size (the ctest smoke run).
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/cspace/grid_update.hpp"
#include "dmg/io/world.hpp"
#include "dmg/scene/occupancy_grid.hpp"

namespace {

using namespace dmg;

Polygon square(double cx, double cy, double side) {
  const double h = side / 2;
  return Polygon{{{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}}, {}};
}

/// CPU seconds of the whole process (all threads) so far: what an update costs apart from
/// waiting for a core on a shared machine.
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/// The warehouse's PGM (P5, trinary: 0 occupied, 205 unknown, 254 free) as OccupancyGrid cells,
/// row 0 at the origin (the image's last row). Empty when the file is not such a PGM.
std::vector<std::int8_t> occupancyCells(const std::string& pgm, int& width, int& height) {
  std::FILE* f = std::fopen(pgm.c_str(), "rb");
  if (!f) return {};
  char magic[3] = {};
  int maxValue = 0;
  std::vector<std::int8_t> cells;
  if (std::fscanf(f, "%2s", magic) == 1 && std::string(magic) == "P5") {
    int c;
    const auto skip = [&] {  // whitespace and # comments
      while ((c = std::fgetc(f)) != EOF) {
        if (c == '#') {
          while ((c = std::fgetc(f)) != EOF && c != '\n') {
          }
        } else if (!std::isspace(c)) {
          std::ungetc(c, f);
          return;
        }
      }
    };
    skip();
    if (std::fscanf(f, "%d", &width) == 1) skip();
    if (std::fscanf(f, "%d", &height) == 1) skip();
    if (std::fscanf(f, "%d", &maxValue) == 1 && maxValue == 255 && width > 0 && height > 0) {
      std::fgetc(f);
      std::vector<unsigned char> image(static_cast<std::size_t>(width) * height);
      if (std::fread(image.data(), 1, image.size(), f) == image.size()) {
        cells.resize(image.size());
        for (int row = 0; row < height; ++row)
          for (int col = 0; col < width; ++col) {
            const unsigned char v = image[static_cast<std::size_t>(height - 1 - row) * width + col];
            cells[static_cast<std::size_t>(row) * width + col] = v == 0 ? 100 : v == 254 ? 0 : -1;
          }
      }
    }
  }
  std::fclose(f);
  return cells;
}

bool same(const OverlapGrid& a, const OverlapGrid& b) {
  return a.spec() == b.spec() && a.classBytes() == b.classBytes() &&
         std::memcmp(a.classData(), b.classData(), a.classBytes()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string robotPath = std::string(DMG_SOURCE_DIR) + "/maps/robots/car.yaml";
  std::string mapPath = std::string(DMG_SOURCE_DIR) + "/maps/warehouse/warehouse.yaml";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--robot" && i + 1 < argc) {
      robotPath = argv[++i];
    } else if (a == "--map" && i + 1 < argc) {
      mapPath = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_grid_update [--quick] [--robot PATH] [--map PATH]\n");
      return 2;
    }
  }
  const World base = loadWorld(mapPath);
  const Robot robot = loadRobot(robotPath);
  const Box2 bounds = base.extent;
  CspaceOptions o;  // the planning defaults (src/ompl/se2/planning.cpp, planningGridOptions)
  o.cellsPerSide = quick ? 256 : 1024;
  o.orientations = quick ? 36 : 144;
  o.storeOverlap = false;
  o.progress = false;

  std::shared_ptr<const OverlapGrid> grid;
  const double tBuild = bench::seconds([&] {
    grid = std::make_shared<const OverlapGrid>(buildOverlapGrid(base, robot, bounds, o));
  });
  const GridSpec& g = grid->spec();
  std::unique_ptr<GridUpdater> updater;
  const double tSetup =
      bench::seconds([&] { updater = std::make_unique<GridUpdater>(grid, base, robot); });
  std::printf("map %s (%zu polygons), robot %s (r_max %.3f m, dilation %.3f m)\n", mapPath.c_str(),
              base.obstacles.size(), robot.name.c_str(), grid->info().robotMaxRadius,
              grid->info().dilation);
  std::printf("grid %s = %zu samples, classes %.1f MB; build %s, updater setup %s\n",
              g.describe().c_str(), g.size(), grid->classBytes() / 1e6,
              bench::fmtTime(tBuild).c_str(), bench::fmtTime(tSetup).c_str());
  std::printf("%-6s %9s %11s %10s %6s %11s %11s %9s %9s %9s %10s %9s\n", "box", "pixels",
              "recomputed", "changed", "rows", "update add", "update del", "min add", "min del",
              "cpu", "rebuild", "ratio");

  // The box's centre: the first aisle, where the warehouse problem starts (free space).
  const double cx = bounds.minX + 0.25 * (bounds.maxX - bounds.minX),
               cy = bounds.minY + 0.184 * (bounds.maxY - bounds.minY);
  bool ok = true;
  const int repeats = quick ? 2 : 9;
  for (const double side : quick ? std::vector<double>{1.0} : std::vector<double>{0.5, 1.0, 2.0}) {
    World boxed = base;
    boxed.obstacles.push_back(square(cx, cy, side));
    std::shared_ptr<const OverlapGrid> reference;
    const double tRebuild = bench::seconds([&] {
      reference = std::make_shared<const OverlapGrid>(buildOverlapGrid(boxed, robot, bounds, o));
    });
    std::vector<double> add, del, cpu;
    GridUpdateStats stAdd, stDel;
    for (int r = 0; r < repeats; ++r) {
      std::shared_ptr<const OverlapGrid> added, removed;
      const double c0 = cpuSeconds();
      add.push_back(bench::seconds([&] { added = updater->update(boxed, &stAdd); }));
      cpu.push_back(cpuSeconds() - c0);
      if (!same(*added, *reference)) {
        std::printf("WRONG: the update adding the %.1f m box differs from the rebuild\n", side);
        ok = false;
      }
      const double c1 = cpuSeconds();
      del.push_back(bench::seconds([&] { removed = updater->update(base, &stDel); }));
      cpu.push_back(cpuSeconds() - c1);
      if (!same(*removed, *grid)) {
        std::printf("WRONG: the update removing the %.1f m box differs from the first build\n",
                    side);
        ok = false;
      }
    }
    const double tAdd = bench::median(add), tDel = bench::median(del);
    const double minAdd = *std::min_element(add.begin(), add.end()),
                 minDel = *std::min_element(del.begin(), del.end());
    char label[16];
    std::snprintf(label, sizeof label, "%.1f m", side);
    std::printf("%-6s %9zu %11zu %10zu %6zu %11s %11s %9s %9s %9s %10s %8.0fx\n", label,
                stAdd.changedPixels, stAdd.recomputedSamples, stAdd.changedSamples,
                stAdd.rowsRasterized, bench::fmtTime(tAdd).c_str(), bench::fmtTime(tDel).c_str(),
                bench::fmtTime(minAdd).c_str(), bench::fmtTime(minDel).c_str(),
                bench::fmtTime(bench::median(cpu)).c_str(), bench::fmtTime(tRebuild).c_str(),
                tRebuild / std::max(tAdd, tDel));
  }
  // The live path: the map as OccupancyGrid cells, a 1 m square of cells set (and cleared), the
  // World remade by worldFromOccupancyGrid (its rectangles change around the square: rows of
  // runs split and merge), then updated. Warehouse only (its PGM), full size only.
  const std::string pgm = mapPath.substr(0, mapPath.size() - 4) + "pgm";
  int width = 0, height = 0;
  std::vector<std::int8_t> cells =
      quick ? std::vector<std::int8_t>{} : occupancyCells(pgm, width, height);
  const OccupancyGridInfo info{width, height, 0.05, 0, 0, 0};
  if (!cells.empty() && geometryDigest(worldFromOccupancyGrid(cells, info).obstacles) ==
                            geometryDigest(base.obstacles)) {
    std::printf(
        "\noccupancy cells (%d x %d, the map's own): a 1 m square of cells set, then cleared\n",
        width, height);
    std::printf("%-8s %8s %8s %6s %9s %11s %11s %11s %9s %10s %10s\n", "edit", "removed", "added",
                "rows", "pixels", "recomputed", "world", "update", "cpu", "rebuild", "ratio");
    // In the aisle, then on a rack row's end (there the rack's rectangles split and merge).
    for (const Point2 d : {Point2{0, 0}, Point2{-4.0, 0.6}}) {
      std::vector<std::int8_t> edited = cells;
      const int c0 = static_cast<int>((cx + d.x) / 0.05) - 10,
                r0 = static_cast<int>((cy + d.y) / 0.05) - 10;
      for (int r = r0; r < r0 + 20; ++r)
        for (int c = c0; c < c0 + 20; ++c) edited[static_cast<std::size_t>(r) * width + c] = 100;
      for (const bool set : {true, false}) {
        World w;
        const double tWorld =
            bench::seconds([&] { w = worldFromOccupancyGrid(set ? edited : cells, info); });
        GridUpdateStats st;
        std::shared_ptr<const OverlapGrid> updated;
        const double cpu0 = cpuSeconds();
        const double tUpdate = bench::seconds([&] { updated = updater->update(w, &st); });
        const double tCpu = cpuSeconds() - cpu0;
        std::shared_ptr<const OverlapGrid> reference;
        const double tRebuild = bench::seconds([&] {
          reference = std::make_shared<const OverlapGrid>(buildOverlapGrid(w, robot, bounds, o));
        });
        if (!same(*updated, *reference)) {
          std::printf("WRONG: the update of the occupancy edit differs from the rebuild\n");
          ok = false;
        }
        std::printf("%-8s %8zu %8zu %6zu %9zu %11zu %11s %11s %9s %10s %9.0fx\n",
                    set ? (d.x == 0 ? "set" : "set*") : "cleared", st.polygonsRemoved,
                    st.polygonsAdded, st.rowsRasterized, st.changedPixels, st.recomputedSamples,
                    bench::fmtTime(tWorld).c_str(), bench::fmtTime(tUpdate).c_str(),
                    bench::fmtTime(tCpu).c_str(), bench::fmtTime(tRebuild).c_str(),
                    tRebuild / (tWorld + tUpdate));
      }
    }
    std::printf(
        "set*: at (%.1f, %.1f), on a rack row's end. world: worldFromOccupancyGrid; ratio = "
        "rebuild / (world + update), one run each\n",
        cx - 4.0, cy + 0.6);
  }
  std::printf(
      "update: wall median (and min) of %d; cpu: median CPU time of all threads per update (add or "
      "remove); ratio = rebuild / the slower median. peak RSS %.0f MB\n",
      repeats, bench::peakRssBytes() / 1e6);
  return ok ? 0 : 1;
}
