// Polygon operations of geometry.hpp on top of Boost.Geometry: Minkowski margins (buffer),
// predicates, clipping areas, and the plain shape helpers. The union (normalize) is in
// polygon_union.cpp. Boost types stay in this file; the public header speaks Point2/Ring/Polygon.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// GCC 12 reports -Wmaybe-uninitialized false positives inside Boost.Geometry 1.74 (buffer
// joins, rescale policy, envelopes); silence them for Boost's own lines only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#pragma GCC diagnostic pop

#include "dmg/geometry/geometry.hpp"

namespace dmg {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, /*ClockWise=*/false, /*Closed=*/true>;  // CCW outer
using BMulti = bg::model::multi_polygon<BPolygon>;
using BBox = bg::model::box<BPoint>;

/// Radius factor putting polygon vertices on a larger circle so that every edge (chord of at
/// most 2π/kCircleVertices, which Boost's join_round guarantees by rounding its step count up)
/// stays outside the true circle: chord distance r'·cos(π/n) = r. The 1e-12 absorbs the
/// rounding of cos/sin in the generated vertices, keeping the containment strict.
double circumscribedFactor() { return (1.0 + 1e-12) / std::cos(kPi / kCircleVertices); }

double signedArea(const Ring& ring) {
  double s = 0.0;
  for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
    const Point2& a = ring[i];
    const Point2& b = ring[(i + 1) % n];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * s;
}

template <typename BRing>
void appendRing(const Ring& ring, BRing& out) {
  out.reserve(ring.size() + 1);
  for (const Point2& p : ring) out.emplace_back(p.x, p.y);
  out.emplace_back(ring.front().x, ring.front().y);  // Boost rings are closed
}

BPolygon toBoost(const Polygon& polygon) {
  BPolygon b;
  appendRing(polygon.outer, b.outer());
  for (const Ring& hole : polygon.holes) {
    b.inners().emplace_back();
    appendRing(hole, b.inners().back());
  }
  bg::correct(b);  // outer CCW, holes CW, as the polygon type demands
  return b;
}

/// Members converted one by one (assumed disjoint, e.g. normalize() output), degenerate ones
/// skipped: what the predicates and clipping need.
std::vector<BPolygon> toBoostList(const PolygonSet& polygons) {
  std::vector<BPolygon> out;
  out.reserve(polygons.size());
  for (const Polygon& p : polygons) {
    if (p.outer.size() < 3) continue;
    out.push_back(toBoost(p));
  }
  return out;
}

template <typename BRing>
Ring fromBoostRing(const BRing& ring) {
  Ring r;
  r.reserve(ring.size());
  for (const BPoint& p : ring) {
    const Point2 q{p.x(), p.y()};
    if (!r.empty() && r.back().x == q.x && r.back().y == q.y) continue;  // repeated vertices
    r.push_back(q);
  }
  while (r.size() >= 2 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
  return r;
}

/// Boost output → PolygonSet, dropping rings that lost their area.
PolygonSet fromBoost(const BMulti& multi) {
  PolygonSet out;
  out.reserve(multi.size());
  for (const BPolygon& b : multi) {
    Polygon p;
    p.outer = fromBoostRing(b.outer());
    if (p.outer.size() < 3 || !(signedArea(p.outer) > 0.0)) continue;
    for (const auto& inner : b.inners()) {
      Ring h = fromBoostRing(inner);
      if (h.size() >= 3 && signedArea(h) < 0.0) p.holes.push_back(std::move(h));
    }
    out.push_back(std::move(p));
  }
  return out;
}

void checkMargin(double margin, const char* who) {
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw std::invalid_argument(std::string(who) + ": margin must be finite and >= 0");
}

/// Boost buffer with round joins on the circumscribed circle; distance < 0 erodes.
PolygonSet buffered(const PolygonSet& polygons, double distance) {
  const PolygonSet merged = normalize(polygons);  // valid input for Boost's buffer
  if (merged.empty()) return {};
  BMulti input;
  for (const Polygon& p : merged) input.push_back(toBoost(p));
  const int n = kCircleVertices;
  bg::strategy::buffer::distance_symmetric<double> dist(distance * circumscribedFactor());
  bg::strategy::buffer::side_straight side;
  bg::strategy::buffer::join_round join(n);
  bg::strategy::buffer::end_flat end;
  bg::strategy::buffer::point_circle circle(n);
  BMulti out;
  bg::buffer(input, out, dist, side, join, end, circle);
  return fromBoost(out);
}

BBox envelopeOf(const BPolygon& p) { return bg::return_envelope<BBox>(p); }

}  // namespace

double area(const Polygon& polygon) {
  double a = std::abs(signedArea(polygon.outer));
  for (const Ring& hole : polygon.holes) a -= std::abs(signedArea(hole));
  return a;
}

double area(const PolygonSet& polygons) {
  double a = 0.0;
  for (const Polygon& p : polygons) a += area(p);
  return a;
}

Box2 bounds(const PolygonSet& polygons) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box2 b{inf, inf, -inf, -inf};  // empty() for an empty set
  for (const Polygon& p : polygons) {
    for (const Point2& q : p.outer) {  // holes lie inside the outer ring
      b.minX = std::min(b.minX, q.x);
      b.minY = std::min(b.minY, q.y);
      b.maxX = std::max(b.maxX, q.x);
      b.maxY = std::max(b.maxY, q.y);
    }
  }
  return b;
}

double maxRadius(const PolygonSet& polygons) {
  double r = 0.0;
  for (const Polygon& p : polygons) {
    for (const Point2& q : p.outer) r = std::max(r, std::hypot(q.x, q.y));
    for (const Ring& h : p.holes)
      for (const Point2& q : h) r = std::max(r, std::hypot(q.x, q.y));
  }
  return r;
}

PolygonSet transformed(const PolygonSet& polygons, const Pose2& g) {
  const double c = std::cos(g.theta), s = std::sin(g.theta);
  const auto move = [&](Ring& ring) {
    for (Point2& p : ring) p = Point2{c * p.x - s * p.y + g.x, s * p.x + c * p.y + g.y};
  };
  PolygonSet out = polygons;  // a rotation keeps orientations
  for (Polygon& p : out) {
    move(p.outer);
    for (Ring& h : p.holes) move(h);
  }
  return out;
}

PolygonSet scaled(const PolygonSet& polygons, double factor) {
  // Orientation is kept for any factor (a negative one is a rotation by π times |factor|).
  PolygonSet out = polygons;
  for (Polygon& p : out) {
    for (Point2& q : p.outer) q = Point2{q.x * factor, q.y * factor};
    for (Ring& h : p.holes)
      for (Point2& q : h) q = Point2{q.x * factor, q.y * factor};
  }
  return out;
}

PolygonSet dilate(const PolygonSet& polygons, double margin) {
  checkMargin(margin, "dilate");
  if (margin == 0.0) return normalize(polygons);
  return buffered(polygons, margin);
}

PolygonSet erode(const PolygonSet& polygons, double margin) {
  checkMargin(margin, "erode");
  if (margin == 0.0) return normalize(polygons);
  return buffered(polygons, -margin);
}

bool covers(const PolygonSet& polygons, Point2 p) {
  const BPoint q(p.x, p.y);
  for (const BPolygon& b : toBoostList(polygons))
    if (bg::covered_by(q, b)) return true;
  return false;
}

double intersectionArea(const PolygonSet& a, const PolygonSet& b) {
  // Member by member with a box test: exact for sets whose members are disjoint (normalized).
  const std::vector<BPolygon> pa = toBoostList(a), pb = toBoostList(b);
  std::vector<BBox> boxB;
  boxB.reserve(pb.size());
  for (const BPolygon& q : pb) boxB.push_back(envelopeOf(q));
  double sum = 0.0;
  for (const BPolygon& p : pa) {
    const BBox boxA = envelopeOf(p);
    for (std::size_t j = 0; j < pb.size(); ++j) {
      if (!bg::intersects(boxA, boxB[j])) continue;
      BMulti out;
      bg::intersection(p, pb[j], out);
      sum += bg::area(out);
    }
  }
  return sum;
}

bool intersects(const PolygonSet& a, const PolygonSet& b) {
  const std::vector<BPolygon> pa = toBoostList(a), pb = toBoostList(b);
  for (const BPolygon& p : pa)
    for (const BPolygon& q : pb)
      if (bg::intersects(p, q)) return true;
  return false;
}

Polygon circlePolygon(double cx, double cy, double r) {
  if (!(r > 0.0) || !std::isfinite(r) || !std::isfinite(cx) || !std::isfinite(cy))
    throw std::invalid_argument("circlePolygon: need a finite centre and radius > 0");
  const double R = r * circumscribedFactor();
  Polygon p;
  p.outer.reserve(kCircleVertices);
  for (int k = 0; k < kCircleVertices; ++k) {  // counter-clockwise
    const double t = 2.0 * kPi * k / kCircleVertices;
    p.outer.push_back({cx + R * std::cos(t), cy + R * std::sin(t)});
  }
  return p;
}

Polygon ellipsePolygon(double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b))
    throw std::invalid_argument("ellipsePolygon: need finite semi-axes > 0");
  // The circumscribed unit-circle polygon, stretched: an affine map keeps containment.
  Polygon p = circlePolygon(0.0, 0.0, 1.0);
  for (Point2& q : p.outer) q = Point2{a * q.x, b * q.y};
  return p;
}

}  // namespace dmg
