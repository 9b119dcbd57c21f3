// Workspace-density benchmark for the paper's two arms (Kyatkin & Chirikjian 1999, §4.2–4.3):
// the 12-module binary VGT as 6+6 on 128×128×10 and the 6-link revolute arm (K = 60) as 3+3
// on 256×256×60. For each: accuracy of the convolved density against a Monte Carlo estimate
// of the whole arm on the same grid (smoothed r with σ = 2 cells, per-cell r, mass ratio),
// the fraction of Monte Carlo-occupied samples the boundary mode marks reachable, and, in one
// run, the time of each segment's brute force, of the convolution and of its floor (the FFTs
// and the t.products() N×N matrix products alone — real for N even, complex for N odd — as in
// bench_convolution, via bench/product_floor.hpp), printed as ratios, and the process's peak
// resident memory while the transform is planned and the chain convolved. Then goal lines
// ("met" / "NOT met", text only: the exit code stays 0, a timing is never a failure).
//
//   bench_workspace [--quick] [--samples S] [--json FILE]
//
// --quick (the ctest smoke test) halves the grids, uses 10^6 samples and the transform's
// default padding; the time and memory goals, set for the full grids, are then not judged.
// Timings are wall-clock on a shared machine; compare the ratios. --json FILE writes every
// printed number.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/detail/parallel.hpp"
#include "dmg/arm/arm.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/transform/fourier.hpp"
#include "support/smoothing.hpp"
#include "transform/detail/fft.hpp"

#include "bench_json.hpp"
#include "bench_support.hpp"
#include "product_floor.hpp"

namespace {

using dmg::bench::fmtBytes;
using dmg::bench::fmtTime;
using dmg::bench::seconds;

using dmg::Field;
using dmg::GridSpec;
using Clock = std::chrono::steady_clock;
using Complex = std::complex<float>;

/// The FFTs and products the chain cannot avoid: N forward real FFTs of the padded frame per
/// distinct factor, N inverse ones, and per spectral product the t.products() N×N products of
/// one multiply (real for N even, complex for N odd: bench/product_floor.hpp). No padding
/// copies, interpolation or gathering (as bench_convolution's floor).
struct Floor {
  double fft = 0, products = 0;
  double total() const { return fft + products; }
};

Floor timeFloor(const dmg::DmgFourier<float>& t, int forwards, int products) {
  using dmg::detail::FftBuffer;
  using dmg::detail::parallelFor;
  const int n = t.grid().orientations;
  const dmg::detail::RealFft2D<float> fft(t.paddedNy(), t.paddedNx());
  std::vector<FftBuffer<float>> frames;
  for (int j = 0; j < n; ++j) {
    frames.emplace_back(fft.realSize());
    std::fill_n(frames.back().data(), fft.realSize(), 0.0f);
    frames.back().data()[j] = 1.0f;
  }
  std::vector<FftBuffer<Complex>> spectra;
  for (int j = 0; j < n; ++j) spectra.emplace_back(fft.complexSize());
  Floor f;
  f.fft = seconds([&] {
    for (int k = 0; k < forwards; ++k)
      parallelFor(n, [&](long b, long e) {
        for (long j = b; j < e; ++j) fft.forward(frames[j].data(), spectra[j].data());
      });
    parallelFor(n, [&](long b, long e) {  // c2r destroys its input: the spectra are scratch now
      for (long j = b; j < e; ++j) fft.inverse(spectra[j].data(), frames[j].data());
    });
  });
  f.products = 0;
  for (int p = 0; p < products; ++p) f.products += dmg::bench::timeMatrixProducts(t);
  return f;
}

struct Case {
  std::string name, file;
  int cells, n;
  double goalSeconds = 0, goalBytes = 0;  // convolution time and peak RSS goals (0: none)
};

struct Row {
  std::string name;
  GridSpec grid;
  std::vector<double> bruteSeconds;  // per distinct segment
  double plan = 0, chain = 0, boundary = 0, monteCarlo = 0;
  double brute() const {
    double s = 0;
    for (double b : bruteSeconds) s += b;
    return s;
  }
  Floor floor;
  int products = 0;             // spectral products of the chain
  std::size_t matrices = 0;     // N×N matrix products per spectral product (t.products())
  double peakBytes = 0;         // the process's peak RSS over plan + chain; 0 if unknown
  bool peakSinceReset = false;  // false: the process's peak so far (getrusage), not just this
  double smoothedR = 0, cellR = 0, massVsMc = 0, massVsCount = 0, coverage = 0, extra = 0;
  double noise = 0;
  std::uint64_t samples = 0;
};

Row runCase(const Case& c, bool quick, std::uint64_t samples) {
  Row row;
  row.name = c.name;
  const dmg::Arm arm = dmg::loadArm(std::string(DMG_SOURCE_DIR) + "/" + c.file);
  // The paper's even grid sizes: cell (cells/2, cells/2) at the base, so the box reaches
  // cells/2 − 1 cells on its short side; keep 2 cells of margin beyond the reach bound.
  const double cell = arm.reach() / (c.cells / 2 - 3);
  const GridSpec g = GridSpec::centered(c.cells, c.cells, c.n, cell);
  row.grid = g;
  dmg::ArmDensityOptions options;
  if (quick) options.fourier = dmg::FourierOptions{};
  options.progress = false;

  // Brute force of each distinct segment, and the chain in one transform.
  const auto runs = dmg::segmentRuns(arm);
  std::vector<Field<float>> densities;
  for (const auto& r : runs) {
    row.bruteSeconds.push_back(seconds(
        [&] { densities.push_back(dmg::bruteForceDensity<float>(arm.segments[r.first], g)); }));
  }
  row.peakSinceReset = dmg::bench::resetPeakRss();
  std::unique_ptr<dmg::DmgFourier<float>> t;
  row.plan = seconds([&] { t = std::make_unique<dmg::DmgFourier<float>>(g, options.fourier); });
  row.matrices = t->products();
  std::vector<const Field<float>*> factors;
  std::vector<int> counts;
  std::vector<double> scales;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    factors.push_back(&densities[i]);
    counts.push_back(runs[i].count);
    scales.push_back(1.0 / static_cast<double>(arm.segments[runs[i].first].configurationCount()));
  }
  Field<float> w;
  row.chain = seconds([&] {
    w = dmg::convolveChain(*t, factors, counts, scales, true, &row.products);
    const float total = static_cast<float>(arm.configurationCount());
    for (float& v : w.values()) v *= total;
  });
  row.peakBytes =
      row.peakSinceReset ? dmg::bench::peakSinceResetBytes() : dmg::bench::peakRssBytes();
  row.floor = timeFloor(*t, static_cast<int>(runs.size()), row.products);
  t.reset();

  dmg::ArmDensityStats bs;
  Field<float> reach;
  row.boundary = seconds([&] { reach = dmg::armReachableSet<float>(arm, g, options, &bs); });
  row.noise = bs.noise;

  row.samples = samples;
  Field<float> mc;
  row.monteCarlo = seconds([&] { mc = dmg::monteCarloDensity<float>(arm, g, samples, 2024); });
  row.smoothedR =
      dmg::quadraticDeviation(dmg::test::smoothSlices(mc, 2.0), dmg::test::smoothSlices(w, 2.0));
  row.cellR = dmg::quadraticDeviation(mc, w);
  row.massVsMc = w.mass() / mc.mass();
  row.massVsCount = w.mass() / static_cast<double>(arm.configurationCount());
  const dmg::test::Coverage cov = dmg::test::coverage(mc, reach);
  row.coverage = cov.fraction();
  row.extra = static_cast<double>(cov.extra) / cov.occupied;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string jsonPath;
  std::uint64_t samples = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      jsonPath = argv[++i];
    } else if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) {
      samples = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--samples S] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  if (samples == 0) samples = quick ? 1000000 : 100000000;
  std::vector<Case> cases{{"VGT 12 = 6+6", "maps/arms/vgt12.yaml", 128, 10, 0.3, 0},
                          {"revolute 6 = 3+3", "maps/arms/revolute6.yaml", 256, 60, 3.0, 1.5e9}};
  if (quick)
    for (Case& c : cases) c.cells /= 2;
  const auto start = Clock::now();
  std::vector<Row> rows;
  for (const Case& c : cases) rows.push_back(runCase(c, quick, samples));
  const double runTime = std::chrono::duration<double>(Clock::now() - start).count();

  const dmg::ArmDensityOptions defaults;
  std::printf("Workspace densities: float, %u threads, padding %.0f, radial oversampling %.0f%s\n",
              dmg::detail::workerCount(), defaults.fourier.padding,
              defaults.fourier.radialOversampling, quick ? ", --quick" : "");
  std::printf("\n1. Accuracy against Monte Carlo of the whole arm (%.3g samples, same grid)\n",
              static_cast<double>(samples));
  std::printf("%-18s %-12s %10s %10s %9s %9s %9s %9s %8s\n", "arm", "grid", "smooth r", "cell r",
              "mass/MC", "mass/K^m", "boundary", "extra", "noise");
  for (const Row& r : rows)
    std::printf("%-18s %-12s %10.3g %10.3g %9.4f %9.4f %8.2f%% %8.2f%% %8.2g\n", r.name.c_str(),
                (std::to_string(r.grid.nx) + "x" + std::to_string(r.grid.ny) + "x" +
                 std::to_string(r.grid.orientations))
                    .c_str(),
                r.smoothedR, r.cellR, r.massVsMc, r.massVsCount, 100 * r.coverage, 100 * r.extra,
                r.noise);
  std::printf(
      "boundary: MC-occupied samples marked reachable; extra: other marked samples, "
      "per MC-occupied one;\nnoise: -min/max of the boundary convolution\n");

  std::printf("\n2. Time (one run) and memory\n");
  std::printf("%-18s %15s %9s %9s %9s %9s %10s %8s %8s | %8s %9s %9s\n", "arm", "brute/seg", "plan",
              "convolve", "peak RSS", "floor", "boundary", "spectral", "NxN", "conv/flr", "fft",
              "prod");
  for (const Row& r : rows) {
    std::string brute;
    for (double s : r.bruteSeconds) brute += (brute.empty() ? "" : "+") + fmtTime(s);
    std::printf("%-18s %15s %9s %9s %9s %9s %10s %8d %8zu | %7.2fx %9s %9s\n", r.name.c_str(),
                brute.c_str(), fmtTime(r.plan).c_str(), fmtTime(r.chain).c_str(),
                r.peakBytes > 0 ? fmtBytes(r.peakBytes).c_str() : "n/a",
                fmtTime(r.floor.total()).c_str(), fmtTime(r.boundary).c_str(), r.products,
                r.matrices, r.chain / r.floor.total(), fmtTime(r.floor.fft).c_str(),
                fmtTime(r.floor.products).c_str());
  }
  std::printf(
      "convolve: forward of each distinct segment, the spectral products, one inverse "
      "(plan not included);\npeak RSS: the process's resident peak while planning and "
      "convolving (VmHWM reset before the plan%s);\nspectral: products in the chain; "
      "NxN: matrix products per spectral product (real for N even, complex for N odd);\n"
      "floor: those FFTs and NxN products alone; paper: 35 s and 15 min on a 250-MHz "
      "workstation\n",
      rows.empty() || rows.front().peakSinceReset ? ""
                                                  : "; not resettable here: the "
                                                    "process's peak so far");

  // Goals: text only, a timing is never a failure.
  nlohmann::json goals = nlohmann::json::array();
  auto goal = [&](const std::string& text, std::optional<bool> met, const std::string& measured,
                  double value, const char* notJudged = "not judged (--quick)") {
    dmg::bench::printGoal(goals, text, met, measured, value, notJudged);
  };
  std::printf("\n");
  char buf[160];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const Case& c = cases[i];
    const std::string grid = std::to_string(r.grid.nx) + "x" + std::to_string(r.grid.ny) + "x" +
                             std::to_string(r.grid.orientations);
    const std::string where = r.name + " " + grid;
    if (c.goalSeconds > 0) {
      std::snprintf(buf, sizeof buf, "%s (brute force + plan + convolve: %s)%s",
                    fmtTime(r.chain).c_str(), fmtTime(r.brute() + r.plan + r.chain).c_str(),
                    quick ? " at --quick's halved grid" : "");
      char text[96];
      std::snprintf(text, sizeof text, "%s convolve <= %g s", where.c_str(), c.goalSeconds);
      goal(text, quick ? std::nullopt : std::optional<bool>(r.chain <= c.goalSeconds), buf,
           r.chain);
    }
    if (c.goalBytes > 0) {
      char text[96];
      std::snprintf(text, sizeof text, "%s peak RSS <= %s", where.c_str(),
                    fmtBytes(c.goalBytes).c_str());
      const bool known = r.peakBytes > 0;
      const std::optional<bool> met =
          quick || !known ? std::nullopt : std::optional<bool>(r.peakBytes <= c.goalBytes);
      goal(text, met, known ? fmtBytes(r.peakBytes) : std::string("n/a"), r.peakBytes,
           quick ? "not judged (--quick)" : "not measured");
    }
    const double massOff = std::abs(r.massVsCount - 1);
    std::snprintf(buf, sizeof buf, "mass/K^m = %.4f (off by %.3f%%)", r.massVsCount, 100 * massOff);
    goal(where + " mass within 0.3% of K^m", massOff <= 0.003, buf, r.massVsCount);
    std::snprintf(buf, sizeof buf, "%.3g (%.3f%%) vs %.3g Monte Carlo samples", r.smoothedR,
                  100 * r.smoothedR, static_cast<double>(r.samples));
    goal(where + " smoothed r <= 0.5%", r.smoothedR <= 0.005, buf, r.smoothedR);
  }
  const double processPeak = dmg::bench::peakRssBytes();
  std::printf("\nPeak RSS of the whole process: %s (includes Monte Carlo and the boundary mode)\n",
              processPeak > 0 ? fmtBytes(processPeak).c_str() : "n/a");
  std::printf("Run time: %.1f s\n", runTime);

  nlohmann::json out;
  for (const Row& r : rows)
    out["cases"].push_back({{"arm", r.name},
                            {"grid", {r.grid.nx, r.grid.ny, r.grid.orientations}},
                            {"cell", r.grid.cell},
                            {"samples", r.samples},
                            {"smoothed_r", r.smoothedR},
                            {"cell_r", r.cellR},
                            {"mass_over_mc", r.massVsMc},
                            {"mass_over_count", r.massVsCount},
                            {"boundary_coverage", r.coverage},
                            {"boundary_extra", r.extra},
                            {"boundary_noise", r.noise},
                            {"brute_force_s", r.bruteSeconds},
                            {"plan_s", r.plan},
                            {"convolve_s", r.chain},
                            {"peak_rss_bytes", r.peakBytes},
                            {"peak_rss_since_reset", r.peakSinceReset},
                            {"spectral_products", r.products},
                            {"matrix_products_each", r.matrices},
                            {"product_kind", dmg::bench::productKind(r.grid.orientations)},
                            {"floor_s", r.floor.total()},
                            {"floor_fft_s", r.floor.fft},
                            {"floor_products_s", r.floor.products},
                            {"convolve_over_floor", r.chain / r.floor.total()},
                            {"boundary_s", r.boundary},
                            {"monte_carlo_s", r.monteCarlo}});
  out["goals"] = goals;
  out["quick"] = quick;
  out["padding"] = defaults.fourier.padding;
  out["radial_oversampling"] = defaults.fourier.radialOversampling;
  out["threads"] = dmg::detail::workerCount();
  out["peak_rss_bytes"] = processPeak;
  out["run_seconds"] = runTime;
  return dmg::bench::writeJson(jsonPath, out, "bench_workspace") ? 0 : 1;
}
