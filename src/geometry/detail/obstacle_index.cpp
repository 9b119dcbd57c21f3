// The obstacle index's construction and the point-in-set helpers (see obstacle_index.hpp).
#include "geometry/detail/obstacle_index.hpp"

#include <limits>
#include <stdexcept>

namespace dmg::detail {

namespace {

template <class F>
void forEachEdge(const PolygonSet& set, F&& f) {
  auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Point2 a = r[i], b = r[(i + 1) % r.size()];
      if (a.x != b.x || a.y != b.y) f(Segment{a, b});
    }
  };
  for (const Polygon& polygon : set) {
    if (polygon.outer.size() < 3) continue;
    ring(polygon.outer);
    for (const Ring& hole : polygon.holes)
      if (hole.size() >= 3) ring(hole);
  }
}

}  // namespace

bool ringContains(const Ring& ring, Point2 p, bool& onBoundary) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2 a = ring[j], b = ring[i];
    if (onSegment({a, b}, p)) onBoundary = true;
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y))
      inside = !inside;
  }
  return inside;
}

bool setContains(const PolygonSet& set, Point2 p) {
  for (const Polygon& polygon : set) {
    if (polygon.outer.size() < 3) continue;
    bool boundary = false;
    bool inside = ringContains(polygon.outer, p, boundary);
    for (const Ring& hole : polygon.holes) inside ^= ringContains(hole, p, boundary);
    if (inside || boundary) return true;
  }
  return false;
}

void requireFinite(const PolygonSet& set, const char* message) {
  for (const Polygon& polygon : set) {
    auto check = [&](const Ring& ring) {
      for (const Point2& p : ring)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw std::invalid_argument(message);
    };
    check(polygon.outer);
    for (const Ring& hole : polygon.holes) check(hole);
  }
}

Box2 boxOf(const Ring& ring) {
  Box2 b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Point2& p : ring) {
    b.minX = std::min(b.minX, p.x);
    b.minY = std::min(b.minY, p.y);
    b.maxX = std::max(b.maxX, p.x);
    b.maxY = std::max(b.maxY, p.y);
  }
  return b;
}

// Parity of crossings of r→p with the edges of the given cells (an edge listed in both
// cells counts once).
bool ObstacleIndex::crossingParity(Point2 r, Point2 p, long c1, long c2) const {
  bool parity = false;
  for (std::uint32_t k = edgeStart_[c1]; k < edgeStart_[c1 + 1]; ++k)
    parity ^= crosses(r, p, edges_[edgeList_[k]]);
  if (c2 >= 0)
    for (std::uint32_t k = edgeStart_[c2]; k < edgeStart_[c2 + 1]; ++k) {
      const std::uint32_t e = edgeList_[k];
      if (std::binary_search(edgeList_.begin() + edgeStart_[c1],
                             edgeList_.begin() + edgeStart_[c1 + 1], e))
        continue;
      parity ^= crosses(r, p, edges_[e]);
    }
  return parity;
}

// Is any reference point within `tol` of an edge of its cell? Then it must move: the
// crossing rule needs r off every edge.
bool ObstacleIndex::refNearEdge(double tol) const {
  for (long c = 0; c < static_cast<long>(ref_.size()); ++c)
    for (std::uint32_t k = edgeStart_[c]; k < edgeStart_[c + 1]; ++k) {
      const Segment& e = edges_[edgeList_[k]];
      const double len = std::hypot(e.b.x - e.a.x, e.b.y - e.a.y);
      if (std::abs(orient(e.a, e.b, ref_[c])) <= tol * len) return true;
    }
  return false;
}

void ObstacleIndex::build(const PolygonSet& obstacles, double targetCell) {
  forEachEdge(obstacles, [&](const Segment& e) { edges_.push_back(e); });
  Box2 all{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Polygon& polygon : obstacles) {
    if (polygon.outer.size() < 3) continue;
    box_.push_back(boxOf(polygon.outer));
    anchor_.push_back(polygon.outer.front());
    all.minX = std::min(all.minX, box_.back().minX);
    all.minY = std::min(all.minY, box_.back().minY);
    all.maxX = std::max(all.maxX, box_.back().maxX);
    all.maxY = std::max(all.maxY, box_.back().maxY);
  }
  if (edges_.empty()) return;
  extent_ = all;
  // About one cell per edge (edges crowd along boundaries, so busy cells hold a few), no
  // larger than targetCell when one is given, at most 2^22 cells.
  const double w = std::max(all.maxX - all.minX, 1e-9), h = std::max(all.maxY - all.minY, 1e-9);
  const double target = std::min<double>(static_cast<double>(edges_.size()), 4194304.0);
  cell_ = std::sqrt(w * h / target);
  if (targetCell > 0) cell_ = std::min(cell_, targetCell);
  cell_ = std::max(cell_, std::max(std::sqrt(w * h / 4194304.0), std::max(w, h) / 2048.0));
  nx_ = static_cast<int>(std::ceil(w / cell_)) + 2;
  ny_ = static_cast<int>(std::ceil(h / cell_)) + 2;
  originX_ = all.minX - cell_;  // one padding cell: cell 0's reference point is outside
  originY_ = all.minY - cell_;
  const long cells = static_cast<long>(nx_) * ny_;

  // Edges into the cells they meet (bounding-box cells, minus those whose rectangle lies
  // wholly on one side of the edge's line; a superset is harmless).
  std::vector<std::vector<std::uint32_t>> perCell(static_cast<std::size_t>(cells));
  for (std::uint32_t k = 0; k < edges_.size(); ++k) {
    const Segment& e = edges_[k];
    const double slack = 1e-9 * cell_;
    const int x0 =
        std::max(0, static_cast<int>((std::min(e.a.x, e.b.x) - slack - originX_) / cell_));
    const int x1 =
        std::min(nx_ - 1, static_cast<int>((std::max(e.a.x, e.b.x) + slack - originX_) / cell_));
    const int y0 =
        std::max(0, static_cast<int>((std::min(e.a.y, e.b.y) - slack - originY_) / cell_));
    const int y1 =
        std::min(ny_ - 1, static_cast<int>((std::max(e.a.y, e.b.y) + slack - originY_) / cell_));
    const double len = std::hypot(e.b.x - e.a.x, e.b.y - e.a.y);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const double cx0 = originX_ + ix * cell_ - slack, cx1 = originX_ + (ix + 1) * cell_ + slack;
        const double cy0 = originY_ + iy * cell_ - slack, cy1 = originY_ + (iy + 1) * cell_ + slack;
        const double s[4] = {orient(e.a, e.b, {cx0, cy0}), orient(e.a, e.b, {cx1, cy0}),
                             orient(e.a, e.b, {cx0, cy1}), orient(e.a, e.b, {cx1, cy1})};
        const double lo = *std::min_element(s, s + 4), hi = *std::max_element(s, s + 4);
        const double tol = 1e-12 * len * cell_;
        if (lo > tol || hi < -tol) continue;
        perCell[static_cast<std::size_t>(iy) * nx_ + ix].push_back(k);
      }
  }
  edgeStart_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (long c = 0; c < cells; ++c)
    edgeStart_[c + 1] = edgeStart_[c] + static_cast<std::uint32_t>(perCell[c].size());
  edgeList_.reserve(edgeStart_.back());
  for (auto& list : perCell) edgeList_.insert(edgeList_.end(), list.begin(), list.end());  // sorted
  perCell.clear();
  cellEdges_.reserve(edgeList_.size());
  for (std::uint32_t k : edgeList_) cellEdges_.push_back(edges_[k]);

  // Reference points at an off-centre offset (axis-aligned maps put edges on simple
  // fractions of the cell); move them if one lands too near an edge.
  static const double offsets[][2] = {{0.5123456789, 0.4876543211},
                                      {0.3141592653, 0.7182818284},
                                      {0.6180339887, 0.2718281828},
                                      {0.1414213562, 0.8660254037}};
  for (const auto& off : offsets) {
    ref_.resize(static_cast<std::size_t>(cells));
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix)
        ref_[static_cast<std::size_t>(iy) * nx_ + ix] = {originX_ + (ix + off[0]) * cell_,
                                                         originY_ + (iy + off[1]) * cell_};
    if (!refNearEdge(1e-9 * cell_)) break;
  }
  // Inside/outside of each reference point by propagation from cell 0 (outside all
  // obstacles): along each row, and down the first column. The segment between two
  // neighbouring reference points stays within their two cells.
  refInside_.assign(static_cast<std::size_t>(cells), 0);
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const long c = static_cast<long>(iy) * nx_ + ix;
      if (c == 0) continue;
      const long prev = ix > 0 ? c - 1 : c - nx_;
      refInside_[c] = static_cast<std::uint8_t>(refInside_[prev] ^
                                                crossingParity(ref_[prev], ref_[c], prev, c));
    }

  // Anchors.
  std::vector<std::vector<std::uint32_t>> anchorsPerCell(static_cast<std::size_t>(cells));
  for (std::uint32_t k = 0; k < anchor_.size(); ++k) {
    int ix, iy;
    if (cellOf(anchor_[k], ix, iy))
      anchorsPerCell[static_cast<std::size_t>(iy) * nx_ + ix].push_back(k);
  }
  anchorStart_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (long c = 0; c < cells; ++c)
    anchorStart_[c + 1] = anchorStart_[c] + static_cast<std::uint32_t>(anchorsPerCell[c].size());
  for (auto& list : anchorsPerCell) anchorList_.insert(anchorList_.end(), list.begin(), list.end());
}

}  // namespace dmg::detail
