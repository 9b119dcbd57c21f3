// A batch of poses checked against one GridScene, as NumPy arrays: the code LiveGrid.check
// runs, and the loop the benchmark hook (dmg._bench, live_bindings.cpp) times in C++ alone.
// Checker.check (check_bindings.cpp) and LiveGrid.check (live_bindings.cpp) both call it.
//
// states: an (n, 3) C-contiguous float64 array of (x, y, θ); anything else is refused with
// ValueError (no silent conversion or copy: the message says how to convert). The GIL is
// released while the batch is checked, split over the hardware threads when it is big enough
// to pay for them. The scene is immutable, so any number of callers may share it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "core/detail/parallel.hpp"
#include "dmg/ompl/se2/grid_scene.hpp"

namespace dmg::python {

/// States per thread below which one more thread costs more than it saves (starting a
/// std::thread costs ~20-50 µs, ~1000 grid lookups; a chunk of this size takes ~1 ms).
constexpr long kBatchStatesPerThread = 16384;

/// The rows of `states`, or ValueError; n is set to their count.
inline const double* batchStates(const py::array& states, long& n) {
  if (!states.dtype().is(py::dtype::of<double>()))
    throw py::value_error("states: expected a float64 array, got dtype " +
                          py::str(states.dtype()).cast<std::string>() +
                          " (pass numpy.ascontiguousarray(states, dtype=numpy.float64))");
  if (states.ndim() != 2 || states.shape(1) != 3)
    throw py::value_error("states: expected an (n, 3) array of (x, y, theta), got shape " +
                          shapeText(states));
  requireContiguous(states, "states");
  n = static_cast<long>(states.shape(0));
  return static_cast<const double*>(states.data());
}

/// The per-state loop over rows [begin, end): valid[i], and source[i] (0 grid, 1 exact) when
/// source is not null. No Python object is touched.
inline void checkRows(const GridScene& scene, const double* s, long begin, long end, bool* valid,
                      std::uint8_t* source) {
  if (source) {
    for (long i = begin; i < end; ++i) {
      AnswerSource a = AnswerSource::Grid;
      valid[i] = scene.check(s[3 * i], s[3 * i + 1], s[3 * i + 2], &a);
      source[i] = a == AnswerSource::Grid ? 0 : 1;
    }
  } else {
    for (long i = begin; i < end; ++i) valid[i] = scene.check(s[3 * i], s[3 * i + 1], s[3 * i + 2]);
  }
}

/// The threads a batch of n gets: one per `perThread` states, at most `threads` (0 = all).
inline unsigned threadsFor(long n, long perThread, unsigned threads) {
  // hardware_concurrency() reads /sys on every call (~5 µs): asked once.
  static const unsigned hardware = detail::workerCount();
  const unsigned useful = static_cast<unsigned>(std::max(1L, n / perThread));
  return std::min(useful, threads ? threads : hardware);
}

/// valid, or (valid, source) with returnSource; threads 0 = as many as the batch pays for.
inline py::object checkBatch(const GridScene& scene, const py::array& states, bool returnSource,
                             unsigned threads) {
  long n = 0;
  const double* s = batchStates(states, n);
  py::array_t<bool> valid(n);
  py::array_t<std::uint8_t> source(returnSource ? n : 0);
  bool* v = valid.mutable_data();
  std::uint8_t* src = returnSource ? source.mutable_data() : nullptr;
  {
    py::gil_scoped_release release;  // `states` stays referenced by the caller's frame
    detail::parallelFor(
        n, [&](long begin, long end) { checkRows(scene, s, begin, end, v, src); },
        threadsFor(n, kBatchStatesPerThread, threads));
  }
  if (returnSource) return py::make_tuple(valid, source);
  return std::move(valid);
}

}  // namespace dmg::python
