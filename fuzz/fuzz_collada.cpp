// libFuzzer harness: COLLADA meshes .dae (src/io/collada_mesh.cpp, Assimp inside) through the
// public loadWorld and loadRobot, the two ways a user reaches them. Which of the two runs is
// decided by the input's length, so one input always takes the same path.
#include <cstddef>
#include <cstdint>

#include "dmg/io/world.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const std::string path = ScratchDir::get().write("input.dae", data, size);
  expectRefusalOrSuccess([&] {
    if (size % 2 == 0) {
      const dmg::World w = dmg::loadWorld(path);
      expectFinite(w.obstacles, "loadWorld (COLLADA): outline vertices are finite");
    } else {
      const dmg::Robot r = dmg::loadRobot(path);
      expectFinite(r.shape, "loadRobot (COLLADA): outline vertices are finite");
    }
  });
  return 0;
}
