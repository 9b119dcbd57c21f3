// C-space benchmark: building the overlap grid (include/dmg/cspace/cspace.hpp) by the paper's DMG
// method and by rotating the robot (Kavraki 1995), against the floor of the FFTs they run, and
// the accuracy of c by DMG against rotate (exact up to rasterization) on the same grid.
//
//   bench_cspace [--quick] [--json FILE]
//
// A second table (not in --quick) builds OMPL's normal maze on a 2048² grid × 72 orientations
// once, by the default method, and prints its time, the process's peak resident memory and
// the build's own memory estimate (estimateCspaceMemory), which refuses builds above the limit.
//
// Cases: the paper's §4.1 setting (an ellipse among a polygon, 256²×C₁₀, N_φ = 20, paper:
// 30 s on a 250-MHz SGI for c alone) and OMPL's "normal" maze with our car (450²×72).
// Our builds also compute the exact-count correlations of the classes: per orientation rotate
// runs 5 forward FFTs (robot dilated, robot eroded at 3 thresholds, the rim-weighted robot)
// and 2 inverse (the free and collision counts packed in one, and c); dmg skips the weighted
// robot's forward FFT (4 + 2) and pays the polar rotation instead. The kernels' forward FFTs
// are banded (only the robot's rows are non-zero), cheaper than the floor's full ones.
// Wall-clock medians; the ratios are what to compare between machines.
#include <sys/resource.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench_json.hpp"
#include "bench_support.hpp"
#include "core/detail/parallel.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/world.hpp"
#include "transform/detail/fft.hpp"

namespace {

using dmg::bench::median;
using dmg::bench::seconds;

using Clock = std::chrono::steady_clock;

struct Case {
  std::string name;
  dmg::World world;
  dmg::Robot robot;
  dmg::Box2 bounds;
  double cell;
  int orientations;
  int nphi;
};

Case paperCase(int n) {
  Case c;
  c.name = "paper: ellipse, polygon";
  // A polygonal obstacle in the middle of a 2.56 m square; the robot an ellipse 0.4 × 0.2 m.
  c.world.obstacles = dmg::normalize({dmg::Polygon{
      {{-0.5, -0.4}, {0.6, -0.5}, {0.3, 0.1}, {0.7, 0.6}, {-0.4, 0.5}, {-0.1, 0.0}}, {}}});
  c.robot.shape = dmg::normalize({dmg::ellipsePolygon(0.2, 0.1)});
  c.bounds = {-1.28, -1.28, 1.28, 1.28};
  c.cell = 2.56 / n;
  c.orientations = 10;
  c.nphi = 20;
  return c;
}

Case mazeCase(int n, int orientations) {
  Case c;
  const dmg::Problem p =
      dmg::loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/ompl-mazes/normal.cfg");
  c.name = "normal maze, car";
  c.world = p.world;
  c.robot = p.robot;
  c.bounds = p.bounds;
  c.cell = (p.bounds.maxX - p.bounds.minX) / n;
  c.orientations = orientations;
  c.nphi = 0;
  return c;
}

/// The FFTs a build cannot avoid: `forward` r2c and `inverse` c2r transforms of the frame per
/// orientation, on the build's threads.
double fftFloor(int frameX, int frameY, int orientations, int forward, int inverse) {
  dmg::detail::RealFft2D<double> fft(frameY, frameX);
  return seconds([&] {
    dmg::detail::parallelFor(orientations, [&](long b, long e) {
      dmg::detail::FftBuffer<double> real(fft.realSize());
      dmg::detail::FftBuffer<std::complex<double>> half(fft.complexSize());
      for (long j = b; j < e; ++j) {
        for (int k = 0; k < forward; ++k) fft.forward(real.data(), half.data());
        for (int k = 0; k < inverse; ++k) fft.inverse(half.data(), real.data());
      }
    });
  });
}

/// The process's peak resident set so far, bytes (Linux reports ru_maxrss in KiB).
double peakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return 1024.0 * static_cast<double>(usage.ru_maxrss);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string jsonPath;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      jsonPath = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_cspace [--quick] [--json FILE]\n");
      return 2;
    }
  }
  const int repeats = quick ? 1 : 3;
  std::vector<Case> cases{paperCase(quick ? 128 : 256),
                          mazeCase(quick ? 225 : 450, quick ? 36 : 72)};
  nlohmann::json rows = nlohmann::json::array();
  std::printf("C-space grid builds, %u threads, median of %d\n\n", dmg::detail::workerCount(),
              repeats);
  std::printf("%-24s %-12s %9s %9s %9s %9s %9s | %8s %8s %10s %10s\n", "case", "grid", "rotate",
              "dmg", "floor r", "floor d", "dmg/rot", "rot/flr", "dmg/flr", "r(c)", "max|dc|");
  for (const Case& c : cases) {
    dmg::CspaceOptions o;
    o.cell = c.cell;
    o.orientations = c.orientations;
    o.nphi = c.nphi;
    o.progress = false;
    std::vector<double> tr, td;
    dmg::OverlapGrid rotate, viaDmg;
    for (int r = 0; r < repeats; ++r) {
      o.method = dmg::OverlapMethod::Rotate;
      tr.push_back(seconds([&] { rotate = dmg::buildOverlapGrid(c.world, c.robot, c.bounds, o); }));
      o.method = dmg::OverlapMethod::Dmg;
      td.push_back(seconds([&] { viaDmg = dmg::buildOverlapGrid(c.world, c.robot, c.bounds, o); }));
    }
    const dmg::GridSpec& g = rotate.spec();
    // The frame the build used: grid + robot reach on each side, good FFT sizes.
    const int pad = static_cast<int>(std::ceil(rotate.info().robotMaxRadius / g.cell +
                                               rotate.info().dilation / g.cell)) +
                    1;
    const int fx = dmg::detail::goodRealFftSize(g.nx + 2 * pad),
              fy = dmg::detail::goodRealFftSize(g.ny + 2 * pad);
    const double floorRotate = fftFloor(fx, fy, g.orientations, 5, 2);
    const double floorDmg = fftFloor(fx, fy, g.orientations, 4, 2);
    double num = 0, den = 0, worst = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double d = viaDmg.overlapData()[i] - rotate.overlapData()[i];
      num += d * d;
      den += static_cast<double>(rotate.overlapData()[i]) * rotate.overlapData()[i];
      worst = std::max(worst, std::abs(d));
    }
    const std::string grid =
        std::to_string(g.nx) + "x" + std::to_string(g.ny) + "x" + std::to_string(g.orientations);
    const double mr = median(tr), md = median(td);
    std::printf("%-24s %-12s %8.3fs %8.3fs %8.3fs %8.3fs %8.2fx | %7.2fx %7.2fx %10.2e %10.2e\n",
                c.name.c_str(), grid.c_str(), mr, md, floorRotate, floorDmg, md / mr,
                mr / floorRotate, md / floorDmg, num / den, worst);
    rows.push_back({{"case", c.name},
                    {"grid", grid},
                    {"rotate_s", mr},
                    {"dmg_s", md},
                    {"floor_rotate_s", floorRotate},
                    {"floor_dmg_s", floorDmg},
                    {"r", num / den},
                    {"max_abs", worst},
                    {"nphi", viaDmg.info().nphi}});
  }
  std::printf(
      "\nfloor r / floor d: the FFTs alone of rotate (5+2 per orientation) and dmg (4+2);\n"
      "r(c): quadratic deviation of dmg's c from rotate's; paper: 30 s for c alone, 256²×C10.\n");
  nlohmann::json out = {{"builds", rows}};
  if (!quick) {
    // The large map last: the cases above peak far lower, so the process's peak is this build's.
    Case big = mazeCase(2048, 72);
    dmg::CspaceOptions o;
    o.cell = big.cell;
    o.orientations = big.orientations;
    o.progress = true;
    const dmg::MemoryEstimate estimate =
        dmg::estimateCspaceMemory(big.world, big.robot, big.bounds, o);
    const double before = peakResidentBytes();
    double built = 0;
    {
      dmg::OverlapGrid grid;
      built = seconds([&] { grid = dmg::buildOverlapGrid(big.world, big.robot, big.bounds, o); });
    }
    const double peak = peakResidentBytes();
    std::printf("\nLarge map: %s, 2048x2048x72 by %s, one build\n", big.name.c_str(),
                o.method == dmg::OverlapMethod::Rotate ? "rotate" : "dmg");
    std::printf(
        "  build %.1f s, process peak %.2f GB (%.2f GB before), estimate %.2f GB, peak / estimate "
        "%.2f\n",
        built, peak / 1e9, before / 1e9, static_cast<double>(estimate.total()) / 1e9,
        peak / static_cast<double>(estimate.total()));
    out["large_map"] = {{"grid", "2048x2048x72"},
                        {"build_s", built},
                        {"peak_bytes", peak},
                        {"estimate_bytes", estimate.total()}};
  }
  return dmg::bench::writeJson(jsonPath, out, "bench_cspace") ? 0 : 1;
}
