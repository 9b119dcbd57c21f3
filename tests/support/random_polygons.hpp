// Random planar test shapes for the OMPL integration tests: star-shaped polygons (simple by
// construction) with holes and islands in the holes, and a few fixed robots.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dmg/geometry/geometry.hpp"

namespace dmg::test {

constexpr double kTestPi = 3.14159265358979323846;

/// A star-shaped ring about (cx, cy): n vertices at increasing angles, radii in [rmin, rmax].
inline Ring starRing(std::mt19937_64& rng, double cx, double cy, double rmin, double rmax, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> angles(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) angles[i] = 2 * kTestPi * (i + 0.8 * u(rng)) / n;
  Ring ring;
  for (double a : angles) {
    const double r = rmin + (rmax - rmin) * u(rng);
    ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

inline Ring reversed(Ring ring) {
  std::reverse(ring.begin(), ring.end());
  return ring;
}

/// `count` star polygons in [0, size]², about half with a hole and some with an island in it;
/// normalized (overlaps merged).
inline PolygonSet randomWorld(std::mt19937_64& rng, int count, double size, double rmin,
                              double rmax) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PolygonSet world;
  for (int k = 0; k < count; ++k) {
    const double cx = size * u(rng), cy = size * u(rng);
    const double r0 = rmin + (rmax - rmin) * u(rng);
    const int n = 5 + static_cast<int>(10 * u(rng));
    Polygon p{starRing(rng, cx, cy, 0.6 * r0, r0, n), {}};
    if (u(rng) < 0.5) {
      p.holes.push_back(reversed(starRing(rng, cx, cy, 0.25 * r0, 0.5 * r0, 6 + n % 5)));
      if (u(rng) < 0.5) world.push_back({starRing(rng, cx, cy, 0.05 * r0, 0.15 * r0, 5), {}});
    }
    world.push_back(p);
  }
  return normalize(world);
}

/// An L-shaped (non-convex) robot about 2 × 1.5, reference point inside.
inline PolygonSet lRobot() {
  return normalize(
      {{{{-1.0, -0.75}, {1.0, -0.75}, {1.0, -0.25}, {-0.5, -0.25}, {-0.5, 0.75}, {-1.0, 0.75}},
        {}}});
}

/// A comb (U with a tooth) robot: strongly non-convex.
inline PolygonSet combRobot() {
  return normalize({{{{-1.2, -0.6},
                      {1.2, -0.6},
                      {1.2, 0.8},
                      {0.8, 0.8},
                      {0.8, -0.2},
                      {0.2, -0.2},
                      {0.2, 0.8},
                      {-0.2, 0.8},
                      {-0.2, -0.2},
                      {-0.8, -0.2},
                      {-0.8, 0.8},
                      {-1.2, 0.8}},
                     {}}});
}

/// A thick ring robot: square 6 × 6 with a 2 × 2 hole, reference point at the centre.
inline PolygonSet ringRobot() {
  return normalize(
      {{{{-3, -3}, {3, -3}, {3, 3}, {-3, 3}}, {{{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}}}});
}

inline PolygonSet boxSet(double x0, double y0, double x1, double y1) {
  return {{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}};
}

}  // namespace dmg::test
