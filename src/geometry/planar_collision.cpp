// The exact 2-D collision check and clearance (see include/dmg/geometry/planar_collision.hpp
// for the method and its guarantees).
#include "dmg/geometry/planar_collision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/detail/obstacle_index.hpp"

namespace dmg {

using detail::ObstacleIndex;
using detail::Segment;

namespace {

// Squared distance between the boxes of two segments: a lower bound on their distance².
inline double boxGap2(const Segment& e, Point2 a, Point2 b) {
  const double gx = std::max({0.0, std::min(e.a.x, e.b.x) - std::max(a.x, b.x),
                              std::min(a.x, b.x) - std::max(e.a.x, e.b.x)});
  const double gy = std::max({0.0, std::min(e.a.y, e.b.y) - std::max(a.y, b.y),
                              std::min(a.y, b.y) - std::max(e.a.y, e.b.y)});
  return gx * gx + gy * gy;
}

}  // namespace

struct PlanarCollisionChecker::Impl {
  ObstacleIndex index;
  PolygonSet robotShape;
  std::vector<Point2> vertices;          // all robot rings, concatenated (body frame)
  std::vector<std::uint32_t> ringStart;  // ring r is vertices[ringStart[r], ringStart[r + 1])
  std::vector<std::uint32_t> anchors;    // first vertex of each robot polygon
  double radius = 0;

  // The robot placed at (x, y, θ): its vertices, their box, and the pose with cos θ, sin θ.
  struct Placed {
    const std::vector<Point2>& p;
    Box2 box;
    double x, y, c, s;
  };
  Placed place(double x, double y, double theta) const {
    thread_local std::vector<Point2> scratch;
    scratch.resize(vertices.size());
    const double c = std::cos(theta), s = std::sin(theta);
    Box2 b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Point2 v = vertices[i];
      const Point2 q{x + c * v.x - s * v.y, y + s * v.x + c * v.y};
      scratch[i] = q;
      b.minX = std::min(b.minX, q.x);
      b.maxX = std::max(b.maxX, q.x);
      b.minY = std::min(b.minY, q.y);
      b.maxY = std::max(b.maxY, q.y);
    }
    return {scratch, b, x, y, c, s};
  }

  template <class F>
  bool anyRobotEdge(const std::vector<Point2>& p, F&& f) const {
    for (std::size_t r = 0; r + 1 < ringStart.size(); ++r) {
      const std::uint32_t begin = ringStart[r], end = ringStart[r + 1];
      for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t j = i + 1 < end ? i + 1 : begin;
        if (f(p[i], p[j])) return true;
      }
    }
    return false;
  }

  bool collides(const Placed& placed) const {
    const std::vector<Point2>& p = placed.p;
    const Box2& rb = placed.box;
    const Box2& ext = index.extent();
    if (rb.maxX < ext.minX || rb.minX > ext.maxX || rb.maxY < ext.minY || rb.minY > ext.maxY)
      return false;
    // 1. A robot piece inside an obstacle.
    for (std::uint32_t a : anchors)
      if (index.contains(p[a])) return true;
    // 2. Crossing or touching boundaries.
    if (anyRobotEdge(p, [&](Point2 a, Point2 b) {
          const Box2 eb{std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x),
                        std::max(a.y, b.y)};
          int x0, x1, y0, y1;
          index.cellRange(eb, x0, x1, y0, y1);
          return index.anyEdgeIn(x0, x1, y0, y1, [&](const Segment& e) {
            if (std::max(e.a.x, e.b.x) < eb.minX || std::min(e.a.x, e.b.x) > eb.maxX ||
                std::max(e.a.y, e.b.y) < eb.minY || std::min(e.a.y, e.b.y) > eb.maxY)
              return false;
            return detail::segmentsMeet(a, b, e.a, e.b);
          });
        }))
      return true;
    // 3. An obstacle piece inside the robot.
    int x0, x1, y0, y1;
    index.cellRange(rb, x0, x1, y0, y1);
    const double c = placed.c, s = placed.s;
    return index.anyAnchorIn(x0, x1, y0, y1, rb, [&](Point2 q) {
      const double dx = q.x - placed.x, dy = q.y - placed.y;  // into the body frame: R(−θ)(q − t)
      return detail::setContains(robotShape, {c * dx + s * dy, -s * dx + c * dy});
    });
  }

  // The least boundary distance² below best2, over the obstacle edges in the cells within r
  // of each robot edge's box. The robot does not meet the obstacles (checked first).
  double nearest2(const std::vector<Point2>& p, double r, double best2) const {
    anyRobotEdge(p, [&](Point2 a, Point2 b) {
      const Box2 eb{std::min(a.x, b.x) - r, std::min(a.y, b.y) - r, std::max(a.x, b.x) + r,
                    std::max(a.y, b.y) + r};
      int x0, x1, y0, y1;
      index.cellRange(eb, x0, x1, y0, y1);
      index.anyEdgeIn(x0, x1, y0, y1, [&](const Segment& e) {
        if (boxGap2(e, a, b) >= best2) return false;
        const double d2 = std::min(std::min(detail::pointSegmentDistance2(a, e.a, e.b),
                                            detail::pointSegmentDistance2(b, e.a, e.b)),
                                   std::min(detail::pointSegmentDistance2(e.a, a, b),
                                            detail::pointSegmentDistance2(e.b, a, b)));
        best2 = std::min(best2, d2);
        return false;
      });
      return false;
    });
    return best2;
  }
};

PlanarCollisionChecker::PlanarCollisionChecker(const PolygonSet& obstacles,
                                               const PolygonSet& robot) {
  detail::requireFinite(obstacles, "PlanarCollisionChecker: non-finite obstacle coordinate");
  detail::requireFinite(robot, "PlanarCollisionChecker: non-finite robot coordinate");
  auto impl = std::make_shared<Impl>();
  for (const Polygon& polygon : robot) {
    if (polygon.outer.size() < 3) continue;
    impl->robotShape.push_back(polygon);
    impl->anchors.push_back(static_cast<std::uint32_t>(impl->vertices.size()));
    auto addRing = [&](const Ring& ring) {
      if (ring.size() < 3) return;
      impl->ringStart.push_back(static_cast<std::uint32_t>(impl->vertices.size()));
      for (const Point2& v : ring) {
        impl->vertices.push_back(v);
        impl->radius = std::max(impl->radius, std::hypot(v.x, v.y));
      }
    };
    addRing(polygon.outer);
    for (const Ring& hole : polygon.holes) addRing(hole);
  }
  if (impl->anchors.empty())
    throw std::invalid_argument("PlanarCollisionChecker: the robot has no polygon");
  impl->ringStart.push_back(static_cast<std::uint32_t>(impl->vertices.size()));
  // Index cells no larger than a quarter of the robot's radius: a robot edge's box then spans
  // a few cells, each holding the few edges near it. Measured on the bundled problems' band
  // states (1024² × 144 grids): against r_max/2, 1.8× faster on the warehouse map (many short
  // edges), the same within noise elsewhere; r_max/7 was slower again (more cells per edge).
  impl->index.build(obstacles, 0.25 * impl->radius);
  impl_ = std::move(impl);
}

bool PlanarCollisionChecker::inCollision(double x, double y, double theta) const {
  const Impl& m = *impl_;
  if (m.index.empty()) return false;
  return m.collides(m.place(x, y, theta));
}

double PlanarCollisionChecker::clearance(double x, double y, double theta, double reach) const {
  const Impl& m = *impl_;
  if (m.index.empty()) return std::numeric_limits<double>::infinity();
  const Impl::Placed placed = m.place(x, y, theta);
  if (m.collides(placed)) return 0.0;
  if (!(reach > 0)) return 0.0;
  // From every robot edge's box (inside the robot's box), a widening by `all` covers every
  // obstacle edge: that search is exact.
  const Box2& ext = m.index.extent();
  const Box2& rb = placed.box;
  const double all = std::max(
      {ext.maxX - rb.minX, rb.maxX - ext.minX, ext.maxY - rb.minY, rb.maxY - ext.minY, 0.0});
  double r = std::min(reach, 2.0 * m.index.cell());
  for (;;) {
    if (r >= all)
      return std::min(std::sqrt(m.nearest2(placed.p, all, std::numeric_limits<double>::infinity())),
                      reach);
    const double best = std::sqrt(m.nearest2(placed.p, r, r * r));
    if (best < r) return best;
    if (r >= reach) return reach;
    r = std::min(reach, 4.0 * r);
  }
}

double PlanarCollisionChecker::robotRadius() const { return impl_->radius; }
double PlanarCollisionChecker::indexCell() const { return impl_->index.cell(); }

}  // namespace dmg
