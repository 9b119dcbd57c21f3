// checkUnion() (and verifiedUnion(), normalize() followed by it): three checks of its result
// against the input pieces that share no code with the overlay that computes it
// (polygon_union.cpp), so that a wrong union is an error at load time instead of a grid that
// silently misses walls:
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
// Cost: exact duplicates among the pieces are tested once (a union of the same set twice is
// that set); a piece of more than kPlainPieceEdges edges answers its winding and distance
// questions through its edges in horizontal bands (PieceBands: the same predicates on fewer
// edges), and the union's edges are banded likewise, so the check is about O(n log n) for a
// round polygon or a mesh, not O(n²).
// A piece's area and coverage use its own region: the raw ring for a triangle (the bulk of a
// mesh), normalize() of that piece alone otherwise (only to resolve its own self-crossings;
// the multi-piece overlay is what is under test).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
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

/// How many horizontal bands to cut [minY, maxY] into for `edges` edges whose y-extents add
/// up to `sumSpan`: about one band per 4 edges (so that a query sees a few edges, not √n), but
/// few enough that listing every edge in each band it spans stays below 16 listings per edge
/// (a band index of tall edges would otherwise grow quadratically): the listings are at most
/// sumSpan · bands / (maxY − minY) + 2 · edges.
std::size_t bandCount(std::size_t edges, double sumSpan, double minY, double maxY) {
  const double e = static_cast<double>(edges);
  double b = e / 4;
  if (sumSpan > 0 && maxY > minY) b = std::min(b, 14.0 * e * (maxY - minY) / sumSpan);
  return static_cast<std::size_t>(std::clamp(b, 1.0, 1048576.0));
}

/// The union's edges bucketed by horizontal bands, for winding numbers of many points.
class BandIndex {
 public:
  BandIndex(const PolygonSet& polygons, const Box2& box) : minY_(box.minY) {
    std::size_t edges = 0;
    double sumSpan = 0;
    const auto measure = [&](const Ring& r) {
      edges += r.size();
      for (std::size_t i = 0, n = r.size(); i < n; ++i)
        sumSpan += std::abs(r[(i + 1) % n].y - r[i].y);
    };
    for (const Polygon& p : polygons) {
      measure(p.outer);
      for (const Ring& h : p.holes) measure(h);
    }
    const std::size_t bands = bandCount(edges, sumSpan, box.minY, box.maxY);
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
    if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0)
      std::swap(t.outer[1], t.outer[2]);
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

/// One piece's edges in horizontal bands, for its per-ring winding numbers and "is any edge
/// nearer than δ" at many points: the same crossing() and segmentDistance() on the same edges
/// as the plain loops (insidePiece(), boundaryDistance()), only fewer of them looked at. An edge
/// is listed in every band its y-range meets; the ones that can matter at p are those whose
/// y-range holds p.y (crossings) or comes within δ of it (distances; 2δ is scanned, so that
/// rounding of the distance cannot drop one).
class PieceBands {
 public:
  explicit PieceBands(const Polygon& piece) {
    rings_.push_back(&piece.outer);
    for (const Ring& h : piece.holes) rings_.push_back(&h);
    std::size_t edges = 0;
    double sumSpan = 0;
    minY_ = std::numeric_limits<double>::infinity();
    double maxY = -minY_;
    for (const Ring* r : rings_) {
      edges += r->size();
      for (std::size_t i = 0, n = r->size(); i < n; ++i) {
        minY_ = std::min(minY_, (*r)[i].y);
        maxY = std::max(maxY, (*r)[i].y);
        sumSpan += std::abs((*r)[(i + 1) % n].y - (*r)[i].y);
      }
    }
    const std::size_t bands = bandCount(edges, sumSpan, minY_, maxY);
    height_ = std::max((maxY - minY_) / static_cast<double>(bands), 1e-300);
    bands_.resize(bands);
    winding_.assign(rings_.size(), 0);
    for (std::size_t k = 0; k < rings_.size(); ++k) {
      const Ring& r = *rings_[k];
      for (std::size_t i = 0, n = r.size(); i < n; ++i) {
        const Point2 a = r[i], b = r[(i + 1) % n];
        for (std::size_t band = bandOf(std::min(a.y, b.y)), last = bandOf(std::max(a.y, b.y));
             band <= last; ++band)
          bands_[band].push_back({a, b, k});
      }
    }
  }
  /// insidePiece(): non-zero winding about the outer ring, zero about every hole.
  bool inside(Point2 p) {
    if (!(p.y >= minY_)) return false;
    const std::size_t band = bandOf(p.y);
    for (const Edge& e : bands_[band]) winding_[e.ring] += crossing(e.a, e.b, p);
    bool in = winding_[0] != 0;
    for (std::size_t k = 1; k < winding_.size(); ++k) in = in && winding_[k] == 0;
    for (const Edge& e : bands_[band]) winding_[e.ring] = 0;
    return in;
  }
  /// boundaryDistance(p) < delta.
  bool nearEdge(Point2 p, double delta) const {
    for (std::size_t band = bandOf(p.y - 2 * delta), last = bandOf(p.y + 2 * delta); band <= last;
         ++band)
      for (const Edge& e : bands_[band])
        if (segmentDistance(p, e.a, e.b) < delta) return true;
    return false;
  }

 private:
  struct Edge {
    Point2 a, b;
    std::size_t ring;
  };
  std::size_t bandOf(double y) const {
    const double f = std::floor((y - minY_) / height_);
    if (!(f >= 0)) return 0;
    return std::min(static_cast<std::size_t>(std::min(f, 1e18)), bands_.size() - 1);
  }
  std::vector<const Ring*> rings_;
  double minY_ = 0, height_ = 1;
  std::vector<std::vector<Edge>> bands_;
  std::vector<int> winding_;
};

/// Rings at most this long are tested edge by edge; longer pieces get a PieceBands.
constexpr std::size_t kPlainPieceEdges = 64;

/// The pieces with exact duplicates left out (the same set twice adds nothing to a union):
/// YAML aliases and mesh exports repeat whole pieces. Indices into `pieces`.
std::vector<std::size_t> distinctPieces(const PolygonSet& pieces) {
  const auto hashRing = [](const Ring& r, std::uint64_t h) {
    for (const Point2& q : r) {
      std::uint64_t bits[2];
      std::memcpy(bits, &q, sizeof bits);
      for (std::uint64_t b : bits) h = (h ^ b) * 0x100000001b3ULL + (h >> 29);
    }
    return h * 0x9e3779b97f4a7c15ULL + r.size();
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    std::uint64_t h = hashRing(pieces[i].outer, 0xcbf29ce484222325ULL);
    for (const Ring& hole : pieces[i].holes) h = hashRing(hole, h);
    keyed[i] = {h, i};
  }
  std::sort(keyed.begin(), keyed.end());
  const auto sameRing = [](const Ring& a, const Ring& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k].x != b[k].x || a[k].y != b[k].y) return false;
    return true;
  };
  const auto samePiece = [&](const Polygon& a, const Polygon& b) {
    if (!sameRing(a.outer, b.outer) || a.holes.size() != b.holes.size()) return false;
    for (std::size_t h = 0; h < a.holes.size(); ++h)
      if (!sameRing(a.holes[h], b.holes[h])) return false;
    return true;
  };
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;  // equal hashes: [i, j)
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    for (std::size_t a = i; a < j; ++a) {
      bool seen = false;
      for (std::size_t b = i; b < a && !seen; ++b)
        seen = samePiece(pieces[keyed[a].second], pieces[keyed[b].second]);
      if (!seen) out.push_back(keyed[a].second);
    }
    i = j;
  }
  std::sort(out.begin(), out.end());
  return out;
}

void checkInteriorPoints(const PolygonSet& pieces, const std::vector<std::size_t>& distinct,
                         const PolygonSet& result, const Box2& box, double delta) {
  const BandIndex index(result, box);
  for (const std::size_t i : distinct) {
    const Polygon& piece = pieces[i];
    const Ring& outer = piece.outer;
    Point2 c{0, 0};
    for (const Point2& v : outer) c = {c.x + v.x, c.y + v.y};
    c = {c.x / static_cast<double>(outer.size()), c.y / static_cast<double>(outer.size())};
    std::vector<Point2> candidates{c};
    for (const Point2& v : outer)
      candidates.push_back({v.x + 0.25 * (c.x - v.x), v.y + 0.25 * (c.y - v.y)});
    std::size_t edges = outer.size();
    for (const Ring& h : piece.holes) edges += h.size();
    std::unique_ptr<PieceBands> bands;
    if (edges > kPlainPieceEdges) bands = std::make_unique<PieceBands>(piece);
    for (const Point2& p : candidates) {
      if (bands) {
        if (!bands->inside(p) || bands->nearEdge(p, delta)) continue;
      } else if (!insidePiece(piece, p) || boundaryDistance(piece, p) < delta) {
        continue;
      }
      if (index.winding(p) <= 0)
        fail("the point " + pointText(p) + " inside polygon " + std::to_string(i) +
             " is not covered by the union");
    }
  }
}

void checkAreasAndCoverage(const PolygonSet& pieces, const std::vector<std::size_t>& distinct,
                           const PolygonSet& result, const Box2& box) {
  const double side = std::max(box.maxX - box.minX, box.maxY - box.minY);
  PixelFrame frame;
  frame.cell = side / kRasterSide;
  frame.nx = static_cast<int>(std::ceil((box.maxX - box.minX) / frame.cell)) + 1;
  frame.ny = static_cast<int>(std::ceil((box.maxY - box.minY) / frame.cell)) + 1;
  frame.originX = box.minX + 0.5 * frame.cell;
  frame.originY = box.minY + 0.5 * frame.cell;
  const std::size_t pixels =
      static_cast<std::size_t>(frame.nx) * static_cast<std::size_t>(frame.ny);
  std::vector<double> largest(pixels, 0.0), sum(pixels, 0.0);
  double largestArea = 0.0, sumArea = 0.0;
  for (const std::size_t i : distinct) {
    const PolygonSet region = pieceRegion(pieces[i]);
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
  const std::vector<std::size_t> distinct = distinctPieces(pieces);
  checkInteriorPoints(pieces, distinct, result, box, 1e-9 * extent);
  checkAreasAndCoverage(pieces, distinct, result, box);
}

PolygonSet verifiedUnion(const PolygonSet& pieces) {
  PolygonSet result = normalize(pieces);  // validates the rings first
  checkUnion(pieces, result);
  return result;
}

}  // namespace dmg
