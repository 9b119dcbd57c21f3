#include "dmg/transform/convolution.hpp"

#include <stdexcept>

#include "dmg/transform/direct.hpp"

namespace dmg {

ConvolutionMethod parseConvolutionMethod(const std::string& name) {
  if (name == "dmg") return ConvolutionMethod::Dmg;
  if (name == "rotate") return ConvolutionMethod::Rotate;
  if (name == "direct") return ConvolutionMethod::Direct;
  throw std::invalid_argument("convolution method '" + name + "': expected dmg, rotate or direct");
}

template <class T>
Field<T> convolve(const Field<T>& f1, const Field<T>& f2, ConvolutionMethod method,
                  const FourierOptions& options, ConvolutionInfo* info) {
  if (info) *info = {};
  if (method == ConvolutionMethod::Direct) return convolveDirect(f1, f2);
  if (method == ConvolutionMethod::Rotate) return convolveRotate(f1, f2, options.padding);
  const DmgFourier<T> transform(f1.spec(), options);
  if (info) *info = {transform.nphi(), transform.radii(), transform.paddedNx(), transform.paddedNy()};
  return transform.convolve(f1, f2);
}

template Field<float> convolve(const Field<float>&, const Field<float>&, ConvolutionMethod,
                               const FourierOptions&, ConvolutionInfo*);
template Field<double> convolve(const Field<double>&, const Field<double>&, ConvolutionMethod,
                                const FourierOptions&, ConvolutionInfo*);

}  // namespace dmg
