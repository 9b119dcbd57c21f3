// Demo: the workspace density of a discretely actuated arm as a convolution on G_N.
// Each segment's density comes from brute force (all K^m configurations); the whole arm's is
// their convolution W₁ * W₂ by the Fourier transform on the discrete motion group (paper
// §4.2, Figs. 5–6). Writes PNG slices (linear grey scale, one tile per orientation) and the density
// as .npy.
//
//   dmg_convolve_demo [--arm maps/arms/vgt12.yaml] [--cell H] [--orientations N] [--out DIR]
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/transform/fourier.hpp"

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void writeSlices(const dmg::Field<float>& f, const std::string& path) {
  std::vector<dmg::RgbImage> tiles;
  for (int j = 0; j < f.spec().orientations; ++j)
    tiles.push_back(dmg::sliceImage(f, j, dmg::GreyScale::Linear, 0, f.spec().nx < 200 ? 2 : 1));
  dmg::writePng(path, dmg::tileImages(tiles, 5));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Workspace density of a discretely actuated arm by convolution on G_N"};
  std::string armPath = std::string(DMG_SOURCE_DIR) + "/maps/arms/vgt12.yaml";
  std::string outDir = "demo-out";
  double cell = 0;
  int orientations = 0;
  app.add_option("--arm", armPath, "arm YAML (schema: include/dmg/io/arm_file.hpp)")
      ->capture_default_str();
  app.add_option("--cell", cell, "cell size in metres (0: reach/62)");
  app.add_option("--orientations", orientations, "N (0: the arm's stop count, or 10)");
  app.add_option("--out", outDir, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const dmg::Arm arm = dmg::loadArm(armPath);
    if (arm.segments.size() < 2)
      throw std::runtime_error(armPath + ": expected a split into 2+ segments");
    const dmg::GridSpec grid = dmg::reachGrid(arm, cell, orientations);
    std::cout << "arm: " << arm.describe() << "\ngrid: " << grid.describe() << "\n";
    std::filesystem::create_directories(outDir);

    auto start = std::chrono::steady_clock::now();
    std::vector<dmg::Field<float>> segments;
    for (const auto& segment : arm.segments)
      segments.push_back(dmg::bruteForceDensity<float>(segment, grid));
    std::cout << "brute force of " << segments.size() << " segments: " << secondsSince(start)
              << " s\n";

    start = std::chrono::steady_clock::now();
    const dmg::DmgFourier<float> transform(grid);
    dmg::Field<float> whole = segments.front();
    for (std::size_t i = 1; i < segments.size(); ++i)
      whole = transform.convolve(whole, segments[i]);
    std::cout << "DMG convolution: " << secondsSince(start) << " s (frame " << transform.paddedNx()
              << "², N_phi " << transform.nphi() << ", " << transform.radii() << " radii)\n";

    const double expected = static_cast<double>(arm.configurationCount());
    std::cout << "mass of the arm's density: " << whole.mass() << " (configurations: " << expected
              << ", ratio " << whole.mass() / expected << ")\n";
    writeSlices(segments.front(), outDir + "/segment_density.png");
    writeSlices(whole, outDir + "/arm_density.png");
    dmg::writeFieldNpy(outDir + "/arm_density.npy", whole);
    std::cout << "wrote " << outDir << "/segment_density.png, arm_density.png, arm_density.npy\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dmg_convolve_demo: " << e.what() << "\n";
    return 1;
  }
}
