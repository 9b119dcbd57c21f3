// GridUpdater: a class grid updated where the world changed, equal to a rebuild
// (grid_update.hpp gives the argument, step by step).
#include "dmg/cspace/grid_update.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/detail/parallel.hpp"
#include "cspace/detail/cspace_plan.hpp"
#include "cspace/detail/cspace_storage.hpp"

namespace dmg {
namespace {

using Word = std::uint64_t;

/// A 0/1 raster as rows of 64-bit words, bit x of a row in word x/64. Each row has two zero
/// words past its last pixel, so that 128 pixels may be read from any pixel of the row
/// (KernelBits::blockHits).
struct BitRaster {
  int nx = 0, ny = 0, words = 0;  // words per row
  std::vector<Word> bits;

  BitRaster() = default;
  BitRaster(int nx_, int ny_)
      : nx(nx_), ny(ny_), words((nx_ + 63) / 64 + 2), bits(static_cast<std::size_t>(words) * ny_) {}
  Word* row(int y) { return bits.data() + static_cast<std::size_t>(y) * words; }
  const Word* row(int y) const { return bits.data() + static_cast<std::size_t>(y) * words; }
};

inline void setBit(Word* row, int x) { row[x >> 6] |= Word(1) << (x & 63); }

/// The 64 pixels of `row` from pixel x on.
inline Word window(const Word* row, int x) {
  const int q = x >> 6, r = x & 63;
  return r ? (row[q] >> r) | (row[q + 1] << (64 - r)) : row[q];
}

__extension__ typedef unsigned __int128 Word2;  // two words: a run's reach past 64 pixels

/// A kernel raster's set pixels as runs along its rows (each at most 64 long), and its
/// bounding box [u0, u1] × [v0, v0 + rows − 1] (rows == 0: no pixel set).
struct KernelBits {
  struct Run {
    int v, a, length;  // pixels (a .. a + length − 1, v) are set
  };
  int u0 = 0, u1 = -1, v0 = 0, rows = 0;
  std::vector<Run> runs;

  KernelBits() = default;
  KernelBits(const std::vector<double>& raster, int n) {
    int v1 = -1;
    u0 = v0 = n;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n;) {
        if (raster[static_cast<std::size_t>(v) * n + u] == 0) {
          ++u;
          continue;
        }
        const int a = u;
        while (u < n && u - a < 64 && raster[static_cast<std::size_t>(v) * n + u] != 0) ++u;
        runs.push_back({v, a, u - a});
        u0 = std::min(u0, a), u1 = std::max(u1, u - 1), v0 = std::min(v0, v), v1 = std::max(v1, v);
      }
    if (runs.empty()) {
      u0 = v0 = 0;
      return;
    }
    rows = v1 - v0 + 1;
  }

  /// Bit t set when the kernel placed at sample (ix0 + t, iy) — kernel pixel (u, v) on frame
  /// pixel (ix0 + t + u, iy + v) — meets a set pixel of `r`, i.e. when the count Σ r·kernel
  /// at that sample is >= 1; for 64 samples at once. A run (v, a, L) meets r at sample
  /// ix0 + t iff some bit t + s, s < L, of r's row iy + v from pixel ix0 + a is set: the OR of
  /// that 128-pixel window shifted by 0 .. L − 1, made by doubling (log2 L shifts). Two
  /// shortcuts: a window with no set pixel adds nothing, and one whose first 64 pixels are all
  /// set hits every sample (s = 0).
  Word blockHits(const BitRaster& r, int ix0, int iy) const {
    Word hit = 0;
    for (const Run& run : runs) {
      const Word* row = r.row(iy + run.v);
      const int x = ix0 + run.a;
      const Word lo = window(row, x), hi = window(row, x + 64);
      if (!(lo | hi)) continue;   // nothing set within reach: most windows away from obstacles
      if (!~lo) return ~Word(0);  // every sample's first pixel of the run is set
      Word2 d = static_cast<Word2>(lo) | static_cast<Word2>(hi) << 64;
      int k = 1;
      for (; 2 * k <= run.length; k *= 2) d |= d >> k;  // bit t: any of t .. t + 2k − 1
      if (k < run.length) d |= d >> (run.length - k);
      hit |= static_cast<Word>(d);
    }
    return hit;
  }
};

/// One orientation's kernels and the bounding box [u0, u1] × [v0, v1] of all four (empty when
/// u1 < u0).
struct OrientationKernels {
  KernelBits touched, eroded[3];
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
};

/// The order in which the collision pairs are tried (any order gives the same answer): an
/// obstacle's inner pixels are full, so pair 1 (obstacle full, robot touched) hits first most
/// often.
constexpr int kPairOrder[3] = {1, 0, 2};

/// The obstacle rasters of one world (or of some of its rows).
struct ObstacleBits {
  BitRaster touched;      // coverage > kTouchedCoverage, or holding a vertex
  BitRaster half, full;   // coverage > kHalf, > kFullCoverage
  BitRaster touchedArea;  // coverage > kTouchedCoverage alone (the Direct method's pair 2)
};

std::uint64_t mix(std::uint64_t h) {  // splitmix64's finalizer
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

std::uint64_t ringHash(std::uint64_t h, const Ring& r) {
  h = mix(h ^ r.size());
  for (const Point2& p : r) {
    std::uint64_t x, y;
    std::memcpy(&x, &p.x, sizeof x);
    std::memcpy(&y, &p.y, sizeof y);
    h = mix(h ^ x) + y;
    h = mix(h);
  }
  return h;
}

std::uint64_t polygonHash(const Polygon& p) {
  std::uint64_t h = ringHash(0x9e3779b97f4a7c15ull ^ p.holes.size(), p.outer);
  for (const Ring& hole : p.holes) h = ringHash(h, hole);
  return h;
}

bool sameRing(const Ring& a, const Ring& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Point2)) == 0);
}

/// Bit for bit (so −0.0 and 0.0 differ, as in the digest).
bool samePolygon(const Polygon& a, const Polygon& b) {
  if (!sameRing(a.outer, b.outer) || a.holes.size() != b.holes.size()) return false;
  for (std::size_t i = 0; i < a.holes.size(); ++i)
    if (!sameRing(a.holes[i], b.holes[i])) return false;
  return true;
}

bool finite(const Polygon& p) {
  const auto ok = [](const Ring& r) {
    for (const Point2& q : r)
      if (!std::isfinite(q.x) || !std::isfinite(q.y)) return false;
    return true;
  };
  if (!ok(p.outer)) return false;
  for (const Ring& h : p.holes)
    if (!ok(h)) return false;
  return true;
}

/// The frame rows [lo, hi) a polygon can change: its box's rows in the rasterizer's own units
/// (edge pieces lie in rows floor(vmin)..ceil(vmax) − 1), one more each side for the vertex
/// rule, which rounds (y − origin)/cell + ½ instead. Clamped to [0, ny].
struct RowRange {
  int lo = 0, hi = 0;
};
RowRange polygonRows(const Polygon& p, const PixelFrame& f) {
  double minY = INFINITY, maxY = -INFINITY;
  const auto scan = [&](const Ring& r) {
    for (const Point2& q : r) minY = std::min(minY, q.y), maxY = std::max(maxY, q.y);
  };
  scan(p.outer);
  for (const Ring& h : p.holes) scan(h);
  if (!(minY <= maxY)) return {};
  const double inv = 1.0 / f.cell, v0 = f.originY - 0.5 * f.cell;
  const double lo = std::floor((minY - v0) * inv) - 1, hi = std::floor((maxY - v0) * inv) + 2;
  const double ny = f.ny;
  RowRange r{static_cast<int>(std::clamp(lo, 0.0, ny)), static_cast<int>(std::clamp(hi, 0.0, ny))};
  if (r.hi < r.lo) r.hi = r.lo;
  return r;
}

/// Longest strictly increasing subsequence of `a`: a flag per element, true when in it.
std::vector<bool> increasingSubsequence(const std::vector<int>& a) {
  std::vector<int> tailValue, tailIndex, previous(a.size(), -1);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(
        std::lower_bound(tailValue.begin(), tailValue.end(), a[i]) - tailValue.begin());
    if (k > 0) previous[i] = tailIndex[k - 1];
    if (k == tailValue.size()) {
      tailValue.push_back(a[i]);
      tailIndex.push_back(static_cast<int>(i));
    } else {
      tailValue[k] = a[i];
      tailIndex[k] = static_cast<int>(i);
    }
  }
  std::vector<bool> in(a.size(), false);
  for (int i = tailIndex.empty() ? -1 : tailIndex.back(); i >= 0; i = previous[i]) in[i] = true;
  return in;
}

/// Code of one summary block by summarize()'s rule (cspace_grid.cpp): the class its members
/// share, Band when they differ.
struct BlockCode {
  static constexpr unsigned kUnset = 0xff;
  unsigned code = kUnset;
  void add(unsigned c) {
    code = code == kUnset || code == c ? c : static_cast<unsigned>(CellClass::Band);
  }
};

inline unsigned packedCode(const std::uint8_t* packed, std::size_t i) {
  return (packed[i / 4] >> (2 * (i % 4))) & 3u;
}
inline void setPacked(std::uint8_t* packed, std::size_t i, unsigned c) {
  const unsigned shift = 2 * (i % 4);
  packed[i / 4] = static_cast<std::uint8_t>((packed[i / 4] & ~(3u << shift)) | (c << shift));
}

}  // namespace

struct GridUpdater::State {
  std::shared_ptr<const OverlapGrid> grid;
  CspaceOptions options;
  detail::Plan plan;
  bool direct = false;  // the Direct method's pair 2 (grid_update.hpp)
  std::vector<OrientationKernels> kernels;
  ObstacleBits obstacles;
  PolygonSet polygons;                    // the current world's, in its order
  std::vector<std::uint64_t> hashes;      // per polygon
  std::vector<RowRange> rows;             // per polygon
  std::array<ClassSummary, 2> summaries;  // the current grid's (equal to summarizeClasses of it)

  const BitRaster& pairRaster(const ObstacleBits& o, int i) const {
    return i == 0 ? o.half : i == 1 ? o.full : direct ? o.touchedArea : o.touched;
  }

  /// The classes (cspace.hpp) of samples ix0 .. ix0 + 63 of row iy at orientation k on the
  /// rasters `o`, where `wanted` has their bits: not touched = Free; touched and C >= 1 =
  /// Collision (the pairs are tried until every touched wanted sample has a hit); else Band.
  void classesOf(const ObstacleBits& o, const OrientationKernels& k, int ix0, int iy, Word wanted,
                 Word& touched, Word& collision) const {
    touched = k.touched.blockHits(o.touched, ix0, iy) & wanted;
    collision = 0;
    for (int i : kPairOrder) {
      if (!(touched & ~collision)) break;
      collision |= k.eroded[i].blockHits(pairRaster(o, i), ix0, iy);
    }
    collision &= touched;
  }
};

namespace {

/// Sets rows [lo, hi) of the four rasters of `o` (rows indexed from lo) from the coverage of
/// those rows and the vertex marks of `polygons` that fall in them: the build's rules
/// (touchedObstacles, thresholded).
void thresholdRows(const std::vector<double>& coverage, const PolygonSet& polygons,
                   const PixelFrame& f, int lo, int hi, ObstacleBits& o) {
  for (int y = lo; y < hi; ++y) {
    const double* c = coverage.data() + static_cast<std::size_t>(y - lo) * f.nx;
    Word *t = o.touched.row(y - lo), *h = o.half.row(y - lo), *full = o.full.row(y - lo),
         *a = o.touchedArea.row(y - lo);
    for (int x = 0; x < f.nx; ++x) {
      if (c[x] > kTouchedCoverage) setBit(t, x), setBit(a, x);
      if (c[x] > detail::kHalf) setBit(h, x);
      if (c[x] > kFullCoverage) setBit(full, x);
    }
  }
  const auto mark = [&](const Ring& ring) {
    int ix, iy;
    for (const Point2& v : ring)
      if (detail::vertexPixel(v, f, ix, iy) && iy >= lo && iy < hi)
        setBit(o.touched.row(iy - lo), ix);
  };
  for (const Polygon& p : polygons) {
    mark(p.outer);
    for (const Ring& hole : p.holes) mark(hole);
  }
}

ObstacleBits makeBits(int nx, int ny) {
  return {BitRaster(nx, ny), BitRaster(nx, ny), BitRaster(nx, ny), BitRaster(nx, ny)};
}

void copyRows(const ObstacleBits& from, int fromRow, ObstacleBits& to, int toRow, int count) {
  const auto copy = [&](const BitRaster& a, BitRaster& b) {
    std::copy(a.row(fromRow), a.row(fromRow) + static_cast<std::size_t>(a.words) * count,
              b.row(toRow));
  };
  copy(from.touched, to.touched);
  copy(from.half, to.half);
  copy(from.full, to.full);
  copy(from.touchedArea, to.touchedArea);
}

}  // namespace

GridUpdater::GridUpdater(std::shared_ptr<const OverlapGrid> grid, const World& world,
                         const Robot& robot)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  if (!grid || grid->classBytes() == 0) throw std::invalid_argument("GridUpdater: no grid");
  if (grid->hasOverlap())
    throw std::invalid_argument(
        "GridUpdater: the grid holds overlap values c; only class grids are updated (c is "
        "a float from FFTs over the whole frame, which a local update cannot reproduce bit "
        "for bit): build it with storeOverlap = false");
  const CspaceBuildInfo& info = grid->info();
  const std::uint64_t worldDigest = geometryDigest(world.obstacles),
                      robotDigest = geometryDigest(robot.shape);
  if (worldDigest != info.worldDigest)
    throw std::invalid_argument("GridUpdater: the grid was built for another world (digest " +
                                digestText(info.worldDigest) + ", world '" + world.source +
                                "' has " + digestText(worldDigest) + ")");
  if (robotDigest != info.robotDigest)
    throw std::invalid_argument("GridUpdater: the grid was built for another robot (digest " +
                                digestText(info.robotDigest) + ", robot '" + robot.source +
                                "' has " + digestText(robotDigest) + ")");
  // The build's options, from what the grid records. The plan's polar ring grid serves only
  // c, so the plan is made as for Rotate; the method matters to the classes only through
  // Direct's pair 2 (grid_update.hpp).
  const GridSpec& spec = grid->spec();
  CspaceOptions& o = s.options;
  o.cell = spec.cell;
  o.orientations = spec.orientations;
  o.margin = info.margin;
  o.rimValue = info.rimValue;
  o.rimScale = info.rimScale;
  o.method = info.method;
  o.storeOverlap = false;
  o.progress = false;
  CspaceOptions planOptions = o;
  planOptions.method = OverlapMethod::Rotate;
  s.plan = detail::makePlan(world, robot, info.stateBounds, planOptions);
  const CspaceBuildInfo& again = s.plan.info;
  if (s.plan.grid != spec || again.margin != info.margin || again.dilation != info.dilation ||
      again.robotMaxRadius != info.robotMaxRadius)
    throw std::invalid_argument(
        "GridUpdater: the grid " + spec.describe() + " (margin " + std::to_string(info.margin) +
        ", dilation " + std::to_string(info.dilation) +
        ") is not what its recorded options "
        "build: " +
        s.plan.grid.describe() + " (margin " + std::to_string(again.margin) + ", dilation " +
        std::to_string(again.dilation) + ")");
  s.direct = info.method == OverlapMethod::Direct;
  s.grid = std::move(grid);

  const detail::Plan& p = s.plan;
  s.kernels.resize(static_cast<std::size_t>(spec.orientations));
  detail::parallelFor(spec.orientations, [&](long begin, long end) {
    for (long j = begin; j < end; ++j) {
      const detail::KernelRasters k = detail::kernelRasters(p, spec.theta(static_cast<int>(j)), o);
      OrientationKernels& ok = s.kernels[static_cast<std::size_t>(j)];
      const int n = p.kernel.nx;
      ok.touched = KernelBits(k.touched, n);
      for (int i = 0; i < 3; ++i) ok.eroded[i] = KernelBits(k.eroded[i], n);
      ok.u0 = ok.v0 = n;
      for (const KernelBits* b : {&ok.touched, &ok.eroded[0], &ok.eroded[1], &ok.eroded[2]})
        if (b->rows > 0) {
          ok.u0 = std::min(ok.u0, b->u0);
          ok.v0 = std::min(ok.v0, b->v0);
          ok.u1 = std::max(ok.u1, b->u1);
          ok.v1 = std::max(ok.v1, b->v0 + b->rows - 1);
        }
    }
  });

  s.obstacles = makeBits(p.frame.nx, p.frame.ny);
  thresholdRows(rasterizeCoverage(world.obstacles, p.frame), world.obstacles, p.frame, 0,
                p.frame.ny, s.obstacles);
  s.polygons = world.obstacles;
  for (const Polygon& poly : s.polygons) {
    s.hashes.push_back(polygonHash(poly));
    s.rows.push_back(polygonRows(poly, p.frame));
  }
  OverlapGrid::Storage view;  // the grid's summaries, as the build or the loader made them
  view.spec = spec;
  view.classes = s.grid->classData();
  view.classBytes = s.grid->classBytes();
  summarizeClasses(view);
  s.summaries = std::move(view.summaries);
}

GridUpdater::~GridUpdater() = default;
GridUpdater::GridUpdater(GridUpdater&&) noexcept = default;
GridUpdater& GridUpdater::operator=(GridUpdater&&) noexcept = default;

std::shared_ptr<const OverlapGrid> GridUpdater::grid() const { return state_->grid; }

std::shared_ptr<const OverlapGrid> GridUpdater::update(const World& newWorld,
                                                       GridUpdateStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  State& s = *state_;
  const detail::Plan& p = s.plan;
  const PixelFrame& f = p.frame;
  const GridSpec& g = s.plan.grid;
  GridUpdateStats st;

  // ---- The polygons removed and added (step 3 of the header) -------------------------------
  const PolygonSet& next = newWorld.obstacles;
  std::unordered_map<std::uint64_t, std::vector<int>> byHash;  // old indices, increasing
  byHash.reserve(s.polygons.size());
  for (std::size_t i = 0; i < s.polygons.size(); ++i)
    byHash[s.hashes[i]].push_back(static_cast<int>(i));
  std::vector<bool> oldUsed(s.polygons.size(), false);
  std::vector<std::uint64_t> nextHashes(next.size());
  std::vector<int> match(next.size(), -1);  // new index → old index
  std::vector<int> keptOld, keptNew;
  for (std::size_t k = 0; k < next.size(); ++k) {
    nextHashes[k] = polygonHash(next[k]);
    const auto it = byHash.find(nextHashes[k]);
    if (it == byHash.end()) continue;
    for (int i : it->second)
      if (!oldUsed[static_cast<std::size_t>(i)] &&
          samePolygon(s.polygons[static_cast<std::size_t>(i)], next[k])) {
        oldUsed[static_cast<std::size_t>(i)] = true;
        match[k] = i;
        keptOld.push_back(i);
        keptNew.push_back(static_cast<int>(k));
        break;
      }
  }
  // Kept polygons whose order relative to the others changed count as removed and added.
  const std::vector<bool> inOrder = increasingSubsequence(keptOld);
  for (std::size_t m = 0; m < keptOld.size(); ++m)
    if (!inOrder[m]) {
      oldUsed[static_cast<std::size_t>(keptOld[m])] = false;
      match[static_cast<std::size_t>(keptNew[m])] = -1;
    }
  std::vector<RowRange> nextRows(next.size());
  std::vector<RowRange> changedRanges;
  for (std::size_t i = 0; i < s.polygons.size(); ++i)
    if (!oldUsed[i]) {
      ++st.polygonsRemoved;
      changedRanges.push_back(s.rows[i]);
    }
  for (std::size_t k = 0; k < next.size(); ++k) {
    if (match[k] < 0 && !finite(next[k]))
      throw std::invalid_argument("GridUpdater::update: world '" + newWorld.source +
                                  "', obstacle " + std::to_string(k) +
                                  ": a non-finite coordinate; expected finite vertices");
    nextRows[k] =
        match[k] >= 0 ? s.rows[static_cast<std::size_t>(match[k])] : polygonRows(next[k], f);
    if (match[k] < 0) {
      ++st.polygonsAdded;
      changedRanges.push_back(nextRows[k]);
    }
  }
  const auto finish = [&](std::shared_ptr<const OverlapGrid> result) {
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stats) *stats = st;
    return result;
  };
  if (changedRanges.empty()) return finish(s.grid);  // the same polygons in the same order

  // ---- The rows they reach, re-rasterized, and the changed pixels ---------------------------
  std::sort(changedRanges.begin(), changedRanges.end(),
            [](const RowRange& a, const RowRange& b) { return a.lo < b.lo; });
  std::vector<RowRange> intervals;
  for (const RowRange& r : changedRanges) {
    if (r.hi <= r.lo) continue;
    if (!intervals.empty() && r.lo <= intervals.back().hi)
      intervals.back().hi = std::max(intervals.back().hi, r.hi);
    else
      intervals.push_back(r);
  }
  struct NewRows {
    int lo, hi;
    ObstacleBits bits;
  };
  std::vector<NewRows> fresh;
  std::vector<int> changedRows;   // frame rows with a changed pixel, increasing
  std::vector<Word> changedBits;  // their changed pixels (BitRaster rows, f.nx wide)
  const int rowWords = s.obstacles.touched.words;
  int wordLo = rowWords, wordHi = -1;  // the words holding changed pixels
  for (const RowRange& r : intervals) {
    PolygonSet reaching;
    for (std::size_t k = 0; k < next.size(); ++k)
      if (nextRows[k].lo < r.hi && nextRows[k].hi > r.lo) reaching.push_back(next[k]);
    NewRows n{r.lo, r.hi, makeBits(f.nx, r.hi - r.lo)};
    thresholdRows(rasterizeCoverageRows(reaching, f, r.lo, r.hi), reaching, f, r.lo, r.hi, n.bits);
    st.rowsRasterized += static_cast<std::size_t>(r.hi - r.lo);
    for (int y = r.lo; y < r.hi; ++y) {
      const Word* a[4] = {s.obstacles.touched.row(y), s.obstacles.half.row(y),
                          s.obstacles.full.row(y), s.obstacles.touchedArea.row(y)};
      const Word* b[4] = {n.bits.touched.row(y - r.lo), n.bits.half.row(y - r.lo),
                          n.bits.full.row(y - r.lo), n.bits.touchedArea.row(y - r.lo)};
      std::vector<Word> diff(static_cast<std::size_t>(rowWords), 0);
      bool any = false;
      for (int w = 0; w < rowWords; ++w) {
        // The rasters the classes read: the touched area alone only for Direct's pair 2.
        Word d = (a[0][w] ^ b[0][w]) | (a[1][w] ^ b[1][w]) | (a[2][w] ^ b[2][w]);
        if (s.direct) d |= a[3][w] ^ b[3][w];
        diff[static_cast<std::size_t>(w)] = d;
        if (d) {
          any = true;
          wordLo = std::min(wordLo, w);
          wordHi = std::max(wordHi, w);
          st.changedPixels += static_cast<std::size_t>(__builtin_popcountll(d));
        }
      }
      if (any) {
        changedRows.push_back(y);
        changedBits.insert(changedBits.end(), diff.begin(), diff.end());
      }
    }
    fresh.push_back(std::move(n));
  }

  // ---- The samples whose window meets a changed pixel, per orientation ----------------------
  struct Change {
    std::size_t sample;
    unsigned code;
  };
  const std::uint8_t* oldClasses = s.grid->classData();
  const std::size_t classBytes = s.grid->classBytes();
  auto storage = std::make_shared<OverlapGrid::Storage>();
  storage->spec = g;
  storage->info = s.grid->info();
  storage->info.worldDigest = geometryDigest(next);
  storage->ownedClasses.resize(classBytes);  // every byte copied below
  // The new world's rasters, aside: the updater takes them only once everything succeeded.
  ObstacleBits updated = s.obstacles;
  for (const NewRows& n : fresh) copyRows(n.bits, 0, updated, n.lo, n.hi - n.lo);
  std::vector<std::vector<Change>> changes(static_cast<std::size_t>(g.orientations));
  std::vector<std::size_t> recomputed(static_cast<std::size_t>(g.orientations), 0);
  {
    // Orientations are handed out one at a time, not in fixed chunks: on a shared machine a
    // worker that loses its core then delays the update by one orientation, not by half of them.
    std::atomic<int> nextOrientation{0};
    const unsigned workers = detail::workerCount();
    detail::parallelFor(
        static_cast<long>(workers),
        [&](long, long) {
          std::vector<Word> column(static_cast<std::size_t>(rowWords));
          for (int j; (j = nextOrientation.fetch_add(1)) < g.orientations;) {
            // Slice j's bytes of the classes (disjoint byte ranges: no two threads write one byte).
            const std::size_t b0 = g.sliceSize() * j / 4;
            const std::size_t b1 =
                j + 1 == g.orientations ? classBytes : g.sliceSize() * (j + 1) / 4;
            std::memcpy(storage->ownedClasses.data() + b0, oldClasses + b0, b1 - b0);
            const OrientationKernels& k = s.kernels[static_cast<std::size_t>(j)];
            if (changedRows.empty() || k.u1 < k.u0)
              continue;  // no kernel pixel: every sample stays Free
            std::vector<Change>& out = changes[static_cast<std::size_t>(j)];
            std::size_t count = 0;
            // Sample rows iy whose window rows [iy + v0, iy + v1] hold a changed row.
            const int yFirst = std::max(0, changedRows.front() - k.v1),
                      yLast = std::min(g.ny - 1, changedRows.back() - k.v0);
            std::size_t first = 0;  // first changed row >= iy + v0
            for (int iy = yFirst; iy <= yLast; ++iy) {
              while (first < changedRows.size() && changedRows[first] < iy + k.v0) ++first;
              std::fill(column.begin() + wordLo, column.begin() + wordHi + 1, 0);
              bool any = false;
              for (std::size_t r = first; r < changedRows.size() && changedRows[r] <= iy + k.v1;
                   ++r) {
                const Word* d = changedBits.data() + r * static_cast<std::size_t>(rowWords);
                for (int w = wordLo; w <= wordHi; ++w) column[static_cast<std::size_t>(w)] |= d[w];
                any = true;
              }
              if (!any) continue;
              // Changed pixel x is in sample ix's window when ix + u0 <= x <= ix + u1.
              int runLo = 0, runHi = -1;
              const auto flush = [&] {
                const int first = std::max(runLo, 0), last = std::min(runHi, g.nx - 1);
                for (int ix0 = first; ix0 <= last; ix0 += 64) {
                  const int n = std::min(64, last - ix0 + 1);
                  const Word wanted = n == 64 ? ~Word(0) : (Word(1) << n) - 1;
                  Word touched, collision;
                  s.classesOf(updated, k, ix0, iy, wanted, touched, collision);
                  const std::size_t i0 = g.index(ix0, iy, j);
                  for (int t = 0; t < n; ++t) {
                    const unsigned c = !(touched >> t & 1) ? static_cast<unsigned>(CellClass::Free)
                                       : (collision >> t & 1)
                                           ? static_cast<unsigned>(CellClass::Collision)
                                           : static_cast<unsigned>(CellClass::Band);
                    if (c != packedCode(oldClasses, i0 + t)) out.push_back({i0 + t, c});
                  }
                  count += static_cast<std::size_t>(n);
                }
              };

              for (int w = wordLo; w <= wordHi; ++w)
                for (Word bitsLeft = column[static_cast<std::size_t>(w)]; bitsLeft;
                     bitsLeft &= bitsLeft - 1) {
                  const int x = 64 * w + __builtin_ctzll(bitsLeft);
                  const int lo = x - k.u1, hi = x - k.u0;
                  if (runHi >= runLo && lo <= runHi + 1) {
                    runHi = std::max(runHi, hi);
                  } else {
                    if (runHi >= runLo) flush();
                    runLo = lo;
                    runHi = hi;
                  }
                }
              if (runHi >= runLo) flush();
            }
            recomputed[static_cast<std::size_t>(j)] = count;
          }
        },
        workers);
  }

  // ---- The new classes and the summaries of the blocks they changed (step 4) ----------------
  std::uint8_t* classes = storage->ownedClasses.data();
  std::array<ClassSummary, 2> summaries = s.summaries;
  ClassSummary &coarse = summaries[0], &fine = summaries[1];
  std::vector<std::size_t> fineBlocks;
  const auto fineIndex = [&](int ix, int iy, int j) {
    return (static_cast<std::size_t>(j >> 2) * fine.by + (iy >> 2)) * fine.bx + (ix >> 2);
  };
  for (std::size_t j = 0; j < changes.size(); ++j) {
    st.recomputedSamples += recomputed[j];
    for (const Change& c : changes[j]) {
      setPacked(classes, c.sample, c.code);
      const int ix = static_cast<int>(c.sample % g.nx),
                iy = static_cast<int>(c.sample / g.nx % g.ny);
      fineBlocks.push_back(fineIndex(ix, iy, static_cast<int>(j)));
    }
    st.changedSamples += changes[j].size();
  }
  std::sort(fineBlocks.begin(), fineBlocks.end());
  fineBlocks.erase(std::unique(fineBlocks.begin(), fineBlocks.end()), fineBlocks.end());
  std::vector<std::size_t> coarseBlocks;
  for (std::size_t b : fineBlocks) {
    const int bx = static_cast<int>(b % fine.bx), by = static_cast<int>(b / fine.bx % fine.by),
              bt = static_cast<int>(b / (static_cast<std::size_t>(fine.bx) * fine.by));
    BlockCode code;
    for (int j = 4 * bt; j < std::min(g.orientations, 4 * bt + 4); ++j)
      for (int iy = 4 * by; iy < std::min(g.ny, 4 * by + 4); ++iy)
        for (int ix = 4 * bx; ix < std::min(g.nx, 4 * bx + 4); ++ix)
          code.add(packedCode(classes, g.index(ix, iy, j)));
    setPacked(fine.codes.data(), b, code.code);
    coarseBlocks.push_back((static_cast<std::size_t>(bt >> 2) * coarse.by + (by >> 2)) * coarse.bx +
                           (bx >> 2));
  }
  std::sort(coarseBlocks.begin(), coarseBlocks.end());
  coarseBlocks.erase(std::unique(coarseBlocks.begin(), coarseBlocks.end()), coarseBlocks.end());
  for (std::size_t b : coarseBlocks) {
    const int cx = static_cast<int>(b % coarse.bx),
              cy = static_cast<int>(b / coarse.bx % coarse.by),
              ct = static_cast<int>(b / (static_cast<std::size_t>(coarse.bx) * coarse.by));
    BlockCode code;
    for (int bt = 4 * ct; bt < std::min(fine.bt, 4 * ct + 4); ++bt)
      for (int by = 4 * cy; by < std::min(fine.by, 4 * cy + 4); ++by)
        for (int bx = 4 * cx; bx < std::min(fine.bx, 4 * cx + 4); ++bx)
          code.add(packedCode(fine.codes.data(),
                              (static_cast<std::size_t>(bt) * fine.by + by) * fine.bx + bx));
    setPacked(coarse.codes.data(), b, code.code);
  }
  storage->summaries = summaries;
  storage->classes = storage->ownedClasses.data();
  storage->classBytes = classBytes;
  storage->overlap = nullptr;
  auto result = std::make_shared<const OverlapGrid>(
      std::shared_ptr<const OverlapGrid::Storage>(std::move(storage)));

  // ---- Commit: the updater now holds the new world (nothing below throws but allocation) ----
  std::vector<std::uint64_t> hashes = std::move(nextHashes);
  PolygonSet polygons = next;
  s.obstacles = std::move(updated);
  s.summaries = std::move(summaries);
  s.polygons = std::move(polygons);
  s.hashes = std::move(hashes);
  s.rows = std::move(nextRows);
  s.grid = result;
  return finish(result);
}

}  // namespace dmg
