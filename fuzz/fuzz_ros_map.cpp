// libFuzzer harness: ROS map_server YAML (src/io/ros_map.cpp) through the public loadWorld, with
// small fixed images beside it (map.pgm, map.ppm, map.png) for the YAML to name.
#include <cstddef>
#include <cstdint>

#include "dmg/io/world.hpp"
#include "fixtures.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  writeMapImages();
  const std::string path = ScratchDir::get().write("input.yaml", data, size);
  loadMapBothWays(path, "loadWorld (ROS map): obstacle vertices are finite",
                  "loadWorld (ROS map): extent is a finite box");
  return 0;
}
