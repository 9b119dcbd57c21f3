// libFuzzer harness: robot YAML (src/io/robot_file.cpp) through the public loadRobot.
#include <cstddef>
#include <cstdint>

#include "dmg/io/world.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const std::string path = ScratchDir::get().write("input.yaml", data, size);
  expectRefusalOrSuccess([&] {
    const dmg::Robot r = dmg::loadRobot(path);
    expectFinite(r.shape, "loadRobot: body vertices are finite");
  });
  return 0;
}
