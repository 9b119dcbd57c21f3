#include "dmg/arm/segment_density.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/detail/parallel.hpp"

namespace dmg {

namespace {

/// A module transform with its rotation cached and θ kept in [0, 2π), the range Binner
/// works in.
using Frame = RotatedPose2;

/// a · b with θ kept in [0, 2π) (both factors already are).
inline Frame compose(const Frame& a, const Frame& b) {
  Frame r = a * b;
  if (r.theta >= kTwoPi) r.theta -= kTwoPi;
  return r;
}

constexpr Frame kIdentity{};

Frame toFrame(const Pose2& p) {
  const double th = angleInTurn(p.theta);
  double c = std::cos(p.theta), s = std::sin(p.theta);
  // Quarter turns exactly (revolute stops at multiples of π/2 then compose without noise).
  if (std::abs(c) < 1e-15) c = 0, s = s > 0 ? 1 : -1;
  if (std::abs(s) < 1e-15) s = 0, c = c > 0 ? 1 : -1;
  return {p.x, p.y, c, s, th};
}

/// The binning rule of segment_density.hpp, for θ already in [0, 2π).
class Binner {
 public:
  explicit Binner(const GridSpec& g)
      : ox_(g.originX),
        oy_(g.originY),
        invH_(1.0 / g.cell),
        nx_(g.nx),
        ny_(g.ny),
        n_(g.orientations),
        thScale_(g.orientations / kTwoPi) {}

  /// The sample index, or −1 outside the x–y box.
  long operator()(double x, double y, double th) const {
    const double fx = (x - ox_) * invH_ + (0.5 + kBinTieTolerance);
    const double fy = (y - oy_) * invH_ + (0.5 + kBinTieTolerance);
    if (!(fx >= 0 && fx < nx_ && fy >= 0 && fy < ny_)) return -1;
    int j = static_cast<int>(th * thScale_ + (0.5 + kBinTieTolerance));
    if (j >= n_) j -= n_;
    return (static_cast<long>(j) * ny_ + static_cast<int>(fy)) * nx_ + static_cast<int>(fx);
  }

 private:
  double ox_, oy_, invH_;
  int nx_, ny_, n_;
  double thScale_;
};

/// All module transforms of an arm, flattened: module i has states[i] entries at offset[i].
struct Kinematics {
  std::vector<Frame> table;
  std::vector<int> states;
  std::vector<std::size_t> offset;

  void add(const ArmSegment& seg) {
    for (int m = 0; m < seg.modules(); ++m) {
      offset.push_back(table.size());
      states.push_back(seg.statesPerModule());
      for (int k = 0; k < seg.statesPerModule(); ++k)
        table.push_back(toFrame(seg.moduleTransform(m, k)));
    }
  }
  int modules() const { return static_cast<int>(states.size()); }

  /// The same chain with runs of consecutive modules merged into single modules of at most
  /// `maxStates` states (their products in mixed radix): a uniform state of the merged
  /// module is a uniform state of each of its parts, and sampling composes fewer frames.
  Kinematics grouped(std::size_t maxStates) const {
    Kinematics g;
    int d = 0;
    while (d < modules()) {
      std::vector<Frame> run(table.begin() + offset[d], table.begin() + offset[d] + states[d]);
      ++d;
      while (d < modules() && run.size() * states[d] <= maxStates) {
        std::vector<Frame> next;
        next.reserve(run.size() * states[d]);
        for (const Frame& a : run)
          for (int k = 0; k < states[d]; ++k) next.push_back(compose(a, table[offset[d] + k]));
        run.swap(next);
        ++d;
      }
      g.offset.push_back(g.table.size());
      g.states.push_back(static_cast<int>(run.size()));
      g.table.insert(g.table.end(), run.begin(), run.end());
    }
    return g;
  }
};

/// One worker's counts: a dense 32-bit array when the worker bins at least twice as many
/// frames as the grid has samples, else a list of bin indices flushed every 2^20 entries (on
/// a fine grid with few configurations, clearing and merging a dense array per worker would
/// cost more than the kinematics).
class Tally {
 public:
  static constexpr std::size_t kListCapacity = std::size_t(1) << 20;
  Tally(std::size_t gridSize, std::uint64_t expected) : dense_(expected / 2 >= gridSize) {
    if (dense_)
      counts_.assign(gridSize, 0u);
    else
      list_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(expected, kListCapacity)));
  }
  /// True when the list is full and must be merged now.
  bool add(long idx) {
    if (dense_) {
      ++counts_[static_cast<std::size_t>(idx)];
      return false;
    }
    list_.push_back(static_cast<std::uint32_t>(idx));
    return list_.size() >= kListCapacity;
  }
  std::uint64_t dropped = 0;

 private:
  template <class>
  friend class CountMerger;
  bool dense_;
  std::vector<std::uint32_t> counts_, list_;
};

/// Accumulates the workers' tallies into the shared result `total` (integer sums, exact in
/// Acc by the callers' choice of Acc, so the result does not depend on the merge order).
template <class Acc>
class CountMerger {
 public:
  explicit CountMerger(Acc* total) : total_(total) {}
  void merge(Tally& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (t.dense_) {
      for (std::size_t i = 0; i < t.counts_.size(); ++i)
        total_[i] += static_cast<Acc>(t.counts_[i]);
      std::fill(t.counts_.begin(), t.counts_.end(), 0u);
    } else {
      for (std::uint32_t i : t.list_) total_[i] += Acc(1);
      t.list_.clear();
    }
    dropped_ += t.dropped;
    t.dropped = 0;
  }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::mutex mutex_;
  Acc* total_;
  std::uint64_t dropped_ = 0;
};

// Local 32-bit counters are flushed before they could overflow.
constexpr std::uint64_t kFlushEvery = std::uint64_t(1) << 31;

/// Enumerates configurations [begin, end) of a segment with K states per module (mixed radix,
/// module 0 most significant), reusing the prefix products.
template <class Acc>
void enumerateRange(const Kinematics& kin, int K, std::uint64_t begin, std::uint64_t end,
                    const Binner& bin, Tally& tally, CountMerger<Acc>& merger) {
  const int m = kin.modules();
  std::vector<int> digit(m);
  std::uint64_t rest = begin;
  for (int d = m - 1; d >= 0; --d) {
    digit[d] = static_cast<int>(rest % K);
    rest /= K;
  }
  // prefix[d] = product of modules 0..d−1 in their current states.
  std::vector<Frame> prefix(m);
  prefix[0] = kIdentity;
  for (int d = 1; d < m; ++d)
    prefix[d] = compose(prefix[d - 1], kin.table[kin.offset[d - 1] + digit[d - 1]]);
  const Frame* last = kin.table.data() + kin.offset[m - 1];
  std::uint64_t remaining = end - begin;
  std::uint64_t drop = 0;
  while (remaining > 0) {
    const int k0 = digit[m - 1];
    const int k1 = static_cast<int>(std::min<std::uint64_t>(K, k0 + remaining));
    const Frame p = prefix[m - 1];
    for (int k = k0; k < k1; ++k) {
      const Frame& t = last[k];
      const double x = p.x + p.c * t.x - p.s * t.y;
      const double y = p.y + p.s * t.x + p.c * t.y;
      double th = p.theta + t.theta;
      if (th >= kTwoPi) th -= kTwoPi;
      const long idx = bin(x, y, th);
      if (idx < 0)
        ++drop;
      else if (tally.add(idx))
        merger.merge(tally);
    }
    remaining -= static_cast<std::uint64_t>(k1 - k0);
    if (remaining == 0) break;
    // Carry into the more significant digits and rebuild the prefixes that changed.
    digit[m - 1] = 0;
    int d = m - 2;
    while (++digit[d] == K) {
      digit[d] = 0;
      --d;
    }
    for (int e = d; e < m - 1; ++e)
      prefix[e + 1] = compose(prefix[e], kin.table[kin.offset[e] + digit[e]]);
  }
  tally.dropped += drop;
}

// ---- random numbers for Monte Carlo --------------------------------------------------------

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// xoshiro256** (Blackman & Vigna), seeded through splitmix64.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t sm = seed ^ (0xD1B54A32D192ED03ULL * (stream + 1));
    for (auto& w : s_) w = splitmix64(sm);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  std::uint32_t next32() {
    if (have_) {
      have_ = false;
      return static_cast<std::uint32_t>(spare_ >> 32);
    }
    spare_ = next();
    have_ = true;
    return static_cast<std::uint32_t>(spare_);
  }
  /// Uniform in [0, n), unbiased (Lemire 2019).
  std::uint32_t below(std::uint32_t n) {
    std::uint64_t m = static_cast<std::uint64_t>(next32()) * n;
    std::uint32_t low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
      while (low < threshold) {
        m = static_cast<std::uint64_t>(next32()) * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  std::uint64_t spare_ = 0;
  bool have_ = false;
};

constexpr std::uint64_t kMonteCarloBlock = 1 << 16;

/// A density from counts that `fill(Acc* out)` adds into a zeroed grid-sized buffer; at most
/// `maxCount` per sample. Counts go straight into the field when T holds them exactly (no
/// grid-sized temporary: fresh memory is slow to fault in), else through 32- or 64-bit ints.
template <class T, class Fill>
Field<T> densityVia(const GridSpec& grid, std::uint64_t maxCount, double scale, Fill&& fill) {
  // Every density is count · scale: with scale in T's normal range and the largest count's
  // product finite, no value is 0 for a counted sample, infinite, or NaN (an arm of absurd
  // lengths once gave a cell volume of inf, densities of 0 and a mass of NaN, silently).
  const double largest = static_cast<double>(maxCount) * scale;
  if (!(scale >= static_cast<double>(std::numeric_limits<T>::min()) &&
        largest <= static_cast<double>(std::numeric_limits<T>::max()))) {
    std::ostringstream o;
    o << "workspace density: the grid " << grid.describe() << " has a cell volume of "
      << grid.cellVolume() << " (cell^2 * 2pi/N), giving " << scale
      << " per configuration in a sample; expected a cell (or arm lengths) whose densities fit "
         "the field's floating-point range";
    throw std::invalid_argument(o.str());
  }
  Field<T> f(grid);
  T* out = f.data();
  const std::size_t n = f.size();
  if (maxCount <= (std::uint64_t(1) << std::numeric_limits<T>::digits)) {
    fill(out);
    for (std::size_t i = 0; i < n; ++i)
      out[i] = static_cast<T>(static_cast<double>(out[i]) * scale);
  } else if (maxCount <= std::numeric_limits<std::uint32_t>::max()) {
    std::vector<std::uint32_t> c(n, 0u);
    fill(c.data());
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<T>(static_cast<double>(c[i]) * scale);
  } else {
    std::vector<std::uint64_t> c(n, 0u);
    fill(c.data());
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<T>(static_cast<double>(c[i]) * scale);
  }
  return f;
}

/// Adds the Monte Carlo counts into `out`; returns the number dropped.
template <class Acc>
std::uint64_t monteCarloInto(const Kinematics& modules, const GridSpec& grid, std::uint64_t samples,
                             std::uint64_t seed, unsigned threads, Acc* out) {
  const Kinematics kin = modules.grouped(1024);  // e.g. 12 VGT modules → 4 composes of 512
  const Binner bin(grid);
  const std::uint64_t blocks = (samples + kMonteCarloBlock - 1) / kMonteCarloBlock;
  CountMerger<Acc> merger(out);
  const int m = kin.modules();
  detail::parallelFor(
      static_cast<long>(blocks),
      [&](long b0, long b1) {
        const std::uint64_t mine =
            std::min(samples, static_cast<std::uint64_t>(b1) * kMonteCarloBlock) -
            static_cast<std::uint64_t>(b0) * kMonteCarloBlock;
        Tally tally(grid.size(), mine);
        std::uint64_t sinceFlush = 0;
        for (long b = b0; b < b1; ++b) {
          Rng rng(seed, static_cast<std::uint64_t>(b));
          const std::uint64_t first = static_cast<std::uint64_t>(b) * kMonteCarloBlock;
          const std::uint64_t n = std::min(kMonteCarloBlock, samples - first);
          if (sinceFlush + n > kFlushEvery) {
            merger.merge(tally);
            sinceFlush = 0;
          }
          for (std::uint64_t i = 0; i < n; ++i) {
            Frame g =
                kin.table[kin.offset[0] + rng.below(static_cast<std::uint32_t>(kin.states[0]))];
            for (int d = 1; d < m; ++d)
              g = compose(
                  g,
                  kin.table[kin.offset[d] + rng.below(static_cast<std::uint32_t>(kin.states[d]))]);
            const long idx = bin(g.x, g.y, g.theta);
            if (idx < 0)
              ++tally.dropped;
            else if (tally.add(idx))
              merger.merge(tally);
          }
          sinceFlush += n;
        }
        merger.merge(tally);
      },
      threads);
  return merger.dropped();
}

template <class T>
Field<T> monteCarlo(const Kinematics& kin, long double total, const GridSpec& grid,
                    std::uint64_t samples, std::uint64_t seed, unsigned threads,
                    BinningStats* stats) {
  grid.validate();
  if (samples == 0) throw std::invalid_argument("monteCarloDensity: expected samples >= 1");
  if (kin.modules() == 0) throw std::invalid_argument("monteCarloDensity: the arm has no modules");
  if ((samples + kMonteCarloBlock - 1) / kMonteCarloBlock >
      static_cast<std::uint64_t>(std::numeric_limits<long>::max()))
    throw std::invalid_argument("monteCarloDensity: too many samples");
  const double scale =
      static_cast<double>(total / static_cast<long double>(samples)) / grid.cellVolume();
  std::uint64_t dropped = 0;
  Field<T> f = densityVia<T>(grid, samples, scale, [&](auto* out) {
    dropped = monteCarloInto(kin, grid, samples, seed, threads, out);
  });
  if (stats) {
    stats->configurations = samples;
    stats->dropped = dropped;
  }
  return f;
}

/// Adds the brute-force counts into `out`; returns the number dropped. The caller has
/// checked the grid and the configuration count.
template <class Acc>
std::uint64_t bruteForceInto(const ArmSegment& segment, const GridSpec& grid, unsigned threads,
                             Acc* out) {
  Kinematics kin;
  kin.add(segment);
  const int K = segment.statesPerModule();
  const std::uint64_t total = static_cast<std::uint64_t>(segment.configurationCount());
  // Chunks of at most 2^31 configurations so that 32-bit local counters cannot overflow;
  // at most one thread per 16384 configurations (each one has its own tally).
  if (threads == 0) threads = detail::workerCount();
  threads = static_cast<unsigned>(
      std::max<std::uint64_t>(1, std::min<std::uint64_t>(threads, (total + 16383) / 16384)));
  const std::uint64_t chunks =
      std::max<std::uint64_t>(threads, (total + kFlushEvery - 1) / kFlushEvery);
  const std::uint64_t chunkSize = (total + chunks - 1) / chunks;
  const Binner bin(grid);
  CountMerger<Acc> merger(out);
  detail::parallelFor(
      static_cast<long>(chunks),
      [&](long c0, long c1) {
        const std::uint64_t mine = std::min(total, static_cast<std::uint64_t>(c1) * chunkSize) -
                                   std::min(total, static_cast<std::uint64_t>(c0) * chunkSize);
        Tally tally(grid.size(), mine);
        for (long c = c0; c < c1; ++c) {
          const std::uint64_t begin = static_cast<std::uint64_t>(c) * chunkSize;
          const std::uint64_t end = std::min(total, begin + chunkSize);
          if (begin >= end) continue;
          enumerateRange(kin, K, begin, end, bin, tally, merger);
          merger.merge(tally);
        }
      },
      threads);
  return merger.dropped();
}

void checkBruteForce(const ArmSegment& segment, const GridSpec& grid) {
  grid.validate();
  if (!segment.bruteForceFeasible())
    throw std::invalid_argument(
        "bruteForceDensity: " + segment.describe() +
        ": more configurations than the brute-force limit 2^32; split the segment");
}

}  // namespace

bool binPose(const GridSpec& grid, const Pose2& g, int& ix, int& iy, int& j) {
  // The same Binner as the enumeration's hot loop: one binning rule, one implementation.
  const long index = Binner(grid)(g.x, g.y, angleInTurn(g.theta));
  if (index < 0) return false;
  ix = static_cast<int>(index % grid.nx);
  iy = static_cast<int>(index / grid.nx % grid.ny);
  j = static_cast<int>(index / (static_cast<long>(grid.nx) * grid.ny));
  return true;
}

int defaultOrientations(const Arm& arm) {
  int k = 0;
  for (const auto& seg : arm.segments) {
    if (seg.type() != ArmSegment::Type::Revolute) return 10;
    if (k != 0 && seg.stops() != k) return 10;
    k = seg.stops();
  }
  return k > 0 ? k : 10;
}

GridSpec reachGrid(const Arm& arm, double cell, int orientations) {
  if (!std::isfinite(cell)) throw std::invalid_argument("reachGrid: expected a finite cell size");
  if (orientations < 0)
    throw std::invalid_argument(
        "reachGrid: expected orientations >= 1 (or 0 for the default), got " +
        std::to_string(orientations));
  const double reach = arm.reach();
  if (!std::isfinite(reach))
    throw std::invalid_argument("reachGrid: expected an arm of finite reach, got " +
                                std::to_string(reach) + " m");
  if (cell <= 0) cell = reach > 0 ? reach / 62 : 1.0;
  if (orientations == 0) orientations = defaultOrientations(arm);
  // Cells from the centre to the outermost centre: the reach plus 2 cells (less 1e-9 of a
  // cell, so that reach/cell = 62 from the default gives 64, not 65).
  const double half = std::ceil(reach / cell - 1e-9) + 2;
  if (!(half < 23170))  // (2·half+1)² must stay well within int and the 2^31-sample limit
    throw std::invalid_argument("reachGrid: cell " + std::to_string(cell) +
                                " is too small for reach " + std::to_string(reach));
  const int n = 2 * static_cast<int>(half) + 1;
  GridSpec g = GridSpec::centered(n, n, orientations, cell);
  g.validate();
  return g;
}

GridSpec reachGrid(const ArmSegment& segment, double cell, int orientations) {
  Arm arm;
  arm.segments.push_back(segment);
  return reachGrid(arm, cell, orientations);
}

std::vector<std::uint64_t> bruteForceCounts(const ArmSegment& segment, const GridSpec& grid,
                                            unsigned threads, BinningStats* stats) {
  checkBruteForce(segment, grid);
  std::vector<std::uint64_t> counts(grid.size(), 0);
  const std::uint64_t dropped = bruteForceInto(segment, grid, threads, counts.data());
  if (stats) {
    stats->configurations = static_cast<std::uint64_t>(segment.configurationCount());
    stats->dropped = dropped;
  }
  return counts;
}

template <class T>
Field<T> bruteForceDensity(const ArmSegment& segment, const GridSpec& grid, unsigned threads,
                           BinningStats* stats) {
  checkBruteForce(segment, grid);
  const auto total = static_cast<std::uint64_t>(segment.configurationCount());
  std::uint64_t dropped = 0;
  Field<T> f = densityVia<T>(grid, total, 1.0 / grid.cellVolume(), [&](auto* out) {
    dropped = bruteForceInto(segment, grid, threads, out);
  });
  if (stats) {
    stats->configurations = total;
    stats->dropped = dropped;
  }
  return f;
}

template <class T>
Field<T> monteCarloDensity(const ArmSegment& segment, const GridSpec& grid, std::uint64_t samples,
                           std::uint64_t seed, unsigned threads, BinningStats* stats) {
  Kinematics kin;
  kin.add(segment);
  return monteCarlo<T>(kin, segment.configurationCount(), grid, samples, seed, threads, stats);
}

template <class T>
Field<T> monteCarloDensity(const Arm& arm, const GridSpec& grid, std::uint64_t samples,
                           std::uint64_t seed, unsigned threads, BinningStats* stats) {
  Kinematics kin;
  for (const auto& seg : arm.segments) kin.add(seg);
  for (int k : kin.states)
    if (k < 1) throw std::invalid_argument("monteCarloDensity: a module without states");
  return monteCarlo<T>(kin, arm.configurationCount(), grid, samples, seed, threads, stats);
}

template <class T>
Field<T> supportIndicator(const Field<T>& density, T value) {
  Field<T> out(density.spec());
  const T* in = density.data();
  T* o = out.data();
  for (std::size_t i = 0; i < density.size(); ++i) o[i] = in[i] > T(0) ? value : T(0);
  return out;
}

template Field<float> bruteForceDensity(const ArmSegment&, const GridSpec&, unsigned,
                                        BinningStats*);
template Field<double> bruteForceDensity(const ArmSegment&, const GridSpec&, unsigned,
                                         BinningStats*);
template Field<float> monteCarloDensity(const ArmSegment&, const GridSpec&, std::uint64_t,
                                        std::uint64_t, unsigned, BinningStats*);
template Field<double> monteCarloDensity(const ArmSegment&, const GridSpec&, std::uint64_t,
                                         std::uint64_t, unsigned, BinningStats*);
template Field<float> monteCarloDensity(const Arm&, const GridSpec&, std::uint64_t, std::uint64_t,
                                        unsigned, BinningStats*);
template Field<double> monteCarloDensity(const Arm&, const GridSpec&, std::uint64_t, std::uint64_t,
                                         unsigned, BinningStats*);
template Field<float> supportIndicator(const Field<float>&, float);
template Field<double> supportIndicator(const Field<double>&, double);

}  // namespace dmg
