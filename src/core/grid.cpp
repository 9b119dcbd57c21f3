#include "dmg/core/grid.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace dmg {

GridSpec GridSpec::centered(int nx, int ny, int orientations, double cell) {
  GridSpec spec;
  spec.nx = nx;
  spec.ny = ny;
  spec.orientations = orientations;
  spec.cell = cell;
  spec.originX = -cell * (nx / 2);
  spec.originY = -cell * (ny / 2);
  return spec;
}

void GridSpec::validate() const {
  auto fail = [](const std::string& field, const std::string& expected) {
    throw std::invalid_argument("grid: field '" + field + "': expected " + expected);
  };
  if (nx < 1) fail("nx", "at least 1 cell, got " + std::to_string(nx));
  if (ny < 1) fail("ny", "at least 1 cell, got " + std::to_string(ny));
  if (orientations < 1) fail("orientations", "N >= 1, got " + std::to_string(orientations));
  if (!(std::isfinite(cell) && cell > 0)) fail("cell", "a finite positive size");
  if (!std::isfinite(originX) || !std::isfinite(originY)) fail("origin", "finite coordinates");
  const double samples = static_cast<double>(nx) * ny * orientations;
  if (samples > static_cast<double>(std::numeric_limits<std::int32_t>::max()))
    fail("nx*ny*orientations", "at most 2^31 samples, got " + std::to_string(samples));
}

bool GridSpec::containsXY(double px, double py) const {
  const double fx = (px - originX) / cell + 0.5;
  const double fy = (py - originY) / cell + 0.5;
  return fx >= 0 && fy >= 0 && fx <= nx && fy <= ny;
}

bool GridSpec::operator==(const GridSpec& o) const {
  return nx == o.nx && ny == o.ny && orientations == o.orientations && cell == o.cell &&
         originX == o.originX && originY == o.originY;
}

std::string GridSpec::describe() const {
  std::ostringstream s;
  s << nx << "x" << ny << "x" << orientations << ", cell " << cell << ", origin (" << originX
    << ", " << originY << ")";
  return s.str();
}

template <class T>
Field<T>::Field(const GridSpec& spec, T fill) : spec_(spec) {
  spec_.validate();
  values_.assign(spec_.size(), fill);
}

template <class T>
Field<T>::Field(const GridSpec& spec, std::vector<T> values)
    : spec_(spec), values_(std::move(values)) {
  spec_.validate();
  if (values_.size() != spec_.size())
    throw std::invalid_argument("field: expected " + std::to_string(spec_.size()) +
                                " values for grid " + spec_.describe() + ", got " +
                                std::to_string(values_.size()));
}

template <class T>
double Field<T>::mass() const {
  double sum = 0;
  for (T v : values_) sum += v;
  return sum * spec_.cellVolume();
}

template <class T>
T Field<T>::sampleSlice(int j, double x, double y) const {
  const double fx = (x - spec_.originX) / spec_.cell;
  const double fy = (y - spec_.originY) / spec_.cell;
  // Zero outside the box [−½, n−½]; held constant between the outermost centres and the edge.
  if (!(fx >= -0.5 && fy >= -0.5 && fx <= spec_.nx - 0.5 && fy <= spec_.ny - 0.5)) return T(0);
  const double cx = std::min(std::max(fx, 0.0), spec_.nx - 1.0);
  const double cy = std::min(std::max(fy, 0.0), spec_.ny - 1.0);
  const int x0 = std::min(static_cast<int>(cx), spec_.nx - 1);
  const int y0 = std::min(static_cast<int>(cy), spec_.ny - 1);
  const int x1 = std::min(x0 + 1, spec_.nx - 1);
  const int y1 = std::min(y0 + 1, spec_.ny - 1);
  const double wx = cx - x0, wy = cy - y0;
  const T* s = slice(j);
  const double v00 = s[y0 * spec_.nx + x0], v10 = s[y0 * spec_.nx + x1];
  const double v01 = s[y1 * spec_.nx + x0], v11 = s[y1 * spec_.nx + x1];
  return static_cast<T>((1 - wy) * ((1 - wx) * v00 + wx * v10) + wy * ((1 - wx) * v01 + wx * v11));
}

template <class T>
T Field<T>::sample(double x, double y, double theta) const {
  const int n = spec_.orientations;
  double ft = theta / kTwoPi * n;
  ft -= std::floor(ft / n) * n;  // wrap into [0, N)
  int j0 = static_cast<int>(ft);
  if (j0 >= n) j0 = 0;  // ft == N after rounding
  const double wt = ft - j0;
  const int j1 = (j0 + 1) % n;
  const double a = sampleSlice(j0, x, y);
  const double b = wt > 0 ? static_cast<double>(sampleSlice(j1, x, y)) : 0.0;
  return static_cast<T>((1 - wt) * a + wt * b);
}

template <class T, class U>
double quadraticDeviation(const Field<T>& reference, const Field<U>& approx) {
  if (reference.spec() != approx.spec())
    throw std::invalid_argument("quadraticDeviation: grids differ: " + reference.spec().describe() +
                                " vs " + approx.spec().describe());
  double num = 0, den = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double f = reference.data()[i];
    const double d = f - static_cast<double>(approx.data()[i]);
    num += d * d;
    den += f * f;
  }
  return den > 0 ? num / den : (num > 0 ? std::numeric_limits<double>::infinity() : 0.0);
}

template class Field<float>;
template class Field<double>;
template double quadraticDeviation(const Field<float>&, const Field<float>&);
template double quadraticDeviation(const Field<double>&, const Field<double>&);
template double quadraticDeviation(const Field<double>&, const Field<float>&);
template double quadraticDeviation(const Field<float>&, const Field<double>&);

}  // namespace dmg
