// The meshes OMPL.app collides for a problem (omplapp_meshes.hpp).
#include "dmg/io/omplapp_meshes.hpp"

#include "dmg/io/world.hpp"
#include "io/detail/world_detail.hpp"

namespace dmg {

ProblemMeshes omplAppMeshes(const Problem& problem) {
  ProblemMeshes m;
  m.worldFromCollada = detail::extensionOf(problem.world.source) == "dae";
  m.robotFromCollada = detail::extensionOf(problem.robot.source) == "dae";
  m.world = m.worldFromCollada ? loadColladaTriangles(problem.world.source)
                               : extrude(problem.world.obstacles, 0.0, 1.0, true);
  if (m.robotFromCollada) {
    m.robot = loadColladaTriangles(problem.robot.source);
    double sx = 0, sy = 0;
    for (const auto& v : m.robot.vertices) sx += v[0], sy += v[1];
    const double n = static_cast<double>(m.robot.vertices.size());
    for (auto& v : m.robot.vertices)
      v[0] -= sx / n, v[1] -= sy / n;  // z stays: OMPL.app's 2-D shift
  } else {
    m.robot = extrude(problem.robot.shape, 0.0, 1.0, true);
  }
  return m;
}

}  // namespace dmg
