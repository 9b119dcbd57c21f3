#include "dmg/transform/convolution.hpp"

#include <stdexcept>

#include "dmg/transform/direct.hpp"

namespace dmg {

ConvolutionMethod parseConvolutionMethod(const std::string& name) {
  if (name == "auto") return ConvolutionMethod::Auto;
  if (name == "dmg") return ConvolutionMethod::Dmg;
  if (name == "rotate") return ConvolutionMethod::Rotate;
  if (name == "direct") return ConvolutionMethod::Direct;
  throw std::invalid_argument("convolution method '" + name +
                              "': expected auto, dmg, rotate or direct");
}

const char* toString(ConvolutionMethod method) {
  switch (method) {
    case ConvolutionMethod::Auto: return "auto";
    case ConvolutionMethod::Dmg: return "dmg";
    case ConvolutionMethod::Rotate: return "rotate";
    case ConvolutionMethod::Direct: return "direct";
  }
  return "?";
}

ConvolutionMethod chooseConvolutionMethod(const GridSpec& grid) {
  const double work =
      static_cast<double>(grid.nx) * grid.ny * grid.orientations * grid.orientations;
  return work > 64.0 * 64.0 * 10.0 * 10.0 ? ConvolutionMethod::Dmg : ConvolutionMethod::Rotate;
}

template <class T>
Field<T> convolve(const Field<T>& f1, const Field<T>& f2, ConvolutionMethod method,
                  const FourierOptions& options, ConvolutionInfo* info) {
  if (method == ConvolutionMethod::Auto) method = chooseConvolutionMethod(f1.spec());
  if (info) *info = {};
  if (info) info->method = method;
  if (method == ConvolutionMethod::Direct) return convolveDirect(f1, f2);
  if (method == ConvolutionMethod::Rotate) return convolveRotate(f1, f2, options.padding);
  const DmgFourier<T> transform(f1.spec(), options);
  if (info)
    *info = {method,
             transform.nphi(),
             transform.radii(),
             transform.paddedNx(),
             transform.paddedNy(),
             transform.products()};
  return transform.convolve(f1, f2);
}

template Field<float> convolve(const Field<float>&, const Field<float>&, ConvolutionMethod,
                               const FourierOptions&, ConvolutionInfo*);
template Field<double> convolve(const Field<double>&, const Field<double>&, ConvolutionMethod,
                                const FourierOptions&, ConvolutionInfo*);

}  // namespace dmg
