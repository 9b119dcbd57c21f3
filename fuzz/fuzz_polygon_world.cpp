// libFuzzer harness: polygon world YAML (src/io/polygon_world.cpp) through the public loadWorld.
#include <cstddef>
#include <cstdint>

#include "dmg/io/world.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const std::string path = ScratchDir::get().write("input.yaml", data, size);
  expectRefusalOrSuccess([&] {
    const dmg::World w = dmg::loadWorld(path);
    expectFinite(w.obstacles, "loadWorld (polygons): obstacle vertices are finite");
    expectFinite(w.extent, "loadWorld (polygons): extent is a finite box");
  });
  return 0;
}
