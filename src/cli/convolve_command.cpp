// dmg convolve A.npy B.npy --cell H -o C.npy: f_A * f_B on G_N (DESIGN.md §2 measure).
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "cli_support.hpp"
#include "commands.hpp"
#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"
#include "dmg/io/npy.hpp"

namespace dmg::cli {
namespace {

struct ConvolveArgs {
  std::string a, b, out;
  double cell = 0;
  double padding = 2.0;
  int nphi = 0;
  std::string method = "dmg";
  std::string precision = "float";
  bool json = false;
};

template <class T>
Field<T> convolveWith(const ConvolveArgs& args, const Field<T>& fa, const Field<T>& fb,
                      nlohmann::json& summary) {
  if (args.method == "direct") return convolveDirect(fa, fb);
  if (args.method == "rotate") return convolveRotate(fa, fb, args.padding);
  FourierOptions options;
  options.padding = args.padding;
  options.nphi = args.nphi;
  const DmgFourier<T> transform(fa.spec(), options);
  summary["nphi"] = transform.nphi();
  summary["radii"] = transform.radii();
  summary["frame"] = {transform.paddedNx(), transform.paddedNy()};
  return transform.convolve(fa, fb);
}

template <class T>
int runConvolve(const ConvolveArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const Field<T> fa = readFieldNpy<T>(args.a, args.cell);
  const Field<T> fb = readFieldNpy<T>(args.b, args.cell);
  const GridSpec& g = fa.spec();
  if (g != fb.spec())
    throw std::invalid_argument(args.b + ": expected the shape of " + args.a + " (" +
                                std::to_string(g.orientations) + ", " + std::to_string(g.ny) +
                                ", " + std::to_string(g.nx) + "), got (" +
                                std::to_string(fb.spec().orientations) + ", " +
                                std::to_string(fb.spec().ny) + ", " + std::to_string(fb.spec().nx) +
                                ")");
  nlohmann::json summary;
  const auto computeStart = std::chrono::steady_clock::now();
  const Field<T> result = convolveWith(args, fa, fb, summary);
  const auto computeEnd = std::chrono::steady_clock::now();
  writeFieldNpy(args.out, result);
  const double seconds = std::chrono::duration<double>(computeEnd - computeStart).count();
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["command"] = "convolve";
  summary["method"] = args.method;
  summary["precision"] = args.precision;
  summary["grid"] = {{"nx", g.nx}, {"ny", g.ny}, {"orientations", g.orientations},
                     {"cell", g.cell}, {"origin", {g.originX, g.originY}}};
  summary["padding"] = args.padding;
  summary["mass"] = {{"a", fa.mass()}, {"b", fb.mass()}, {"result", result.mass()}};
  summary["seconds"] = seconds;
  summary["total_seconds"] = total;
  summary["output"] = args.out;
  if (args.json) {
    std::cout << summary.dump() << "\n";
  } else {
    std::cout << "convolved " << args.a << " * " << args.b << " on " << g.describe() << " with "
              << args.method << " in " << seconds << " s -> " << args.out << "\n"
              << "mass: " << fa.mass() << " * " << fb.mass() << " = " << fa.mass() * fb.mass()
              << ", result " << result.mass() << "\n";
  }
  return 0;
}

}  // namespace

void addConvolveCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ConvolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convolve",
      "Convolve two functions on G_N stored as .npy arrays of shape (N, ny, nx); both inputs\n"
      "and the output share one grid whose cell (nx/2, ny/2) is the origin. The measure is\n"
      "dx dy dθ, so mass(A*B) = mass(A)·mass(B); the paper's eq. (13) is this divided by (2π)².");
  cmd->add_option("a", args->a, "first factor (applied at the base: A * B)")->required();
  cmd->add_option("b", args->b, "second factor")->required();
  cmd->add_option("--cell", args->cell, "cell size h in metres")
      ->required()
      ->check(finiteIn(0, 1e6, true, "a finite cell size in metres, > 0 and <= 1e6"));
  cmd->add_option("-o,--output", args->out, "output .npy (float32, or float64 with --double)")
      ->required();
  cmd->add_option("--pad", args->padding, "zero-padding factor of the FFT frame (>= 1)")
      ->capture_default_str()
      ->check(finiteIn(1, 16, false, "a padding factor from 1 to 16"));
  cmd->add_option("--nphi", args->nphi, "polar angles per rotation segment (0: automatic)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--method", args->method, "dmg (paper), rotate (Kavraki), direct (sum)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dmg", "rotate", "direct"}));
  cmd->add_flag_function(
      "--double", [args](std::int64_t) { args->precision = "double"; },
      "compute and write in double precision");
  cmd->add_flag("--json", args->json, "print a one-line JSON summary");
  cmd->callback([args, &action] {
    action = [args] {
      return args->precision == "double" ? runConvolve<double>(*args) : runConvolve<float>(*args);
    };
  });
}

}  // namespace dmg::cli
