// The last guard before a computed field is handed out (private header): every value finite,
// or an error naming what computed it. Why: products of finite densities or convolutions of
// finite fields can leave the field's floating-point range, and a NaN must never reach a
// command's output as a result (an arm of huge links once printed "mass -nan").
#pragma once

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dmg/core/grid.hpp"

namespace dmg::detail {

/// Throws std::overflow_error "<who>: the result on grid ... is not finite at sample i
/// (value v); expected <expected>" at the first non-finite value of `f`.
template <class T>
void requireFinite(const Field<T>& f, const std::string& who, const std::string& expected) {
  const T* v = f.data();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!std::isfinite(v[i])) {
      std::ostringstream o;
      o << who << ": the result on grid " << f.spec().describe() << " is not finite at sample " << i
        << " (value " << v[i] << "); expected " << expected;
      throw std::overflow_error(o.str());
    }
}

/// What a convolution's inputs must satisfy, for requireFinite's messages.
inline constexpr char kConvolutionRange[] =
    "inputs whose convolution fits the field's floating-point range (use double precision or "
    "scale the inputs down)";

}  // namespace dmg::detail
