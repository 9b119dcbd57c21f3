// COLLADA files checked as XML (pugixml) before Assimp reads them (private header).
//
// Why: Assimp 5.2.5 trusts the text of the arrays it parses. A non-numeric token inside <p>
// never advances its integer parser, so it appends indices until memory runs out (a valid
// mesh with " x" added ran 120 s and reached 14.6 GB); a `count` attribute far above the data
// makes it reserve that much before reading; a negative index is silently read as 0. We read
// what Assimp would and refuse, with the file, the element and what was expected:
//   - a file over kMaxColladaBytes, a NUL byte, XML that does not parse, elements nested
//     deeper than 256;
//   - the elements Assimp builds meshes and scenes from outside their schema parents
//     (<library_*> in <COLLADA>, <geometry> in <library_geometries>, <mesh> in <geometry>,
//     <vertices> and primitives in <mesh>, <visual_scene> in <library_visual_scenes>,
//     <node> in <node>, <visual_scene> or <library_nodes>): a <library_geometries> inside a
//     <mesh> crashed Assimp 5.2;
//   - <float_array>, <int_array> with anything but finite numbers, or without a `count` or
//     with one other than the number of values (Assimp reserves `count`, and crashes on an
//     array that has none);
//   - <p>, <vcount>, <h> with anything but non-negative integers, <v> with anything but
//     integers (all below 2^31, Assimp's int);
//   - <accessor> count / offset / stride that are not non-negative integers or reach past
//     their array; <input> offsets above 63;
//   - <triangles> / <polylist> whose <p> does not hold count · 3 (or Σ vcount) vertices of
//     (max offset + 1) indices each, <polylist> with a `count` other than its <vcount>'s;
//     <lines> with more primitives declared than indices given (SketchUp writes wrong line
//     counts, which Assimp tolerates, so only the allocation is bounded);
//   - an index in <p> at or above the element count of the source its input reads, where
//     the source resolves within the file (VERTEX through <vertices> to POSITION);
//   - node transforms (<matrix> 16, <translate> / <scale> 3, <rotate> 4, <lookat> 9,
//     <skew> 7 values) that are not that many finite numbers; <unit meter> not finite > 0;
//   - a scene graph Assimp cannot build (collada_check.cpp's SceneGraph resolves it by
//     Assimp's own rules, without expanding it): an <instance_node> cycle (a node instancing
//     itself, or nodes instancing each other, through <library_nodes> or not), which Assimp
//     5.2 expands by recursion until the stack overflows (SIGSEGV); an <instance_node>,
//     <instance_geometry> or <instance_controller> whose url names nothing in the file
//     (Assimp logs it and leaves the part out: a silently smaller shape); controllers that
//     read each other in a cycle (Assimp follows the chain forever); no
//     <scene><instance_visual_scene> naming a visual scene defined before it, or two;
//   - a node tree deeper than 256 once instances are expanded (Assimp builds it, and we walk
//     it, recursively), more nodes than kMaxColladaNodeInstances or more faces than
//     kMaxColladaFaces once every instance is counted. The counts are paths through the
//     graph, summed by dynamic programming over it in saturating 64-bit arithmetic: a 3 KB
//     file whose node k instances node k + 1 twice, 26 levels deep, means 2^26 instances
//     (Assimp reached 8 GB, then std::bad_alloc); we refuse it in milliseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace dmg::detail {

/// The largest COLLADA file we read: OMPL.app's meshes are below 1 MiB, and the checked DOM
/// costs a few times the file.
constexpr std::size_t kMaxColladaBytes = std::size_t{64} << 20;

/// The most nodes the scene may build, every <instance_node> expanded. Assimp makes one aiNode
/// of 1144 bytes (sizeof, Assimp 5.2.5) plus its child and mesh arrays per instance, so the
/// limit bounds that tree near 160 MB; OMPL.app's meshes have a few nodes.
constexpr std::uint64_t kMaxColladaNodeInstances = std::uint64_t{1} << 17;

/// The most faces (triangles after triangulation, and line segments) the scene may hold, every
/// instance counted: each instance's vertices are copied and transformed, its triangles
/// projected, and all of a world's (or robot's) go into one polygon union. Peak memory of
/// `dmg cspace --map F.dae --robot maps/robots/car.yaml --cell 0.1 --orientations 4` (a
/// 1000 x 1000 x 4 grid; /usr/bin/time %M, 2 shared cores, the union as of commit eb62617):
///   1e3 triangles 130 MB; flat soups of 1e5 220 MB, of 1e6 2.0 GB (230 s; reading the 58 MB
///   file, our DOM, Assimp's and its mesh, is the half that instancing does not cost); one
///   geometry of 1e4 disjoint triangles placed 100 / 200 times, i.e. 1e6 / 2e6 triangles,
///   1.03 / 2.04 GB (151 / 278 s).
/// So about 1 KB per triangle past the file's own cost, and 2e6 keeps a scene near 2 GB. A flat
/// file under kMaxColladaBytes holds about 1e6 triangles; only instancing reaches the limit.
constexpr std::uint64_t kMaxColladaFaces = 2'000'000;

/// Throws std::runtime_error naming `path`, the element (its id or line) and what was
/// expected when the file breaks one of the rules above; returns when Assimp may read it.
void checkColladaFile(const std::string& path);

/// The same for text already in memory; `path` only names it in messages.
void checkColladaText(const std::string& path, const std::string& text);

}  // namespace dmg::detail
