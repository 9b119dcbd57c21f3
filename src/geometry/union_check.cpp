// checkUnion() (and verifiedUnion(), normalize() followed by it): three checks of its result against the input pieces that
// share no code with the overlay that computes it (polygon_union.cpp), so that a wrong union
// is an error at load time instead of a grid that silently misses walls:
//  1. Interior points. For every piece, its vertex centroid and its vertices pulled a quarter
//     of the way towards it, wherever such a point lies inside the piece (winding numbers of
//     the raw rings, the non-zero rule that normalize() documents) and at least δ from every
//     edge of the piece, must be covered by the union (winding numbers of the union's rings,
//     through a band index). δ = 1e-9 of the input's extent: far above the snap step, so
//     rounding of the union cannot move its boundary across such a point.
//  2. Areas. max_i area(piece i) ≤ area(union) ≤ Σ_i area(piece i), to 1e-9 relative.
//  3. Coverage rasters. On a lattice of at most kRasterSide pixels per side over the input,
//     every pixel's exact coverage by the union lies between the largest coverage by a
//     single piece and min(1, Σ coverages by the pieces), to kCoverageTolerance. This catches
//     lost and invented area wherever it is, down to a fraction of a pixel. The lower bound is
//     only as strong as single pieces are large against a pixel (a pixel holding parts of
//     several small pieces only demands as much as the largest part), hence the fine lattice
//     even for few pieces: at 78² instead of 512², the test's 2 cm hole in a 1 m box of three
//     triangles went unseen.
// A piece's area and coverage use its own region: the raw ring for a triangle (the bulk of a
// mesh), normalize() of that piece alone otherwise (only to resolve its own self-crossings;
// the multi-piece overlay is what is under test).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace dmg {
namespace {

constexpr int kRasterSide = 512;
/// Coverage is accumulated in double per edge crossing: errors ~1e-12. A lost or invented
/// piece of area a shows up as a coverage error of at least a / (pixels it spans).
constexpr double kCoverageTolerance = 1e-7;

/// What edge a → b adds to the winding number of p (Sunday's crossing rule: half-open in y,
/// +1 for an upward edge with p on its left, −1 for a downward edge with p on its right).
int crossing(Point2 a, Point2 b, Point2 p) {
  const double side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
  if (a.y <= p.y) return (b.y > p.y && side > 0) ? 1 : 0;
  return (b.y <= p.y && side < 0) ? -1 : 0;
}

int winding(const Ring& ring, Point2 p) {
  int w = 0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) w += crossing(ring[i], ring[(i + 1) % n], p);
  return w;
}

bool insidePiece(const Polygon& piece, Point2 p) {
  if (winding(piece.outer, p) == 0) return false;
  for (const Ring& h : piece.holes)
    if (winding(h, p) != 0) return false;
  return true;
}

double segmentDistance(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

double boundaryDistance(const Polygon& piece, Point2 p) {
  double d = std::numeric_limits<double>::infinity();
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0, n = r.size(); i < n; ++i)
      d = std::min(d, segmentDistance(p, r[i], r[(i + 1) % n]));
  };
  ring(piece.outer);
  for (const Ring& h : piece.holes) ring(h);
  return d;
}

/// The union's edges bucketed by horizontal bands, for winding numbers of many points.
class BandIndex {
 public:
  BandIndex(const PolygonSet& polygons, const Box2& box) : minY_(box.minY) {
    std::size_t edges = 0;
    for (const Polygon& p : polygons) {
      edges += p.outer.size();
      for (const Ring& h : p.holes) edges += h.size();
    }
    const std::size_t bands = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::sqrt(static_cast<double>(edges))), 1, 4096);
    height_ = std::max((box.maxY - box.minY) / static_cast<double>(bands), 1e-300);
    bands_.resize(bands);
    for (const Polygon& p : polygons) {
      add(p.outer);
      for (const Ring& h : p.holes) add(h);
    }
  }
  /// Sum of the winding numbers of all rings (outer rings CCW, holes CW): > 0 inside.
  int winding(Point2 p) const {
    const long band = bandOf(p.y);
    if (band < 0 || band >= static_cast<long>(bands_.size())) return 0;
    int w = 0;
    for (const auto& e : bands_[static_cast<std::size_t>(band)]) w += crossing(e.a, e.b, p);
    return w;
  }

 private:
  struct Edge {
    Point2 a, b;
  };
  long bandOf(double y) const { return static_cast<long>(std::floor((y - minY_) / height_)); }
  void add(const Ring& r) {
    const long last = static_cast<long>(bands_.size()) - 1;
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      const Point2 a = r[i], b = r[(i + 1) % n];
      const long lo = std::clamp(bandOf(std::min(a.y, b.y)), 0L, last);
      const long hi = std::clamp(bandOf(std::max(a.y, b.y)), 0L, last);
      for (long k = lo; k <= hi; ++k) bands_[static_cast<std::size_t>(k)].push_back({a, b});
    }
  }
  double minY_;
  double height_ = 1.0;
  std::vector<std::vector<Edge>> bands_;
};

std::string pointText(Point2 p) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("union check failed: " + what +
                           " (the union of the polygons is wrong; please report this input)");
}

/// The region of one piece, for areas and coverage (see the file comment).
PolygonSet pieceRegion(const Polygon& piece) {
  if (piece.holes.empty() && piece.outer.size() == 3) {
    Polygon t = piece;
    if (area(t) == 0.0) return {};
    const Point2 &a = t.outer[0], &b = t.outer[1], &c = t.outer[2];
    if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0) std::swap(t.outer[1], t.outer[2]);
    return {t};
  }
  return normalize({piece});
}

Box2 boxOf(const PolygonSet& a, Box2 b) {
  const Box2 c = bounds(a);
  if (c.empty()) return b;
  if (b.empty()) return c;
  return {std::min(b.minX, c.minX), std::min(b.minY, c.minY), std::max(b.maxX, c.maxX),
          std::max(b.maxY, c.maxY)};
}

void checkInteriorPoints(const PolygonSet& pieces, const PolygonSet& result, const Box2& box,
                         double delta) {
  const BandIndex index(result, box);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Ring& outer = pieces[i].outer;
    Point2 c{0, 0};
    for (const Point2& v : outer) c = {c.x + v.x, c.y + v.y};
    c = {c.x / static_cast<double>(outer.size()), c.y / static_cast<double>(outer.size())};
    std::vector<Point2> candidates{c};
    for (const Point2& v : outer) candidates.push_back({v.x + 0.25 * (c.x - v.x), v.y + 0.25 * (c.y - v.y)});
    for (const Point2& p : candidates) {
      if (!insidePiece(pieces[i], p) || boundaryDistance(pieces[i], p) < delta) continue;
      if (index.winding(p) <= 0)
        fail("the point " + pointText(p) + " inside polygon " + std::to_string(i) +
             " is not covered by the union");
    }
  }
}

void checkAreasAndCoverage(const PolygonSet& pieces, const PolygonSet& result, const Box2& box) {
  const double side = std::max(box.maxX - box.minX, box.maxY - box.minY);
  PixelFrame frame;
  frame.cell = side / kRasterSide;
  frame.nx = static_cast<int>(std::ceil((box.maxX - box.minX) / frame.cell)) + 1;
  frame.ny = static_cast<int>(std::ceil((box.maxY - box.minY) / frame.cell)) + 1;
  frame.originX = box.minX + 0.5 * frame.cell;
  frame.originY = box.minY + 0.5 * frame.cell;
  const std::size_t pixels = static_cast<std::size_t>(frame.nx) * static_cast<std::size_t>(frame.ny);
  std::vector<double> largest(pixels, 0.0), sum(pixels, 0.0);
  double largestArea = 0.0, sumArea = 0.0;
  for (const Polygon& piece : pieces) {
    const PolygonSet region = pieceRegion(piece);
    const double a = area(region);
    if (!(a > 0.0)) continue;
    largestArea = std::max(largestArea, a);
    sumArea += a;
    // The piece's own sub-lattice: only the pixels its box touches.
    const Box2 b = bounds(region);
    const auto index = [&](double v, double origin) {
      return static_cast<int>(std::floor((v - origin) / frame.cell + 0.5));
    };
    const int x0 = std::max(0, index(b.minX, frame.originX) - 1);
    const int y0 = std::max(0, index(b.minY, frame.originY) - 1);
    const int x1 = std::min(frame.nx - 1, index(b.maxX, frame.originX) + 1);
    const int y1 = std::min(frame.ny - 1, index(b.maxY, frame.originY) + 1);
    PixelFrame sub{x1 - x0 + 1, y1 - y0 + 1, frame.cell, frame.originX + x0 * frame.cell,
                   frame.originY + y0 * frame.cell};
    const std::vector<double> cov = rasterizeCoverage(region, sub);
    for (int y = 0; y < sub.ny; ++y) {
      for (int x = 0; x < sub.nx; ++x) {
        const double v = cov[static_cast<std::size_t>(y) * sub.nx + x];
        const std::size_t k = static_cast<std::size_t>(y + y0) * frame.nx + (x + x0);
        largest[k] = std::max(largest[k], v);
        sum[k] += v;
      }
    }
  }
  const double unionArea = area(result);
  const double slack = 1e-9 * std::max(sumArea, 1e-300);
  if (unionArea < largestArea - slack || unionArea > sumArea + slack) {
    std::ostringstream s;
    s.precision(12);
    s << "the union's area " << unionArea << " is not between the largest polygon's area "
      << largestArea << " and the sum of the polygons' areas " << sumArea;
    fail(s.str());
  }
  const std::vector<double> covered = rasterizeCoverage(result, frame);
  for (std::size_t k = 0; k < pixels; ++k) {
    const double lo = largest[k], hi = std::min(1.0, sum[k]);
    if (covered[k] >= lo - kCoverageTolerance && covered[k] <= hi + kCoverageTolerance) continue;
    const Point2 centre{frame.originX + static_cast<double>(k % frame.nx) * frame.cell,
                        frame.originY + static_cast<double>(k / frame.nx) * frame.cell};
    std::ostringstream s;
    s.precision(9);
    s << "the union covers " << covered[k] << " of the pixel of side " << frame.cell << " at "
      << pointText(centre) << ", where the polygons cover between " << lo << " and " << hi;
    fail(s.str());
  }
}

}  // namespace

void checkUnion(const PolygonSet& pieces, const PolygonSet& result) {
  const Box2 box = boxOf(pieces, boxOf(result, Box2{1, 1, 0, 0}));
  if (box.empty()) return;
  const double extent = std::max({box.maxX - box.minX, box.maxY - box.minY, 1e-300});
  checkInteriorPoints(pieces, result, box, 1e-9 * extent);
  checkAreasAndCoverage(pieces, result, box);
}

PolygonSet verifiedUnion(const PolygonSet& pieces) {
  PolygonSet result = normalize(pieces);  // validates the rings first
  checkUnion(pieces, result);
  return result;
}

}  // namespace dmg
