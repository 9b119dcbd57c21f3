// Worlds (2-D obstacles), robots and planning problems, read from the files users have
// (the types are the scene layer's: dmg/scene/world.hpp, dmg/scene/problem.hpp).
//
// World files:
//  * ROS map_server YAML (`image`, `resolution`, `origin`, `negate`, `occupied_thresh`,
//    `free_thresh`, `mode`) with a PGM (P2/P5), PPM (P3/P6) or PNG image, Nav2 semantics
//    (image path relative to the YAML's folder, origin = world pose of the lower-left corner
//    of the image). Occupied cells become obstacles; unknown cells too unless
//    `WorldOptions::unknownIsObstacle` is false. Runs of obstacle cells are merged into
//    disjoint rectangles, so the exact geometry is the union of the obstacle cells.
//    What counts as an obstacle: each pixel gets Nav2's OccupancyGrid value (shade = mean of
//    R, G, B / 255, in trinary mode with any alpha channel averaged in; occ = negate ? shade :
//    1 − shade), then
//      trinary (default): occ > occupied_thresh → obstacle; occ < free_thresh → free;
//                         otherwise unknown;
//      scale: alpha < 255 → unknown; occ > occupied_thresh → obstacle; everything else free
//             (Nav2's intermediate 0..99 values are free, as in its default trinary costmap);
//      raw:   v = round(shade · 255) (negate ignored): v == 100 → obstacle; v > 100 → unknown;
//             v < 100 → free.
//    Unknown cells are obstacles unless WorldOptions::unknownIsObstacle is false. `negate`
//    (0/1/true/false) and `mode` are optional; image, resolution, origin [x, y, yaw] and both
//    thresholds are required. Images above 2^28 pixels are refused. Any other key is an error
//    naming the file, the key, its line and the keys expected: Nav2's map_io and ROS 1's
//    map_server read no other, so it can only be a typo (`negat: 1` would plan with negate 0).
//    The rectangles are counted before any is made, and a map that makes more than
//    kMaxMapRectangles (100000) is refused, so memory stays bounded and linear in the pixels.
//    Why 1e5: a rectangle costs about 10 KB in `dmg plan` and 16 KB in `dmg bench` (both
//    checkers), FCL's bounding-volume trees over its 8 wall triangles most of it (World's
//    polygon: 128 B); peaks measured at 95872 rectangles 1.05 and 1.41 GB, at 125952 1.33 and
//    1.88 GB. Real maps make far fewer: the bundled 800 x 500 warehouse with speckle makes 860
//    (a 1-pixel checkerboard, the worst case, one per 2 pixels).
//  * Polygon YAML: `polygons:` a list of {outer: [[x, y], ...], holes: [[[x, y], ...], ...]}
//    in world coordinates (metres), optional `bounds: [min_x, min_y, max_x, max_y]`.
//  * COLLADA (.dae, OMPL.app's *_planar_env.dae) read with Assimp; the planar shape is the
//    projection X = x_file, Y = z_file (docs/omplapp-files.md). Precisely: X and Y of the
//    vertices after Assimp's own transforms (<unit meter> scale, Z_UP → Y_UP as
//    (x, y, z) → (x, z, −y)) and every node <matrix> from the root down, as OMPL.app uses them.
// Robot files:
//  * Robot YAML: `type: polygon` with `points: [[x, y], ...]` (any simple polygon, possibly
//    non-convex), or `type: circle` with `radius`, or `type: ellipse` with `a`, `b` (semi-axes
//    along body x and y). Optional `name`. Coordinates in the body frame: the reference point
//    is the origin.
//  * COLLADA robot mesh (OMPL.app's *_robot.dae): projected as above and shifted so that the
//    mean of its imported vertices (OMPL.app's reference point) is the origin.
// Problem files: OMPL.app's `.cfg` (INI), read as OMPL.app's benchmark reads it.
//   [problem]   robot, world (relative to the .cfg's folder; may name any world or robot file
//               above), start.x/y/theta, goal.x/y/theta, volume.min.x/y, volume.max.x/y.
//               Required: robot, world, start.x/y, goal.x/y and the four volume keys; the
//               thetas default to 0, `name` to the file's stem. Every number must be finite,
//               the volume within ±1e9 m (every world's coordinate bound) and the thetas
//               within ±1e6 rad (where a double still holds a heading to 1.2e-10 rad; at
//               1e300 it holds none, so such a θ is refused, not wrapped). The thetas are
//               wrapped into OMPL's SE(2) range [−π, π) (wrapAngleSo2),
//               so θ and θ + 2πk read as the same pose (π as −π). OMPL.app's optional keys:
//               `objective` and `objective.threshold` are kept (Problem::objective, dmg
//               applies neither: `dmg bench` always stops at the first exact solution, see
//               dmg/ompl/se2/benchmark.hpp); `control` and `threshold` (OMPL.app's kinodynamic
//               problems) are accepted and ignored: dmg plans geometrically.
//   [benchmark] time_limit (seconds in [0, 1e9]), mem_limit (MB in [0, 1e9]), run_count
//               (integer in [0, 1e5]): the maxima are what OMPL represents, the CLI's too
//               (dmg/core/planning_limits.hpp); all optional, 0 when absent; `output` and
//               `save_paths` are accepted and ignored
//               (`dmg bench --out` chooses the folder, paths are not saved).
//   [planner]   `type =` starts a planner entry (value ignored, as by OMPL.app), and every
//               `type.param = value` line after it, up to the next `type =`, belongs to that
//               entry: `type.name` is its display name, the others are planner parameters
//               (OMPL ParamSet names, applied by `dmg bench`). A type may be listed any
//               number of times (OMPL.app's Barriers.cfg lists `aps` with 1 and 4 planners);
//               a parameter before any `type =` line, or repeated within one entry, is an
//               error naming its line. Planner keys are read in lower case, as by OMPL.app.
// Unknown keys and sections are errors naming the file, the line and the key, with the keys
// expected: OMPL.app ignores them silently, so a misspelt `goal.thetha` would plan to θ = 0
// without a word, and a warning is lost in the output of a 30-run benchmark; every key of
// OMPL.app's own problem files above is known. A key repeated in [problem] or [benchmark] is
// an error naming both lines.
//
// Every error is a std::runtime_error whose message names the file, the field (with its line
// where the format has lines) and what was expected.
#pragma once

#include <string>

#include "dmg/geometry/geometry.hpp"
#include "dmg/scene/problem.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

/// By content and extension: .yaml/.yml (ROS map when it has `image`, else polygon world),
/// .dae (COLLADA).
World loadWorld(const std::string& path, const WorldOptions& options = {});
/// .yaml/.yml robot description or .dae robot mesh.
Robot loadRobot(const std::string& path);
Problem loadProblem(const std::string& cfgPath, const WorldOptions& options = {});

/// The triangles of a COLLADA file in 3-D as OMPL.app's collision check collides them: every
/// mesh's vertices after Assimp's transforms and the node transforms (the axes above, so the
/// planar shape is X, Y and the extrusion runs along Z), one copy per node instance, points
/// and lines dropped, read with the same checks and import flags as loadWorld. Not shifted:
/// OMPL.app's robot reference point is the mean of these vertices' X and Y.
TriangleMesh loadColladaTriangles(const std::string& path);

}  // namespace dmg
