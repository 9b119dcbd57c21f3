// libFuzzer harness: COLLADA meshes .dae (src/io/collada_mesh.cpp, Assimp inside) through the
// public loadWorld and loadRobot, the two ways a user reaches the outlines, and through
// loadColladaTriangles, the 3-D triangles of OMPL.app's mesh check. Which one runs is decided
// by the input's length, so one input always takes the same path.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dmg/io/world.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const std::string path = ScratchDir::get().write("input.dae", data, size);
  expectRefusalOrSuccess([&] {
    if (size % 3 == 0) {
      const dmg::World w = dmg::loadWorld(path);
      expectFinite(w.obstacles, "loadWorld (COLLADA): outline vertices are finite");
    } else if (size % 3 == 1) {
      const dmg::Robot r = dmg::loadRobot(path);
      expectFinite(r.shape, "loadRobot (COLLADA): outline vertices are finite");
    } else {
      const dmg::TriangleMesh m = dmg::loadColladaTriangles(path);
      for (const auto& v : m.vertices)
        expect(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]),
               "loadColladaTriangles: vertices are finite");
      for (const auto& t : m.triangles)
        expect(t[0] < m.vertices.size() && t[1] < m.vertices.size() && t[2] < m.vertices.size(),
               "loadColladaTriangles: triangle indices name vertices");
    }
  });
  return 0;
}
