// The ansatz function of eq. (18) (include/dmg/transform/ansatz.hpp).
#include "dmg/transform/ansatz.hpp"

#include <cmath>

namespace dmg {
namespace {

double normalPdf(double u, double sigma) {
  const double z = u / sigma;
  return std::exp(-0.5 * z * z) / (sigma * std::sqrt(kTwoPi));
}

}  // namespace

double ansatz(double x, double y, double theta, const AnsatzParams& p) {
  const double t = wrapAngle(theta);
  const double c = std::cos(t);
  const double ridge = 0.5 * (1 + c) * p.c1 + 0.5 * (1 - c) * p.c2;
  const double r = std::hypot(x, y);
  const double phi = wrapAngle(std::atan2(y, x));  // atan2 gives −π on the negative x axis
  const double weight = (1 + p.c3 * c) * (1 + p.c3 * c);
  return p.c5 * normalPdf(r - ridge, p.sigma1) * weight *
         normalPdf(wrapAngle(phi - p.c4 * t), p.sigma2);
}

template <class T>
Field<T> sampleAnsatz(const GridSpec& spec, const AnsatzParams& params) {
  Field<T> f(spec);
  const int n = spec.orientations;
  for (int j = 0; j < n; ++j) {
    const double theta = 2 * j == n ? kPi : (2 * j < n ? kTwoPi * j / n : kTwoPi * (j - n) / n);
    for (int iy = 0; iy < spec.ny; ++iy)
      for (int ix = 0; ix < spec.nx; ++ix)
        f(ix, iy, j) = static_cast<T>(ansatz(spec.x(ix), spec.y(iy), theta, params));
  }
  return f;
}

template Field<float> sampleAnsatz(const GridSpec&, const AnsatzParams&);
template Field<double> sampleAnsatz(const GridSpec&, const AnsatzParams&);

}  // namespace dmg
