// Density-guided inverse kinematics of discretely actuated arms (see include/dmg/arm/arm_ik.hpp).
//
// Every segment's configurations are enumerated once, their end frames kept in the segment's
// base frame. For a remaining frame q (the goal seen from the segment's base), configuration
// c leaves r = e_c⁻¹ q for the tail; position and orientation errors are invariant under the
// common left factor, so the whole search runs in these local frames.
#include "dmg/arm/arm_ik.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "arm/detail/tail_cache.hpp"
#include "core/detail/parallel.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "dmg/arm/segment_density.hpp"

namespace dmg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Convolved tails are computed at the transform's defaults (padding 2, Keys' cubic kernel,
/// fourier.hpp); the code enters the cache digest so that a change of method makes old files
/// stale: 0x…2d320202 was the linear kernel at radial oversampling 2, whose caches are now
/// recomputed.
constexpr std::uint64_t kTailMethod = 0x7461696c2d330301ULL;

/// Every configuration's end frame of one segment in its base frame, index = mixed radix;
/// θ wrapped to (−π, π].
using EndFrames = std::vector<RotatedPose2>;

EndFrames enumerateEndFrames(const ArmSegment& seg) {
  std::vector<Pose2> list{Pose2::identity()};
  for (int m = 0; m < seg.modules(); ++m) {  // module 0 most significant, as the radix says
    std::vector<Pose2> next;
    next.reserve(list.size() * seg.statesPerModule());
    for (const Pose2& a : list)
      for (int k = 0; k < seg.statesPerModule(); ++k) next.push_back(a * seg.moduleTransform(m, k));
    list.swap(next);
  }
  EndFrames f(list.size());
  for (std::size_t i = 0; i < list.size(); ++i)
    f[i] = RotatedPose2::of({list[i].x, list[i].y, wrapAngle(list[i].theta)});
  return f;
}

/// The exact solve of a segment: the configuration minimising |p − r| + w·|Δθ| over all of
/// them, found through square buckets of the end positions searched ring by ring from r's
/// bucket until no closer bucket can hold a better one — exact, like full enumeration (ties go
/// to the lower configuration index), at a few hundred frames per query instead of 2^18.
class ExactSolver {
 public:
  ExactSolver(const EndFrames& f, double weight) : weight_(weight) {
    const auto [xmin, xmax] = std::minmax_element(
        f.begin(), f.end(), [](const RotatedPose2& a, const RotatedPose2& b) { return a.x < b.x; });
    const auto [ymin, ymax] = std::minmax_element(
        f.begin(), f.end(), [](const RotatedPose2& a, const RotatedPose2& b) { return a.y < b.y; });
    const double xlo = xmin->x, xhi = xmax->x, ylo = ymin->y, yhi = ymax->y;
    x0_ = xlo;
    y0_ = ylo;
    b_ = std::max({xhi - xlo, yhi - ylo, 1e-9}) / kBucketsAcross;
    nbx_ = std::min(kBucketsAcross, static_cast<int>((xhi - xlo) / b_)) + 1;
    nby_ = std::min(kBucketsAcross, static_cast<int>((yhi - ylo) / b_)) + 1;
    std::vector<std::uint32_t> bucket(f.size());
    start_.assign(static_cast<std::size_t>(nbx_) * nby_ + 1, 0);
    for (std::size_t i = 0; i < f.size(); ++i) {
      bucket[i] = static_cast<std::uint32_t>(cellY(f[i].y) * nbx_ + cellX(f[i].x));
      ++start_[bucket[i] + 1];
    }
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    points_.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)  // increasing i inside each bucket
      points_[fill[bucket[i]]++] = {f[i].x, f[i].y, f[i].theta, static_cast<std::uint32_t>(i)};
  }

  /// (cost, configuration index); rth in (−π, π].
  std::pair<double, std::uint32_t> solve(double rx, double ry, double rth) const {
    const int bx = cellX(rx), by = cellY(ry);
    double best = kInf;
    std::uint32_t bestIndex = 0;
    auto scan = [&](int ix, int iy) {
      const std::size_t b = static_cast<std::size_t>(iy) * nbx_ + ix;
      for (std::uint32_t p = start_[b]; p < start_[b + 1]; ++p) {
        const Point& q = points_[p];
        const double cost = std::hypot(q.x - rx, q.y - ry) + weight_ * angularDistance(q.th, rth);
        if (cost < best || (cost == best && q.index < bestIndex)) best = cost, bestIndex = q.index;
      }
    };
    const int rings = std::max(nbx_, nby_);
    // Every frame in ring d is at least (d − 1)·b from r along one axis (also when r lies
    // outside the buckets' box: its bucket is then the nearest one on the clamped axes).
    for (int d = 0; d <= rings && !((d - 1) * b_ > best); ++d) {
      for (int iy = by - d; iy <= by + d; ++iy) {
        if (iy < 0 || iy >= nby_) continue;
        const bool edge = iy == by - d || iy == by + d;
        for (int ix = bx - d; ix <= bx + d; ix += (edge || d == 0) ? 1 : 2 * d)
          if (ix >= 0 && ix < nbx_) scan(ix, iy);
      }
    }
    return {best, bestIndex};
  }

 private:
  static constexpr int kBucketsAcross = 64;
  struct Point {
    double x, y, th;
    std::uint32_t index;
  };
  int cellX(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - x0_) / b_)), 0, nbx_ - 1);
  }
  int cellY(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - y0_) / b_)), 0, nby_ - 1);
  }

  double weight_, x0_ = 0, y0_ = 0, b_ = 1;
  int nbx_ = 1, nby_ = 1;
  std::vector<std::uint32_t> start_;
  std::vector<Point> points_;
};

/// Separable Gaussian blur of every slice in x–y, σ in cells (kernel cut at 3σ).
void blurSlices(Field<float>& f, double sigma) {
  if (!(sigma > 0)) return;
  const GridSpec& g = f.spec();
  const int radius = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * radius + 1);
  double sum = 0;
  for (int k = -radius; k <= radius; ++k)
    sum += kernel[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
  for (double& k : kernel) k /= sum;
  std::vector<double> tmp(g.sliceSize());
  for (int j = 0; j < g.orientations; ++j) {
    float* s = f.slice(j);
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        double acc = 0;
        for (int k = std::max(-radius, -ix); k <= std::min(radius, g.nx - 1 - ix); ++k)
          acc += kernel[k + radius] * s[iy * g.nx + ix + k];
        tmp[iy * g.nx + ix] = acc;
      }
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        double acc = 0;
        for (int k = std::max(-radius, -iy); k <= std::min(radius, g.ny - 1 - iy); ++k)
          acc += kernel[k + radius] * tmp[(iy + k) * g.nx + ix];
        s[iy * g.nx + ix] = static_cast<float>(acc);
      }
  }
}

/// 1-D squared distance transform (Felzenszwalb & Huttenlocher 2012) of n values at unit
/// spacing: out[q] = min_p (q − p)² + in[p].
void distance1d(const double* in, int n, double* out, std::vector<int>& v, std::vector<double>& z) {
  v.assign(n, 0);
  z.assign(n + 1, 0);
  auto meet = [&](int q, int p) {  // where the parabolas rooted at q and p intersect
    return ((in[q] + double(q) * q) - (in[p] + double(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double sq = meet(q, v[k]);
    while (sq <= z[k]) sq = meet(q, v[--k]);  // z[0] = −∞ stops it
    v[++k] = q;
    z[k] = sq;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    out[q] = double(q - v[k]) * (q - v[k]) + in[v[k]];
  }
}

/// Per slice, the distance in metres from each sample centre to the nearest sample centre
/// where `support` holds (+inf in a slice without support).
Field<float> supportGap(const Field<float>& density, float cut) {
  const GridSpec& g = density.spec();
  Field<float> gap(g);
  constexpr double kFar = 1e20;  // "no support" in squared cells: finite for the arithmetic,
                                 // far above any real squared distance (< 2^32)
  std::vector<double> a(g.sliceSize()), col(std::max(g.nx, g.ny)), out(std::max(g.nx, g.ny));
  std::vector<int> v;
  std::vector<double> z;
  for (int j = 0; j < g.orientations; ++j) {
    const float* d = density.slice(j);
    for (std::size_t i = 0; i < g.sliceSize(); ++i) a[i] = d[i] > cut ? 0.0 : kFar;
    for (int iy = 0; iy < g.ny; ++iy) {
      distance1d(&a[static_cast<std::size_t>(iy) * g.nx], g.nx, out.data(), v, z);
      std::copy(out.begin(), out.begin() + g.nx,
                a.begin() + static_cast<std::ptrdiff_t>(iy) * g.nx);
    }
    for (int ix = 0; ix < g.nx; ++ix) {
      for (int iy = 0; iy < g.ny; ++iy) col[iy] = a[static_cast<std::size_t>(iy) * g.nx + ix];
      distance1d(col.data(), g.ny, out.data(), v, z);
      for (int iy = 0; iy < g.ny; ++iy) a[static_cast<std::size_t>(iy) * g.nx + ix] = out[iy];
    }
    float* o = gap.slice(j);
    for (std::size_t i = 0; i < g.sliceSize(); ++i)
      o[i] = a[i] >= kFar / 2 ? std::numeric_limits<float>::infinity()
                              : static_cast<float>(std::sqrt(a[i]) * g.cell);
  }
  return gap;
}

/// A tail's density as the sampler reads it, and the distance to its support.
struct Tail {
  Field<float> weights;  ///< noise removed (convolved tails), optionally blurred
  Field<float> gap;      ///< supportGap of the unblurred density

  /// The weight at r. Trilinear is Field::sample's rule (zero outside the box, held beyond
  /// the outermost centres, θ wraps) written out here: this is the sampler's inner loop, run
  /// once per configuration per sample, and inlined it costs about half of the call.
  double at(const Pose2& r, IkLookup mode) const {
    const GridSpec& g = weights.spec();
    if (mode == IkLookup::Nearest) {
      int ix, iy, j;
      return binPose(g, r, ix, iy, j) ? std::max(0.0f, weights(ix, iy, j)) : 0.0;
    }
    const double fx = (r.x - g.originX) / g.cell, fy = (r.y - g.originY) / g.cell;
    if (!(fx >= -0.5 && fy >= -0.5 && fx <= g.nx - 0.5 && fy <= g.ny - 0.5)) return 0.0;
    const double cx = std::clamp(fx, 0.0, g.nx - 1.0), cy = std::clamp(fy, 0.0, g.ny - 1.0);
    const int x0 = std::min(static_cast<int>(cx), g.nx - 1),
              y0 = std::min(static_cast<int>(cy), g.ny - 1);
    const int x1 = std::min(x0 + 1, g.nx - 1), y1 = std::min(y0 + 1, g.ny - 1);
    const double wx = cx - x0, wy = cy - y0;
    const int n = g.orientations;
    double ft = r.theta / kTwoPi * n;
    ft -= std::floor(ft / n) * n;
    int j0 = static_cast<int>(ft);
    if (j0 >= n) j0 = 0;
    const double wt = ft - j0;
    const int j1 = j0 + 1 == n ? 0 : j0 + 1;
    auto bilinear = [&](int j) {
      const float* s = weights.slice(j);
      const double v00 = s[y0 * g.nx + x0], v10 = s[y0 * g.nx + x1];
      const double v01 = s[y1 * g.nx + x0], v11 = s[y1 * g.nx + x1];
      return (1 - wy) * ((1 - wx) * v00 + wx * v10) + wy * ((1 - wx) * v01 + wx * v11);
    };
    const double v = (1 - wt) * bilinear(j0) + (wt > 0 ? wt * bilinear(j1) : 0.0);
    return v > 0 ? v : 0.0;
  }

  double supportRadius = 0;  ///< max over support samples of |centre| + half a cell diagonal

  /// Whether some support sample lies within the tolerances of r, up to the sample's own bin
  /// (it stands for frames up to half a cell diagonal and half a bin of angle from its
  /// centre). Two lower bounds on r's distance to the support: the gap at r's nearest centre
  /// less r's distance to that centre (triangle inequality), and |r| − supportRadius (the
  /// first alone is useless far outside the grid).
  bool near(const Pose2& r, double posTol, double angTol) const {
    const GridSpec& g = gap.spec();
    const double halfDiagonal = g.cell * std::sqrt(0.5);
    if (std::hypot(r.x, r.y) - supportRadius > posTol) return false;
    const int ix =
        std::clamp(static_cast<int>(std::lround((r.x - g.originX) / g.cell)), 0, g.nx - 1);
    const int iy =
        std::clamp(static_cast<int>(std::lround((r.y - g.originY) / g.cell)), 0, g.ny - 1);
    const double slack = std::hypot(r.x - g.x(ix), r.y - g.y(iy));
    const double reach = posTol + halfDiagonal + slack;
    const double th = wrapAngle(r.theta), angReach = angTol + kPi / g.orientations;
    for (int j = 0; j < g.orientations; ++j)
      if (angularDistance(wrapAngle(g.theta(j)), th) <= angReach && gap(ix, iy, j) <= reach)
        return true;
    return false;
  }
};

using Clock = std::chrono::steady_clock;

Arm tailArm(const Arm& arm, std::size_t first) {
  Arm t;
  t.name = arm.name + " tail " + std::to_string(first);
  t.segments.assign(arm.segments.begin() + static_cast<std::ptrdiff_t>(first), arm.segments.end());
  return t;
}

void checkGoal(const Pose2& goal, const char* who) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.theta))
    throw std::invalid_argument(std::string(who) + ": expected a finite goal frame");
}

std::atomic<std::uint64_t> nextSamplerId{1};

/// The base segment's running weight sums for the last goal this thread sampled: they depend
/// on the goal alone, and callers (OMPL's goal sampler, best of k) draw many samples for one
/// goal, which then cost one draw plus the later segments instead of a pass over 2^18
/// lookups. Per thread, so const members stay free of locks; keyed by a sampler id that is
/// never reused (an address could be).
struct BaseWeights {
  std::uint64_t sampler = 0;
  double x = 0, y = 0, theta = 0;
  std::vector<double> running;
};
thread_local BaseWeights tBase;

}  // namespace

struct DensityIkSampler::Impl {
  std::uint64_t id = nextSamplerId++;
  Arm arm;
  IkOptions options;
  std::vector<EndFrames> frames;  ///< per segment
  std::vector<Tail> tails;        ///< tails[i]: segments i..s−1 (i >= 1; tails[0] is empty)
  std::unique_ptr<ExactSolver> last;
  double weight = 1;
  bool fromCache = false;
  std::string cacheStatus;
  double tailSeconds = 0;

  /// w[c] = density of tail i+1 at configuration c's remaining frame; returns the sum.
  void weights(std::size_t segment, const Pose2& q, std::vector<double>& w) const {
    const EndFrames& f = frames[segment];
    const Tail& t = tails[segment + 1];
    w.resize(f.size());
    detail::parallelFor(
        static_cast<long>(f.size()),
        [&](long b, long e) {
          for (long i = b; i < e; ++i)
            w[i] = t.at(f[static_cast<std::size_t>(i)].inverseTimes(q), options.lookup);
        },
        options.threads);
  }

  /// The fallback when no configuration leaves the tail a frame of positive density (the goal
  /// is beyond the tail's reach from every choice): the configuration that ends nearest the
  /// goal's position, so the arm at least stretches towards it.
  std::size_t nearestEnd(std::size_t segment, const Pose2& q) const {
    const EndFrames& f = frames[segment];
    std::size_t best = 0;
    double bestD = kInf;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double d = std::hypot(f[i].x - q.x, f[i].y - q.y);
      if (d < bestD) bestD = d, best = i;
    }
    return best;
  }

  Pose2 advance(std::size_t segment, std::size_t c, const Pose2& q) const {
    Pose2 r = frames[segment][c].inverseTimes(q);
    r.theta = wrapAngle(r.theta);
    return r;
  }

  IkSample makeSample(const std::vector<std::size_t>& chosen, const Pose2& goal) const {
    IkSample out;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const std::vector<int> part = arm.segments[i].configuration(chosen[i]);
      out.states.insert(out.states.end(), part.begin(), part.end());
    }
    out.frame = arm.forward(out.states);
    out.positionError = std::hypot(out.frame.x - goal.x, out.frame.y - goal.y);
    out.orientationError = std::abs(wrapAngle(out.frame.theta - goal.theta));
    return out;
  }

  double cost(const IkSample& s) const { return s.positionError + weight * s.orientationError; }
};

DensityIkSampler::DensityIkSampler(const Arm& arm, const IkOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.arm = arm;
  m.options = options;
  if (arm.segments.empty())
    throw std::invalid_argument("DensityIkSampler: the arm has no segments");
  if (!(options.smoothing >= 0) || !std::isfinite(options.smoothing))
    throw std::invalid_argument("DensityIkSampler: expected smoothing >= 0 (cells)");
  for (std::size_t i = 0; i < arm.segments.size(); ++i)
    if (arm.segments[i].configurationCount() > kMaxIkSegmentConfigurations)
      throw std::invalid_argument(
          "DensityIkSampler: segment " + std::to_string(i) + " (" + arm.segments[i].describe() +
          ") has more than 2^24 configurations, too many to enumerate per sample; split it");
  const double reach = arm.reach();
  m.weight = reach > 0 ? reach / kPi : 1.0;
  for (const ArmSegment& s : arm.segments) m.frames.push_back(enumerateEndFrames(s));
  m.last = std::make_unique<ExactSolver>(m.frames.back(), m.weight);

  const std::size_t s = arm.segments.size();
  if (s == 1) return;
  const auto t0 = Clock::now();
  const int orientations =
      options.orientations > 0 ? options.orientations : defaultOrientations(arm);
  std::vector<GridSpec> grids;
  for (std::size_t i = 1; i < s; ++i)
    grids.push_back(reachGrid(tailArm(arm, i), options.cell, orientations));
  const std::uint64_t digest = detail::tailCacheDigest(arm, grids, kTailMethod);

  std::vector<Field<float>> raw;
  if (!options.cachePath.empty()) {
    try {
      raw = detail::loadTailCache(options.cachePath, digest, grids);
      m.fromCache = true;
    } catch (const std::runtime_error& e) {
      // A missing file is the normal first run, not worth a status line. Asked by stat, not by
      // an open, which would block on a FIFO (core/detail/input_file.hpp).
      struct stat st {};
      if (::stat(options.cachePath.c_str(), &st) == 0 || errno != ENOENT)
        m.cacheStatus = std::string(e.what()) + "; rebuilt";
    }
  }
  if (!m.fromCache) {
    for (std::size_t i = 1; i < s; ++i) {
      const Arm tail = tailArm(arm, i);
      if (tail.segments.size() == 1) {
        raw.push_back(
            bruteForceDensity<float>(tail.segments.front(), grids[i - 1], options.threads));
      } else {
        ArmDensityOptions ao;  // the transform's defaults (kTailMethod names them)
        ao.threads = options.threads;
        ao.progress = options.progress;
        raw.push_back(armDensity<float>(tail, grids[i - 1], ao));
      }
    }
    if (!options.cachePath.empty()) {
      try {
        detail::saveTailCache(options.cachePath, digest, raw);
      } catch (const std::runtime_error& e) {
        m.cacheStatus += (m.cacheStatus.empty() ? "" : "; ") + std::string(e.what());
      }
    }
  }
  m.tails.resize(s);
  for (std::size_t i = 1; i < s; ++i) {
    Field<float>& w = raw[i - 1];
    // Convolved tails carry interpolation noise of either sign, up to ~1e-3 of the maximum
    // (convolved_density.hpp); below the boundary mode's threshold a value is noise, not a way in.
    float cut = 0;
    if (s - i > 1) {
      const float maxValue = *std::max_element(w.values().begin(), w.values().end());
      cut = static_cast<float>(kBoundaryThreshold * maxValue);
      for (float& v : w.values()) v = v > cut ? v : 0.0f;
    }
    m.tails[i].gap = supportGap(w, 0.0f);
    const GridSpec& g = w.spec();
    for (int j = 0; j < g.orientations; ++j)
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix)
          if (w(ix, iy, j) > 0)
            m.tails[i].supportRadius = std::max(
                m.tails[i].supportRadius, std::hypot(g.x(ix), g.y(iy)) + g.cell * std::sqrt(0.5));
    blurSlices(w, options.smoothing);
    m.tails[i].weights = std::move(w);
  }
  m.tailSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

DensityIkSampler::~DensityIkSampler() = default;
DensityIkSampler::DensityIkSampler(DensityIkSampler&&) noexcept = default;
DensityIkSampler& DensityIkSampler::operator=(DensityIkSampler&&) noexcept = default;

const Arm& DensityIkSampler::arm() const { return impl_->arm; }
double DensityIkSampler::orientationWeight() const { return impl_->weight; }
bool DensityIkSampler::loadedFromCache() const { return impl_->fromCache; }
const std::string& DensityIkSampler::cacheStatus() const { return impl_->cacheStatus; }
double DensityIkSampler::tailSeconds() const { return impl_->tailSeconds; }

IkSample DensityIkSampler::sample(const Pose2& goal, std::mt19937_64& rng) const {
  checkGoal(goal, "DensityIkSampler::sample");
  const Impl& m = *impl_;
  const std::size_t s = m.arm.segments.size();
  std::vector<std::size_t> chosen(s);
  Pose2 q{goal.x, goal.y, wrapAngle(goal.theta)};
  std::vector<double> later;
  for (std::size_t i = 0; i + 1 < s; ++i) {
    const bool base = i == 0;
    const bool cached =
        base && tBase.sampler == m.id && tBase.x == q.x && tBase.y == q.y && tBase.theta == q.theta;
    std::vector<double>& w = base ? tBase.running : later;
    if (!cached) {
      if (base) tBase.sampler = 0;  // invalid until complete (weights() may throw)
      m.weights(i, q, w);
      // The running sum in index order, whatever the thread count: one draw, one answer.
      double sum = 0;
      for (double& v : w) v = sum += v;
      if (base) tBase.sampler = m.id, tBase.x = q.x, tBase.y = q.y, tBase.theta = q.theta;
    }
    const std::vector<double>& run = base ? tBase.running : later;
    const double total = run.empty() ? 0.0 : run.back();
    // One 53-bit uniform per segment, consumed even by the fallback, so the generator's
    // stream does not depend on the goal.
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53 * total;
    std::size_t c;
    if (total > 0) {
      c = static_cast<std::size_t>(std::upper_bound(run.begin(), run.end(), u) - run.begin());
      if (c >= run.size())  // u rounded up to the total: the last positive weight
        c = static_cast<std::size_t>(std::lower_bound(run.begin(), run.end(), total) - run.begin());
    } else {
      c = m.nearestEnd(i, q);
    }
    chosen[i] = c;
    q = m.advance(i, c, q);
  }
  chosen[s - 1] = m.last->solve(q.x, q.y, q.theta).second;
  return m.makeSample(chosen, goal);
}

std::vector<IkSample> DensityIkSampler::best(const Pose2& goal, int k) const {
  checkGoal(goal, "DensityIkSampler::best");
  if (k < 1) return {};
  const Impl& m = *impl_;
  const std::size_t s = m.arm.segments.size();
  std::vector<IkSample> out;
  if (s == 1) {  // the only segment: its k best configurations, by full enumeration
    const EndFrames& f = m.frames[0];
    const double th = wrapAngle(goal.theta);
    std::vector<std::pair<double, std::size_t>> costs(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
      costs[i] = {
          std::hypot(f[i].x - goal.x, f[i].y - goal.y) + m.weight * angularDistance(f[i].theta, th),
          i};
    const std::size_t n = std::min<std::size_t>(k, costs.size());
    std::partial_sort(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(n), costs.end());
    for (std::size_t i = 0; i < n; ++i) out.push_back(m.makeSample({costs[i].second}, goal));
    return out;
  }
  struct Beam {
    std::vector<std::size_t> chosen;
    Pose2 q;
  };
  std::vector<Beam> beam{{{}, {goal.x, goal.y, wrapAngle(goal.theta)}}};
  std::vector<double> w;
  for (std::size_t i = 0; i + 1 < s; ++i) {
    // (weight, beam entry, configuration): each entry's k best, then the k best of those.
    std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
    auto better = [](const auto& a, const auto& b) {
      if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
      return std::make_pair(std::get<1>(a), std::get<2>(a)) <
             std::make_pair(std::get<1>(b), std::get<2>(b));
    };
    for (std::size_t b = 0; b < beam.size(); ++b) {
      m.weights(i, beam[b].q, w);
      std::vector<std::size_t> order;
      for (std::size_t c = 0; c < w.size(); ++c)
        if (w[c] > 0) order.push_back(c);
      const std::size_t n = std::min<std::size_t>(k, order.size());
      std::partial_sort(
          order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
          [&](std::size_t a, std::size_t c) { return w[a] != w[c] ? w[a] > w[c] : a < c; });
      for (std::size_t r = 0; r < n; ++r) candidates.emplace_back(w[order[r]], b, order[r]);
    }
    std::vector<Beam> next;
    if (candidates.empty()) {  // nowhere positive: every entry stretches towards the goal
      for (const Beam& b : beam) {
        const std::size_t c = m.nearestEnd(i, b.q);
        next.push_back(b);
        next.back().chosen.push_back(c);
        next.back().q = m.advance(i, c, b.q);
      }
    } else {
      const std::size_t n = std::min<std::size_t>(k, candidates.size());
      std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(n),
                        candidates.end(), better);
      for (std::size_t r = 0; r < n; ++r) {
        const auto& [weight, b, c] = candidates[r];
        (void)weight;
        next.push_back(beam[b]);
        next.back().chosen.push_back(c);
        next.back().q = m.advance(i, c, beam[b].q);
      }
    }
    beam.swap(next);
  }
  for (Beam& b : beam) {
    b.chosen.push_back(m.last->solve(b.q.x, b.q.y, b.q.theta).second);
    out.push_back(m.makeSample(b.chosen, goal));
  }
  std::stable_sort(out.begin(), out.end(),
                   [&](const IkSample& a, const IkSample& b) { return m.cost(a) < m.cost(b); });
  return out;
}

bool DensityIkSampler::reachable(const Pose2& goal, double positionTolerance,
                                 double orientationTolerance) const {
  checkGoal(goal, "DensityIkSampler::reachable");
  if (!(positionTolerance >= 0) || !(orientationTolerance >= 0))
    throw std::invalid_argument("DensityIkSampler::reachable: expected tolerances >= 0");
  const Impl& m = *impl_;
  if (m.arm.segments.size() == 1) {
    const std::vector<IkSample> b = best(goal, 1);
    return b.front().positionError <= positionTolerance &&
           b.front().orientationError <= orientationTolerance;
  }
  const EndFrames& f = m.frames[0];
  const Tail& t = m.tails[1];
  const Pose2 q{goal.x, goal.y, wrapAngle(goal.theta)};
  std::atomic<bool> found{false};
  detail::parallelFor(
      static_cast<long>(f.size()),
      [&](long b, long e) {
        for (long i = b; i < e && !found.load(std::memory_order_relaxed); ++i)
          if (t.near(f[static_cast<std::size_t>(i)].inverseTimes(q), positionTolerance,
                     orientationTolerance))
            found = true;
      },
      m.options.threads);
  return found;
}

std::string defaultTailCachePath(const std::string& armPath, double cell, int orientations,
                                 const std::vector<int>& split) {
  std::string base = armPath;
  for (std::size_t i = 0; i < split.size(); ++i)
    base += (i ? "-" : ".split-") + std::to_string(split[i]);
  char buf[64];
  std::snprintf(buf, sizeof buf, ".tails-%.6g-%d.dmgt", cell, orientations);
  return base + buf;
}

}  // namespace dmg
