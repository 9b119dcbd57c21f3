// Convolves a delta at the identity with a bump through the installed library: exit code 0
// when the result reproduces the bump's mass.
#include <cmath>
#include <iostream>

#include "dmg/transform/fourier.hpp"

int main() {
  const dmg::GridSpec g = dmg::GridSpec::centered(16, 16, 4, 0.1);
  dmg::Field<float> delta(g), bump(g);
  delta(8, 8, 0) = static_cast<float>(1.0 / g.cellVolume());
  for (int iy = 0; iy < 16; ++iy)
    for (int ix = 0; ix < 16; ++ix)
      bump(ix, iy, 1) = std::exp(-0.1f * ((ix - 8) * (ix - 8) + (iy - 8) * (iy - 8)));
  const auto out = dmg::DmgFourier<float>(g).convolve(delta, bump);
  const double ratio = out.mass() / bump.mass();
  std::cout << "consumer: mass ratio " << ratio << "\n";
  return std::abs(ratio - 1.0) < 0.02 ? 0 : 1;
}
