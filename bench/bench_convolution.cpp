// Convolution benchmark: the DMG transform (include/dmg/transform/fourier.hpp, its fused
// convolve) side by side with rotate-in-space (convolveRotate of include/dmg/transform/direct.hpp,
// equal to the direct sum to ~1e-14, so it is the accuracy reference where the direct sum is too
// slow) and with the DMG's floor — the FFTs and matrix products it cannot avoid at the same
// sizes. Float precision, the library's default threads.
//
//   bench_convolution [--quick] [--json FILE]
//
// 1. One row per size (64²×10, 128²×10, 256²×20, 256²×60; --quick drops 256²×60) on the tests'
//    smooth random fields: the polar grid (radii, products = N×N matrix products per multiply),
//    plan, DMG convolve and rotate times (medians; rotate runs once at 256²×60, ~5 s), the floor
//    (2N forward + N inverse real FFTs of the frame + the products: real N×N for N even,
//    complex for N odd, bench/product_floor.hpp), the ratios, r = quadraticDeviation(rotate,
//    DMG) and mass(DMG)/mass(rotate).
// 2. The same columns at 256²×60 (not with --quick) for the field: f1 = f2 = a Gaussian
//    of σ = 20 cells centred 40 cells from the grid centre, turning with the slice; plus both
//    masses over ∫f1·∫f2 (less than 1 where the result reaches beyond the grid).
// 3. The DMG split into forward (both inputs) / multiply / inverse against the floor's parts.
// 4. The direct sum (convolveDirect) on small dense grids and its extrapolation to 128²×10.
// Then goal lines ("met" / "NOT met": text only, the exit code stays 0 — a timing is never a
// failure), and the process's peak RSS (getrusage; it includes rotate's buffers).
//
// Timings are wall-clock medians on a shared machine; the ratios are what to compare between
// machines and runs. --json FILE writes every printed number.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/detail/parallel.hpp"
#include "dmg/core/progress.hpp"
#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"
#include "support/fields.hpp"
#include "transform/detail/fft.hpp"

#include "bench_json.hpp"
#include "bench_support.hpp"
#include "product_floor.hpp"

namespace {

using dmg::bench::fmtBytes;
using dmg::bench::fmtTime;
using dmg::bench::median;
using dmg::bench::seconds;

using dmg::FieldF;
using dmg::GridSpec;
using Complex = std::complex<float>;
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

/// The field: in slice j a Gaussian of σ = `sigmaCells` cells (peak 1) centred
/// `offsetCells`·(cos 2πj/N, sin 2πj/N) cells from the grid centre.
FieldF turningGaussian(const GridSpec& g, double sigmaCells = 20, double offsetCells = 40) {
  FieldF f(g);
  const double s2 = 2 * sigmaCells * sigmaCells * g.cell * g.cell;
  for (int j = 0; j < g.orientations; ++j) {
    const double cx = offsetCells * g.cell * std::cos(g.theta(j));
    const double cy = offsetCells * g.cell * std::sin(g.theta(j));
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        const double dx = g.x(ix) - cx, dy = g.y(iy) - cy;
        f(ix, iy, j) = static_cast<float>(std::exp(-(dx * dx + dy * dy) / s2));
      }
  }
  return f;
}

// ---- the DMG convolution, whole and split ------------------------------------------------

struct DmgTimes {
  double plan = 0, convolve = 0, forward = 0, multiply = 0, inverse = 0;  // forward: both inputs
};

/// Medians over `reps` of t.convolve (the fused path; its last result in `result`) and, one
/// after the other, of forward (both inputs), multiply and inverse.
DmgTimes timeDmg(const dmg::DmgFourier<float>& t, const FieldF& f1, const FieldF& f2, int reps,
                 FieldF& result, dmg::Progress& progress) {
  std::vector<double> conv, fwd, mul, inv;
  for (int r = 0; r < reps; ++r) {
    conv.push_back(seconds([&] { result = t.convolve(f1, f2); }));
    progress.advance();
  }
  for (int r = 0; r < reps; ++r) {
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

// ---- the floor: the same FFTs and matrix products, nothing else -------------------------

struct FloorTimes {
  double fftForward = 0, products = 0, fftInverse = 0;
  double total() const { return fftForward + products + fftInverse; }
};

/// 2N forward and N inverse real FFTs of the padded frame (parallel over slices) and the
/// t.products() N×N products of one multiply (product_floor.hpp: real for N even, complex for
/// N odd), as the library runs them but without padding copies, interpolation, or gathering
/// the matrices from the spectra.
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

// ---- one row: DMG, floor and rotate on the same inputs -----------------------------------

struct Row {
  GridSpec grid;
  int frameX = 0, frameY = 0, radii = 0, nphi = 0;
  std::size_t points = 0, products = 0;
  int dmgReps = 0, rotateReps = 0;
  DmgTimes dmg;
  FloorTimes floor;
  double rotate = 0;                                   // median seconds
  double r = 0;                                        // quadraticDeviation(rotate, DMG)
  double massDmg = 0, massRotate = 0, massInputs = 0;  // massInputs = ∫f1·∫f2
  double dmgOverFloor() const { return dmg.convolve / floor.total(); }
  double rotateOverDmg() const { return rotate / dmg.convolve; }
  double massRatio() const { return massDmg / massRotate; }
};

std::size_t rowSteps(int dmgReps, int rotateReps) { return 1 + 3 * dmgReps + rotateReps; }

Row measureRow(const GridSpec& g, const FieldF& f1, const FieldF& f2, int dmgReps, int rotateReps,
               dmg::Progress& progress) {
  Row row;
  row.grid = g;
  row.dmgReps = dmgReps;
  row.rotateReps = rotateReps;
  std::unique_ptr<dmg::DmgFourier<float>> t;
  const double plan = seconds([&] { t = std::make_unique<dmg::DmgFourier<float>>(g); });
  progress.advance();
  row.frameX = t->paddedNx();
  row.frameY = t->paddedNy();
  row.radii = t->radii();
  row.nphi = t->nphi();
  row.points = t->points();
  row.products = t->products();
  FieldF viaDmg, viaRotate;
  row.dmg = timeDmg(*t, f1, f2, dmgReps, viaDmg, progress);
  row.dmg.plan = plan;
  row.floor = timeFloor(*t, f1, dmgReps, progress);
  t.reset();
  std::vector<double> times;
  for (int r = 0; r < rotateReps; ++r) {
    times.push_back(seconds([&] { viaRotate = dmg::convolveRotate(f1, f2, 2.0); }));
    progress.advance();
  }
  row.rotate = median(times);
  row.r = dmg::quadraticDeviation(viaRotate, viaDmg);
  row.massDmg = viaDmg.mass();
  row.massRotate = viaRotate.mass();
  row.massInputs = f1.mass() * f2.mass();
  return row;
}

void printTable(const std::vector<Row>& rows, bool inputMass) {
  std::printf("%-12s %-9s %5s %8s | %8s %8s %8s %8s | %8s %8s %9s %9s", "grid", "frame", "radii",
              "products", "plan", "DMG", "rotate", "floor", "DMG/flr", "rot/DMG", "r", "mDMG/mrot");
  if (inputMass) std::printf(" %9s %9s", "mDMG/in", "mrot/in");
  std::printf("\n");
  for (const Row& r : rows) {
    const std::string frame = std::to_string(r.frameY) + "x" + std::to_string(r.frameX);
    std::printf("%-12s %-9s %5d %8zu | %8s %8s %8s %8s | %7.2fx %7.2fx %9.2e %9.6f",
                label(r.grid).c_str(), frame.c_str(), r.radii, r.products,
                fmtTime(r.dmg.plan).c_str(), fmtTime(r.dmg.convolve).c_str(),
                fmtTime(r.rotate).c_str(), fmtTime(r.floor.total()).c_str(), r.dmgOverFloor(),
                r.rotateOverDmg(), r.r, r.massRatio());
    if (inputMass)
      std::printf(" %9.6f %9.6f", r.massDmg / r.massInputs, r.massRotate / r.massInputs);
    std::printf("\n");
  }
}

json rowJson(const Row& r) {
  return {{"grid", label(r.grid)},
          {"frame", {r.frameY, r.frameX}},
          {"radii", r.radii},
          {"nphi_outer", r.nphi},
          {"points", r.points},
          {"products", r.products},
          {"product_kind", dmg::bench::productKind(r.grid.orientations)},
          {"dmg_reps", r.dmgReps},
          {"rotate_reps", r.rotateReps},
          {"plan_s", r.dmg.plan},
          {"convolve_s", r.dmg.convolve},
          {"forward_s", r.dmg.forward},
          {"multiply_s", r.dmg.multiply},
          {"inverse_s", r.dmg.inverse},
          {"rotate_s", r.rotate},
          {"floor",
           {{"fft_forward_s", r.floor.fftForward},
            {"products_s", r.floor.products},
            {"fft_inverse_s", r.floor.fftInverse},
            {"total_s", r.floor.total()}}},
          {"dmg_over_floor", r.dmgOverFloor()},
          {"rotate_over_dmg", r.rotateOverDmg()},
          {"forward_over_fft", r.dmg.forward / r.floor.fftForward},
          {"multiply_over_products", r.dmg.multiply / r.floor.products},
          {"inverse_over_fft", r.dmg.inverse / r.floor.fftInverse},
          {"r_vs_rotate", r.r},
          {"mass_dmg", r.massDmg},
          {"mass_rotate", r.massRotate},
          {"mass_inputs", r.massInputs},
          {"mass_dmg_over_rotate", r.massRatio()},
          {"mass_dmg_over_inputs", r.massDmg / r.massInputs},
          {"mass_rotate_over_inputs", r.massRotate / r.massInputs}};
}

/// The row of `rows` where key(row) is largest.
template <class Key>
const Row& worst(const std::vector<const Row*>& rows, Key key) {
  const Row* w = rows.front();
  for (const Row* r : rows)
    if (key(*r) > key(*w)) w = r;
  return *w;
}

// ---- table 4: helpers for the direct sum's scaling fit ------------------------------------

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
    int cells, n, dmgReps, rotateReps;
  };
  std::vector<Shape> shapes = {{64, 10, 5, 3}, {128, 10, 5, 3}, {256, 20, 5, 3}, {256, 60, 3, 1}};
  if (opt.quick) shapes = {{64, 10, 3, 3}, {128, 10, 3, 3}, {256, 20, 3, 1}};
  const Shape gaussianShape{256, 60, 3, 1};
  const std::vector<Shape> directShapes = {
      {16, 4, 3, 0}, {24, 4, 3, 0}, {32, 4, 3, 0}, {16, 8, 3, 0}};
  const int directReps = opt.quick ? 1 : 3;

  std::size_t steps = directShapes.size();
  for (const Shape& s : shapes) steps += rowSteps(s.dmgReps, s.rotateReps);
  if (!opt.quick) steps += rowSteps(gaussianShape.dmgReps, gaussianShape.rotateReps);
  dmg::Progress progress("bench_convolution", steps);

  // 1. Smooth random fields, every size.
  std::vector<Row> smoothRows;
  for (const Shape& s : shapes) {
    const GridSpec g = GridSpec::centered(s.cells, s.cells, s.n, kCell);
    const FieldF f1 = smoothField(g, 1), f2 = smoothField(g, 2);
    smoothRows.push_back(measureRow(g, f1, f2, s.dmgReps, s.rotateReps, progress));
  }

  // 2. The turning Gaussian, f1 = f2, at 256²×60.
  std::vector<Row> gaussianRows;
  if (!opt.quick) {
    const GridSpec g =
        GridSpec::centered(gaussianShape.cells, gaussianShape.cells, gaussianShape.n, kCell);
    const FieldF f = turningGaussian(g);
    gaussianRows.push_back(
        measureRow(g, f, f, gaussianShape.dmgReps, gaussianShape.rotateReps, progress));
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

  // ---- the tables ----
  json out;
  out["machine"] = {{"hardware_concurrency", std::thread::hardware_concurrency()},
                    {"threads", dmg::detail::workerCount()},
                    {"precision", "float"},
                    {"quick", opt.quick}};
  std::printf("DMG convolution benchmark: float, %u threads (hardware_concurrency %u)%s\n",
              dmg::detail::workerCount(), std::thread::hardware_concurrency(),
              opt.quick ? ", --quick" : "");
  std::printf(
      "Timings are wall-clock medians on a shared machine; the ratios are the meaningful "
      "numbers.\n\n");

  std::printf(
      "1. DMG (fused convolve, default options) side by side with rotate in space "
      "(convolveRotate, padding 2)\n   and the floor; smooth random fields "
      "(test::randomSmoothField seeds 1, 2)\n");
  printTable(smoothRows, false);
  std::string reps;
  for (const Row& r : smoothRows)
    reps +=
        (reps.empty() ? "" : ", ") + std::to_string(r.dmgReps) + "/" + std::to_string(r.rotateReps);
  std::printf(
      "products: NxN matrix products per multiply (real for N even, complex for N odd);\n"
      "DMG, floor, rotate: medians of (DMG/rotate runs per row) %s;\n"
      "floor: 2N fwd + N inv real FFTs of the frame + the products;\n"
      "r = sum|rotate - DMG|^2 / sum|rotate|^2; mDMG/mrot = mass(DMG) / mass(rotate)\n",
      reps.c_str());
  for (const Row& r : smoothRows) out["smooth"].push_back(rowJson(r));

  if (!gaussianRows.empty()) {
    std::printf(
        "\n2. The issue's field: f1 = f2 = Gaussian, sigma 20 cells, centred 40 cells "
        "from the grid centre, turning with the slice\n");
    printTable(gaussianRows, true);
    std::printf(
        "mDMG/in, mrot/in: mass over int f1 * int f2 (below 1 where the result reaches "
        "beyond the grid)\n");
    for (const Row& r : gaussianRows) out["gaussian"].push_back(rowJson(r));
  }

  std::printf(
      "\n3. DMG split (forward = both inputs; medians, one after the other) against the "
      "floor's parts\n");
  std::printf("%-12s %-8s | %9s %9s %9s | %9s %9s %9s | %8s %8s %8s\n", "grid", "fields", "forward",
              "multiply", "inverse", "fft fwd", "products", "fft inv", "fwd/fft", "mul/prod",
              "inv/fft");
  auto splitRow = [](const Row& r, const char* fields) {
    const FloorTimes& f = r.floor;
    std::printf("%-12s %-8s | %9s %9s %9s | %9s %9s %9s | %7.2fx %7.2fx %7.2fx\n",
                label(r.grid).c_str(), fields, fmtTime(r.dmg.forward).c_str(),
                fmtTime(r.dmg.multiply).c_str(), fmtTime(r.dmg.inverse).c_str(),
                fmtTime(f.fftForward).c_str(), fmtTime(f.products).c_str(),
                fmtTime(f.fftInverse).c_str(), r.dmg.forward / f.fftForward,
                r.dmg.multiply / f.products, r.dmg.inverse / f.fftInverse);
  };
  for (const Row& r : smoothRows) splitRow(r, "smooth");
  for (const Row& r : gaussianRows) splitRow(r, "gaussian");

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
  double dmgTarget = 0;
  for (const Row& r : smoothRows)
    if (r.grid.nx == 128 && r.grid.orientations == 10) dmgTarget = r.dmg.convolve;
  std::printf("time ~ work^%.3f; extrapolated to %s (work %.3g): %s, %.0fx the DMG\n", fit.exponent,
              label(target).c_str(), work(target), fmtTime(directTarget).c_str(),
              directTarget / dmgTarget);
  out["direct"]["exponent"] = fit.exponent;
  out["direct"]["extrapolated"] = {{"grid", label(target)},
                                   {"work", work(target)},
                                   {"seconds", directTarget},
                                   {"over_dmg", directTarget / dmgTarget}};

  // ---- goals (text only: a timing is never a failure) ----
  std::printf("\n");
  json goals = json::array();
  auto goal = [&](const std::string& text, std::optional<bool> met, const std::string& measured,
                  double value) {
    dmg::bench::printGoal(goals, text, met, measured, value, "not measured (--quick)");
  };
  char buf[160];
  const Row* big = nullptr;
  for (const Row& r : smoothRows)
    if (r.grid.nx == 256 && r.grid.orientations == 60) big = &r;
  if (big) {
    std::snprintf(buf, sizeof buf, "%s (smooth fields)", fmtTime(big->dmg.convolve).c_str());
    goal("256x256x60 DMG convolve <= 0.5 s", big->dmg.convolve <= 0.5, buf, big->dmg.convolve);
    std::snprintf(buf, sizeof buf, "%.2fx", big->dmgOverFloor());
    goal("256x256x60 DMG within 2x of its floor", big->dmgOverFloor() <= 2, buf,
         big->dmgOverFloor());
  } else {
    goal("256x256x60 DMG convolve <= 0.5 s", std::nullopt, "no 256x256x60 row", 0);
  }
  struct Set {
    const char* name;
    const std::vector<Row>* rows;
  };
  for (const Set& set :
       {Set{"smooth fields", &smoothRows}, Set{"issue's Gaussian", &gaussianRows}}) {
    if (set.rows->empty()) continue;
    std::vector<const Row*> rows;
    for (const Row& r : *set.rows) rows.push_back(&r);
    const Row& wr = worst(rows, [](const Row& r) { return r.r; });
    std::snprintf(buf, sizeof buf, "largest %.2e (%s)", wr.r, label(wr.grid).c_str());
    goal(std::string("r <= 1e-4 at every size, ") + set.name, wr.r <= 1e-4, buf, wr.r);
    auto massOff = [](const Row& r) { return std::abs(r.massRatio() - 1); };
    const Row& wm = worst(rows, massOff);
    std::snprintf(buf, sizeof buf, "largest %.4f%% (%s)", 100 * massOff(wm),
                  label(wm.grid).c_str());
    goal(std::string("|mass(DMG)/mass(rotate) - 1| <= 0.2% at every size, ") + set.name,
         massOff(wm) <= 0.002, buf, massOff(wm));
  }
  {
    std::vector<const Row*> rows;
    for (const std::vector<Row>* set : {&smoothRows, &gaussianRows})
      for (const Row& r : *set)
        if (r.grid.sliceSize() * r.grid.orientations >= 128u * 128u * 10u) rows.push_back(&r);
    const Row& slowest = worst(rows, [](const Row& r) { return -r.rotateOverDmg(); });
    std::snprintf(buf, sizeof buf, "smallest rotate/DMG %.2fx (%s)", slowest.rotateOverDmg(),
                  label(slowest.grid).c_str());
    goal("DMG faster than rotate at every size >= 128x128x10", slowest.rotateOverDmg() > 1, buf,
         slowest.rotateOverDmg());
  }

  out["goals"] = goals;
  const double rss = dmg::bench::peakRssBytes();
  std::printf(
      "\nPeak RSS of the process: %s (includes rotate's buffers, the reference results and "
      "the split run's spectra)\n",
      fmtBytes(rss).c_str());
  std::printf("Run time: %.1f s\n", runTime);
  out["peak_rss_bytes"] = rss;
  out["run_seconds"] = runTime;
  if (!dmg::bench::writeJson(opt.json, out, "bench_convolution")) return 1;
  return 0;
}
