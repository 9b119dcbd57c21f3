// dmg convolve A.npy B.npy --cell H -o C.npy: f_A * f_B on G_N (DESIGN.md §2 measure).

#include "cli_support.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/transform/convolution.hpp"

namespace dmg::cli {
namespace {

struct ConvolveArgs {
  std::string a, b, out, method = "auto", precision = "float";
  double cell = 0;
  FourierOptions fourier;  // padding and nphi from the command line
  bool json = false;
};

std::string shapeText(const GridSpec& g) {
  return "(" + std::to_string(g.orientations) + ", " + std::to_string(g.ny) + ", " +
         std::to_string(g.nx) + ")";
}

template <class T>
int runConvolve(const ConvolveArgs& a) {
  const auto start = Clock::now();
  readsFile(a.a);
  readsFile(a.b);
  checkWritable(a.out, OutputKind::Npy, "output");
  const Field<T> fa = readFieldNpy<T>(a.a, a.cell), fb = readFieldNpy<T>(a.b, a.cell);
  const GridSpec& g = fa.spec();
  if (g != fb.spec())
    throw std::invalid_argument(a.b + ": expected the shape of " + a.a + " " + shapeText(g) +
                                ", got " + shapeText(fb.spec()));
  const auto computeStart = Clock::now();
  ConvolutionInfo info;
  const Field<T> result = convolve(fa, fb, parseConvolutionMethod(a.method), a.fourier, &info);
  const double seconds = secondsSince(computeStart);
  writeFieldNpy(a.out, result);
  const std::string method = toString(info.method);
  // Say what ran and why when the size chose it.
  const std::string how =
      a.method == "auto"
          ? method + " (auto: " + (method == "dmg" ? "nx·ny·N² > 64²·10²" : "nx·ny·N² <= 64²·10²") +
                ")"
          : method;
  nlohmann::json s = {{"command", "convolve"},
                      {"method", method},
                      {"requested_method", a.method},
                      {"precision", a.precision},
                      {"padding", a.fourier.padding},
                      {"grid",
                       {{"nx", g.nx},
                        {"ny", g.ny},
                        {"orientations", g.orientations},
                        {"cell", g.cell},
                        {"origin", {g.originX, g.originY}}}},
                      {"mass", {{"a", fa.mass()}, {"b", fb.mass()}, {"result", result.mass()}}},
                      {"seconds", seconds},
                      {"total_seconds", secondsSince(start)},
                      {"output", a.out}};
  if (info.method == ConvolutionMethod::Dmg)
    s.update({{"nphi", info.nphi},
              {"radii", info.radii},
              {"frame", {info.paddedNx, info.paddedNy}},
              {"products", info.products}});
  if (a.json) return printJson(s);
  std::cout << "convolved " << a.a << " * " << a.b << " on " << g.describe() << " with " << how
            << " in " << seconds << " s -> " << a.out << "\nmass: " << fa.mass() << " * "
            << fb.mass() << " = " << fa.mass() * fb.mass() << ", result " << result.mass() << "\n";
  return 0;
}

}  // namespace

void addConvolveCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<ConvolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convolve",
      "Convolve two functions on G_N stored as .npy arrays of shape (N, ny, nx); both inputs\n"
      "and the output share one grid whose cell (nx/2, ny/2) is the origin. The measure is\n"
      "dx dy dθ, so mass(A*B) = mass(A)·mass(B); the paper's eq. (13) is this divided by (2π)².");
  cmd->add_option("a", a->a, "first factor (applied at the base: A * B)")->required();
  cmd->add_option("b", a->b, "second factor")->required();
  cmd->add_option("--cell", a->cell, "cell size h in metres")
      ->required()
      ->check(finiteIn(0, 1e6, true, "a cell size in metres"));
  cmd->add_option("-o,--output", a->out, "output .npy (float32, or float64 with --double)")
      ->required();
  cmd->add_option("--pad", a->fourier.padding, "zero-padding factor of the FFT frame (>= 1)")
      ->capture_default_str()
      ->check(finiteIn(1, 16, false, "a padding factor"));
  cmd->add_option("--nphi", a->fourier.nphi, "polar angles per rotation segment (0: automatic)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option(
         "--method", a->method,
         "auto (dmg from 64x64x10 up, else rotate), dmg (paper), rotate (Kavraki), direct (sum)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "dmg", "rotate", "direct"}));
  cmd->add_flag_function(
      "--double", [a](std::int64_t) { a->precision = "double"; },
      "compute and write in double precision");
  cmd->add_flag("--json", a->json, "print a one-line JSON summary");
  addForceFlag(cmd);
  cmd->callback([a, &action] {
    action = [a] {
      return a->precision == "double" ? runConvolve<double>(*a) : runConvolve<float>(*a);
    };
  });
}

}  // namespace dmg::cli
