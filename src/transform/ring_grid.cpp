#include "transform/detail/ring_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "dmg/core/se2.hpp"

namespace dmg::detail {
namespace {

/// The kernel's taps along one axis for a point at fraction `frac` ∈ [0, 1) past sample 0:
/// offsets first..first+count−1 and their weights.
int axisTaps(Kernel kernel, double frac, int& first, double w[4]) {
  if (kernel == Kernel::Linear) {
    first = 0;
    w[0] = 1 - frac;
    w[1] = frac;
    return 2;
  }
  // Keys (1981), a = −½: interpolates, reproduces quadratics, C¹.
  const double t = frac, t2 = t * t, t3 = t2 * t;
  first = -1;
  w[0] = -0.5 * t3 + t2 - 0.5 * t;
  w[1] = 1.5 * t3 - 2.5 * t2 + 1;
  w[2] = -1.5 * t3 + 2 * t2 + 0.5 * t;
  w[3] = 0.5 * t3 - 0.5 * t2;
  return 4;
}

int stencilHalfWidth(Kernel kernel) { return kernel == Kernel::Linear ? 1 : 2; }

}  // namespace

RingGrid RingGrid::make(int frameX, int frameY, double cell, int orientations, int nphi,
                        double radialOversampling, double angularOversampling, int nradii,
                        Kernel kernel) {
  RingGrid g;
  g.frameX = frameX;
  g.frameY = frameY;
  g.halfX = frameX / 2 + 1;
  g.cell = cell;
  g.orientations = orientations;
  const double frequencyStep = std::min(kTwoPi / (frameX * cell), kTwoPi / (frameY * cell));
  g.dRho = frequencyStep / radialOversampling;
  const double band = std::hypot(kPi / cell, kPi / cell);  // the frequency square's corner
  const int half = stencilHalfWidth(kernel);
  g.radii = nradii ? nradii : static_cast<int>(std::ceil(band / g.dRho)) + half + 1;
  // Bins inside the band, served by rings that all exist.
  g.reach = std::min(band, (g.radii - half - 1) * g.dRho);
  const int n = orientations;
  g.nphi.resize(g.radii);
  for (int k = 0; k < g.radii; ++k) {
    int p = nphi;
    if (p == 0) {
      const double arc = frequencyStep / angularOversampling;
      p = std::max(1, static_cast<int>(std::ceil(kTwoPi * k * g.dRho / arc / n - 1e-9)));
    }
    if (n % 2 == 1 && p % 2 == 1) ++p;  // N·N_φ even: −p is a polar point too
    g.nphi[k] = p;
  }
  g.start.assign(g.radii + 1, 0);
  for (int k = 0; k < g.radii; ++k)
    g.start[k + 1] = g.start[k] + static_cast<std::size_t>(n) * g.nphi[k];
  return g;
}

std::size_t RingGrid::products() const {
  return std::accumulate(nphi.begin(), nphi.end(), std::size_t(0));
}
int RingGrid::maxNphi() const { return *std::max_element(nphi.begin(), nphi.end()); }

double RingGrid::px(int kx) const { return kTwoPi * kx / (frameX * cell); }
double RingGrid::py(int ky) const { return kTwoPi * ky / (frameY * cell); }

void RingGrid::polarPoint(int k, int t, double& qx, double& qy) const {
  const double rho = k * dRho, psi = kTwoPi * t / angles(k);
  qx = rho * std::cos(psi);
  qy = rho * std::sin(psi);
}

template <class T>
void polarPointStencil(const RingGrid& g, Kernel kernel, int k, int t, Stencil<T>& s) {
  s.count = 0;
  double qx, qy;
  g.polarPoint(k, t, qx, qy);
  const double fx = qx * g.frameX * g.cell / kTwoPi, fy = qy * g.frameY * g.cell / kTwoPi;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  int firstX, firstY;
  double wx[4], wy[4];
  const int cx = axisTaps(kernel, fx - x0, firstX, wx);
  const int cy = axisTaps(kernel, fy - y0, firstY, wy);
  for (int j = 0; j < cy; ++j)
    for (int i = 0; i < cx; ++i) {
      int kx = x0 + firstX + i, ky = y0 + firstY + j;
      // Beyond Nyquist the band-limited spectrum is zero: no aliased value is used.
      if (std::abs(kx) > g.frameX / 2 || std::abs(ky) > g.frameY / 2) continue;
      const double w = wx[i] * wy[j];
      if (w == 0) continue;
      bool conj = false;
      if (kx < 0) {  // F(−p) = conj F(p) for real f
        kx = -kx;
        ky = -ky;
        conj = true;
      }
      const int row = ky < 0 ? ky + g.frameY : ky;
      s.index[s.count] = static_cast<std::int32_t>(row * g.halfX + kx);
      s.weight[s.count] = T(w);
      s.conjugate[s.count] = conj;
      ++s.count;
    }
}

template <class T>
void binStencil(const RingGrid& g, Kernel kernel, int row, int col, Stencil<T>& s) {
  s.count = 0;
  const double qy = g.py(g.rowFrequency(row)), qx = g.px(col);
  const double rho = std::hypot(qx, qy);
  if (rho > g.reach) return;
  const int n = g.orientations;
  const double fr = rho / g.dRho;
  const int k0 = static_cast<int>(std::floor(fr));
  double psi = std::atan2(qy, qx);
  if (psi < 0) psi += kTwoPi;
  int firstR;
  double wr[4];
  const int cr = axisTaps(kernel, fr - k0, firstR, wr);
  for (int i = 0; i < cr; ++i) {
    int k = k0 + firstR + i;
    double ringPsi = psi;
    if (k < 0) {  // ring −k through the origin: the point at angle ψ + π
      k = -k;
      ringPsi += kPi;
    }
    if (k >= g.radii || wr[i] == 0) continue;
    auto slot = [&](int t) { return static_cast<std::int32_t>(g.offset(k, t, 0) / n); };
    if (k == 0) {  // the origin: every angle holds F(0)
      s.index[s.count] = slot(0);
      s.weight[s.count] = T(wr[i]);
      s.conjugate[s.count] = false;
      ++s.count;
      continue;
    }
    const int a = g.angles(k);
    double ft = ringPsi / kTwoPi * a;
    ft -= a * std::floor(ft / a);
    const int t0 = static_cast<int>(std::floor(ft));
    int firstT;
    double wt[4];
    const int ct = axisTaps(kernel, ft - t0, firstT, wt);
    for (int j = 0; j < ct; ++j) {
      if (wt[j] == 0) continue;
      const int t = ((t0 + firstT + j) % a + a) % a;
      s.index[s.count] = slot(t);
      s.weight[s.count] = T(wr[i] * wt[j]);
      s.conjugate[s.count] = false;
      ++s.count;
    }
  }
}

template <class T>
std::vector<Stencil<T>> spectrumToPolar(const RingGrid& g, Kernel kernel) {
  std::vector<Stencil<T>> out(g.points());
  for (int k = 0; k < g.radii; ++k)
    for (int t = 0; t < g.angles(k); ++t) polarPointStencil(g, kernel, k, t, out[g.start[k] + t]);
  return out;
}

template <class T>
std::vector<Stencil<T>> polarToSpectrum(const RingGrid& g, Kernel kernel) {
  std::vector<Stencil<T>> out(g.bins());
  for (int row = 0; row < g.frameY; ++row)
    for (int col = 0; col < g.halfX; ++col)
      binStencil(g, kernel, row, col, out[static_cast<std::size_t>(row) * g.halfX + col]);
  return out;
}

template std::vector<Stencil<float>> spectrumToPolar<float>(const RingGrid&, Kernel);
template std::vector<Stencil<double>> spectrumToPolar<double>(const RingGrid&, Kernel);
template std::vector<Stencil<float>> polarToSpectrum<float>(const RingGrid&, Kernel);
template std::vector<Stencil<double>> polarToSpectrum<double>(const RingGrid&, Kernel);
template void polarPointStencil<double>(const RingGrid&, Kernel, int, int, Stencil<double>&);
template void binStencil<float>(const RingGrid&, Kernel, int, int, Stencil<float>&);

}  // namespace dmg::detail
