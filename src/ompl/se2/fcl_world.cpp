// FCL collision checking of polygon worlds (see include/dmg/ompl/se2/fcl_world.hpp for the
// method and its guarantees).
#include "dmg/ompl/se2/fcl_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcl/fcl.h>

#include "ompl/se2/detail/fcl_mesh.hpp"

namespace dmg {
namespace {

using Model = detail::FclMesh;

struct Segment {
  Point2 a, b;
};

inline double orient(Point2 a, Point2 b, Point2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// True when p lies on the closed segment ab (exactly collinear): the boundary belongs to
// the closed set.
inline bool onSegment(const Segment& e, Point2 p) {
  return orient(e.a, e.b, p) == 0.0 && p.x >= std::min(e.a.x, e.b.x) &&
         p.x <= std::max(e.a.x, e.b.x) && p.y >= std::min(e.a.y, e.b.y) &&
         p.y <= std::max(e.a.y, e.b.y);
}

// Does the segment r→p cross edge e? Half-open rule about the line rp (a point on that line
// counts as being on its negative side), so that a polygon vertex lying on rp is counted once
// by its two edges; r is never on an edge (the grid makes sure), and callers check p on an
// edge first. Crossing parity then equals inside(r) xor inside(p).
inline bool crosses(Point2 r, Point2 p, const Segment& e) {
  const bool sa = orient(r, p, e.a) > 0.0, sb = orient(r, p, e.b) > 0.0;
  if (sa == sb) return false;
  return (orient(e.a, e.b, r) > 0.0) != (orient(e.a, e.b, p) > 0.0);
}

// Even–odd point-in-polygon with the closed boundary included, for the robot's (small) rings.
bool ringContains(const Ring& ring, Point2 p, bool& onBoundary) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2 a = ring[j], b = ring[i];
    if (onSegment({a, b}, p)) onBoundary = true;
    if ((a.y > p.y) != (b.y > p.y) &&
        p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y))
      inside = !inside;
  }
  return inside;
}

bool setContains(const PolygonSet& set, Point2 p) {
  for (const Polygon& polygon : set) {
    bool boundary = false;
    bool inside = ringContains(polygon.outer, p, boundary);
    for (const Ring& hole : polygon.holes) inside ^= ringContains(hole, p, boundary);
    if (inside || boundary) return true;
  }
  return false;
}

void requireFinite(const PolygonSet& set, const char* what) {
  for (const Polygon& polygon : set) {
    auto check = [&](const Ring& ring) {
      for (const Point2& p : ring)
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
          throw std::invalid_argument(std::string("FclCollisionChecker: non-finite ") + what +
                                      " coordinate");
    };
    check(polygon.outer);
    for (const Ring& hole : polygon.holes) check(hole);
  }
}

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

// The side walls of the prisms over the polygons (no caps: see the header), z ∈ [−1, 1].
std::shared_ptr<Model> wallModel(const PolygonSet& set) { return detail::fclMesh(extrude(set, -1.0, 1.0, false)); }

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

}  // namespace

// A uniform grid over the obstacles' box (padded by one cell) holding, per cell, the obstacle
// edges that meet it, a reference point whose inside/outside status is precomputed, and the
// obstacle polygons whose first vertex ("anchor") falls in it.
struct ObstacleIndex {
  double originX = 0, originY = 0, cell = 1;
  int nx = 0, ny = 0;
  std::vector<Segment> edges;
  std::vector<std::uint32_t> edgeStart, edgeList;  // CSR: cell → edges
  std::vector<Point2> ref;
  std::vector<std::uint8_t> refInside;
  std::vector<Point2> anchor;  // per obstacle polygon
  std::vector<Box2> box;       // per obstacle polygon
  std::vector<std::uint32_t> anchorStart, anchorList;  // CSR: cell → polygons

  bool cellOf(Point2 p, int& ix, int& iy) const {
    const double fx = (p.x - originX) / cell, fy = (p.y - originY) / cell;
    if (!(fx >= 0 && fy >= 0 && fx < nx && fy < ny)) return false;
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
    return true;
  }

  // Parity of crossings of r→p with the edges of the given cells (an edge listed in both
  // cells counts once).
  bool crossingParity(Point2 r, Point2 p, long c1, long c2) const {
    bool parity = false;
    for (std::uint32_t k = edgeStart[c1]; k < edgeStart[c1 + 1]; ++k)
      parity ^= crosses(r, p, edges[edgeList[k]]);
    if (c2 >= 0)
      for (std::uint32_t k = edgeStart[c2]; k < edgeStart[c2 + 1]; ++k) {
        const std::uint32_t e = edgeList[k];
        if (std::binary_search(edgeList.begin() + edgeStart[c1], edgeList.begin() + edgeStart[c1 + 1], e))
          continue;
        parity ^= crosses(r, p, edges[e]);
      }
    return parity;
  }

  bool contains(Point2 p) const {
    int ix, iy;
    if (!cellOf(p, ix, iy)) return false;
    const long c = static_cast<long>(iy) * nx + ix;
    bool inside = refInside[c] != 0;
    for (std::uint32_t k = edgeStart[c]; k < edgeStart[c + 1]; ++k) {
      const Segment& e = edges[edgeList[k]];
      if (onSegment(e, p)) return true;
      inside ^= crosses(ref[c], p, e);
    }
    return inside;
  }

  // Is any reference point within `tol` of an edge of its cell? Then it must move: the
  // crossing rule needs r off every edge.
  bool refNearEdge(double tol) const {
    for (long c = 0; c < static_cast<long>(ref.size()); ++c)
      for (std::uint32_t k = edgeStart[c]; k < edgeStart[c + 1]; ++k) {
        const Segment& e = edges[edgeList[k]];
        const double len = std::hypot(e.b.x - e.a.x, e.b.y - e.a.y);
        if (std::abs(orient(e.a, e.b, ref[c])) <= tol * len) return true;
      }
    return false;
  }

  void build(const PolygonSet& obstacles) {
    forEachEdge(obstacles, [&](const Segment& e) { edges.push_back(e); });
    Box2 all{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const Polygon& polygon : obstacles) {
      if (polygon.outer.size() < 3) continue;
      box.push_back(boxOf(polygon.outer));
      anchor.push_back(polygon.outer.front());
      all.minX = std::min(all.minX, box.back().minX);
      all.minY = std::min(all.minY, box.back().minY);
      all.maxX = std::max(all.maxX, box.back().maxX);
      all.maxY = std::max(all.maxY, box.back().maxY);
    }
    if (edges.empty()) return;
    // About one cell per edge (edges crowd along boundaries, so busy cells hold a few),
    // at most 2^22 cells.
    const double w = std::max(all.maxX - all.minX, 1e-9), h = std::max(all.maxY - all.minY, 1e-9);
    const double target = std::min<double>(static_cast<double>(edges.size()), 4194304.0);
    cell = std::max(std::sqrt(w * h / target), std::max(w, h) / 2048.0);
    nx = static_cast<int>(std::ceil(w / cell)) + 2;
    ny = static_cast<int>(std::ceil(h / cell)) + 2;
    originX = all.minX - cell;  // one padding cell: cell 0's reference point is outside
    originY = all.minY - cell;
    const long cells = static_cast<long>(nx) * ny;

    // Edges into the cells they meet (bounding-box cells, minus those whose rectangle lies
    // wholly on one side of the edge's line; a superset is harmless).
    std::vector<std::vector<std::uint32_t>> perCell(static_cast<std::size_t>(cells));
    for (std::uint32_t k = 0; k < edges.size(); ++k) {
      const Segment& e = edges[k];
      const double slack = 1e-9 * cell;
      const int x0 = std::max(0, static_cast<int>((std::min(e.a.x, e.b.x) - slack - originX) / cell));
      const int x1 = std::min(nx - 1, static_cast<int>((std::max(e.a.x, e.b.x) + slack - originX) / cell));
      const int y0 = std::max(0, static_cast<int>((std::min(e.a.y, e.b.y) - slack - originY) / cell));
      const int y1 = std::min(ny - 1, static_cast<int>((std::max(e.a.y, e.b.y) + slack - originY) / cell));
      const double len = std::hypot(e.b.x - e.a.x, e.b.y - e.a.y);
      for (int iy = y0; iy <= y1; ++iy)
        for (int ix = x0; ix <= x1; ++ix) {
          const double cx0 = originX + ix * cell - slack, cx1 = originX + (ix + 1) * cell + slack;
          const double cy0 = originY + iy * cell - slack, cy1 = originY + (iy + 1) * cell + slack;
          const double s[4] = {orient(e.a, e.b, {cx0, cy0}), orient(e.a, e.b, {cx1, cy0}),
                               orient(e.a, e.b, {cx0, cy1}), orient(e.a, e.b, {cx1, cy1})};
          const double lo = *std::min_element(s, s + 4), hi = *std::max_element(s, s + 4);
          const double tol = 1e-12 * len * cell;
          if (lo > tol || hi < -tol) continue;
          perCell[static_cast<std::size_t>(iy) * nx + ix].push_back(k);
        }
    }
    edgeStart.assign(static_cast<std::size_t>(cells) + 1, 0);
    for (long c = 0; c < cells; ++c) edgeStart[c + 1] = edgeStart[c] + static_cast<std::uint32_t>(perCell[c].size());
    edgeList.reserve(edgeStart.back());
    for (auto& list : perCell) edgeList.insert(edgeList.end(), list.begin(), list.end());  // sorted
    perCell.clear();

    // Reference points at an off-centre offset (axis-aligned maps put edges on simple
    // fractions of the cell); move them if one lands too near an edge.
    static const double offsets[][2] = {{0.5123456789, 0.4876543211}, {0.3141592653, 0.7182818284},
                                        {0.6180339887, 0.2718281828}, {0.1414213562, 0.8660254037}};
    for (const auto& off : offsets) {
      ref.resize(static_cast<std::size_t>(cells));
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix)
          ref[static_cast<std::size_t>(iy) * nx + ix] = {originX + (ix + off[0]) * cell,
                                                         originY + (iy + off[1]) * cell};
      if (!refNearEdge(1e-9 * cell)) break;
    }
    // Inside/outside of each reference point by propagation from cell 0 (outside all
    // obstacles): along each row, and down the first column. The segment between two
    // neighbouring reference points stays within their two cells.
    refInside.assign(static_cast<std::size_t>(cells), 0);
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const long c = static_cast<long>(iy) * nx + ix;
        if (c == 0) continue;
        const long prev = ix > 0 ? c - 1 : c - nx;
        refInside[c] = static_cast<std::uint8_t>(refInside[prev] ^ crossingParity(ref[prev], ref[c], prev, c));
      }

    // Anchors.
    std::vector<std::vector<std::uint32_t>> anchorsPerCell(static_cast<std::size_t>(cells));
    for (std::uint32_t k = 0; k < anchor.size(); ++k) {
      int ix, iy;
      if (cellOf(anchor[k], ix, iy)) anchorsPerCell[static_cast<std::size_t>(iy) * nx + ix].push_back(k);
    }
    anchorStart.assign(static_cast<std::size_t>(cells) + 1, 0);
    for (long c = 0; c < cells; ++c)
      anchorStart[c + 1] = anchorStart[c] + static_cast<std::uint32_t>(anchorsPerCell[c].size());
    for (auto& list : anchorsPerCell) anchorList.insert(anchorList.end(), list.begin(), list.end());
  }
};

struct FclCollisionChecker::Impl {
  std::shared_ptr<Model> world, robot;
  PolygonSet robotShape;
  std::vector<Point2> robotAnchors;  // first vertex of each robot polygon
  std::vector<Point2> robotVertices;
  double radius = 0;
  ObstacleIndex index;
};

FclCollisionChecker::FclCollisionChecker(const PolygonSet& obstacles, const PolygonSet& robot) {
  requireFinite(obstacles, "obstacle");
  requireFinite(robot, "robot");
  auto impl = std::make_shared<Impl>();
  impl->robot = wallModel(robot);
  if (!impl->robot) throw std::invalid_argument("FclCollisionChecker: the robot has no polygon");
  impl->world = wallModel(obstacles);
  impl->robotShape = robot;
  for (const Polygon& polygon : robot) {
    if (polygon.outer.size() < 3) continue;
    impl->robotAnchors.push_back(polygon.outer.front());
    for (const Point2& p : polygon.outer) {
      impl->robotVertices.push_back(p);
      impl->radius = std::max(impl->radius, std::hypot(p.x, p.y));
    }
  }
  impl->index.build(obstacles);
  impl_ = std::move(impl);
}

bool FclCollisionChecker::inCollision(double x, double y, double theta) const {
  const Impl& m = *impl_;
  if (!m.world) return false;
  const double c = std::cos(theta), s = std::sin(theta);
  auto place = [&](Point2 p) { return Point2{x + c * p.x - s * p.y, y + s * p.x + c * p.y}; };

  // 1. A robot piece inside an obstacle (cheap: one point per robot polygon).
  for (const Point2& p : m.robotAnchors)
    if (m.index.contains(place(p))) return true;

  // 2. Crossing boundaries.
  const fcl::Transform3d tf = detail::planarPose(x, y, theta);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(m.robot.get(), tf, m.world.get(), fcl::Transform3d::Identity(), request, result);
  if (result.isCollision()) return true;

  // 3. An obstacle piece inside the robot: only polygons whose box lies in the placed robot's
  // box can be, and their anchors lie in the cells that box covers. The outer rings bound
  // the robot, so their vertices give its box.
  Box2 rb{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Point2& v : m.robotVertices) {
    const Point2 p = place(v);
    rb.minX = std::min(rb.minX, p.x);
    rb.minY = std::min(rb.minY, p.y);
    rb.maxX = std::max(rb.maxX, p.x);
    rb.maxY = std::max(rb.maxY, p.y);
  }
  const ObstacleIndex& ix = m.index;
  const int x0 = std::max(0, static_cast<int>(std::floor((rb.minX - ix.originX) / ix.cell)));
  const int x1 = std::min(ix.nx - 1, static_cast<int>(std::floor((rb.maxX - ix.originX) / ix.cell)));
  const int y0 = std::max(0, static_cast<int>(std::floor((rb.minY - ix.originY) / ix.cell)));
  const int y1 = std::min(ix.ny - 1, static_cast<int>(std::floor((rb.maxY - ix.originY) / ix.cell)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int jx = x0; jx <= x1; ++jx) {
      const long cellIndex = static_cast<long>(iy) * ix.nx + jx;
      for (std::uint32_t k = ix.anchorStart[cellIndex]; k < ix.anchorStart[cellIndex + 1]; ++k) {
        const std::uint32_t poly = ix.anchorList[k];
        const Box2& b = ix.box[poly];
        if (b.minX < rb.minX || b.maxX > rb.maxX || b.minY < rb.minY || b.maxY > rb.maxY) continue;
        // Into the body frame: R(−θ)(p − t).
        const Point2 q = ix.anchor[poly];
        const double dx = q.x - x, dy = q.y - y;
        if (setContains(m.robotShape, {c * dx + s * dy, -s * dx + c * dy})) return true;
      }
    }
  return false;
}

double FclCollisionChecker::clearance(double x, double y, double theta) const {
  const Impl& m = *impl_;
  if (!m.world) return std::numeric_limits<double>::infinity();
  if (inCollision(x, y, theta)) return 0.0;
  // Disjoint closed sets: their distance is the distance between their boundaries, which
  // the wall meshes are (at z = 0 the closest points of two vertical walls are level).
  const fcl::Transform3d tf = detail::planarPose(x, y, theta);
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(m.robot.get(), tf, m.world.get(), fcl::Transform3d::Identity(), request, result);
  return std::max(0.0, result.min_distance);
}

double FclCollisionChecker::robotRadius() const { return impl_->radius; }
std::size_t FclCollisionChecker::worldTriangles() const {
  return impl_->world ? static_cast<std::size_t>(impl_->world->num_tris) : 0;
}
std::size_t FclCollisionChecker::robotTriangles() const {
  return static_cast<std::size_t>(impl_->robot->num_tris);
}

}  // namespace dmg
