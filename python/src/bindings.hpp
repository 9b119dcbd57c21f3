// The pieces of the dmg Python module (module.cpp ties them together) and what they share:
// how the library's errors become Python's.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include "dmg/core/planning_limits.hpp"  // detail::limitText

namespace dmg::python {

namespace py = pybind11;

void bindScenes(py::module_& m);
void bindGrids(py::module_& m);
void bindChecks(py::module_& m);
void bindPlanning(py::module_& m);
void bindLive(py::module_& m);
void bindArms(py::module_& m);

/// Calls f() for a function that reads `path` and maps its errors, keeping the library's
/// message (which names the file and what was wrong):
///   the file does not exist          → FileNotFoundError (an OSError)
///   any other std::runtime_error     → ValueError (the file is there but its content is bad)
///   std::invalid_argument            → ValueError (pybind11's own translation)
/// The GIL is released while f runs: f must not touch Python objects.
template <class F>
auto readingFile(const std::string& path, F&& f) {
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    std::error_code ec;
    PyErr_SetString(std::filesystem::exists(path, ec) ? PyExc_ValueError : PyExc_FileNotFoundError,
                    e.what());
    throw py::error_already_set();
  }
}

/// Calls f() for a function that writes a file: std::runtime_error → OSError.
template <class F>
void writingFile(F&& f) {
  try {
    py::gil_scoped_release release;
    f();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

/// Throws ValueError unless `a` is C-contiguous: no argument is copied behind the caller's
/// back (the message says how to make the copy).
inline void requireContiguous(const py::array& a, const char* what) {
  if (!(a.flags() & py::array::c_style))
    throw py::value_error(std::string(what) +
                          ": expected a C-contiguous array (pass numpy.ascontiguousarray(a))");
}

/// A finite number in [low, high], or ValueError naming the option and the range, the ranges
/// written as the CLI's messages write them (detail::limitText: "[0, 1e6]").
inline double finiteIn(const char* name, double v, double low, double high, const char* what) {
  if (!(std::isfinite(v) && v >= low && v <= high))
    throw py::value_error("option '" + std::string(name) + "': expected " + what + " in [" +
                          detail::limitText(low) + ", " + detail::limitText(high) + "], got " +
                          py::repr(py::float_(v)).cast<std::string>());
  return v;
}

/// "(3, 4)" for messages.
inline std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// A read-only NumPy array.
inline py::array readOnly(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

}  // namespace dmg::python
