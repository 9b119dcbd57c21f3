// Generated large inputs for the union at scale (tests/geometry/test_union_scale.cpp and
// bench/bench_union.cpp): each has a union known without the library.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>

#include "dmg/geometry/geometry.hpp"

namespace dmg::test {

/// One polygon of n vertices on a circle of radius r about (cx, cy), counter-clockwise; its
/// union is itself.
inline Polygon circleOf(std::size_t n, double cx, double cy, double r) {
  Polygon p;
  p.outer.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 2.0 * 3.14159265358979323846 * static_cast<double>(k) / static_cast<double>(n);
    p.outer.push_back({cx + r * std::cos(t), cy + r * std::sin(t)});
  }
  return p;
}

inline Polygon triangle(Point2 a, Point2 b, Point2 c) {
  Polygon t;
  t.outer = {a, b, c};
  return t;
}

/// The square [0, side]² cut into k × k cells of two triangles each (2k² triangles, shared
/// edges): its union is the square.
inline PolygonSet subdividedSquare(int k, double side) {
  PolygonSet out;
  out.reserve(static_cast<std::size_t>(2 * k) * static_cast<std::size_t>(k));
  const double h = side / k;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      const Point2 a{i * h, j * h}, b{(i + 1) * h, j * h}, c{(i + 1) * h, (j + 1) * h},
          d{i * h, (j + 1) * h};
      out.push_back(triangle(a, b, c));
      out.push_back(triangle(a, c, d));
    }
  return out;
}

/// A mesh-export style soup covering exactly [0, side]²: k rows; even rows of k cells, odd rows
/// of 2k cells (T-junctions on every row line), two triangles per cell, every triangle twice
/// (the second with reversed vertex order, as a bottom cap); then, inside the square, one small
/// random overlapping triangle per 50 and one sliver (height 1e-6 of a cell, on a row line) per
/// 100 of those. About 6k² · 1.03 triangles; its union is the square.
inline PolygonSet meshSoup(int k, double side, unsigned seed) {
  PolygonSet out;
  const double h = side / k;
  for (int j = 0; j < k; ++j) {
    const int cols = (j % 2 == 0) ? k : 2 * k;
    const double w = side / cols;
    for (int i = 0; i < cols; ++i) {
      const Point2 a{i * w, j * h}, b{(i + 1) * w, j * h}, c{(i + 1) * w, (j + 1) * h},
          d{i * w, (j + 1) * h};
      out.push_back(triangle(a, b, c));
      out.push_back(triangle(a, c, b));
      out.push_back(triangle(a, c, d));
      out.push_back(triangle(a, d, c));
    }
  }
  const std::size_t n = out.size();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t m = 0; m < n / 50; ++m) {
    const double r = h * (0.5 + 2.0 * u(rng));
    const double cx = r + (side - 2 * r) * u(rng), cy = r + (side - 2 * r) * u(rng);
    Point2 p[3];
    for (Point2& q : p) {
      const double t = 6.283185307179586 * u(rng);
      q = {cx + r * std::cos(t), cy + r * std::sin(t)};
    }
    out.push_back(triangle(p[0], p[1], p[2]));
  }
  for (std::size_t m = 0; m < n / 100; ++m) {
    const double y = h * static_cast<double>(1 + static_cast<int>(u(rng) * (k - 1)));
    const double x = (side - 3 * h) * u(rng);
    out.push_back(triangle({x, y}, {x + 3 * h, y}, {x + 1.5 * h, y + 1e-6 * h}));
  }
  return out;
}

}  // namespace dmg::test
