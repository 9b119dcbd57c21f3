// The picture of a plan (planPicture, dmg/io/plan_pictures.hpp) on the bundled maze at 900 px,
// and its fills (WorldCanvas::fill, dmg/io/world_image.hpp) against the whole-frame fill that
// WorldCanvas used before: rasterize the coverage of the whole frame and blend every pixel,
// kept here as the baseline. Both draw the same picture (obstacles, then the robot at the
// poses planPicture picks, then start and goal) in one process; the pictures are compared byte
// for byte, so a fill that differs from the baseline fails the run.
//   bench_plan_picture [--quick] [--png PATH]
// --quick: one timed run each (the ctest smoke run). --png: also write planPicture's picture
// there, and time that.
// The path is a fixed serpentine through the maze (no planner, so every run draws the same).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/io/world.hpp"
#include "dmg/io/world_image.hpp"
#include "support/maze_path.hpp"
#include "support/reference_canvas.hpp"

namespace {

using namespace dmg;
using Rgb = std::array<std::uint8_t, 3>;

using test::mazePath;

/// The baseline: WorldCanvas's frame and its former whole-frame fill.
using WholeFrameCanvas = test::ReferenceCanvas;

/// The fills of planPicture (everything but the red path line) on canvas `c`.
template <class Canvas>
int drawFills(Canvas& c, const Problem& p, const std::vector<Pose2>& dense, double pixelSize) {
  c.fill(p.world.obstacles, {40, 70, 200}, 1.0);
  const double spacing = std::max(maxRadius(p.robot.shape), pixelSize);
  double travelled = spacing;
  int robots = 0;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (i > 0) travelled += std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y);
    if (travelled >= spacing || i + 1 == dense.size()) {
      c.fill(transformed(p.robot.shape, dense[i]), {250, 160, 30}, 0.45);
      travelled = 0;
      ++robots;
    }
  }
  c.fill(transformed(p.robot.shape, p.start), {30, 170, 60}, 0.9);
  c.fill(transformed(p.robot.shape, p.goal), {220, 30, 30}, 0.9);
  return robots + 3;
}

template <class F>
double medianSeconds(int runs, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) t.push_back(bench::seconds(f));
  return bench::median(t);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string png;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--png") == 0 && i + 1 < argc) {
      png = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_plan_picture [--quick] [--png PATH]\n");
      return 2;
    }
  }
  const int runs = quick ? 1 : 7, maxPixels = 900;
  const Problem p = loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/worlds/maze.cfg");
  const std::vector<Pose2> dense = mazePath();

  RgbImage picture;
  const double tPicture = medianSeconds(runs, [&] { picture = planPicture(p, dense, maxPixels); });
  // What `dmg plan --png` pays on top of the picture: the PNG encoder (png_image.hpp).
  const double tPng = png.empty() ? 0 : medianSeconds(runs, [&] { writePng(png, picture); });

  int fills = 0;
  RgbImage viaCanvas, viaBaseline;
  const double tCanvas = medianSeconds(runs, [&] {
    WorldCanvas c(p.bounds, maxPixels);
    fills = drawFills(c, p, dense, c.pixelSize());
    viaCanvas = c.image();
  });
  const double tBaseline = medianSeconds(runs, [&] {
    WholeFrameCanvas c(p.bounds, maxPixels);
    drawFills(c, p, dense, c.frame.cell);
    viaBaseline = c.image;
  });

  std::printf("maze (maps/worlds/maze.cfg), %d x %d px, %zu path poses, %d fills, median of %d\n",
              picture.width, picture.height, dense.size(), fills, runs);
  std::printf("%-44s %12s\n", "step", "time");
  std::printf("%-44s %12s\n", "planPicture (fills + path line)", bench::fmtTime(tPicture).c_str());
  if (!png.empty())
    std::printf("%-44s %12s\n", "writePng of the picture", bench::fmtTime(tPng).c_str());
  std::printf("%-44s %12s\n", "fills, WorldCanvas::fill", bench::fmtTime(tCanvas).c_str());
  std::printf("%-44s %12s\n", "fills, whole-frame fill (baseline)",
              bench::fmtTime(tBaseline).c_str());
  std::printf("%-44s %12.1f\n", "ratio baseline / WorldCanvas::fill", tBaseline / tCanvas);
  if (viaCanvas.width != viaBaseline.width || viaCanvas.height != viaBaseline.height ||
      viaCanvas.rgb != viaBaseline.rgb) {
    std::fprintf(stderr, "FAIL: WorldCanvas::fill's picture differs from the whole-frame fill's\n");
    return 1;
  }
  std::printf("pictures identical byte for byte: yes\n");
  return 0;
}
