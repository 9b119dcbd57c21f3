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
//     <skew> 7 values) that are not that many finite numbers; <unit meter> not finite > 0.
#pragma once

#include <cstddef>
#include <string>

namespace dmg::detail {

/// The largest COLLADA file we read: OMPL.app's meshes are below 1 MiB, and the checked DOM
/// costs a few times the file.
constexpr std::size_t kMaxColladaBytes = std::size_t{64} << 20;

/// Throws std::runtime_error naming `path`, the element (its id or line) and what was
/// expected when the file breaks one of the rules above; returns when Assimp may read it.
void checkColladaFile(const std::string& path);

/// The same for text already in memory; `path` only names it in messages.
void checkColladaText(const std::string& path, const std::string& text);

}  // namespace dmg::detail
