// Planar polygon geometry: the exact shapes of obstacles and robots, the Minkowski margins of
// the near-collision band (docs/conventions.md §4), and area-coverage rasterization onto a grid.
//
// Conventions:
//  * A Ring is a closed loop of vertices without the repeated first vertex. After
//    normalize(), outer rings run counter-clockwise and holes clockwise, rings are simple,
//    and the polygons of a PolygonSet have disjoint interiors (their union was taken), so
//    areas and coverages add up.
//  * A robot is a PolygonSet in its body frame; its reference point is the frame origin.
//    A state g = (x, y, θ) places it by rotating by θ about the origin, then translating.
//  * Curved shapes (circles, ellipses, dilation arcs) become polygons that CONTAIN the true
//    shape (vertices on a slightly larger curve), so a check on the polygon is conservative.
//
// The union (normalize(), below) is computed by Clipper 6 (libpolyclipping) on integer
// coordinates, after an exact cancellation of shared edges of our own; buffer, intersection and
// point-in-polygon use Boost.Geometry; the types here stay plain so that public headers need
// nothing but the standard library.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dmg/core/se2.hpp"

namespace dmg {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

using Ring = std::vector<Point2>;

struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

using PolygonSet = std::vector<Polygon>;

struct Box2 {
  double minX = 0.0, minY = 0.0, maxX = 0.0, maxY = 0.0;
  bool empty() const { return !(maxX >= minX && maxY >= minY); }
};

/// Vertices per full circle used for circles, ellipses and round joins (circumscribed).
constexpr int kCircleVertices = 128;

/// The union of the polygons, oriented and simple as described above.
///  * Fill rule: a ring encloses the points it winds around a non-zero number of times (so a
///    self-crossing "bow-tie" ring is its two lobes); a polygon is its outer ring's region
///    minus its holes' regions. Zero-area pieces add nothing.
///  * Throws std::invalid_argument for non-finite coordinates or any beyond ±1e9 (metres:
///    the ROS map reader's bound too), rings of fewer than 3
///    vertices, and a polygon whose holes cover all of its outer ring (naming the polygon):
///    an obstacle never vanishes silently. A hole that only pokes out of its outer ring
///    clips it, by the rule above.
///  * Computed exactly by Clipper 6 (libpolyclipping) on integer coordinates: the input is
///    snapped to a power-of-two grid of 2^-51 of its extent, and every intersection of the
///    overlay is rounded to that grid. Why not Boost.Geometry's union, which this library
///    used before: on mesh exports (every face several times, float-rounded vertices, shared
///    edges and T-junctions) its floating-point overlay lost whole walls or invented area
///    (measured on maze exports: docs/results.md#geometry); an integer overlay has no such
///    cases.
///  * Cost: O(n log n) in the input's vertices n, plus Clipper's sweep over what is left once
///    edges shared by pieces (mesh faces, duplicated caps, T-junctions) cancel exactly: the
///    union's outline and the overlaps. Measured: one 1e5-vertex polygon 0.5 s, a mesh soup of
///    1e6 triangles 4.6 s on a loaded 2-core machine (bench/bench_union).
PolygonSet normalize(const PolygonSet& polygons);

/// Checks that `result` is the union of `pieces` by tests that share no code with the
/// overlay of normalize() (src/geometry/union_check.cpp): points well inside each piece are
/// covered, the area lies between the largest piece's and the pieces' sum, and per-pixel exact
/// coverage lies between the largest piece's and min(1, the pieces' sum). Throws
/// std::runtime_error naming the failed test and where. Exact duplicates among the pieces are
/// checked once; cost O(n log n) for pieces of few vertices, O(n · edges per band) for big
/// ones (each piece's edges in horizontal bands of ~4 edges).
void checkUnion(const PolygonSet& pieces, const PolygonSet& result);
/// normalize() followed by checkUnion(). The readers of worlds and robots use it, so a wrong
/// union is an error at load time, never a silently wrong grid.
PolygonSet verifiedUnion(const PolygonSet& pieces);

double area(const Polygon& polygon);      ///< holes subtracted; any orientation
double area(const PolygonSet& polygons);  ///< sum of the members (normalize() first)
Box2 bounds(const PolygonSet& polygons);
/// The largest distance of any vertex from the origin (the robot's r_max).
double maxRadius(const PolygonSet& polygons);

/// The polygons moved by g (rotate by θ about the origin, then translate by (x, y)).
PolygonSet transformed(const PolygonSet& polygons, const Pose2& g);
/// Scaled by `factor` about the origin (the paper's rim: the robot scaled by 1/k).
PolygonSet scaled(const PolygonSet& polygons, double factor);

/// Minkowski sum with a disc of radius `margin` >= 0, conservative: the result contains the
/// true dilation (round joins on a circle of radius margin/cos(π/kCircleVertices)).
PolygonSet dilate(const PolygonSet& polygons, double margin);
/// Minkowski erosion by a disc of radius `margin` >= 0, conservative: the result lies inside
/// the true erosion (every point of it is at least `margin` inside the input). May be empty.
PolygonSet erode(const PolygonSet& polygons, double margin);

/// True when p lies in the closed region (boundary included).
bool covers(const PolygonSet& polygons, Point2 p);
/// Area of the intersection of two sets (exact polygon clipping): the reference for overlaps.
double intersectionArea(const PolygonSet& a, const PolygonSet& b);
/// True when the closed regions share a point (touching counts).
bool intersects(const PolygonSet& a, const PolygonSet& b);

/// A circle of radius r about (cx, cy), circumscribed polygon.
Polygon circlePolygon(double cx, double cy, double r);
/// An ellipse with semi-axes a (along x) and b, centred on the origin, circumscribed polygon.
Polygon ellipsePolygon(double a, double b);

/// A square pixel lattice: pixel (ix, iy) is centred on (originX + ix·cell, originY +
/// iy·cell) and covers ± cell/2 about its centre. Row-major, index iy·nx + ix.
struct PixelFrame {
  int nx = 0;
  int ny = 0;
  double cell = 1.0;
  double originX = 0.0;
  double originY = 0.0;
};

/// Exact area coverage: each pixel gets area(pixel ∩ polygons) / cell², in [0, 1] (up to
/// rounding ~1e-12) for normalized input. Pixels outside the frame are dropped, so shapes may
/// extend beyond it. Cost O(pixels touched by edges + pixels inside).
std::vector<double> rasterizeCoverage(const PolygonSet& polygons, const PixelFrame& frame);
/// Rows [rowBegin, rowEnd) of rasterizeCoverage(polygons, frame) ((rowEnd − rowBegin)·nx
/// values), bit-identical to the full raster's rows: a row depends only on the edges inside it
/// (rasterize.cpp). Leaving out polygons that reach none of the rows changes no bit, so a
/// caller may pass only those whose box meets the rows (in their original order). Throws
/// std::invalid_argument unless 0 <= rowBegin <= rowEnd <= frame.ny. Cost O(edge crossings
/// of the rows + their pixels).
std::vector<double> rasterizeCoverageRows(const PolygonSet& polygons, const PixelFrame& frame,
                                          int rowBegin, int rowEnd);

/// Triangles in 3-D: what FCL collides (dmg/ompl/se2/fcl_world.hpp) and what OMPL.app's
/// COLLADA meshes hold (dmg/io/world.hpp, loadColladaTriangles).
struct TriangleMesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into `vertices`
};

/// The polygons extruded to prisms over z ∈ [z0, z1], the way OMPL.app's planar meshes are
/// made. Side walls: two triangles per edge of every ring (holes included; zero-length edges
/// and rings of fewer than 3 vertices are skipped). With `caps`, also the faces z = z0 and
/// z = z1, each polygon cut into trapezoids between consecutive heights of its vertices (two
/// triangles each, even–odd between the edges crossing the strip, so holes stay open): the
/// cap triangles cover exactly the polygon, for the normalized sets above. The caps are not
/// a conforming triangulation (T-junctions), which collision checks do not need.
TriangleMesh extrude(const PolygonSet& polygons, double z0, double z1, bool caps);

}  // namespace dmg
