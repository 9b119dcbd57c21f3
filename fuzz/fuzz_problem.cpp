// libFuzzer harness: OMPL.app problem files .cfg (src/io/problem_file.cpp) through the public
// loadProblem, with a small robot (robot.yaml) and world (world.yaml) beside it to name.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dmg/io/world.hpp"
#include "fixtures.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const ScratchDir& dir = ScratchDir::get();
  static const bool fixtures = [&] {
    dir.write("robot.yaml", robotFixture());
    dir.write("world.yaml", worldFixture());
    return true;
  }();
  (void)fixtures;
  const std::string path = dir.write("input.cfg", data, size);
  expectRefusalOrSuccess([&] {
    const dmg::Problem p = dmg::loadProblem(path);
    expectFinite(p.bounds, "loadProblem: volume is a finite box");
    for (const dmg::Pose2& s : {p.start, p.goal})
      expect(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta),
             "loadProblem: start and goal are finite");
    expect(std::isfinite(p.timeLimit), "loadProblem: time limit is finite");
  });
  return 0;
}
