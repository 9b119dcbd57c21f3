// The convolution f₁ * f₂ on G_N by a method chosen at run time (`dmg convolve --method`): the
// DMG transform (fourier.hpp) or one of its references (direct.hpp).
#pragma once

#include <cstddef>
#include <string>

#include "dmg/core/grid.hpp"
#include "dmg/transform/fourier.hpp"

namespace dmg {

enum class ConvolutionMethod {
  Auto,    ///< whichever of Dmg and Rotate the grid's size favours (chooseConvolutionMethod)
  Dmg,     ///< the paper's transform, DmgFourier::convolve
  Rotate,  ///< Kavraki's rotate in space, convolveRotate (padding from the options)
  Direct,  ///< the direct sum, convolveDirect (small grids)
};
/// "auto", "dmg", "rotate" or "direct"; std::invalid_argument listing them for anything else.
ConvolutionMethod parseConvolutionMethod(const std::string& name);
const char* toString(ConvolutionMethod method);

/// Rotate-in-space costs N² FFTs of the frame, the DMG transform 3N plus its interpolation
/// and N_φ·N_p products of N×N: rotate is faster only on small grids. Measured crossover
/// (bench/bench_convolution, 2 cores): at 64²×10 the two take the same time; from 128²×10 up
/// the DMG transform is faster (docs/results.md#transform-speed). So Dmg when
/// nx·ny·N² > 64²·10², Rotate below.
ConvolutionMethod chooseConvolutionMethod(const GridSpec& grid);

/// What was run (`method` never Auto), and what the DMG transform used (zero otherwise).
struct ConvolutionInfo {
  ConvolutionMethod method = ConvolutionMethod::Dmg;
  int nphi = 0;                    ///< N_φ of the outermost ring
  int radii = 0;                   ///< N_p
  int paddedNx = 0, paddedNy = 0;  ///< the FFT frame
  std::size_t products = 0;        ///< N×N matrix products
};

/// f1 * f2 (f1 applied at the base); both on one grid. `options` are the transform's (Rotate
/// reads only its padding, Direct none of them).
template <class T>
Field<T> convolve(const Field<T>& f1, const Field<T>& f2, ConvolutionMethod method,
                  const FourierOptions& options = {}, ConvolutionInfo* info = nullptr);

}  // namespace dmg
