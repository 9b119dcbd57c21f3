// Whole-arm densities: brute force per segment, spectral chain, boundary mode (see header).
#include "dmg/arm/convolved_density.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/detail/field_check.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/core/progress.hpp"

namespace dmg {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Products needed for a run of m equal factors.
int runProducts(int m, bool doubling) {
  if (!doubling) return m - 1;
  int squarings = 0, ones = 0;  // ⌊log₂ m⌋ squarings, one product per further set bit
  for (int v = m; v > 0; v >>= 1) {
    if (v > 1) ++squarings;
    ones += v & 1;
  }
  return squarings + ones - 1;
}

/// x^m by repeated squaring (or m − 1 sequential products) with `mul` an associative
/// product; powers of one x commute, so the order inside the run is free.
template <class V, class Mul>
V power(V x, int m, bool doubling, Mul&& mul) {
  if (!doubling) {
    V acc = x;
    for (int k = 1; k < m; ++k) acc = mul(acc, x);
    return acc;
  }
  std::optional<V> acc;
  for (;;) {
    if (m & 1) {
      if (!acc)
        acc = (m == 1) ? std::move(x) : x;
      else
        acc = mul(*acc, x);
    }
    m >>= 1;
    if (m == 0) break;
    x = mul(x, x);
  }
  return std::move(*acc);
}

void checkArm(const Arm& arm, const GridSpec& grid, const char* who) {
  if (arm.segments.empty())
    throw std::invalid_argument(std::string(who) + ": the arm has no segments");
  grid.validate();
  for (std::size_t i = 0; i < arm.segments.size(); ++i)
    if (!arm.segments[i].bruteForceFeasible())
      throw std::invalid_argument(std::string(who) + ": segment " + std::to_string(i) + " (" +
                                  arm.segments[i].describe() +
                                  ") has more configurations than the brute-force limit 2^32; "
                                  "split it");
}

/// Products (or convolutions) of the whole chain: inside the runs, then between them.
std::size_t chainProducts(const std::vector<SegmentRun>& runs, bool doubling) {
  std::size_t n = runs.size() - 1;
  for (const SegmentRun& r : runs) n += runProducts(r.count, doubling);
  return n;
}

template <class T>
void scaleField(Field<T>& f, double s) {
  if (s == 1.0) return;
  for (T& v : f.values()) v = static_cast<T>(v * s);
}

/// 1 on every sample whose 3×3 neighbourhood in its slice holds a value > cut, else 0.
/// Why dilate: the convolution is sampled at cell centres, while brute force marks a cell
/// when any frame lands in its box; a frame within half a cell of the reachable region's rim
/// can land in a cell whose centre is outside it.
template <class T>
Field<T> dilateAboveThreshold(const Field<T>& c, T cut) {
  const GridSpec& g = c.spec();
  Field<T> out(g);
  for (int j = 0; j < g.orientations; ++j) {
    const T* in = c.slice(j);
    T* o = out.slice(j);
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        if (!(in[static_cast<std::size_t>(iy) * g.nx + ix] > cut)) continue;
        for (int y = std::max(0, iy - 1); y <= std::min(g.ny - 1, iy + 1); ++y)
          for (int x = std::max(0, ix - 1); x <= std::min(g.nx - 1, ix + 1); ++x)
            o[static_cast<std::size_t>(y) * g.nx + x] = T(1);
      }
  }
  return out;
}

}  // namespace

bool sameSegment(const ArmSegment& a, const ArmSegment& b) {
  return a.type() == b.type() && a.modules() == b.modules() &&
         a.statesPerModule() == b.statesPerModule() && a.lMin() == b.lMin() &&
         a.lMax() == b.lMax() && a.s() == b.s() && a.links() == b.links();
}

std::vector<SegmentRun> segmentRuns(const Arm& arm) {
  std::vector<SegmentRun> runs;
  for (std::size_t i = 0; i < arm.segments.size(); ++i) {
    if (!runs.empty() && sameSegment(arm.segments[runs.back().first], arm.segments[i]))
      ++runs.back().count;
    else
      runs.push_back({i, 1});
  }
  return runs;
}

ArmSegment joinedSegment(const Arm& arm) {
  if (arm.segments.empty()) throw std::invalid_argument("joinedSegment: the arm has no segments");
  const ArmSegment& first = arm.segments.front();
  for (const ArmSegment& s : arm.segments) {
    const bool same =
        s.type() == first.type() &&
        (s.type() == ArmSegment::Type::Revolute
             ? s.stops() == first.stops()
             : s.lMin() == first.lMin() && s.lMax() == first.lMax() && s.s() == first.s());
    if (!same)
      throw std::invalid_argument(
          "brute force of the whole arm needs segments of one kind (same type; same l_min, "
          "l_max, s or same stops); got " +
          first.describe() + " and " + s.describe());
  }
  if (first.type() == ArmSegment::Type::BinaryVgt)
    return ArmSegment::binaryVgt(arm.modules(), first.lMin(), first.lMax(), first.s());
  std::vector<double> links;
  for (const ArmSegment& s : arm.segments)
    links.insert(links.end(), s.links().begin(), s.links().end());
  return ArmSegment::revolute(links, first.stops());
}

template <class T>
Field<T> convolveChain(const DmgFourier<T>& transform, const std::vector<const Field<T>*>& factors,
                       const std::vector<int>& counts, const std::vector<double>& scales,
                       bool doubling, int* convolutions, Progress* progress) {
  if (factors.empty() || factors.size() != counts.size() || factors.size() != scales.size())
    throw std::invalid_argument(
        "convolveChain: expected as many counts and scales as factors (>= 1)");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (!factors[i] || factors[i]->spec() != transform.grid())
      throw std::invalid_argument("convolveChain: factor " + std::to_string(i) +
                                  " does not live on the transform's grid " +
                                  transform.grid().describe());
    if (counts[i] < 1)
      throw std::invalid_argument("convolveChain: expected counts >= 1, got " +
                                  std::to_string(counts[i]));
  }
  // One product (two segments, or a run of two identical ones): the fused convolution, which
  // never stores the inputs' polar spectra; the same numbers as forward, multiply, inverse.
  const bool single = (factors.size() == 2 && counts[0] == 1 && counts[1] == 1) ||
                      (factors.size() == 1 && counts[0] == 2);
  if (single) {
    Field<T> a = *factors[0];
    scaleField(a, scales[0]);
    Field<T> b = a;
    if (factors.size() == 2) {
      b = *factors[1];
      scaleField(b, scales[1]);
    }
    if (progress)
      for (std::size_t i = 0; i < factors.size(); ++i) progress->advance();
    Field<T> out = transform.convolve(a, b);
    if (progress) progress->advance();
    if (convolutions) *convolutions = 1;
    return out;
  }
  int products = 0;
  auto mul = [&](const PolarSpectrum<T>& a, const PolarSpectrum<T>& b) {
    ++products;
    PolarSpectrum<T> p = transform.multiply(a, b);
    if (progress) progress->advance();
    return p;
  };
  std::optional<PolarSpectrum<T>> total;
  for (std::size_t i = 0; i < factors.size(); ++i) {
    Field<T> scaled = *factors[i];
    scaleField(scaled, scales[i]);
    PolarSpectrum<T> spectrum = transform.forward(scaled);
    if (progress) progress->advance();
    PolarSpectrum<T> run = power(std::move(spectrum), counts[i], doubling, mul);
    // Base first: the product so far is applied at the base, the new run on its end frame.
    total = total ? mul(*total, run) : std::move(run);
  }
  if (convolutions) *convolutions = products;
  return transform.inverse(*total);
}

template <class T>
Field<T> armDensity(const Arm& arm, const GridSpec& grid, const ArmDensityOptions& options,
                    ArmDensityStats* stats) {
  checkArm(arm, grid, "armDensity");
  const std::vector<SegmentRun> runs = segmentRuns(arm);
  // Progress units: one brute force and one forward transform per run, one per product.
  Progress progress("workspace density", 2 * runs.size() + chainProducts(runs, options.doubling),
                    options.progress);
  ArmDensityStats st;
  st.configurations = arm.configurationCount();

  auto t0 = Clock::now();
  std::vector<Field<T>> densities;
  long double kept = 1;  // whole-arm configurations whose every segment stays on the grid
  for (const SegmentRun& r : runs) {
    const ArmSegment& seg = arm.segments[r.first];
    BinningStats bs;
    densities.push_back(bruteForceDensity<T>(seg, grid, options.threads, &bs));
    kept *= std::pow(static_cast<long double>(bs.configurations - bs.dropped), r.count);
    progress.advance();
  }
  st.bruteForceSegments = static_cast<int>(runs.size());
  st.dropped = st.configurations - kept;
  st.bruteForceSeconds = secondsSince(t0);

  const double total = static_cast<double>(st.configurations);
  if (!(total / grid.cellVolume() < static_cast<double>(std::numeric_limits<T>::max())))
    throw std::overflow_error("armDensity: a density of " + std::to_string(total) +
                              " configurations per cell volume overflows the field's precision");
  t0 = Clock::now();
  Field<T> result;
  if (runs.size() == 1 && runs.front().count == 1) {
    result = std::move(densities.front());  // one segment: its brute force is exact
  } else {
    FourierOptions fo = options.fourier;
    if (fo.threads == 0) fo.threads = options.threads;
    const DmgFourier<T> transform(grid, fo);
    std::vector<const Field<T>*> factors;
    std::vector<int> counts;
    std::vector<double> scales;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      factors.push_back(&densities[i]);
      counts.push_back(runs[i].count);
      scales.push_back(1.0 / static_cast<double>(arm.segments[runs[i].first].configurationCount()));
    }
    result = convolveChain(transform, factors, counts, scales, options.doubling, &st.convolutions,
                           &progress);
    scaleField(result, total);
  }
  progress.finish();
  st.convolutionSeconds = secondsSince(t0);
  // The last guard before a density is handed out: products of densities can leave the
  // field's range even when each factor is in it, and a NaN must never become a "result".
  detail::requireFinite(result, "armDensity",
                        "a cell whose products of densities fit the field's floating-point range");
  if (stats) *stats = st;
  return result;
}

template <class T>
Field<T> armReachableSet(const Arm& arm, const GridSpec& grid, const ArmDensityOptions& options,
                         ArmDensityStats* stats) {
  checkArm(arm, grid, "armReachableSet");
  if (!(options.boundaryThreshold >= 0 && options.boundaryThreshold < 1))
    throw std::invalid_argument("armReachableSet: expected a threshold in [0, 1), got " +
                                std::to_string(options.boundaryThreshold));
  const std::vector<SegmentRun> runs = segmentRuns(arm);
  Progress progress("workspace boundary", runs.size() + chainProducts(runs, options.doubling),
                    options.progress);
  ArmDensityStats st;
  st.configurations = arm.configurationCount();

  auto t0 = Clock::now();
  std::vector<Field<T>> indicators;
  for (const SegmentRun& r : runs) {
    indicators.push_back(
        supportIndicator(bruteForceDensity<T>(arm.segments[r.first], grid, options.threads)));
    progress.advance();
  }
  st.bruteForceSegments = static_cast<int>(runs.size());
  st.bruteForceSeconds = secondsSince(t0);

  t0 = Clock::now();
  std::optional<DmgFourier<T>> transform;
  // One convolution of two indicators, thresholded back to an indicator (paper §4.2).
  auto step = [&](const Field<T>& a, const Field<T>& b) {
    if (!transform) {
      FourierOptions fo = options.fourier;
      if (fo.threads == 0) fo.threads = options.threads;
      transform.emplace(grid, fo);
    }
    const PolarSpectrum<T> sa = transform->forward(a);
    const Field<T> c = transform->inverse(
        &a == &b ? transform->multiply(sa, sa) : transform->multiply(sa, transform->forward(b)));
    const auto [lo, hi] = std::minmax_element(c.values().begin(), c.values().end());
    st.minValue = *lo;
    st.maxValue = *hi;
    if (*hi > 0) st.noise = std::max(st.noise, -static_cast<double>(*lo) / *hi);
    const T cut = static_cast<T>(options.boundaryThreshold * st.maxValue);
    ++st.convolutions;
    progress.advance();
    return dilateAboveThreshold(c, cut);
  };
  std::optional<Field<T>> total;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Field<T> run = power(std::move(indicators[i]), runs[i].count, options.doubling, step);
    total = total ? step(*total, run) : std::move(run);
  }
  progress.finish();
  st.convolutionSeconds = secondsSince(t0);
  if (stats) *stats = st;
  return std::move(*total);
}

template Field<float> convolveChain(const DmgFourier<float>&,
                                    const std::vector<const Field<float>*>&,
                                    const std::vector<int>&, const std::vector<double>&, bool, int*,
                                    Progress*);
template Field<double> convolveChain(const DmgFourier<double>&,
                                     const std::vector<const Field<double>*>&,
                                     const std::vector<int>&, const std::vector<double>&, bool,
                                     int*, Progress*);
template Field<float> armDensity(const Arm&, const GridSpec&, const ArmDensityOptions&,
                                 ArmDensityStats*);
template Field<double> armDensity(const Arm&, const GridSpec&, const ArmDensityOptions&,
                                  ArmDensityStats*);
template Field<float> armReachableSet(const Arm&, const GridSpec&, const ArmDensityOptions&,
                                      ArmDensityStats*);
template Field<double> armReachableSet(const Arm&, const GridSpec&, const ArmDensityOptions&,
                                       ArmDensityStats*);

}  // namespace dmg
