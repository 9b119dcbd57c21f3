#include "transform/detail/polar_grid.hpp"

#include <algorithm>
#include <cmath>

#include "dmg/core/grid.hpp"

namespace dmg::detail {

PolarGrid PolarGrid::make(int frameX, int frameY, double cell, int orientations, int nphi,
                          double radialOversampling, int nradii) {
  PolarGrid g;
  g.frameX = frameX;
  g.frameY = frameY;
  g.halfX = frameX / 2 + 1;
  g.cell = cell;
  const int n = orientations;
  g.nphi = nphi;
  if (g.nphi == 0) {
    g.nphi = static_cast<int>(std::ceil(kPi * std::max(frameX, frameY) / n));
    if (n % 2 == 1 && g.nphi % 2 == 1) ++g.nphi;  // N·N_φ even: −p is a polar point too
  }
  g.angles = n * g.nphi;
  g.dRho = std::min(kTwoPi / (frameX * cell), kTwoPi / (frameY * cell)) / radialOversampling;
  const double rhoCorner = std::hypot(kPi / cell, kPi / cell);
  g.radii = nradii ? nradii : static_cast<int>(std::ceil(rhoCorner / g.dRho)) + 2;
  return g;
}

double PolarGrid::px(int kx) const { return kTwoPi * kx / (frameX * cell); }
double PolarGrid::py(int ky) const { return kTwoPi * ky / (frameY * cell); }

void PolarGrid::polarPoint(int k, int t, double& qx, double& qy) const {
  const double rho = k * dRho, psi = kTwoPi * t / angles;
  qx = rho * std::cos(psi);
  qy = rho * std::sin(psi);
}

namespace {

template <class T>
bool spectrumTap(const PolarGrid& g, int kx, int ky, T weight, Tap<T>& tap) {
  if (std::abs(kx) > g.frameX / 2 || std::abs(ky) > g.frameY / 2) return false;
  bool conj = false;
  if (kx < 0) {  // F(−p) = conj F(p) for real f
    kx = -kx;
    ky = -ky;
    conj = true;
  }
  const int row = ky < 0 ? ky + g.frameY : ky;
  tap = Tap<T>{static_cast<std::int32_t>(row * g.halfX + kx), weight, conj};
  return true;
}

}  // namespace

template <class T>
void polarPointTaps(const PolarGrid& g, int k, int t, Tap<T> taps[4]) {
  double qx, qy;
  g.polarPoint(k, t, qx, qy);
  const double fx = qx * g.frameX * g.cell / kTwoPi, fy = qy * g.frameY * g.cell / kTwoPi;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const double wx = fx - x0, wy = fy - y0;
  const double w[4] = {(1 - wx) * (1 - wy), wx * (1 - wy), (1 - wx) * wy, wx * wy};
  const int cx[4] = {x0, x0 + 1, x0, x0 + 1}, cy[4] = {y0, y0, y0 + 1, y0 + 1};
  for (int c = 0; c < 4; ++c) {
    taps[c] = Tap<T>{0, T(0), false};
    spectrumTap(g, cx[c], cy[c], T(w[c]), taps[c]);
  }
}

template <class T>
std::vector<Tap<T>> polarFromSpectrumTaps(const PolarGrid& g) {
  std::vector<Tap<T>> taps(g.points() * 4);
  for (int k = 0; k < g.radii; ++k)
    for (int t = 0; t < g.angles; ++t)
      polarPointTaps(g, k, t, taps.data() + (static_cast<std::size_t>(k) * g.angles + t) * 4);
  return taps;
}

template <class T>
std::vector<Tap<T>> spectrumFromPolarTaps(const PolarGrid& g) {
  std::vector<Tap<T>> taps(g.bins() * 4);
  for (int row = 0; row < g.frameY; ++row) {
    const double qy = g.py(g.rowFrequency(row));
    for (int col = 0; col < g.halfX; ++col) {
      const double qx = g.px(col);
      const std::size_t b = static_cast<std::size_t>(row) * g.halfX + col;
      const double fr = std::hypot(qx, qy) / g.dRho;
      double ft = std::atan2(qy, qx) / kTwoPi * g.angles;
      if (ft < 0) ft += g.angles;
      const double inside = fr <= g.radii - 1 ? 1.0 : 0.0;
      const int k0 = std::min(static_cast<int>(fr), g.radii - 2);
      const int t0 = static_cast<int>(ft) % g.angles;
      const double wr = std::min(fr - k0, 1.0), wt = ft - std::floor(ft);
      const int t1 = (t0 + 1) % g.angles;
      auto at = [&](int k, int t) { return static_cast<std::int32_t>(k * g.angles + t); };
      taps[b * 4 + 0] = Tap<T>{at(k0, t0), T(inside * (1 - wr) * (1 - wt)), false};
      taps[b * 4 + 1] = Tap<T>{at(k0, t1), T(inside * (1 - wr) * wt), false};
      taps[b * 4 + 2] = Tap<T>{at(k0 + 1, t0), T(inside * wr * (1 - wt)), false};
      taps[b * 4 + 3] = Tap<T>{at(k0 + 1, t1), T(inside * wr * wt), false};
    }
  }
  return taps;
}

template void polarPointTaps<float>(const PolarGrid&, int, int, Tap<float>[4]);
template void polarPointTaps<double>(const PolarGrid&, int, int, Tap<double>[4]);
template std::vector<Tap<float>> polarFromSpectrumTaps<float>(const PolarGrid&);
template std::vector<Tap<double>> polarFromSpectrumTaps<double>(const PolarGrid&);
template std::vector<Tap<float>> spectrumFromPolarTaps<float>(const PolarGrid&);
template std::vector<Tap<double>> spectrumFromPolarTaps<double>(const PolarGrid&);

}  // namespace dmg::detail
