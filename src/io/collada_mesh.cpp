// COLLADA meshes (OMPL.app's *_planar_env.dae and *_robot.dae) read with Assimp and flattened
// to the plane the way OMPL.app sees them (docs/omplapp-files.md), or kept as 3-D triangles
// for OMPL.app's own mesh–mesh check (loadColladaTriangles); both walk the scene alike.
//
// Axes, as measured on Assimp 5.2 (tests/io/test_world.cpp writes the files): the importer
// applies <unit meter> and, for <up_axis>Z_UP</up_axis>, a root transform
// (x, y, z) → (x, z, −y); node <matrix> transforms (and <instance_node> copies) sit below it.
// OMPL.app takes X and Y of the fully transformed vertices, so for a Z_UP file in metres the
// planar shape is X = x_file, Y = z_file (after the file's own node transforms). We do
// exactly that: walk the node tree, compose mTransformation from the root down, and keep
// (X, Y) of every transformed vertex.
//
// The shapes are extrusions along file y, so after projection the side walls are segments
// (zero area) and top and bottom faces coincide: the outline is the union of the
// non-degenerate projected triangles.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/detail/collada_check.hpp"
#include "io/detail/world_detail.hpp"

namespace dmg::detail {

namespace {

// Every mesh instance of the scene with its vertices in world space: node mTransformation
// composed from the root down (Assimp's own axis and unit transforms sit at the root).
// `visit(mesh, vertices)` is called once per node instance of a mesh.
template <class Visit>
void walkMeshes(const aiScene& scene, const aiNode* node, const aiMatrix4x4& parent, int depth,
                const std::string& path, std::vector<aiVector3D>& vertices, Visit&& visit) {
  // Assimp builds the tree itself; the bound only guards against a pathological file.
  if (depth > 256) throw std::runtime_error(path + ": node tree: expected depth <= 256");
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[node->mMeshes[m]];
    vertices.resize(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      // Float overflow in a chain of node matrices (or Assimp's own conversions) gives
      // inf/NaN, which would poison the robot's reference point and slip through the
      // degenerate-triangle test (a NaN cross product is "not > 0").
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::runtime_error(
            path + ": mesh '" + std::string(mesh->mName.C_Str()) + "' vertex " + std::to_string(v) +
            ": expected finite coordinates after the node transforms, got (" + std::to_string(p.x) +
            ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")");
      vertices[v] = p;
    }
    visit(*mesh, vertices);
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    walkMeshes(scene, node->mChildren[c], transform, depth + 1, path, vertices, visit);
}

// Reads the file and calls `visit` for each mesh instance (walkMeshes); returns the number of
// vertices visited, and throws when there is none.
template <class Visit>
std::size_t readCollada(const std::string& path, Visit&& visit) {
  checkColladaFile(path);  // Assimp 5.2 hangs or misreads on malformed arrays (collada_check.hpp)
  Assimp::Importer importer;
  // Keep what OMPL.app keeps: triangles, with identical vertices joined (the reference point
  // is a mean over those vertices, so the joining matters).
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode)
    throw std::runtime_error(path + ": cannot read COLLADA mesh: " + importer.GetErrorString());
  std::size_t vertexCount = 0;
  std::vector<aiVector3D> vertices;
  walkMeshes(*scene, scene->mRootNode, aiMatrix4x4(), 0, path, vertices,
             [&](const aiMesh& mesh, const std::vector<aiVector3D>& world) {
               vertexCount += mesh.mNumVertices;
               visit(mesh, world);
             });
  if (vertexCount == 0)
    throw std::runtime_error(path + ": meshes: expected at least one mesh with vertices");
  return vertexCount;
}

}  // namespace

PolygonSet loadColladaOutline(const std::string& path, Point2* referencePoint) {
  PolygonSet triangles;
  double sumX = 0, sumY = 0;
  const std::size_t vertexCount =
      readCollada(path, [&](const aiMesh& mesh, const std::vector<aiVector3D>& world) {
        std::vector<Point2> xy(world.size());
        for (std::size_t v = 0; v < world.size(); ++v) {
          xy[v] = {static_cast<double>(world[v].x), static_cast<double>(world[v].y)};
          sumX += xy[v].x;
          sumY += xy[v].y;
        }
        for (unsigned fi = 0; fi < mesh.mNumFaces; ++fi) {
          const aiFace& face = mesh.mFaces[fi];
          if (face.mNumIndices != 3)
            continue;  // points and lines (aiProcess_Triangulate leaves them)
          const Point2 a = xy[face.mIndices[0]], b = xy[face.mIndices[1]], c = xy[face.mIndices[2]];
          const double cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
          const double l2 = std::max({(b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y),
                                      (c.x - a.x) * (c.x - a.x) + (c.y - a.y) * (c.y - a.y),
                                      (c.x - b.x) * (c.x - b.x) + (c.y - b.y) * (c.y - b.y)});
          // Side walls project to slivers; float rounding of the transform may leave them a
          // hair of area, so "degenerate" is relative to the triangle's own size.
          if (!(std::abs(cross) > 1e-9 * l2)) continue;
          Polygon t;
          t.outer = cross > 0 ? Ring{a, b, c} : Ring{a, c, b};  // counter-clockwise
          triangles.push_back(std::move(t));
        }
      });
  if (triangles.empty())
    throw std::runtime_error(path +
                             ": triangles: expected triangles of non-zero area in the "
                             "X-Y plane (X = x_file, Y = z_file for Z_UP), got none");
  if (referencePoint)
    *referencePoint = {sumX / static_cast<double>(vertexCount),
                       sumY / static_cast<double>(vertexCount)};
  try {
    return verifiedUnion(triangles);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": triangles: " + e.what());
  }
}

}  // namespace dmg::detail

namespace dmg {

TriangleMesh loadColladaTriangles(const std::string& path) {
  TriangleMesh out;
  detail::readCollada(path, [&](const aiMesh& mesh, const std::vector<aiVector3D>& world) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (const aiVector3D& p : world)
      out.vertices.push_back(
          {static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)});
    for (unsigned fi = 0; fi < mesh.mNumFaces; ++fi) {
      const aiFace& face = mesh.mFaces[fi];
      if (face.mNumIndices != 3) continue;  // points and lines, as above
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  });
  return out;
}

}  // namespace dmg
