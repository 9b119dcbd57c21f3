// NumPy .npy files (format versions 1.0, 2.0 and 3.0; little-endian float32 or float64;
// C order). A Field is stored with shape (N, ny, nx): numpy's f[j, iy, ix] is the value at
// orientation θ_j, cell (ix, iy) — exactly the library's memory layout (docs/conventions.md §1).
//
// Reading is strict: a truncated file, a header that does not parse, a dtype other than
// '<f4'/'<f8', Fortran order, a shape whose data does not match the file size, or a
// non-finite value throws std::runtime_error naming the file and what was expected. The file
// size bounds every allocation.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dmg/core/grid.hpp"

namespace dmg {

enum class NpyDtype { Float32, Float64 };

struct NpyArray {
  NpyDtype dtype = NpyDtype::Float64;
  std::vector<std::size_t> shape;
  std::vector<double> values;  ///< converted to double, C order
};

/// Reads any float32/float64 array.
NpyArray readNpy(const std::string& path);

/// Writes `values` (C order) with the given shape; T is float (→ '<f4') or double ('<f8').
template <class T>
void writeNpy(const std::string& path, const std::vector<std::size_t>& shape, const T* values);

/// Reads a rank-3 (N, ny, nx) array as a Field on GridSpec::centered(nx, ny, N, cell).
/// A rank-2 (ny, nx) array is read as N = 1. Throws for anything else.
template <class T>
Field<T> readFieldNpy(const std::string& path, double cell);

template <class T>
void writeFieldNpy(const std::string& path, const Field<T>& field);

}  // namespace dmg
