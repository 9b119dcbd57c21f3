// libFuzzer harness: arm YAML (src/io/arm_file.cpp) through the public loadArm. An accepted arm
// must have a finite reach and finite frames in its all-zero configuration, since the
// densities, IK and planning all start from those.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/io/arm_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const std::string path = ScratchDir::get().write("input.yaml", data, size);
  expectRefusalOrSuccess([&] {
    const dmg::Arm arm = dmg::loadArm(path);
    expect(std::isfinite(arm.reach()), "loadArm: reach is finite");
    // Stay bounded: an accepted arm may have up to millions of modules in principle.
    if (arm.modules() > 100000) return;
    const std::vector<int> zero(static_cast<std::size_t>(arm.modules()), 0);
    for (const dmg::Pose2& f : arm.frames(zero))
      expect(std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.theta),
             "loadArm: frames of the zero configuration are finite");
  });
  return 0;
}
