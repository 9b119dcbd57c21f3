// Discretely actuated arms from Python: arm files (dmg/io/arm_file.hpp), workspace densities
// and reachable sets as `dmg workspace` computes them (dmg/arm/arm_workspace.hpp), and
// density-guided inverse kinematics as `dmg ik` does it (dmg/arm/arm_ik.hpp, ik_search.hpp).
//
// The options and defaults are the CLI's (src/cli/workspace_command.cpp, ik_command.cpp),
// under snake_case names and with the CLI's ranges. Two limits are this module's own, since
// a Python caller gets every result back as one array held in memory:
//  * kMaxArmGridSamples: a workspace grid (or the IK tails' grids together) of more samples
//    is refused before anything is allocated. The library itself allows 2^31 samples, which
//    is 8 GB per float field before the transform's padded frames; 2^26 is 17 times the
//    paper's largest grid (256²×60), and its arrays alone (the density and reach fields in
//    float32, the float64 copy, the bool array) are then 1.1 GB. `max_samples` raises it
//    for a caller who has the memory.
//  * kMaxIkSamples: samples per call of IkSampler.sample / search (the output holds n rows).
// Every computation releases the GIL; the objects are immutable, so several Python threads
// may use one IkSampler at once (DensityIkSampler's const members are thread-safe).
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "core/detail/output_file.hpp"  // checkCachePath: a cache path never replaces a user's file
#include "dmg/arm/arm_ik.hpp"
#include "dmg/arm/arm_workspace.hpp"
#include "dmg/arm/ik_search.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/core/number_list.hpp"  // PoseTolerance
#include "dmg/io/arm_file.hpp"

namespace dmg::python {
namespace {

constexpr double kMaxArmGridSamples = 67108864.0;  // 2^26, see above
constexpr long long kMaxIkSamples = 1000000;       // 10^6 rows; call again for more

/// An arm and where it came from (the IK tail cache is named after the file and the split).
struct PyArm {
  Arm arm;
  std::string source;
  std::vector<int> split;
};

std::string reprOf(double v) { return py::repr(py::float_(v)).cast<std::string>(); }

int orientationsOption(int n) {
  if (n < 0 || n > 100000)  // `dmg workspace/ik --orientations`
    throw py::value_error(
        "option 'orientations': expected N in [0, 100000] (0: the common stop "
        "count of revolute arms, else 10), got " +
        std::to_string(n));
  return n;
}

void requireSamples(double samples, double maxSamples, const std::string& what) {
  if (samples > maxSamples)
    throw py::value_error(
        what + " has " + std::to_string(static_cast<long long>(samples)) +
        " samples, more than max_samples = " + std::to_string(static_cast<long long>(maxSamples)) +
        " (choose a coarser cell or fewer orientations, or raise max_samples)");
}

double maxSamplesOption(double v) {
  return finiteIn("max_samples", v, 1, 2147483648.0, "a sample count");
}

/// (x, y, θ) with finite coordinates; θ wrapped into [−π, π) as `dmg ik --goal` does.
Pose2 goalOf(const std::array<double, 3>& g) {
  static const char* names[] = {"x", "y", "theta"};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(g[i]))
      throw py::value_error("goal: expected finite (x, y, theta), got " + std::string(names[i]) +
                            " = " + reprOf(g[i]));
  return {g[0], g[1], wrapAngleSo2(g[2])};
}

/// (position, orientation): two finite numbers >= 0 (parsePoseTolerance's rule).
PoseTolerance toleranceOf(const std::array<double, 2>& t) {
  if (!(std::isfinite(t[0]) && t[0] >= 0 && std::isfinite(t[1]) && t[1] >= 0))
    throw py::value_error(
        "tolerance: expected (position m, orientation rad), two finite numbers "
        ">= 0, got (" +
        reprOf(t[0]) + ", " + reprOf(t[1]) + ")");
  return {t[0], t[1]};
}

/// A Python int in [low, high]; any other int (even beyond 64 bits) is ValueError.
long long countOf(const py::int_& n, const char* name, long long low, long long high,
                  const char* what = "a sample count") {
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(n.ptr(), &overflow);
  if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (overflow || v < low || v > high)
    throw py::value_error(std::string(name) + ": expected " + what + " in [" + std::to_string(low) +
                          ", " + std::to_string(high) + "], got " +
                          py::repr(n).cast<std::string>());
  return v;
}

/// A Python int in [0, 2^64).
std::uint64_t seedOf(const py::int_& seed) {
  const unsigned long long v = PyLong_AsUnsignedLongLong(seed.ptr());
  if (v == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error("seed: expected an integer in [0, 2^64), got " +
                          py::repr(seed).cast<std::string>());
  }
  return v;
}

// ---- arms -----------------------------------------------------------------------------------

py::dict segmentDict(const ArmSegment& s) {
  py::dict d;
  d["type"] = s.typeName();
  d["modules"] = s.modules();
  d["states"] = s.statesPerModule();
  if (s.type() == ArmSegment::Type::BinaryVgt) {
    d["l_min"] = s.lMin(), d["l_max"] = s.lMax(), d["s"] = s.s();
  } else {
    d["stops"] = s.stops(), d["links"] = s.links();
  }
  return d;
}

/// Frames of configurations: (n, modules) integers → (n, 3) float64, θ in [−π, π).
py::array_t<double> forwardOf(const PyArm& a, const py::array& states) {
  const int m = a.arm.modules();
  if (states.ndim() != 2 || states.shape(1) != m)
    throw py::value_error("states: expected an integer array of shape (n, " + std::to_string(m) +
                          "), got shape " + shapeText(states));
  if (states.dtype().kind() != 'i' && states.dtype().kind() != 'u')
    throw py::value_error("states: expected an integer array, got dtype " +
                          py::str(states.dtype()).cast<std::string>());
  const auto s =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(states);
  const py::ssize_t n = states.shape(0);
  py::array_t<double> out({n, py::ssize_t{3}});
  const std::int64_t* in = s.data();
  double* o = out.mutable_data();
  std::vector<int> limits;
  for (const ArmSegment& seg : a.arm.segments)
    for (int k = 0; k < seg.modules(); ++k) limits.push_back(seg.statesPerModule());
  for (py::ssize_t r = 0; r < n; ++r)
    for (int k = 0; k < m; ++k) {
      const std::int64_t v = in[r * m + k];
      if (v < 0 || v >= limits[k])
        throw py::value_error("states[" + std::to_string(r) + ", " + std::to_string(k) +
                              "]: expected a state in [0, " + std::to_string(limits[k]) +
                              "), got " + std::to_string(v));
    }
  {
    py::gil_scoped_release release;
    std::vector<int> c(m);
    for (py::ssize_t r = 0; r < n; ++r) {
      for (int k = 0; k < m; ++k) c[k] = static_cast<int>(in[r * m + k]);
      const Pose2 f = a.arm.forward(c);
      o[3 * r] = f.x, o[3 * r + 1] = f.y, o[3 * r + 2] = wrapAngleSo2(f.theta);
    }
  }
  return out;
}

// ---- workspaces -----------------------------------------------------------------------------

struct PyWorkspace {
  GridSpec spec;
  py::array density, reach;
  std::string method, reachMode;
  std::size_t reachable = 0;
  double mass = 0, configurations = 0, dropped = 0, threshold = 0, noise = 0;
  double bruteForceSeconds = 0, convolutionSeconds = 0;
  int convolutions = 0;
};

PyWorkspace workspaceOf(const PyArm& a, const std::string& method, double cell, int orientations,
                        bool boundary, double padding, unsigned threads, bool progress,
                        double maxSamples) {
  if (method != "convolve" && method != "brute")
    throw py::value_error(
        "option 'method': expected 'convolve' (segments by brute force, the "
        "arm by convolution) or 'brute' (the whole arm), got '" +
        method + "'");
  cell = finiteIn("cell", cell, 0, 1e6, "a cell size in metres (0: the arm's reach / 62)");
  orientations = orientationsOption(orientations);
  ArmDensityOptions options;
  options.fourier.padding = finiteIn("padding", padding, 2, 16, "a padding factor");
  options.threads = threads;
  options.progress = progress;
  maxSamples = maxSamplesOption(maxSamples);
  const bool brute = method == "brute";
  PyWorkspace w;
  ArmWorkspace aw;
  w.spec = reachGrid(a.arm, cell, orientations);  // invalid_argument → ValueError
  if (brute) bruteForceArm(a.arm);                // refuses before the grid is allocated
  requireSamples(static_cast<double>(w.spec.size()), maxSamples,
                 "the workspace grid " + w.spec.describe());
  {
    py::gil_scoped_release release;
    aw = armWorkspace(a.arm, w.spec, brute ? WorkspaceMethod::Brute : WorkspaceMethod::Convolve,
                      boundary, options);
  }
  const std::vector<py::ssize_t> shape = {w.spec.orientations, w.spec.ny, w.spec.nx};
  py::array_t<double> density(shape);
  py::array_t<bool> reach(shape);
  {
    py::gil_scoped_release release;
    double* d = density.mutable_data();
    bool* r = reach.mutable_data();
    for (std::size_t i = 0; i < aw.density.size(); ++i) d[i] = aw.density.data()[i];
    for (std::size_t i = 0; i < aw.reach.size(); ++i) r[i] = aw.reach.data()[i] > 0;
  }
  w.density = readOnly(density);
  w.reach = readOnly(reach);
  w.method = method;
  w.reachMode = toString(aw.reachMode);
  w.reachable = aw.reachable;
  w.mass = aw.density.mass();
  w.configurations = static_cast<double>(aw.stats.configurations);
  w.dropped = static_cast<double>(aw.stats.dropped);
  w.convolutions = aw.stats.convolutions;
  w.threshold = aw.reachMode == ReachMode::Support ? 0.0 : options.boundaryThreshold;
  w.noise = aw.boundary.noise;
  w.bruteForceSeconds = aw.stats.bruteForceSeconds + aw.boundary.bruteForceSeconds;
  w.convolutionSeconds = aw.stats.convolutionSeconds + aw.boundary.convolutionSeconds;
  return w;
}

// ---- inverse kinematics ---------------------------------------------------------------------

struct PyIk {
  std::shared_ptr<const PyArm> arm;
  std::string cachePath;
  std::unique_ptr<DensityIkSampler> ik;
};

/// The tails' grids as DensityIkSampler makes them (arm_ik.cpp: one per tail i+1..s, each on
/// reachGrid(tail, cell, N) with N the whole arm's default), counted before they are allocated.
double tailSamples(const Arm& arm, double cell, int orientations) {
  if (orientations == 0) orientations = defaultOrientations(arm);
  double total = 0;
  for (std::size_t i = 1; i < arm.segments.size(); ++i) {
    Arm tail;
    tail.segments.assign(arm.segments.begin() + static_cast<std::ptrdiff_t>(i), arm.segments.end());
    total += static_cast<double>(reachGrid(tail, cell, orientations).size());
  }
  return total;
}

std::unique_ptr<PyIk> makeIk(std::shared_ptr<PyArm> arm, double cell, int orientations,
                             const py::object& cache, unsigned threads, bool progress,
                             double maxSamples) {
  auto p = std::make_unique<PyIk>();
  IkOptions o;
  o.cell = finiteIn("cell", cell, 0, 1e6, "a cell size in metres (0: each tail's reach / 62)");
  o.orientations = orientationsOption(orientations);
  o.threads = threads;
  o.progress = progress;
  if (cache.is_none() || (py::isinstance<py::bool_>(cache) && !cache.cast<bool>())) {
    o.cachePath.clear();
  } else if (py::isinstance<py::bool_>(cache)) {  // True: `dmg ik`'s default, beside the arm file
    o.cachePath = defaultTailCachePath(arm->source, o.cell, o.orientations, arm->split);
  } else if (py::isinstance<py::str>(cache) || py::hasattr(cache, "__fspath__")) {
    o.cachePath = py::module_::import("os").attr("fspath")(cache).cast<std::string>();
    if (o.cachePath.empty()) throw py::value_error("option 'cache': expected a file path, got ''");
  } else {
    throw py::type_error(
        "option 'cache': expected None or False (no cache), True (beside the arm "
        "file) or a path, got " +
        py::repr(cache).cast<std::string>());
  }
  requireSamples(tailSamples(arm->arm, o.cell, o.orientations), maxSamplesOption(maxSamples),
                 "the tail densities' grids");
  p->cachePath = o.cachePath;
  p->arm = std::move(arm);
  try {
    py::gil_scoped_release release;
    detail::checkCachePath(o.cachePath, detail::OutputKind::TailCache, "tail cache");
    p->ik = std::make_unique<DensityIkSampler>(p->arm->arm, o);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {  // checkCachePath: the path holds a user's file
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
  return p;
}

/// (states (k, modules) int32, frames (k, 3) float64, θ in [−π, π)).
py::tuple samplesArrays(const std::vector<IkSample>& s, int modules) {
  const auto k = static_cast<py::ssize_t>(s.size());
  py::array_t<std::int32_t> states({k, static_cast<py::ssize_t>(modules)});
  py::array_t<double> frames({k, py::ssize_t{3}});
  std::int32_t* st = states.mutable_data();
  double* fr = frames.mutable_data();
  for (py::ssize_t i = 0; i < k; ++i) {
    for (int j = 0; j < modules; ++j) st[i * modules + j] = s[i].states[j];
    fr[3 * i] = s[i].frame.x, fr[3 * i + 1] = s[i].frame.y;
    fr[3 * i + 2] = wrapAngleSo2(s[i].frame.theta);
  }
  return py::make_tuple(states, frames);
}

py::tuple ikSample(const PyIk& p, const std::array<double, 3>& goalIn, const py::int_& count,
                   const std::optional<std::array<double, 2>>& tolerance, const py::int_& seedIn) {
  const Pose2 goal = goalOf(goalIn);
  const long long n = countOf(count, "n", 1, kMaxIkSamples);
  const std::uint64_t seed = seedOf(seedIn);
  const std::optional<PoseTolerance> tol =
      tolerance ? std::optional<PoseTolerance>(toleranceOf(*tolerance)) : std::nullopt;
  std::vector<IkSample> kept;
  {
    py::gil_scoped_release release;
    std::mt19937_64 rng(seed);  // as searchIk: one generator for the run
    for (long long i = 0; i < n; ++i) {
      IkSample s = p.ik->sample(goal, rng);
      if (!tol || (s.positionError <= tol->position && s.orientationError <= tol->orientation))
        kept.push_back(std::move(s));
    }
  }
  return samplesArrays(kept, p.arm->arm.modules());
}

py::tuple ikSearch(const PyIk& p, const std::array<double, 3>& goalIn, const py::int_& count,
                   const py::int_& topIn, const py::int_& seedIn) {
  const Pose2 goal = goalOf(goalIn);
  const long long samples = countOf(count, "samples", 0, kMaxIkSamples);  // 0: the beam alone
  const int top = static_cast<int>(countOf(topIn, "top", 1, 100000, "a count"));  // dmg ik --top
  const std::uint64_t seed = seedOf(seedIn);
  IkSearch found;
  {
    py::gil_scoped_release release;
    found = searchIk(*p.ik, goal, static_cast<int>(samples), top, seed);
  }
  return samplesArrays(found.results, p.arm->arm.modules());
}

}  // namespace

void bindArms(py::module_& m) {
  using ArmPtr = std::shared_ptr<PyArm>;  // never modified after load_arm
  py::class_<PyArm, ArmPtr>(m, "Arm", "A discretely actuated planar arm (immutable)")
      .def_property_readonly("name", [](const PyArm& a) { return a.arm.name; })
      .def_property_readonly("source", [](const PyArm& a) { return a.source; })
      .def_property_readonly(
          "split", [](const PyArm& a) { return a.split; },
          "The split given to load_arm ([] = the file's own)")
      .def_property_readonly("modules", [](const PyArm& a) { return a.arm.modules(); })
      .def_property_readonly(
          "configurations",
          [](const PyArm& a) { return static_cast<double>(a.arm.configurationCount()); },
          "K^m over the segments (a float: 8^72 does not fit 64 bits)")
      .def_property_readonly(
          "reach", [](const PyArm& a) { return a.arm.reach(); },
          "A bound on the distance of any end frame from the base (m)")
      .def_property_readonly(
          "segments",
          [](const PyArm& a) {
            py::list l;
            for (const ArmSegment& s : a.arm.segments) l.append(segmentDict(s));
            return l;
          },
          "Base first: dicts of type, modules, states and the parameters")
      .def("forward", &forwardOf, py::arg("states"),
           "End frames (n, 3) float64 (x, y, theta in [-pi, pi)) of configurations (n, modules),\n"
           "one state per module, base first")
      .def("__repr__", [](const PyArm& a) { return "<dmg.Arm " + a.arm.describe() + ">"; });

  m.def(
      "load_arm",
      [](const std::string& path, std::optional<std::vector<int>> split) {
        auto a = std::make_shared<PyArm>();
        a->source = path;
        a->split = split.value_or(std::vector<int>{});
        a->arm = readingFile(path, [&] { return loadArm(path, a->split); });
        return a;
      },
      py::arg("path"), py::arg("split") = py::none(),
      "An arm file (YAML, include/dmg/io/arm_file.hpp); split: module counts of the segments,\n"
      "base first, replacing the file's (dmg --split)");

  py::class_<PyWorkspace>(m, "ArmWorkspace", "An arm's workspace density and reachable set")
      .def_readonly("spec", &PyWorkspace::spec)
      .def_readonly("density", &PyWorkspace::density,
                    "float64 (N, ny, nx), read-only: configurations per unit volume of SE(2); "
                    "density[j, iy, ix] is the bin of (origin + cell*(ix, iy), 2*pi*j/N)")
      .def_readonly("reach", &PyWorkspace::reach,
                    "bool (N, ny, nx), read-only: the samples the arm reaches (reach_mode)")
      .def_readonly("method", &PyWorkspace::method)
      .def_readonly("reach_mode", &PyWorkspace::reachMode,
                    "'support' (brute), 'boundary' (convolve, boundary=True) or 'threshold'")
      .def_readonly("reachable", &PyWorkspace::reachable, "samples of reach set")
      .def_readonly("mass", &PyWorkspace::mass, "sum(density) * cell^2 * 2*pi/N")
      .def_readonly("configurations", &PyWorkspace::configurations)
      .def_readonly("dropped", &PyWorkspace::dropped)
      .def_readonly("convolutions", &PyWorkspace::convolutions)
      .def_readonly("threshold", &PyWorkspace::threshold,
                    "the reach threshold as a fraction of the maximum (0 for support)")
      .def_readonly("noise", &PyWorkspace::noise,
                    "boundary mode: max over convolutions of -min/max")
      .def_readonly("brute_force_seconds", &PyWorkspace::bruteForceSeconds)
      .def_readonly("convolution_seconds", &PyWorkspace::convolutionSeconds)
      .def_property_readonly("cell_volume",
                             [](const PyWorkspace& w) { return w.spec.cellVolume(); })
      .def_property_readonly(
          "extent",
          [](const PyWorkspace& w) {
            const GridSpec& g = w.spec;
            const double h = g.cell / 2;
            return py::make_tuple(g.x(0) - h, g.x(g.nx - 1) + h, g.y(0) - h, g.y(g.ny - 1) + h);
          },
          "(left, right, bottom, top) of the cells' boxes: imshow(..., origin='lower', extent=)")
      .def("__repr__", [](const PyWorkspace& w) {
        return "<dmg.ArmWorkspace " + w.method + " on " + w.spec.describe() + ", " +
               std::to_string(w.reachable) + " reachable samples (" + w.reachMode + ")>";
      });

  m.def("arm_workspace", &workspaceOf, py::arg("arm"), py::kw_only(),
        py::arg("method") = "convolve", py::arg("cell") = 0.0, py::arg("orientations") = 0,
        py::arg("boundary") = false, py::arg("padding") = 2.0, py::arg("threads") = 0u,
        py::arg("progress") = true, py::arg("max_samples") = kMaxArmGridSamples,
        "The workspace density and reachable set of `dmg workspace` (arm_workspace.hpp):\n"
        "  method: 'convolve' (segments by brute force, the arm by convolution on G_N) or\n"
        "          'brute' (the whole arm by brute force: exact, at most 2^32 configurations)\n"
        "  cell: metres, 0 = the arm's reach / 62; orientations: N, 0 = the common stop count\n"
        "        of revolute arms, else 10 (reachGrid: centred on the base, nx = ny odd)\n"
        "  boundary: convolve only, the reachable set by the paper's boundary mode (else the\n"
        "            density above 5e-3 of its maximum; brute gives the exact support)\n"
        "  padding: the FFT frame's zero-padding factor in [2, 16]; threads: 0 = all\n"
        "  progress: a bar on stderr when it is a terminal\n"
        "  max_samples: refuse a grid of more samples (this module's limit, default 2^26)\n"
        "Arrays are (N, ny, nx): axis 0 the orientation j (theta = 2*pi*j/N), axis 1 y, axis 2 x.");

  py::class_<PyIk>(
      m, "IkSampler",
      "Density-guided inverse kinematics (`dmg ik`, arm_ik.hpp): the tails' densities\n"
      "are computed (or loaded from the cache) once; thread-safe")
      .def(py::init(&makeIk), py::arg("arm"), py::kw_only(), py::arg("cell") = 0.0,
           py::arg("orientations") = 0, py::arg("cache") = py::none(), py::arg("threads") = 0u,
           py::arg("progress") = true, py::arg("max_samples") = kMaxArmGridSamples,
           "cell, orientations: the tails' grid (0: each tail's reach / 62; the common stop count\n"
           "of revolute arms, else 10); cache: None/False = none, True = dmg ik's file beside the\n"
           "arm file, or a path (a stale or corrupt cache is rebuilt; a file of another kind is\n"
           "refused with OSError); max_samples: refuse tails' grids of more samples in all")
      .def("sample", &ikSample, py::arg("goal"), py::arg("n"), py::arg("tolerance") = py::none(),
           py::arg("seed") = py::int_(1),
           "n density-guided samples at goal (x, y, theta), n in [1, 10^6], drawn with one\n"
           "generator seeded with seed; with tolerance (position m, orientation rad) only those\n"
           "within it, in the order drawn. Returns (states int32 (k, modules), frames float64\n"
           "(k, 3), theta in [-pi, pi))")
      .def("search", &ikSearch, py::arg("goal"), py::arg("samples") = py::int_(100),
           py::arg("top") = py::int_(5), py::arg("seed") = py::int_(1),
           "dmg ik's answer: `samples` guided samples and the beam search best(top), ranked by\n"
           "position + orientation_weight * orientation error, duplicates dropped, the first top:\n"
           "(states (k, modules) int32, frames (k, 3) float64), best first")
      .def(
          "reachable",
          [](const PyIk& p, const std::array<double, 3>& goal, const std::array<double, 2>& tol) {
            const Pose2 g = goalOf(goal);
            const PoseTolerance t = toleranceOf(tol);
            py::gil_scoped_release release;
            return p.ik->reachable(g, t.position, t.orientation);
          },
          py::arg("goal"), py::arg("tolerance") = std::array<double, 2>{0.05, 0.1},
          "False when no configuration comes within tolerance (dmg ik's exit code 3)")
      .def_property_readonly("arm",
                             [](const PyIk& p) { return std::const_pointer_cast<PyArm>(p.arm); })
      .def_property_readonly("orientation_weight",
                             [](const PyIk& p) { return p.ik->orientationWeight(); })
      .def_property_readonly("cache_path", [](const PyIk& p) { return p.cachePath; })
      .def_property_readonly("loaded_from_cache",
                             [](const PyIk& p) { return p.ik->loadedFromCache(); })
      .def_property_readonly(
          "cache_status", [](const PyIk& p) { return p.ik->cacheStatus(); },
          "'' or why the cache was not used or not written")
      .def_property_readonly("tail_seconds", [](const PyIk& p) { return p.ik->tailSeconds(); });
}

}  // namespace dmg::python
