// Subdivision surfaces with OpenSubdiv (Far): uniform refinement with face-varying UVs, and
// limit-surface evaluation with first and second derivatives, which give the exact curvature
// tensor of the subdivision surface (and the base of the renderer's true-displacement reference).
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/geometry/topology.h>

#include <glm/glm.hpp>

#include <memory>
#include <vector>

namespace mesotile::geometry {

// A polygon mesh with shared positions and face-varying UVs (the input OpenSubdiv wants).
struct PolygonMesh {
  std::vector<glm::vec3> positions;
  std::vector<int> face_sizes;     // vertices per face
  std::vector<int> face_vertices;  // position indices, counter-clockwise seen from outside
  std::vector<glm::vec2> uvs;      // face-varying values; may be empty
  std::vector<int> face_uvs;       // uv index per face corner, laid out as face_vertices
  // Infinitely sharp creases, as pairs of position indices: hard edges, where the triangles on
  // either side carry different normals, so that flat faces stay flat (a cube stays a cube).
  std::vector<int> crease_edges;
  // One value per position refined with the vertex rule (the tile scale); may be empty.
  std::vector<float> vertex_scalars;
};

enum class SubdivisionScheme { Loop, CatmullClark };

// The welded surface of a triangle mesh: positions welded (topology.welded_positions), UVs kept
// per corner as face-varying values, hard edges as creases, tile scales (when the mesh has them)
// as vertex scalars.
PolygonMesh polygon_mesh_from(const TriangleMesh& mesh, const Topology& topology);

// Uniform refinement to `level` (Loop wants triangles, Catmull-Clark any polygons). Vertices are
// moved to the limit surface with its exact normals; UVs are refined linearly inside each face
// (face-varying, boundaries kept), so a base face's UV chart keeps its tile counts. Quads are split
// into two triangles. The result has normals and UVs (when the input has them), no tangents.
TriangleMesh subdivide(const PolygonMesh& mesh, SubdivisionScheme scheme, int level);
// Loop subdivision of a triangle mesh (welded first, so seams do not open).
TriangleMesh subdivide(const TriangleMesh& mesh, int level);
// Midpoint refinement of a triangle mesh: every triangle into 4 per level, each edge's new vertex
// at its midpoint with every per-vertex attribute (normals renormalized, tangents' w from the
// first end, UVs, tile scales and anisotropy) the mean of its ends'. The surface is the mesh as
// drawn, flat triangles with linearly interpolated normals, only finer: the base of a reference
// that displaces the mesh as the other modes see it. Curvatures are dropped (a flat piece has
// none of its own; prepare_surface recomputes them).
TriangleMesh subdivide_linear(const TriangleMesh& mesh, int level);

// The limit surface of a subdivision mesh, evaluated per base face at parameters (u, v): [0,1]^2
// on quads (Catmull-Clark needs all faces quads here), u, v >= 0, u + v <= 1 on triangles (Loop).
class LimitSurface {
 public:
  LimitSurface(const PolygonMesh& mesh, SubdivisionScheme scheme, int isolation_level = 6);
  ~LimitSurface();
  LimitSurface(const LimitSurface&) = delete;
  LimitSurface& operator=(const LimitSurface&) = delete;

  struct Sample {
    glm::dvec3 position{0}, du{0}, dv{0}, duu{0}, duv{0}, dvv{0};
    glm::dvec3 normal{0};  // normalize(du x dv)
    // Curvature from the fundamental forms, DESIGN 2 convention (positive = convex for an
    // outward normal): world tensor with dot(d, curvature d) the normal curvature along unit d.
    glm::dmat3 curvature{0.0};
    double k1 = 0, k2 = 0;   // principal curvatures, k1 >= k2
    glm::dvec3 direction1{0};  // unit direction of k1
  };

  int face_count() const;
  Sample evaluate(int face, double u, double v) const;

  // Samples every base face on an n x n grid (n segments per edge) and returns the triangles,
  // with the limit normals; `samples` (if not null) gets the limit sample of each vertex.
  TriangleMesh tessellate(int n, std::vector<Sample>* samples = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mesotile::geometry
