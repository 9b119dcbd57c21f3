// Configuration-space obstacles of a planar rigid robot: the SE(2) overlap grid
// (Kyatkin & Chirikjian 1999, eqs. 1, 15–17 and §4.1; docs/conventions.md §2–4).
//
// The overlap c(x, y, θ_j) = area(robot at (x, y, θ_j) ∩ obstacles) / area(robot) (eq. 1) is
// sampled on a GridSpec whose x–y box covers the state bounds, with the rasterization pixel
// equal to the grid cell: pixel centres are the grid's sample positions, so the robot placed
// at a sample sits on the pixel lattice. Obstacles and robot are rasterized by exact area
// coverage (geometry.hpp), so c converges to the exact area ratio as the cell shrinks.
//
// Methods for c (OverlapMethod; the classes below are the same whichever is chosen):
//  * Dmg — the paper's: one FFT of the robot, Cartesian → polar interpolation onto rings of
//    N·N_φ(k) angles (the transform's ring grid and Keys' cubic kernel, fourier.hpp), the
//    rotation by θ_j as an index shift of j·N_φ(k) angles, polar → Cartesian, product with
//    the obstacles' spectrum, one inverse FFT per orientation. What it adds to rasterization
//    error is interpolation, which has converged at these defaults: what is left is that a
//    turned raster is not the raster of the turned robot (tests/cspace/test_cspace.cpp).
//  * Rotate — Kavraki (1995): the robot rasterized at each θ_j, one FFT correlation each.
//    Exact up to rasterization (double-precision FFTs).
//  * Direct — the sum of eq. (1) over pixels, one orientation at a time (small grids; the
//    reference for the FFT methods).
// The obstacles' FFT is computed once; the FFT frame is the grid plus the robot's reach (plus
// the band's margin) on each side, so nothing wraps around and nothing more is padded.
//
// The rim (paper §4.1): the robot's weight is 1 inside the robot scaled by 1/k about its
// reference point and V in the rim between that and the robot; c is normalised by the
// weighted area, so a small overlap lying wholly in the rim reads q = V/(V − (V−1)/k²) times
// its area ratio: the paper's ε' = ε/q. V = 1 (the default) is eq. (1) itself.
//
// ---- Classes: free, band, collision (docs/conventions.md §4) ------------------------------
// A state is classified by its NEAREST sample s. Between a state g and s every robot point
// moves at most  m = h·√2/2 + 2·r_max·sin(π/(2N))  (translation to the nearest cell centre,
// plus the chord of the rotation to the nearest θ_j; r_max = the robot's farthest point from
// its reference point). So robot(g) ⊂ robot(s) ⊕ disc(m) and robot(g) ⊇ robot(s) ⊖ disc(m).
// The classes are NOT thresholds on c (whose error is only measured, not bounded); each
// comes from an integer count computed by a double-precision FFT correlation of 0/1 rasters,
// exact after rounding to the nearest integer (FFT error ≪ 0.5):
//  * free ⇔ no pixel is both "touched" by the obstacles (coverage > kTouchedCoverage) and
//    touched by the robot dilated by D = margin + δ, δ = kFreeSlack·h (margin >= m,
//    CspaceOptions::margin; both offsets get 1e-6·(r_max + h) more, for the ~1e-8 snapping of
//    Boost's polygon offsets). Why that is sound: if robot(g) shares a point p with an
//    obstacle, p ∈ robot(s) ⊕ m, so the disc B(p, δ) lies in robot(s) ⊕ D. The obstacle is a
//    union of polygons, one of which holds p; its part inside B(p, δ) has area at least
//    α·δ²/2, α its smallest interior angle, and at least a quarter of that lies in one pixel P.
//    So P's coverage by the obstacle and by robot(s) ⊕ D both exceed α·δ²/(8h²) = α·3.1e-4,
//    which is above kTouchedCoverage for every corner wider than α = 3.2e-6 rad (0.0002°):
//    P is touched by both, the count is >= 1, and s is not free. That needs the obstacle to
//    reach δ from p; one that does not (an obstacle of area below ~4e-9·h², a 1 m post on a
//    30 km cell) is seen by its vertices instead: every pixel holding an obstacle vertex counts
//    as touched by the obstacles, and if a vertex v lies within δ/2 of p, the disc B(v, δ/2)
//    lies in robot(s) ⊕ D and covers a quarter disc, 4.9e-4·h², of v's pixel (case A). If no
//    vertex is that near, the obstacle's boundary crosses B(p, δ/2) in straight edges only, and
//    only a sliver between two such edges can have less area than the bound (below). (Version 1 and
//    2 grids used δ = h·√2 — pixel-sized, assumption-free, and twice the band.)
//  * collision ⇔ some pixel is covered by the obstacles and by the robot eroded by `margin`
//    with coverages a + b > 1: then the two share more than a·cell² + b·cell² − cell² > 0 of
//    that pixel, so they overlap with positive area, and robot(g) ⊇ robot(s) ⊖ margin overlaps
//    the obstacle for every g whose nearest sample is s. The test is the sum of three integer
//    counts, one per threshold pair (a > ½ and b > ½; a full and b touched; a touched and b
//    full — full meaning coverage > kFullCoverage). Both counts come from one inverse FFT, as
//    T + m·C with m above any touched count T, while a bound on the FFT's rounding allows it
//    (cspace_build.cpp, packingBase), from one FFT each otherwise. The second
//    and third pairs matter for thin robots and thin walls: an L of 0.25 m bars eroded by
//    0.1 m never covers half of a 0.11 m pixel, but a wall's inner pixels are full.
//  * band: everything else — these states go to an exact check (FCL) in the validity checker.
// Dilation and erosion are conservative polygon offsets (geometry.hpp), so the argument holds
// for the polygons used. Obstacle slivers thinner than ~1e-9 of a cell are below resolution.
// States outside the grid's x–y box are OutOfBounds.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "dmg/core/grid.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

enum class CellClass : std::uint8_t { Free = 0, Band = 1, Collision = 2, OutOfBounds = 3 };
enum class OverlapMethod : std::uint32_t { Dmg = 0, Rotate = 1, Direct = 2 };

const char* toString(CellClass c);
const char* toString(OverlapMethod m);
OverlapMethod parseOverlapMethod(const std::string& name);  ///< "dmg" | "rotate" | "direct"

/// Coverage above which a pixel counts as touched by a shape (see the classes above).
constexpr double kTouchedCoverage = 1e-9;
/// Coverage above which a pixel counts as full: kFullCoverage + kTouchedCoverage > 1, and
/// both are far beyond the rasterizer's rounding (~1e-12).
constexpr double kFullCoverage = 1 - 0.5e-9;
/// δ/h of the free test's dilation (above): obstacle corners sharper than 3.2e-6 rad are
/// below the resolution of the argument.
constexpr double kFreeSlack = 0.05;

struct CspaceOptions {
  double cell = 0;         ///< h in metres; 0: the state box's longer side / cellsPerSide
  int cellsPerSide = 512;  ///< used when cell is 0
  int orientations = 72;   ///< N
  /// Rotate by default: it was faster than Dmg in every full-size case measured
  /// (bench/bench_cspace, docs/results.md#cspace-build) — for a robot much smaller than the
  /// map, rasterizing it at θ_j and one FFT cost less than the polar rotation of a whole
  /// frame's spectrum — and it is exact; Dmg's c stays close to it. The classes do not depend
  /// on the method.
  OverlapMethod method = OverlapMethod::Rotate;
  int nphi = 0;  ///< Dmg: polar angles per rotation step on every ring, 0 = per ring (fourier.hpp)
  double rimValue = 1;       ///< V >= 1 (1: no rim)
  double rimScale = 1;       ///< k >= 1: the inner robot is scaled by 1/k
  double margin = 0;         ///< the band's margin; 0 = the worst-case displacement m; < m refused
  bool storeOverlap = true;  ///< keep c (float per sample) besides the 2-bit classes
  std::size_t memoryLimit = 0;  ///< bytes the build may use; 0 = 80% of MemAvailable
  unsigned threads = 0;         ///< 0 = all hardware threads
  bool progress = true;         ///< progress bar on a TTY (stderr)
  bool progressAlways = false;  ///< with progress: draw it even when stderr is no terminal
};

/// CspaceOptions::memoryLimit from GiB as the CLI and the Python module take it: 0 stays 0
/// (80% of MemAvailable); a positive limit below one byte is one byte, so that a tiny limit
/// refuses the build instead of turning into the default. `gib` is finite and ≥ 0 (the callers
/// check its range and name their argument).
inline std::size_t memoryLimitFromGiB(double gib) {
  if (!(gib > 0)) return 0;
  const double bytes = gib * 1073741824.0;
  return bytes < 1 ? 1 : static_cast<std::size_t>(bytes);
}

/// What a build will allocate, predicted before allocating anything.
struct MemoryEstimate {
  std::size_t result = 0;   ///< classes (+ overlap values)
  std::size_t working = 0;  ///< rasters, spectra and per-thread FFT buffers
  std::size_t total() const { return result + working; }
};

/// Parameters a grid was built with (stored in the grid file).
struct CspaceBuildInfo {
  /// Rotate by default: it was faster than Dmg in every full-size case measured
  /// (bench/bench_cspace, docs/results.md#cspace-build) — for a robot much smaller than the
  /// map, rasterizing it at θ_j and one FFT cost less than the polar rotation of a whole
  /// frame's spectrum — and it is exact; Dmg's c stays close to it. The classes do not depend
  /// on the method.
  OverlapMethod method = OverlapMethod::Rotate;
  int nphi = 0;  ///< Dmg: N_φ of the outermost ring (the options' nphi when that was > 0)
  double rimValue = 1, rimScale = 1;
  double displacement = 0;  ///< m, worst case
  double margin = 0;        ///< >= m
  double dilation = 0;      ///< D = margin + kFreeSlack·h
  double robotMaxRadius = 0;
  double robotArea = 0;
  std::uint64_t worldDigest = 0;
  std::uint64_t robotDigest = 0;
  Box2 stateBounds;
};

/// The precomputed grid: 2-bit classes for every sample, optionally the overlap c.
/// Immutable once built or loaded; every const member is thread-safe. Lookups (classify,
/// classAt) first read two in-memory summaries — one 2-bit code per block of 16³ and of 4³
/// samples, set where the whole block is Free or Collision — built from the classes when the
/// grid is built or loaded (~1/64 of the classes' size, so they stay in cache and spare most
/// lookups a DRAM access; measured in bench/bench_validity, docs/results.md#validity).
class OverlapGrid {
 public:
  OverlapGrid();
  ~OverlapGrid();
  OverlapGrid(OverlapGrid&&) noexcept;
  OverlapGrid& operator=(OverlapGrid&&) noexcept;

  const GridSpec& spec() const;
  const CspaceBuildInfo& info() const;
  bool hasOverlap() const;

  /// Class of the sample nearest to (x, y, θ); OutOfBounds outside the grid's x–y box.
  CellClass classify(double x, double y, double theta) const;
  /// classify(), also giving the nearest sample's indices (unset when OutOfBounds). θ is taken
  /// mod 2π.
  CellClass nearestSample(double x, double y, double theta, int& ix, int& iy, int& j) const;
  CellClass classAt(int ix, int iy, int j) const;
  /// c at (x, y, θ) by trilinear interpolation (0 outside); requires hasOverlap().
  float overlap(double x, double y, double theta) const;
  /// The stored c values (grid layout); nullptr without them.
  const float* overlapData() const;
  /// The packed classes: sample i's class is bits 2(i mod 4)..+1 of byte i/4.
  const std::uint8_t* classData() const;
  std::size_t classBytes() const;
  /// Fractions of samples in each class (Free, Band, Collision).
  std::array<double, 3> classFractions() const;

  struct Storage;  ///< owned vectors or a read-only memory map (cspace_file.cpp)
  explicit OverlapGrid(std::shared_ptr<const Storage> storage);

 private:
  std::shared_ptr<const Storage> storage_;
};

/// The grid for `bounds` (a state box) with the options' cell and N; exposed so that tools can
/// state sizes before building.
GridSpec cspaceGrid(const Box2& bounds, const CspaceOptions& options);
/// m for a robot of radius rMax on `grid`.
double worstCaseDisplacement(const GridSpec& grid, double rMax);

MemoryEstimate estimateCspaceMemory(const World& world, const Robot& robot, const Box2& bounds,
                                    const CspaceOptions& options);

/// Builds the grid. Throws std::invalid_argument for bad options (naming the option) and
/// std::runtime_error when the estimate exceeds the memory limit (stating both).
OverlapGrid buildOverlapGrid(const World& world, const Robot& robot, const Box2& bounds,
                             const CspaceOptions& options);

// ---- The grid file ---------------------------------------------------------------------------
// Byte layout, checksums and staleness in full: docs/formats.md#dmgc.
// Little-endian binary, version kGridFileVersion (the class rules are part of the version):
//   header (512 bytes): magic "DMGCSPACE\0\0\0\0\0\0\0", u32 version, u32 header size, the
//   GridSpec, CspaceBuildInfo, u64 offsets and sizes of the class and overlap sections, a
//   64-bit checksum of the data sections and one of the header itself;
//   classes (2 bits per sample, 4096-byte aligned), overlap values (f32, optional).
// The reader memory-maps the file and refuses — with a message naming the file and what is
// wrong — a short or truncated file, a wrong magic or version, inconsistent sizes, a header
// or data checksum mismatch, or (when expected digests are given) a grid built for another
// world or robot. It never hands out a half-checked grid.
// Version 5: the data checksum no longer depends on how the sections are split for hashing
// (version 4's writer and reader disagreed, and a sound grid was refused as corrupted, when a
// class section whose length is not a multiple of 32 bytes preceded more than 16384 overlap
// values: 90 × 90 × 4, say).
// Version 4: obstacle vertices mark their pixels touched (version 3 missed obstacles of area
// below ~4e-9·h²). Version 3: the free test dilates by margin + kFreeSlack·h (version ≤ 2:
// + h·√2) and the collision class uses the three coverage pairs above (version 1: one). Older
// files are refused, and loadOrBuildGrid rebuilds them.
constexpr std::uint32_t kGridFileVersion = 5;
/// The most samples (nx·ny·N) a grid may have: the one limit of the writer (cspaceGrid(),
/// so a build refuses before any work) and of the reader, which validates the file's
/// GridSpec (core/grid.hpp) — that refuses more than 2^31 − 1, since grid indices are formed
/// in int in places. A file claiming more is refused naming this limit, never rebuilt-and-
/// refused in a loop.
constexpr std::uint64_t kMaxGridSamples = 2147483647;  // 2^31 − 1

void saveOverlapGrid(const std::string& path, const OverlapGrid& grid);

struct ExpectedInputs {
  bool check = false;
  std::uint64_t worldDigest = 0;
  std::uint64_t robotDigest = 0;
};
OverlapGrid loadOverlapGrid(const std::string& path, const ExpectedInputs& expected = {});

}  // namespace dmg
