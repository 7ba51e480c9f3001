// Welded topology: the surface a mesh describes once UV seams and split normals are ignored.
//
// glTF (and the GPU) split a vertex wherever any attribute differs: a UV seam or a hard edge
// leaves two vertices at one position, and the triangle list alone then looks like an open mesh
// cut along every seam. Welding by position (tolerance relative to the bounding box) recovers the
// surface, so normals and curvature can be continuous across seams (DESIGN 6), and its topology
// (boundary, non-manifold edges, components, Euler characteristic, genus) can be reported.
#pragma once

#include <mesotile/geometry/mesh.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mesotile::geometry {

struct WeldOptions {
  // Two vertices weld when closer than this fraction of the bounding box diagonal.
  float relative_tolerance = 1e-5f;
};

struct Topology {
  // welded_index[i]: the welded vertex of mesh vertex i.
  std::vector<std::uint32_t> welded_index;
  std::vector<glm::vec3> welded_positions;
  // The mesh's triangles in welded indices (three per triangle, same order as the mesh's).
  std::vector<std::uint32_t> triangles;

  std::size_t vertices = 0;  // welded vertices used by at least one triangle
  std::size_t edges = 0;     // distinct undirected edges
  std::size_t faces = 0;     // non-degenerate triangles
  std::size_t degenerate_triangles = 0;  // two corners welded together (dropped from the counts)
  std::size_t boundary_edges = 0;        // edges with one triangle
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;    // edges with three or more triangles
  std::size_t inconsistent_edges = 0;    // two triangles traversing an edge in the same direction
  std::size_t components = 0;            // edge-connected components
  long euler_characteristic = 0;         // V - E + F
  // Sum over components of g where chi = 2C - 2g - b. Meaningful for orientable manifolds.
  long genus = 0;
  // UV seams: welded edges whose two triangles use different mesh vertices (split attributes).
  std::size_t seam_edges = 0;

  bool closed() const { return boundary_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && inconsistent_edges == 0; }
  // "closed, genus 1, 1 component" or "open (12 boundary edges in 1 loop), ..."
  std::string summary() const;
};

// Welds `mesh` by position and measures its topology (the half-edge structure is built with
// OpenMesh). Never throws for odd topology: open or non-manifold meshes are reported, not refused.
Topology weld(const TriangleMesh& mesh, const WeldOptions& options = {});

// Logs a warning naming `what` when the welded surface is open or non-manifold.
void warn_if_not_closed_manifold(const Topology& topology, const std::string& what);

}  // namespace mesotile::geometry
