// Building the overlap grid: rasters, FFT correlations, the classes (cspace.hpp explains the
// margins and why the classes are sound).
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>

#include "core/detail/parallel.hpp"
#include "cspace/detail/cspace_plan.hpp"
#include "cspace/detail/cspace_storage.hpp"
#include "dmg/core/progress.hpp"
#include "transform/detail/fft.hpp"
#include "transform/detail/ring_grid.hpp"

namespace dmg {
namespace {

using Complex = std::complex<double>;

/// The direct method refuses builds of more multiply-adds than this (about a minute).
constexpr double kMaxDirectOperations = 2e10;

/// The dmg method's interpolation between the FFT frame's spectrum and the polar rings.
constexpr detail::Kernel kPolarKernel = detail::Kernel::Cubic;
/// The robot's polar spectrum: single precision, since c is stored as a float.
using PolarValue = std::complex<float>;
/// A bin's taps into the polar slots (Keys' cubic: 4 rings × 4 angles; unused taps weigh 0),
/// each slot as its (ring, φ) block and rotation n (slot = block·N + n, ring_grid.hpp), so that
/// turning needs no division. N <= 4096 (cspace_grid.cpp) fits the 16 bits.
struct BinTaps {
  static constexpr int kCount = 16;
  std::int32_t block[kCount];
  std::uint16_t rotation[kCount];
  float weight[kCount];
};

/// The FFT frame's side limit in pixels (grid plus the robot's kernel on both sides).
constexpr double kMaxFrameSide = 1 << 20;

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

/// A cell h' whose FFT frame stays within kMaxFrameSide for a grid over the same state box
/// and a dilated robot reaching `reach` metres at the current cell. At h' the box takes at
/// most side/h' + 1 cells, and the margin grows by less than 2h' (cell·√2/2 plus the free
/// test's slack), so the pad is at most reach/h' + 4 cells: the frame is at most
/// (side + 2·reach)/h' + 9 pixels; 16 leaves room for the printed rounding.
double minimumCell(const GridSpec& grid, double reach) {
  const double side = std::max(grid.nx, grid.ny) * grid.cell;  // the state box, rounded up
  return (side + 2 * reach) / (kMaxFrameSide - 16);
}

void checkOptions(const CspaceOptions& o) {
  if (!(o.rimValue >= 1) || !std::isfinite(o.rimValue))
    throw std::invalid_argument("option 'rim' value V: expected a finite number >= 1");
  if (!(o.rimScale >= 1) || !std::isfinite(o.rimScale))
    throw std::invalid_argument("option 'rim' scale k: expected a finite number >= 1");
  if (!(o.margin >= 0) || !std::isfinite(o.margin))
    throw std::invalid_argument("option 'margin': expected a finite distance >= 0 (metres)");
  if (o.nphi < 0) throw std::invalid_argument("option 'nphi': expected >= 1 (or 0 for automatic)");
}

}  // namespace

namespace detail {

Plan makePlan(const World& world, const Robot& robot, const Box2& bounds, const CspaceOptions& o) {
  checkOptions(o);
  Plan p;
  p.grid = cspaceGrid(bounds, o);
  const double h = p.grid.cell;
  p.robot = robot.shape;
  const double robotArea = area(p.robot);
  if (p.robot.empty() || !(robotArea > 0))
    throw std::invalid_argument("robot '" + robot.source + "': its shape has no area");
  CspaceBuildInfo& info = p.info;
  info.method = o.method;
  info.rimValue = o.rimValue;
  info.rimScale = o.rimScale;
  info.robotMaxRadius = maxRadius(p.robot);
  info.robotArea = robotArea;
  info.displacement = worstCaseDisplacement(p.grid, info.robotMaxRadius);
  info.margin = o.margin == 0 ? info.displacement : o.margin;
  if (info.margin < info.displacement)
    throw std::invalid_argument("option 'margin': " + std::to_string(o.margin) +
                                " m is below the worst-case displacement to the nearest sample, " +
                                std::to_string(info.displacement) +
                                " m (cell·√2/2 + 2·r_max·sin(π/2N)); use at least that");
  // δ of the free test (cspace.hpp), plus slack for rounding: Boost.Geometry snaps offset
  // polygons to ~1e-8 of their extent (geometry.cpp), so offsets get 1e-6 of it.
  const double slack = 1e-6 * (info.robotMaxRadius + h);
  info.dilation = info.margin + kFreeSlack * h + slack;
  info.worldDigest = geometryDigest(world.obstacles);
  info.robotDigest = geometryDigest(robot.shape);
  info.stateBounds = bounds;
  if (o.rimValue > 1 && o.rimScale > 1) p.inner = scaled(p.robot, 1.0 / o.rimScale);
  try {
    p.dilated = dilate(p.robot, info.dilation);
    p.eroded = erode(p.robot, info.margin + slack);
  } catch (const std::exception& e) {  // Boost.Geometry's integer rescaling can overflow
    throw std::invalid_argument("robot '" + robot.source +
                                "': offsetting its shape by the margin " + number(info.dilation) +
                                " m (cell " + number(h) + " m): " + e.what() +
                                "; expected a cell and margin within a few "
                                "orders of magnitude of the robot's size");
  }
  // The kernel half-width in cells, in double: a cell far below the robot's size (a default
  // cell that follows a tiny map) makes it overflow any integer, so it is refused before any
  // pixel count is formed in integers.
  const double reach = maxRadius(p.dilated);
  const double padCells = std::ceil(reach / h) + 1;
  const double wide = p.grid.nx + 2 * padCells, high = p.grid.ny + 2 * padCells;
  if (!(wide <= kMaxFrameSide && high <= kMaxFrameSide))
    throw std::invalid_argument(
        "option 'cell': a cell of " + number(h) + " m" +
        (o.cell == 0 ? " (the default: the state box's longer side / " +
                           std::to_string(o.cellsPerSide) + ", from map '" + world.source + "')"
                     : std::string()) +
        " makes the FFT frame " + number(std::max(wide, high)) + " pixels per side (the grid " +
        p.grid.describe() + " plus the dilated robot's radius of " + number(reach) +
        " m on each side); expected at most 2^20: use a cell of at least " +
        number(minimumCell(p.grid, reach)) + " m");
  p.pad = static_cast<int>(padCells);
  const int wideFrame = p.grid.nx + 2 * p.pad, highFrame = p.grid.ny + 2 * p.pad;
  p.frame = PixelFrame{detail::goodRealFftSize(wideFrame), detail::goodRealFftSize(highFrame), h,
                       p.grid.originX - p.pad * h, p.grid.originY - p.pad * h};
  p.kernel = PixelFrame{2 * p.pad + 1, 2 * p.pad + 1, h, -p.pad * h, -p.pad * h};
  if (o.method == OverlapMethod::Dmg)
    p.polar = detail::RingGrid::make(p.frame.nx, p.frame.ny, h, p.grid.orientations, o.nphi, 1.0,
                                     1.0, 0, kPolarKernel);
  info.nphi = o.method == OverlapMethod::Dmg ? p.polar.maxNphi() : 0;
  p.threads = o.threads ? o.threads : detail::workerCount();
  p.threads =
      std::max(1u, std::min<unsigned>(p.threads, static_cast<unsigned>(p.grid.orientations)));
  return p;
}

}  // namespace detail

namespace {

using detail::kCollisionPairs;
using detail::KernelRasters;
using detail::kernelRasters;
using detail::kHalf;
using detail::makePlan;
using detail::Plan;
using detail::thresholded;
using detail::touchedObstacles;
using detail::weightedRaster;

MemoryEstimate estimate(const Plan& p, bool storeOverlap) {
  MemoryEstimate m;
  const std::size_t samples = p.grid.size();
  m.result = packedClassBytes(samples) + (storeOverlap ? samples * sizeof(float) : 0);
  const std::size_t real = static_cast<std::size_t>(p.frame.nx) * p.frame.ny * sizeof(double);
  const std::size_t half =
      static_cast<std::size_t>(p.frame.ny) * (p.frame.nx / 2 + 1) * sizeof(Complex);
  // The banded kernel transforms' buffers (Correlator::Buffers::band and work, 4 of each).
  const std::size_t band =
      4 * ((2 * static_cast<std::size_t>(p.pad) + 1) * p.frame.nx * sizeof(double) +
           detail::BandRealFft2D<double>::workSize(p.frame.ny, p.frame.nx, p.pad, p.pad) *
               sizeof(Complex));
  const std::size_t spectra = (storeOverlap ? 4 : 3) * half;  // the obstacles' (Correlator)
  // Two phases: the spectra are made from the obstacle raster and its touched raster, one
  // frame per thread; both are freed before the workers allocate their FFT buffers and a
  // slice of classes.
  const std::size_t setup = 2 * real + std::min<std::size_t>(p.threads, 4) * real;
  const std::size_t workers = p.threads * (real + half + band + p.grid.sliceSize());
  m.working = spectra + std::max(setup, workers);
  if (p.info.method == OverlapMethod::Dmg && storeOverlap)
    m.working += p.polar.points() * sizeof(PolarValue) + p.polar.bins() * sizeof(BinTaps);
  if (p.info.method ==
      OverlapMethod::Direct)  // no FFT: the raster, 4 thresholded, 4 slices per worker
    m.working = 5 * real + p.threads * (4 * sizeof(double) + 1) * p.grid.sliceSize();
  return m;
}

std::size_t availableMemory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return std::size_t(4) << 30;  // no /proc: assume 4 GiB
}

std::string gib(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f GiB", bytes / 1073741824.0);
  return text;
}

}  // namespace

namespace detail {

std::vector<double> weightedRaster(const Plan& p, double theta, const CspaceOptions& o) {
  const Pose2 turn{0, 0, theta};
  std::vector<double> w = rasterizeCoverage(transformed(p.robot, turn), p.kernel);
  if (!p.inner.empty()) {  // V in the rim, 1 inside: V·cov(R) − (V − 1)·cov(R/k)
    const std::vector<double> in = rasterizeCoverage(transformed(p.inner, turn), p.kernel);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = o.rimValue * w[i] - (o.rimValue - 1) * in[i];
  }
  return w;
}

std::vector<double> thresholded(std::vector<double> coverage, double above) {
  for (double& v : coverage) v = v > above ? 1.0 : 0.0;
  return coverage;
}

bool vertexPixel(const Point2& v, const PixelFrame& frame, int& ix, int& iy) {
  const double fx = std::floor((v.x - frame.originX) / frame.cell + 0.5);
  const double fy = std::floor((v.y - frame.originY) / frame.cell + 0.5);
  if (!(fx >= 0 && fy >= 0 && fx < frame.nx && fy < frame.ny)) return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

std::vector<double> touchedObstacles(const std::vector<double>& coverage,
                                     const PolygonSet& obstacles, const PixelFrame& frame) {
  std::vector<double> t = thresholded(coverage, kTouchedCoverage);
  auto mark = [&](const Ring& ring) {
    int ix, iy;
    for (const Point2& v : ring)
      if (vertexPixel(v, frame, ix, iy))
        t[static_cast<std::size_t>(iy) * frame.nx + static_cast<std::size_t>(ix)] = 1.0;
  };
  for (const Polygon& polygon : obstacles) {
    mark(polygon.outer);
    for (const Ring& hole : polygon.holes) mark(hole);
  }
  return t;
}

KernelRasters kernelRasters(const Plan& p, double theta, const CspaceOptions& o) {
  const Pose2 turn{0, 0, theta};
  KernelRasters k;
  k.weighted = weightedRaster(p, theta, o);
  k.touched =
      thresholded(rasterizeCoverage(transformed(p.dilated, turn), p.kernel), kTouchedCoverage);
  const std::vector<double> eroded = p.eroded.empty()
                                         ? std::vector<double>(k.weighted.size(), 0.0)
                                         : rasterizeCoverage(transformed(p.eroded, turn), p.kernel);
  for (int i = 0; i < 3; ++i) k.eroded[i] = thresholded(eroded, kCollisionPairs[i].robot);
  return k;
}

}  // namespace detail

namespace {

/// m for packing a slice's two counts into one FFT (Correlator::correlateCounts), or 0 when
/// they must not share one. m is one more than the largest possible touched count (the
/// touched kernel's pixels: each meets at most one obstacle pixel per sample). Packing is
/// exact while the FFTs' absolute error stays ≪ ½: a double FFT's error is at most about
/// 4ε·log2(P) of the array's L2 norm (forward and inverse, P pixels), which is at most √P
/// times its largest value m·(C + 1); packing is used when that bound is below 0.1. The
/// counts alone (unpacked) are what the classes always rested on.
double packingBase(const KernelRasters& k, const Plan& p) {
  double touched = 0, collision = 0;
  for (double v : k.touched) touched += v;
  for (const std::vector<double>& e : k.eroded)
    for (double v : e) collision += v;
  const double m = touched + 1;
  const double pixels = static_cast<double>(p.frame.nx) * p.frame.ny;
  const double errorBound =
      4 * 2.3e-16 * std::log2(pixels) * std::sqrt(pixels) * m * (collision + 1);
  return errorBound < 0.1 ? m : 0;
}

/// a·conj(b), written out: std::complex's product also checks for NaN (Annex G), a branch
/// per value in loops that are memory-bound otherwise.
inline Complex timesConj(const Complex& a, const Complex& b) {
  return {a.real() * b.real() + a.imag() * b.imag(), a.imag() * b.real() - a.real() * b.imag()};
}

/// FFT correlation of kernels with the obstacle rasters (double precision throughout).
class Correlator {
 public:
  /// The obstacles' spectra: their coverage (only when c is wanted) and the three
  /// thresholded rasters, one per thread at a time. Each is stored divided by the frame
  /// size, the inverse FFT's missing factor, so that no product pays for it again.
  Correlator(const Plan& p, const std::vector<double>& obstacles,
             const std::vector<double>& touched, bool coverage)
      : plan_(p), fft_(p.frame.ny, p.frame.nx), band_(p.frame.ny, p.frame.nx, p.pad, p.pad) {
    struct Job {
      Which which;
      double threshold;  // below 0: the coverage itself
    };
    std::vector<Job> jobs{{Touched, kTouchedCoverage}, {Half, kHalf}, {Full, kFullCoverage}};
    if (coverage) jobs.push_back({Coverage, -1});
    for (const Job& job : jobs)
      spectra_[job.which] = detail::FftBuffer<Complex>(fft_.complexSize());
    const double scale = 1.0 / (static_cast<double>(p.frame.nx) * p.frame.ny);
    detail::parallelFor(
        static_cast<long>(jobs.size()),
        [&](long begin, long end) {
          detail::FftBuffer<double> frame(fft_.realSize());
          for (long n = begin; n < end; ++n) {
            const double t = jobs[n].threshold;
            if (jobs[n].which == Touched)
              std::copy(touched.begin(), touched.end(), frame.data());
            else
              for (std::size_t i = 0; i < obstacles.size(); ++i)
                frame[i] = t < 0 ? obstacles[i] : obstacles[i] > t ? 1.0 : 0.0;
            detail::FftBuffer<Complex>& s = spectra_[jobs[n].which];
            fft_.forward(frame.data(), s.data());
            for (std::size_t i = 0; i < s.size(); ++i) s[i] *= scale;
          }
        },
        p.threads);
  }

  enum Which { Coverage, Touched, Half, Full };
  /// The obstacle raster of kCollisionPairs[i].
  static Which pairObstacle(int i) { return i == 0 ? Half : i == 1 ? Full : Touched; }

  /// Per thread. One band and work buffer per count kernel (the touched robot and the three
  /// collision pairs), whose spectra are made in step.
  static constexpr int kCountKernels = 4;
  struct Buffers {
    detail::FftBuffer<double> real;
    detail::FftBuffer<Complex> half;
    std::vector<detail::FftBuffer<double>> band;   // kernels' rows in the frame's width
    std::vector<detail::FftBuffer<Complex>> work;  // the banded transform's scratch
    Buffers(const detail::RealFft2D<double>& f, const detail::BandRealFft2D<double>& k)
        : real(f.realSize()), half(f.complexSize()) {
      for (int i = 0; i < kCountKernels; ++i) {
        band.emplace_back(k.bandSize());
        work.emplace_back(k.workSize());
      }
    }
  };
  Buffers buffers() const { return Buffers(fft_, band_); }

  /// The half spectrum of a kernel raster into b.half (see multiplyKernel).
  void kernelSpectrum(const std::vector<double>& kernel, Buffers& b) const {
    placeKernel(kernel, b.band[0]);
    band_.forward(b.band[0].data(), b.half.data(), b.work[0].data());
  }

  /// b.half holds a kernel spectrum K̂; leaves Σ_y O(y)·K(y − x) in b.real (frame layout).
  void correlateSpectrum(Which which, Buffers& b) const {
    const detail::FftBuffer<Complex>& o = spectrum(which);
    for (std::size_t i = 0; i < b.half.size(); ++i) b.half[i] = timesConj(o[i], b.half[i]);
    fft_.inverse(b.half.data(), b.real.data());
  }

  /// Both counts of a slice by one inverse FFT: leaves T + m·C in b.real, T the touched count
  /// (Σ_y Touched(y)·touched(y − x)) and C the collision count (the sum over the collision
  /// pairs of their correlations, >= 1 exactly when one of them is). Both are non-negative
  /// integers and T < m, so they are the remainder and quotient of the rounded value by m
  /// (classifyPacked), exact while the FFT's error stays ≪ 0.5 (packingBase). The four
  /// kernels' spectra are made in step, block by block, so the sum is written once.
  /// Weighted: wT·T + wC·C (1 and m packed; 0 and 1 for C alone, when T is correlated
  /// on its own).
  void correlateCounts(const KernelRasters& k, double wT, double wC, Buffers& b) const {
    const std::vector<double>* kernels[kCountKernels] = {&k.touched, &k.eroded[0], &k.eroded[1],
                                                         &k.eroded[2]};
    const Complex* o[kCountKernels] = {spectrum(Touched).data(), spectrum(pairObstacle(0)).data(),
                                       spectrum(pairObstacle(1)).data(),
                                       spectrum(pairObstacle(2)).data()};
    for (int i = 0; i < kCountKernels; ++i) {
      placeKernel(*kernels[i], b.band[i]);
      band_.transformRows(b.band[i].data(), b.work[i].data());
    }
    Complex* dst = b.half.data();
    const std::size_t h = band_.halfCols(), p = band_.blocks();
    for (int k2 = 0; k2 < band_.blocks(); ++k2) {
      const Complex* rows[kCountKernels];
      for (int i = 0; i < kCountKernels; ++i) rows[i] = band_.transformBlock(k2, b.work[i].data());
      for (int k1 = 0; k1 < band_.blockRows(); ++k1) {
        const std::size_t at = (k2 + p * k1) * h, r = k1 * h;
        for (std::size_t c = 0; c < h; ++c)
          dst[at + c] = wT * timesConj(o[0][at + c], rows[0][r + c]) +
                        wC * (timesConj(o[1][at + c], rows[1][r + c]) +
                              timesConj(o[2][at + c], rows[2][r + c]) +
                              timesConj(o[3][at + c], rows[3][r + c]));
      }
    }
    fft_.inverse(b.half.data(), b.real.data());
  }

  void correlate(const std::vector<double>& kernel, Which which, Buffers& b) const {
    multiplyKernel(kernel, which, b);
    fft_.inverse(b.half.data(), b.real.data());
  }

  /// The correlations at grid row iy after correlate(): element ix is sample (ix, iy).
  const double* gridRow(const Buffers& b, int iy) const {
    return b.real.data() + static_cast<std::size_t>(iy + plan_.pad) * plan_.frame.nx + plan_.pad;
  }

 private:
  /// A kernel raster into `band`, placed with its reference pixel at frame index 0: kernel
  /// row v is frame row v − pad (wrapping), the band the banded transform expects.
  void placeKernel(const std::vector<double>& kernel, detail::FftBuffer<double>& band) const {
    band.zero();
    const int n = plan_.kernel.nx, pad = plan_.pad, fx = plan_.frame.nx;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        const double value = kernel[static_cast<std::size_t>(v) * n + u];
        if (value == 0) continue;
        const int x = (u - pad + fx) % fx;
        band[static_cast<std::size_t>(v) * fx + x] = value;
      }
  }

  /// b.half = Ô·conj(K̂) for a kernel raster: its spectrum is used block by block as the
  /// banded transform makes it, never stored whole (one pass over b.half and Ô).
  void multiplyKernel(const std::vector<double>& kernel, Which which, Buffers& b) const {
    placeKernel(kernel, b.band[0]);
    const Complex* o = spectrum(which).data();
    Complex* dst = b.half.data();
    const std::size_t h = band_.halfCols(), p = band_.blocks();
    const int q = band_.blockRows();
    band_.forEachBlock(b.band[0].data(), b.work[0].data(), [&](int k2, const Complex* rows) {
      for (int k1 = 0; k1 < q; ++k1) {
        const std::size_t at = (k2 + p * k1) * h;
        const Complex* kr = rows + k1 * h;
        for (std::size_t c = 0; c < h; ++c) dst[at + c] = timesConj(o[at + c], kr[c]);
      }
    });
  }

  const Plan& plan_;
  detail::RealFft2D<double> fft_;
  detail::BandRealFft2D<double> band_;  // kernel spectra (their rows are a band of the frame's)
  const detail::FftBuffer<Complex>& spectrum(Which w) const { return spectra_[w]; }
  detail::FftBuffer<Complex> spectra_[4];  // by Which
};

/// The paper's rotation: the robot's spectrum once on the ring grid; orientation j reads it
/// turned by j rotation steps, which on ring k is a shift of j·N_φ(k) angles, and
/// interpolates back to the Cartesian bins. Keys' cubic kernel both ways, as the transform's
/// default (fourier.hpp): one sample per frequency step is then enough.
class PolarRobot {
 public:
  PolarRobot(const Plan& p, const Correlator& c, const std::vector<double>& kernel0) : plan_(p) {
    const detail::RingGrid& g = p.polar;
    if (g.points() > static_cast<std::size_t>(INT32_MAX))
      throw std::invalid_argument(
          "method 'dmg': the polar grid of " + std::to_string(g.points()) +
          " points is too large to index; use method 'rotate' or a larger cell");
    Correlator::Buffers b = c.buffers();
    c.kernelSpectrum(kernel0, b);
    const int n = g.orientations;
    // Stencils into the spectrum computed point by point: stored, they would take ~150 bytes
    // per polar point for a single use. Values in the slot layout (ring_grid.hpp), one slice.
    polar_.resize(g.points());
    detail::parallelFor(
        g.radii,
        [&](long begin, long end) {
          detail::Stencil<double> st;
          for (long k = begin; k < end; ++k)
            for (int t = 0; t < g.angles(static_cast<int>(k)); ++t) {
              detail::polarPointStencil(g, kPolarKernel, static_cast<int>(k), t, st);
              Complex v(0);
              for (int i = 0; i < st.count; ++i) {
                const Complex s = b.half[st.index[i]];
                v += st.weight[i] * (st.conjugate[i] ? std::conj(s) : s);
              }
              polar_[g.offset(static_cast<int>(k), t, 0) / n] = PolarValue(v);
            }
        },
        p.threads);
    // The way back is the same for every orientation but for the shift: stored, and not
    // zero-filled first (default-initialised: every tap is written below).
    taps_.reset(new BinTaps[g.bins()]);
    detail::parallelFor(
        g.frameY,
        [&](long begin, long end) {
          detail::Stencil<float> st;
          for (long row = begin; row < end; ++row)
            for (int col = 0; col < g.halfX; ++col) {
              detail::binStencil(g, kPolarKernel, static_cast<int>(row), col, st);
              BinTaps& t = taps_[static_cast<std::size_t>(row) * g.halfX + col];
              for (int i = 0; i < BinTaps::kCount; ++i) {
                const std::int32_t slot = i < st.count ? st.index[i] : 0;
                t.block[i] = slot / n;
                t.rotation[i] = static_cast<std::uint16_t>(slot % n);
                t.weight[i] = i < st.count ? st.weight[i] : 0.0f;
              }
            }
        },
        p.threads);
  }

  /// K̂(A_j⁻¹ p) at every half-spectrum bin, into `half`: turning by j reads rotation
  /// n − j (mod N) of the same (ring, φ) block.
  void rotatedSpectrum(int j, detail::FftBuffer<Complex>& half) const {
    const int n = plan_.polar.orientations;
    for (std::size_t bin = 0; bin < plan_.polar.bins(); ++bin) {
      const BinTaps& t = taps_[bin];
      std::complex<float> v(0);
      for (int i = 0; i < BinTaps::kCount; ++i) {
        const int r = t.rotation[i];
        const std::size_t from =
            static_cast<std::size_t>(t.block[i]) * n + (r >= j ? r - j : r - j + n);
        v += t.weight[i] * polar_[from];
      }
      half[bin] = Complex(v);
    }
  }

 private:
  const Plan& plan_;
  std::unique_ptr<BinTaps[]> taps_;
  std::vector<PolarValue> polar_;
};

/// Σ_u obstacles[x + u]·kernel[u] at every grid sample of one slice (the Direct method).
void directCorrelate(const Plan& p, const std::vector<double>& obstacles,
                     const std::vector<double>& kernel, std::vector<double>& out) {
  const int n = p.kernel.nx, fx = p.frame.nx;
  out.assign(p.grid.sliceSize(), 0.0);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const double w = kernel[static_cast<std::size_t>(v) * n + u];
      if (w == 0) continue;
      for (int iy = 0; iy < p.grid.ny; ++iy) {
        const double* row = obstacles.data() + static_cast<std::size_t>(iy + v) * fx + u;
        double* dst = out.data() + static_cast<std::size_t>(iy) * p.grid.nx;
        for (int ix = 0; ix < p.grid.nx; ++ix) dst[ix] += w * row[ix];
      }
    }
}

/// A slice's classes from its two counts (cspace.hpp), in two passes so that each count can
/// be read where its correlation left it: free where no pixel is touched by both, then
/// collision among the rest where the collision count is >= 1, band otherwise.
/// `count(iy)` points at grid row iy of the count.
template <class Row>
void classifyFree(const GridSpec& g, const Row& touchedCount, std::uint8_t* classes) {
  for (int iy = 0; iy < g.ny; ++iy) {
    const double* t = touchedCount(iy);
    std::uint8_t* c = classes + static_cast<std::size_t>(iy) * g.nx;
    for (int ix = 0; ix < g.nx; ++ix)
      c[ix] = static_cast<std::uint8_t>(t[ix] < 0.5 ? CellClass::Free : CellClass::Band);
  }
}
template <class Row>
void classifyCollision(const GridSpec& g, const Row& collisionCount, std::uint8_t* classes) {
  constexpr auto kBand = static_cast<std::uint8_t>(CellClass::Band);
  for (int iy = 0; iy < g.ny; ++iy) {
    const double* n = collisionCount(iy);
    std::uint8_t* c = classes + static_cast<std::size_t>(iy) * g.nx;
    for (int ix = 0; ix < g.nx; ++ix)
      if (c[ix] == kBand && n[ix] > 0.5) c[ix] = static_cast<std::uint8_t>(CellClass::Collision);
  }
}

/// The same from the packed counts T + m·C of Correlator::correlateCounts: C is the rounded
/// quotient by m (T + ½ + rounding lies in [0, m), so the floor is exact), T what is left.
template <class Row>
void classifyPacked(const GridSpec& g, const Row& packed, double m, std::uint8_t* classes) {
  const double perM = 1.0 / m;  // (T + ½)/m is at least ½/m from an integer: no division needed
  for (int iy = 0; iy < g.ny; ++iy) {
    const double* v = packed(iy);
    std::uint8_t* c = classes + static_cast<std::size_t>(iy) * g.nx;
    for (int ix = 0; ix < g.nx; ++ix) {
      const double collision = std::floor((v[ix] + 0.5) * perM), touched = v[ix] - collision * m;
      c[ix] = static_cast<std::uint8_t>(touched < 0.5     ? CellClass::Free
                                        : collision > 0.5 ? CellClass::Collision
                                                          : CellClass::Band);
    }
  }
}

/// c = weighted correlation / weighted area, clamped to [0, 1] (rounding), for one slice.
/// By the reciprocal: a division per sample cost more than the rest of the loop, and the
/// product differs from the quotient by an ulp of a double, far below c's float.
template <class Row>
void storeOverlap(const GridSpec& g, const Row& weighted, double weightedArea, float* c) {
  const double perArea = 1.0 / weightedArea;
  for (int iy = 0; iy < g.ny; ++iy) {
    const double* w = weighted(iy);
    float* dst = c + static_cast<std::size_t>(iy) * g.nx;
    for (int ix = 0; ix < g.nx; ++ix)
      dst[ix] = static_cast<float>(std::clamp(w[ix] * perArea, 0.0, 1.0));
  }
}

/// Ors a slice's classes into the packed grid at sample `first`.
void packSlice(const std::uint8_t* classes, std::size_t n, std::size_t first,
               std::uint8_t* packed) {
  std::size_t i = 0;
  if (first % 4 == 0)  // whole bytes: four samples at a time
    for (; i + 4 <= n; i += 4)
      packed[(first + i) / 4] |= static_cast<std::uint8_t>(
          classes[i] | classes[i + 1] << 2 | classes[i + 2] << 4 | classes[i + 3] << 6);
  for (; i < n; ++i) {
    const std::size_t s = first + i;
    packed[s / 4] = static_cast<std::uint8_t>(packed[s / 4] | (classes[i] << (2 * (s % 4))));
  }
}

}  // namespace

MemoryEstimate estimateCspaceMemory(const World& world, const Robot& robot, const Box2& bounds,
                                    const CspaceOptions& options) {
  return estimate(makePlan(world, robot, bounds, options), options.storeOverlap);
}

OverlapGrid buildOverlapGrid(const World& world, const Robot& robot, const Box2& bounds,
                             const CspaceOptions& options) {
  const Plan plan = makePlan(world, robot, bounds, options);
  const MemoryEstimate need = estimate(plan, options.storeOverlap);
  const std::size_t limit = options.memoryLimit ? options.memoryLimit : availableMemory() / 10 * 8;
  if (need.total() > limit)
    throw std::runtime_error(
        "the grid " + plan.grid.describe() + " needs " + gib(need.total()) + " (" +
        gib(need.result) + " result, " + gib(need.working) + " working), more than the " +
        gib(limit) + " allowed; use a larger cell, fewer orientations or no overlap values");
  if (options.method == OverlapMethod::Direct) {
    const double ops = 5.0 * plan.grid.size() * plan.kernel.nx * plan.kernel.ny;
    if (ops > kMaxDirectOperations)
      throw std::invalid_argument(
          "method 'direct' would take " + std::to_string(ops) +
          " multiply-adds; it is a reference for small grids — use dmg or rotate");
  }

  auto storage = std::make_shared<OverlapGrid::Storage>();
  storage->spec = plan.grid;
  storage->info = plan.info;
  storage->ownedClasses.assign(packedClassBytes(plan.grid.size()), 0);
  if (options.storeOverlap)
    storage->ownedOverlap.resize(plan.grid.size());  // unset: all written below

  std::vector<double> obstacles = rasterizeCoverage(world.obstacles, plan.frame);
  std::unique_ptr<Correlator> correlator;
  std::unique_ptr<PolarRobot> polarRobot;
  std::vector<double> touchedRaster = touchedObstacles(obstacles, world.obstacles, plan.frame),
                      pairObstacles[3];
  if (options.method == OverlapMethod::Direct) {
    for (int i = 0; i < 3; ++i)
      pairObstacles[i] = thresholded(obstacles, kCollisionPairs[i].obstacle);
  } else {
    correlator = std::make_unique<Correlator>(plan, obstacles, touchedRaster, options.storeOverlap);
    std::vector<double>().swap(obstacles);  // the spectra hold everything the FFTs need
    std::vector<double>().swap(touchedRaster);
    if (options.method == OverlapMethod::Dmg && options.storeOverlap)  // only c uses it
      polarRobot =
          std::make_unique<PolarRobot>(plan, *correlator, weightedRaster(plan, 0.0, options));
  }

  const GridSpec& g = plan.grid;
  std::mutex packMutex;
  Progress progress("C-space " + std::string(toString(options.method)), g.orientations,
                    options.progress,
                    options.progressAlways ? ProgressOutput::Always : ProgressOutput::Terminal);
  detail::parallelFor(
      g.orientations,
      [&](long begin, long end) {
        std::vector<std::uint8_t> classes(g.sliceSize());
        std::vector<double> weighted, touched, full, term;  // Direct only
        std::unique_ptr<Correlator::Buffers> b;
        if (correlator) b = std::make_unique<Correlator::Buffers>(correlator->buffers());
        // Each correlation is read in place: row iy of the FFT frame, or of a Direct slice.
        const auto frameRow = [&](int iy) { return correlator->gridRow(*b, iy); };
        const auto sliceRow = [&](const std::vector<double>& v) {
          return [&v, &g](int iy) { return v.data() + static_cast<std::size_t>(iy) * g.nx; };
        };
        for (long jl = begin; jl < end; ++jl) {
          const int j = static_cast<int>(jl);
          const KernelRasters k = kernelRasters(plan, g.theta(j), options);
          double weightedArea = 0;
          for (double v : k.weighted) weightedArea += v;
          float* c =
              options.storeOverlap ? storage->ownedOverlap.data() + g.sliceSize() * j : nullptr;
          if (options.method == OverlapMethod::Direct) {
            directCorrelate(plan, touchedRaster, k.touched, touched);
            full.assign(g.sliceSize(), 0.0);  // Σ over the collision pairs
            for (int i = 0; i < 3; ++i) {
              directCorrelate(plan, pairObstacles[i], k.eroded[i], term);
              for (std::size_t s = 0; s < full.size(); ++s) full[s] += term[s];
            }
            classifyFree(g, sliceRow(touched), classes.data());
            classifyCollision(g, sliceRow(full), classes.data());
            if (c) {
              directCorrelate(plan, obstacles, k.weighted, weighted);
              storeOverlap(g, sliceRow(weighted), weightedArea, c);
            }
          } else {
            const double m = packingBase(k, plan);
            if (m > 0) {
              correlator->correlateCounts(k, 1, m, *b);
              classifyPacked(g, frameRow, m, classes.data());
            } else {  // counts too large to share one FFT exactly: one each
              correlator->correlate(k.touched, Correlator::Touched, *b);
              classifyFree(g, frameRow, classes.data());
              correlator->correlateCounts(k, 0, 1, *b);
              classifyCollision(g, frameRow, classes.data());
            }
            if (c) {
              if (polarRobot) {
                polarRobot->rotatedSpectrum(j, b->half);
                correlator->correlateSpectrum(Correlator::Coverage, *b);
              } else {
                correlator->correlate(k.weighted, Correlator::Coverage, *b);
              }
              storeOverlap(g, frameRow, weightedArea, c);
            }
          }
          {
            // Slices need not start on a byte boundary: pack under a lock.
            std::lock_guard<std::mutex> lock(packMutex);
            packSlice(classes.data(), g.sliceSize(), g.sliceSize() * j,
                      storage->ownedClasses.data());
          }
          progress.advance();
        }
      },
      plan.threads);
  progress.finish();

  storage->classes = storage->ownedClasses.data();
  storage->classBytes = storage->ownedClasses.size();
  storage->overlap = options.storeOverlap ? storage->ownedOverlap.data() : nullptr;
  summarizeClasses(*storage);
  return OverlapGrid(std::move(storage));
}

}  // namespace dmg
