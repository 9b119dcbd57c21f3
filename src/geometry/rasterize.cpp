// Exact area-coverage rasterization of polygons onto a PixelFrame (geometry.hpp).
//
// The method is the signed-area accumulation of font rasterizers. In pixel units (pixel ix
// spans u ∈ [ix, ix + 1]) the winding number of a point is the sum, over the edges crossing
// its horizontal line to its left, of −sign(dv) — so a pixel's coverage is
//     c(ix, iy) = Σ_edges −∫_edge dv · clamp(ix + 1 − u(v), 0, 1)
// restricted to the pixel's row. Cut every edge at row and column boundaries: a piece inside
// column k with signed height Δv and mean abscissa ū contributes −Δv·(k + 1 − ū) to pixel k
// and the full −Δv to every pixel right of it. Storing the DIFFERENCE along the row (pixel k
// gets −Δv·(k + 1 − ū), pixel k + 1 gets −Δv·(ū − k)) makes each piece touch two cells; one
// prefix sum per row then yields the coverage. Cost: O(edge crossings + pixels), memory: the
// output itself.
//
// Clipping: rows outside the frame do not matter to in-frame pixels, so edges are cut to
// v ∈ [0, ny]. Horizontally, clamp(ix + 1 − u, 0, 1) is unchanged for in-frame pixels when u
// is clamped to [0, nx], so the part of a piece left of the frame acts as a vertical piece on
// u = 0 (its −Δv goes into pixel 0's difference) and the part right of it is dropped.
//
// Rows (rasterizeCoverageRows): a row's differences and its prefix sum involve only the edge
// pieces inside that row, so rows [b, e) are computed by clipping edges to v ∈ [b, e] instead
// of [0, ny]. For a row j in [b, e) the piece's ends max(v0, b, j) = max(v0, j) and
// min(v1, e, j + 1) = min(v1, j + 1) are the same doubles as in the full raster, and so is
// everything computed from them, in the same order: the rows are bit-identical (both paths run
// the one function below). A polygon that reaches none of the rows adds nothing to them, so
// leaving it out changes no bit either.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace dmg {
namespace {

/// Accumulates the row differences of one frame (see the file comment).
class CoverageAccumulator {
 public:
  /// Rows [rowBegin, rowEnd) of a frame nx wide; diff holds them from rowBegin on.
  CoverageAccumulator(std::vector<double>& diff, int nx, int rowBegin, int rowEnd)
      : diff_(diff), nx_(nx), rowBegin_(rowBegin), rowEnd_(rowEnd) {}

  /// Adds the edge (u0, v0) → (u1, v1) in pixel units, weighted by `sign` (+1 for rings that
  /// add area, −1 for holes, already folded with the ring's orientation).
  void addEdge(double u0, double v0, double u1, double v1, double sign) {
    if (v0 == v1) return;  // horizontal edges enclose no area against the left side
    // Walk upward; the direction goes into the sign. Coverage weight is −dv.
    double w = -sign;
    if (v0 > v1) {
      std::swap(u0, u1);
      std::swap(v0, v1);
      w = -w;
    }
    const double vLo = std::max(v0, static_cast<double>(rowBegin_));
    const double vHi = std::min(v1, static_cast<double>(rowEnd_));
    if (!(vLo < vHi)) return;
    const double uMin = std::min(u0, u1), uMax = std::max(u0, u1);
    // Abscissa at height v, interpolated from the original end points (no drift along the
    // edge) and exact at them, so vertices on pixel corners stay on the corners.
    const auto uAt = [&](double v) {
      if (v == v0) return u0;
      if (v == v1) return u1;
      return std::clamp(u0 + (v - v0) / (v1 - v0) * (u1 - u0), uMin, uMax);
    };
    const int jFirst = static_cast<int>(std::floor(vLo));
    const int jLast = std::min(static_cast<int>(std::ceil(vHi)) - 1, rowEnd_ - 1);
    for (int j = jFirst; j <= jLast; ++j) {
      const double va = std::max(vLo, static_cast<double>(j));
      const double vb = std::min(vHi, static_cast<double>(j + 1));
      if (!(va < vb)) continue;
      addRowPiece(&diff_[static_cast<std::size_t>(j - rowBegin_) * static_cast<std::size_t>(nx_)],
                  uAt(va), va, uAt(vb), vb, w);
    }
  }

 private:
  /// A piece inside one row, va < vb, weight w per unit of height.
  void addRowPiece(double* row, double ua, double va, double ub, double vb, double w) const {
    const double nx = static_cast<double>(nx_);
    if (ua == ub) {  // vertical: one column (or the left side, or nothing)
      addColumnPiece(row, ua, ua, vb - va, w);
      return;
    }
    if (ua <= 0.0 && ub <= 0.0) {  // wholly left of the frame: a vertical piece at u = 0
      row[0] += w * (vb - va);
      return;
    }
    if (ua >= nx && ub >= nx) return;  // wholly right: adds nothing to in-frame pixels
    // Order by abscissa; the height covered between two abscissae is what matters.
    double uL = ua, vL = va, uR = ub, vR = vb;
    if (uL > uR) {
      std::swap(uL, uR);
      std::swap(vL, vR);
    }
    const auto vAt = [&](double u) {
      if (u <= uL) return vL;
      if (u >= uR) return vR;
      return std::clamp(vL + (u - uL) / (uR - uL) * (vR - vL), va, vb);
    };
    // Columns from the left side (−1 stands for "left of the frame") to the last in-frame one;
    // clamping in double first keeps huge coordinates from overflowing the int conversion.
    const int kFirst = static_cast<int>(std::clamp(std::floor(uL), -1.0, nx - 1.0));
    const int kLast = static_cast<int>(std::clamp(std::floor(uR), -1.0, nx - 1.0));
    for (int k = kFirst; k <= kLast; ++k) {
      const double x1 = (k < 0) ? uL : std::max(uL, static_cast<double>(k));
      const double x2 = (k < 0) ? std::min(uR, 0.0) : std::min(uR, static_cast<double>(k + 1));
      if (!(x1 < x2)) continue;
      const double dv = std::abs(vAt(x2) - vAt(x1));
      if (k < 0) {
        row[0] += w * dv;
      } else {
        addColumnPiece(row, x1, x2, dv, w);
      }
    }
  }

  /// A piece with abscissae in [x1, x2] inside one column (or left of / right of the frame).
  void addColumnPiece(double* row, double x1, double x2, double dv, double w) const {
    const double xm = 0.5 * (x1 + x2);
    if (xm <= 0.0) {
      row[0] += w * dv;
      return;
    }
    if (xm >= static_cast<double>(nx_)) return;
    const int k = std::min(static_cast<int>(std::floor(xm)), nx_ - 1);
    const double inside = static_cast<double>(k + 1) - xm;  // fraction of pixel k right of it
    row[k] += w * dv * inside;
    if (k + 1 < nx_) row[k + 1] += w * dv * (1.0 - inside);
  }

  std::vector<double>& diff_;
  int nx_;
  int rowBegin_, rowEnd_;
};

/// Twice the signed area in the given units (positive for counter-clockwise).
double signedArea2(const Ring& ring) {
  double s = 0.0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point2& a = ring[i];
    const Point2& b = ring[(i + 1) % n];
    s += a.x * b.y - b.x * a.y;
  }
  return s;
}

/// Rows [rowBegin, rowEnd) of the coverage (both public functions; see the file comment).
/// Not inlined, so that the full raster and its rows are the same machine code.
__attribute__((noinline)) std::vector<double> coverageRows(const PolygonSet& polygons,
                                                           const PixelFrame& frame, int rowBegin,
                                                           int rowEnd, const char* caller) {
  if (!(frame.cell > 0.0) || !std::isfinite(frame.cell) || !std::isfinite(frame.originX) ||
      !std::isfinite(frame.originY))
    throw std::invalid_argument(std::string(caller) +
                                ": the frame needs a finite cell > 0 and a finite origin");
  if (frame.nx < 0 || frame.ny < 0)
    throw std::invalid_argument(std::string(caller) + ": negative frame size");
  if (rowBegin < 0 || rowEnd < rowBegin || rowEnd > frame.ny)
    throw std::invalid_argument(std::string(caller) + ": rows [" + std::to_string(rowBegin) + ", " +
                                std::to_string(rowEnd) + "): expected 0 <= begin <= end <= ny = " +
                                std::to_string(frame.ny));
  const std::size_t n =
      static_cast<std::size_t>(frame.nx) * static_cast<std::size_t>(rowEnd - rowBegin);
  std::vector<double> coverage(n, 0.0);
  if (n == 0) return coverage;

  CoverageAccumulator acc(coverage, frame.nx, rowBegin, rowEnd);
  // Pixel (ix, iy) is centred on origin + i·cell, so its lower-left corner is at i − 1/2.
  const double inv = 1.0 / frame.cell;
  const double u0 = frame.originX - 0.5 * frame.cell;
  const double v0 = frame.originY - 0.5 * frame.cell;
  const auto addRing = [&](const Ring& ring, double sign) {
    if (ring.size() < 3) return;
    // Orientation-proof: an outer ring adds area, a hole removes it, whichever way they run.
    const double a2 = signedArea2(ring);
    if (a2 == 0.0) return;
    const double w = (a2 > 0.0) ? sign : -sign;
    for (std::size_t i = 0, m = ring.size(); i < m; ++i) {
      const Point2& a = ring[i];
      const Point2& b = ring[(i + 1) % m];
      acc.addEdge((a.x - u0) * inv, (a.y - v0) * inv, (b.x - u0) * inv, (b.y - v0) * inv, w);
    }
  };
  for (const Polygon& polygon : polygons) {
    addRing(polygon.outer, 1.0);
    for (const Ring& hole : polygon.holes) addRing(hole, -1.0);
  }

  // Prefix sums turn the row differences into coverages; clamp the rounding (~1e-13).
  for (int iy = 0; iy < rowEnd - rowBegin; ++iy) {
    double* row = &coverage[static_cast<std::size_t>(iy) * static_cast<std::size_t>(frame.nx)];
    double running = 0.0;
    for (int ix = 0; ix < frame.nx; ++ix) {
      running += row[ix];
      row[ix] = std::clamp(running, 0.0, 1.0);
    }
  }
  return coverage;
}

}  // namespace

std::vector<double> rasterizeCoverage(const PolygonSet& polygons, const PixelFrame& frame) {
  return coverageRows(polygons, frame, 0, std::max(frame.ny, 0), "rasterizeCoverage");
}

std::vector<double> rasterizeCoverageRows(const PolygonSet& polygons, const PixelFrame& frame,
                                          int rowBegin, int rowEnd) {
  return coverageRows(polygons, frame, rowBegin, rowEnd, "rasterizeCoverageRows");
}

}  // namespace dmg
