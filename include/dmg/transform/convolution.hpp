// The convolution f₁ * f₂ on G_N by a method chosen at run time (`dmg convolve --method`): the
// DMG transform (fourier.hpp) or one of its references (direct.hpp).
#pragma once

#include <string>

#include "dmg/core/grid.hpp"
#include "dmg/transform/fourier.hpp"

namespace dmg {

enum class ConvolutionMethod {
  Dmg,     ///< the paper's transform, DmgFourier::convolve
  Rotate,  ///< Kavraki's rotate in space, convolveRotate (padding from the options)
  Direct,  ///< the direct sum, convolveDirect (small grids)
};
/// "dmg", "rotate" or "direct"; std::invalid_argument listing them for anything else.
ConvolutionMethod parseConvolutionMethod(const std::string& name);

/// What the DMG transform used (zero for the other methods).
struct ConvolutionInfo {
  int nphi = 0;                   ///< N_φ
  int radii = 0;                  ///< N_p
  int paddedNx = 0, paddedNy = 0;  ///< the FFT frame
};

/// f1 * f2 (f1 applied at the base); both on one grid. `options` are the transform's (Rotate
/// reads only its padding, Direct none of them).
template <class T>
Field<T> convolve(const Field<T>& f1, const Field<T>& f2, ConvolutionMethod method,
                  const FourierOptions& options = {}, ConvolutionInfo* info = nullptr);

}  // namespace dmg
