// Convolution benchmark: the DMG transform (include/dmg/transform/fourier.hpp) against its floor — the
// FFTs and matrix products it cannot avoid at the same sizes — and against the two reference
// methods of include/dmg/transform/direct.hpp. Float precision, the library's default threads.
//
//   bench_convolution [--quick] [--json FILE]
//
// Timings are wall-clock medians; the ratios are what to compare between machines and runs.
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"
#include "dmg/core/progress.hpp"
#include "transform/detail/fft.hpp"
#include "core/detail/parallel.hpp"
#include "support/fields.hpp"

#include "bench_json.hpp"
#include "bench_support.hpp"
#include "product_floor.hpp"

namespace {

using dmg::bench::fmtTime;
using dmg::bench::median;
using dmg::bench::seconds;

using dmg::FieldF;
using dmg::GridSpec;
using Complex = std::complex<float>;
using Matrix = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic>;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kCell = 0.01;

std::string label(const GridSpec& g) {
  return std::to_string(g.nx) + "x" + std::to_string(g.ny) + "x" + std::to_string(g.orientations);
}

/// The tests' smooth random field (a few Gaussian bumps per slice) plus `baseline` everywhere
/// (baseline > 0 leaves no zero sample, so the direct sum skips nothing).
FieldF smoothField(const GridSpec& g, unsigned seed, float baseline = 0) {
  FieldF f = dmg::test::randomSmoothField<float>(g, seed);
  for (float& v : f.values()) v += baseline;
  return f;
}

// ---- 1. the DMG convolution, whole and split ---------------------------------------------

struct DmgTimes {
  double plan = 0, convolve = 0, forward = 0, multiply = 0, inverse = 0;  // forward: both inputs
};

DmgTimes timeDmg(const dmg::DmgFourier<float>& t, const FieldF& f1, const FieldF& f2, int reps,
                 dmg::Progress& progress) {
  std::vector<double> conv, fwd, mul, inv;
  for (int r = 0; r < reps; ++r) {
    conv.push_back(seconds([&] { (void)t.convolve(f1, f2); }));
    dmg::PolarSpectrum<float> s1, s2, g;
    fwd.push_back(seconds([&] {
      s1 = t.forward(f1);
      s2 = t.forward(f2);
    }));
    mul.push_back(seconds([&] { g = t.multiply(s1, s2); }));
    inv.push_back(seconds([&] { (void)t.inverse(g); }));
    progress.advance();
  }
  return {0, median(conv), median(fwd), median(mul), median(inv)};
}

// ---- 2. the floor: the same FFTs and matrix products, nothing else -------------------------

struct FloorTimes {
  double fftForward = 0, products = 0, fftInverse = 0;
  double total() const { return fftForward + products + fftInverse; }
};

/// 2N forward and N inverse real FFTs of the padded frame (parallel over slices) and
/// t.products() N×N products (product_floor.hpp: real for N even), as the library runs them
/// but without padding copies, interpolation, or gathering the matrices from the spectra.
FloorTimes timeFloor(const dmg::DmgFourier<float>& t, const FieldF& f, int reps,
                     dmg::Progress& progress) {
  using dmg::detail::FftBuffer;
  using dmg::detail::parallelFor;
  const GridSpec& g = t.grid();
  const int n = g.orientations;
  const dmg::detail::RealFft2D<float> fft(t.paddedNy(), t.paddedNx());
  std::vector<FftBuffer<float>> frames;  // slice j of f in the corner of a zero frame
  for (int j = 0; j < n; ++j) {
    frames.emplace_back(fft.realSize());
    for (int iy = 0; iy < g.ny; ++iy)
      std::copy_n(f.slice(j) + iy * g.nx, g.nx, frames.back().data() + iy * fft.cols());
  }
  std::vector<FftBuffer<Complex>> spectra;
  for (int s = 0; s < 2 * n; ++s) spectra.emplace_back(fft.complexSize());

  std::vector<double> fwd, mul, inv;
  for (int r = 0; r < reps; ++r) {
    fwd.push_back(seconds([&] {  // r2c out of place keeps its input
      parallelFor(2 * n, [&](long begin, long end) {
        for (long s = begin; s < end; ++s) fft.forward(frames[s % n].data(), spectra[s].data());
      });
    }));
    mul.push_back(dmg::bench::timeMatrixProducts(t));
    inv.push_back(seconds([&] {  // c2r destroys its input: run it on a copy
      parallelFor(n, [&](long begin, long end) {
        FftBuffer<Complex> half(fft.complexSize());
        FftBuffer<float> out(fft.realSize());
        for (long j = begin; j < end; ++j) {
          std::copy_n(spectra[j].data(), half.size(), half.data());
          fft.inverse(half.data(), out.data());
        }
      });
    }));
    progress.advance();
  }
  return {median(fwd), median(mul), median(inv)};
}

// ---- 4. helpers for the direct sum's scaling fit ---------------------------------------------

double work(const GridSpec& g) {  // cells² · N²
  const double cells = static_cast<double>(g.nx) * g.ny;
  return cells * cells * g.orientations * g.orientations;
}

struct Fit {
  double exponent = 0, logScale = 0;
  double at(double w) const { return std::exp(logScale + exponent * std::log(w)); }
};

Fit fitPowerLaw(const std::vector<double>& w, const std::vector<double>& t) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    mx += std::log(w[i]) / w.size();
    my += std::log(t[i]) / w.size();
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    sxy += (std::log(w[i]) - mx) * (std::log(t[i]) - my);
    sxx += (std::log(w[i]) - mx) * (std::log(w[i]) - mx);
  }
  const double p = sxy / sxx;
  return {p, my - p * mx};
}

struct Options {
  bool quick = false;
  std::string json;
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      opt.quick = true;
    } else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) {
      opt.json = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--json FILE]\n", argv[0]);
      return 2;
    }
  }
  const auto start = Clock::now();

  struct Shape {
    int cells, n, reps;
  };
  std::vector<Shape> dmgShapes = {{128, 10, 5}, {256, 20, 5}, {256, 60, 3}};
  if (opt.quick) dmgShapes = {{128, 10, 1}, {256, 20, 1}};
  const std::vector<Shape> directShapes = {{16, 4, 3}, {24, 4, 3}, {32, 4, 3}, {16, 8, 3}};
  const int rotateReps = opt.quick ? 1 : 3;
  const double rotateBudget = 60;  // seconds: beyond this 256²×60 is estimated, not run
  const int directReps = opt.quick ? 1 : 3;

  std::size_t steps = directShapes.size() + 3;  // + the rotate steps
  for (const Shape& s : dmgShapes) steps += 1 + 2 * s.reps;
  dmg::Progress progress("bench_convolution", steps);

  // 1 + 2. DMG and floor.
  struct DmgRow {
    GridSpec grid;
    int frameX, frameY, radii, nphi, angles;
    DmgTimes dmg;
    FloorTimes floor;
  };
  std::vector<DmgRow> dmgRows;
  for (const Shape& s : dmgShapes) {
    const GridSpec g = GridSpec::centered(s.cells, s.cells, s.n, kCell);
    const FieldF f1 = smoothField(g, 1), f2 = smoothField(g, 2);
    std::unique_ptr<dmg::DmgFourier<float>> t;
    const double plan = seconds([&] { t = std::make_unique<dmg::DmgFourier<float>>(g); });
    progress.advance();
    DmgRow row{g, t->paddedNx(), t->paddedNy(), t->radii(), t->nphi(), t->angles(),
               timeDmg(*t, f1, f2, s.reps, progress), timeFloor(*t, f1, s.reps, progress)};
    row.dmg.plan = plan;
    dmgRows.push_back(row);
  }
  auto dmgTime = [&](int cells, int n) {
    for (const DmgRow& r : dmgRows)
      if (r.grid.nx == cells && r.grid.orientations == n) return r.dmg.convolve;
    return 0.0;
  };

  // 3. Rotate in space, padding 2.
  struct RotateRow {
    GridSpec grid;
    double time;
    bool estimated;
  };
  std::vector<RotateRow> rotateRows;
  for (const Shape& s : std::vector<Shape>{{128, 10, rotateReps}, {256, 20, 1}}) {
    const GridSpec g = GridSpec::centered(s.cells, s.cells, s.n, kCell);
    const FieldF f1 = smoothField(g, 1), f2 = smoothField(g, 2);
    std::vector<double> times;
    for (int r = 0; r < s.reps; ++r)
      times.push_back(seconds([&] { (void)dmg::convolveRotate(f1, f2, 2.0); }));
    rotateRows.push_back({g, median(times), false});
    progress.advance();
  }
  {  // 256²×60: N² pairs of FFTs, so 9× the 256²×20 time; run only if that fits the budget.
    const GridSpec g = GridSpec::centered(256, 256, 60, kCell);
    const double estimate = rotateRows.back().time * 9.0;
    if (!opt.quick && estimate <= rotateBudget) {
      const FieldF f1 = smoothField(g, 1), f2 = smoothField(g, 2);
      rotateRows.push_back({g, seconds([&] { (void)dmg::convolveRotate(f1, f2, 2.0); }), false});
    } else {
      rotateRows.push_back({g, estimate, true});
    }
    progress.advance();
  }

  // 4. The direct sum on small dense grids, and its extrapolation to 128²×10.
  std::vector<double> directWork, directTime;
  for (const Shape& s : directShapes) {
    const GridSpec g = GridSpec::centered(s.cells, s.cells, s.n, kCell);
    const FieldF f1 = smoothField(g, 1, 0.1f), f2 = smoothField(g, 2, 0.1f);
    std::vector<double> times;
    for (int r = 0; r < directReps; ++r)
      times.push_back(seconds([&] { (void)dmg::convolveDirect(f1, f2); }));
    directWork.push_back(work(g));
    directTime.push_back(median(times));
    progress.advance();
  }
  const Fit fit = fitPowerLaw(directWork, directTime);
  const GridSpec target = GridSpec::centered(128, 128, 10, kCell);
  const double directTarget = fit.at(work(target));
  progress.finish();
  const double runTime = std::chrono::duration<double>(Clock::now() - start).count();

  // ---- the table ----
  json out;
  out["machine"] = {{"hardware_concurrency", std::thread::hardware_concurrency()},
                    {"threads", dmg::detail::workerCount()},
                    {"precision", "float"},
                    {"quick", opt.quick}};
  std::printf("DMG convolution benchmark: float, %u threads (hardware_concurrency %u)%s\n",
              dmg::detail::workerCount(), std::thread::hardware_concurrency(),
              opt.quick ? ", --quick" : "");
  std::printf("Timings are wall-clock medians on a shared machine; the ratios are the meaningful "
              "numbers.\n\n");

  std::printf("1. DMG convolution (default options; forward = both inputs)\n");
  std::printf("%-12s %-9s %6s %5s %7s | %9s %9s %9s %9s %9s\n", "grid", "frame", "radii", "nphi",
              "angles", "plan", "convolve", "forward", "multiply", "inverse");
  for (const DmgRow& r : dmgRows) {
    const std::string frame = std::to_string(r.frameY) + "x" + std::to_string(r.frameX);
    std::printf("%-12s %-9s %6d %5d %7d | %9s %9s %9s %9s %9s\n", label(r.grid).c_str(),
                frame.c_str(), r.radii, r.nphi, r.angles, fmtTime(r.dmg.plan).c_str(),
                fmtTime(r.dmg.convolve).c_str(), fmtTime(r.dmg.forward).c_str(),
                fmtTime(r.dmg.multiply).c_str(), fmtTime(r.dmg.inverse).c_str());
  }

  std::printf("\n2. Floor: 2N fwd + N inv real FFTs of the frame, t.products() NxN products "
              "(real for N even)\n");
  std::printf("%-12s %9s %9s %9s %9s | %9s %9s %9s %9s\n", "grid", "fft fwd", "products",
              "fft inv", "floor", "DMG/floor", "fwd/fft", "mul/prod", "inv/fft");
  for (const DmgRow& r : dmgRows) {
    const FloorTimes& f = r.floor;
    std::printf("%-12s %9s %9s %9s %9s | %8.2fx %8.2fx %8.2fx %8.2fx\n", label(r.grid).c_str(),
                fmtTime(f.fftForward).c_str(), fmtTime(f.products).c_str(),
                fmtTime(f.fftInverse).c_str(), fmtTime(f.total()).c_str(),
                r.dmg.convolve / f.total(), r.dmg.forward / f.fftForward,
                r.dmg.multiply / f.products, r.dmg.inverse / f.fftInverse);
    out["dmg"].push_back({{"grid", label(r.grid)},
                          {"frame", {r.frameY, r.frameX}},
                          {"radii", r.radii},
                          {"nphi", r.nphi},
                          {"angles", r.angles},
                          {"plan_s", r.dmg.plan},
                          {"convolve_s", r.dmg.convolve},
                          {"forward_s", r.dmg.forward},
                          {"multiply_s", r.dmg.multiply},
                          {"inverse_s", r.dmg.inverse},
                          {"floor", {{"fft_forward_s", f.fftForward},
                                     {"products_s", f.products},
                                     {"fft_inverse_s", f.fftInverse},
                                     {"total_s", f.total()}}},
                          {"dmg_over_floor", r.dmg.convolve / f.total()}});
  }
  for (const DmgRow& r : dmgRows)
    if (r.grid.nx == 256 && r.grid.orientations == 60) {
      const double ratio = r.dmg.convolve / r.floor.total();
      std::printf("Goal (256x256x60 within 2x of its floor): %s, %.2fx\n",
                  ratio <= 2 ? "met" : "NOT met", ratio);
    }

  std::printf("\n3. Rotate in space (convolveRotate, padding 2)\n");
  std::printf("%-12s %11s %11s %11s\n", "grid", "rotate", "DMG", "rotate/DMG");
  for (const RotateRow& r : rotateRows) {
    const double d = dmgTime(r.grid.nx, r.grid.orientations);
    const std::string t = fmtTime(r.time) + (r.estimated ? "*" : "");
    char ratio[32] = "-";
    if (d > 0) std::snprintf(ratio, sizeof ratio, "%.1fx", r.time / d);
    std::printf("%-12s %11s %11s %11s\n", label(r.grid).c_str(), t.c_str(),
                d > 0 ? fmtTime(d).c_str() : "-", ratio);
    out["rotate"].push_back({{"grid", label(r.grid)},
                             {"seconds", r.time},
                             {"estimated", r.estimated},
                             {"over_dmg", d > 0 ? json(r.time / d) : json(nullptr)}});
  }
  if (rotateRows.back().estimated)
    std::printf("* estimated from 256x256x20 scaled by N^2 (9x), not run\n");

  std::printf("\n4. Direct sum (convolveDirect, dense inputs)\n");
  std::printf("%-12s %12s %11s\n", "grid", "cells^2*N^2", "time");
  for (std::size_t i = 0; i < directShapes.size(); ++i) {
    const Shape& s = directShapes[i];
    const GridSpec g = GridSpec::centered(s.cells, s.cells, s.n, kCell);
    std::printf("%-12s %12.3g %11s\n", label(g).c_str(), directWork[i],
                fmtTime(directTime[i]).c_str());
    out["direct"]["points"].push_back(
        {{"grid", label(g)}, {"work", directWork[i]}, {"seconds", directTime[i]}});
  }
  const double dmgTarget = dmgTime(128, 10);
  std::printf("time ~ work^%.3f; extrapolated to %s (work %.3g): %s, %.0fx the DMG\n",
              fit.exponent, label(target).c_str(), work(target), fmtTime(directTarget).c_str(),
              directTarget / dmgTarget);
  out["direct"]["exponent"] = fit.exponent;
  out["direct"]["extrapolated"] = {{"grid", label(target)},
                                   {"seconds", directTarget},
                                   {"over_dmg", directTarget / dmgTarget}};

  std::printf("\nRun time: %.1f s\n", runTime);
  out["run_seconds"] = runTime;
  if (!dmg::bench::writeJson(opt.json, out, "bench_convolution")) return 1;
  return 0;
}
