// Polygons extruded to prisms (geometry.hpp, extrude): side walls, and caps cut into
// horizontal trapezoids.
//
// Why trapezoids and not ear clipping: the caps only have to cover the polygon for a
// collision check, and a strip decomposition handles holes and several rings with no
// bridging: between two consecutive vertex heights no edge starts or ends, so the edges
// crossing the strip are ordered by x the same way all along it (the rings are simple), and
// even–odd pairs of them bound the polygon's part of the strip.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace dmg {
namespace {

struct Edge {
  Point2 a, b;
};

// The edges of a polygon's usable rings, zero-length ones dropped.
std::vector<Edge> edgesOf(const Polygon& polygon) {
  std::vector<Edge> edges;
  auto ring = [&](const Ring& r) {
    if (r.size() < 3) return;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Point2 a = r[i], b = r[(i + 1) % r.size()];
      if (a.x != b.x || a.y != b.y) edges.push_back({a, b});
    }
  };
  if (polygon.outer.size() < 3) return edges;  // no region: holes alone bound nothing
  ring(polygon.outer);
  for (const Ring& hole : polygon.holes) ring(hole);
  return edges;
}

class MeshBuilder {
 public:
  explicit MeshBuilder(TriangleMesh& mesh) : mesh_(mesh) {}

  std::uint32_t vertex(double x, double y, double z) {
    mesh_.vertices.push_back({x, y, z});
    return static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
  }

  // A planar quadrilateral a b c d (in order) as two triangles; a triangle of zero area
  // (a trapezoid that narrows to a point) is left out.
  void quad(const std::array<double, 3>& a, const std::array<double, 3>& b,
            const std::array<double, 3>& c, const std::array<double, 3>& d) {
    const std::uint32_t i = vertex(a[0], a[1], a[2]), j = vertex(b[0], b[1], b[2]),
                        k = vertex(c[0], c[1], c[2]), l = vertex(d[0], d[1], d[2]);
    if (!degenerate(a, b, c)) mesh_.triangles.push_back({i, j, k});
    if (!degenerate(a, c, d)) mesh_.triangles.push_back({i, k, l});
  }

 private:
  static bool degenerate(const std::array<double, 3>& a, const std::array<double, 3>& b,
                         const std::array<double, 3>& c) {
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    return u[1] * v[2] - u[2] * v[1] == 0 && u[2] * v[0] - u[0] * v[2] == 0 &&
           u[0] * v[1] - u[1] * v[0] == 0;
  }

  TriangleMesh& mesh_;
};

// x of the (non-horizontal) edge at height y, exact at the endpoints.
double xAt(const Edge& e, double y) {
  if (y == e.a.y) return e.a.x;
  if (y == e.b.y) return e.b.x;
  return e.a.x + (y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
}

void addCaps(const std::vector<Edge>& edges, double z0, double z1, MeshBuilder& out) {
  std::vector<double> heights;
  for (const Edge& e : edges) heights.push_back(e.a.y);
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end()), heights.end());
  struct Crossing {
    double lo, hi;  // x at the strip's bottom and top
  };
  std::vector<Crossing> crossings;
  for (std::size_t s = 0; s + 1 < heights.size(); ++s) {
    const double ya = heights[s], yb = heights[s + 1];
    crossings.clear();
    for (const Edge& e : edges)
      if (std::min(e.a.y, e.b.y) <= ya && std::max(e.a.y, e.b.y) >= yb)
        crossings.push_back({xAt(e, ya), xAt(e, yb)});
    std::sort(crossings.begin(), crossings.end(),
              [](const Crossing& p, const Crossing& q) { return p.lo + p.hi < q.lo + q.hi; });
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const Crossing& l = crossings[k];
      const Crossing& r = crossings[k + 1];
      for (const double z : {z0, z1})
        out.quad({l.lo, ya, z}, {r.lo, ya, z}, {r.hi, yb, z}, {l.hi, yb, z});
    }
  }
}

}  // namespace

TriangleMesh extrude(const PolygonSet& polygons, double z0, double z1, bool caps) {
  TriangleMesh mesh;
  MeshBuilder out(mesh);
  for (const Polygon& polygon : polygons) {
    const std::vector<Edge> edges = edgesOf(polygon);
    for (const Edge& e : edges)
      out.quad({e.a.x, e.a.y, z0}, {e.b.x, e.b.y, z0}, {e.b.x, e.b.y, z1}, {e.a.x, e.a.y, z1});
    if (caps) addCaps(edges, z0, z1, out);
  }
  return mesh;
}

}  // namespace dmg
