// Everything VDM needs per vertex, in one call: tangent frames, welded topology, curvature
// tensors and tile scale (DESIGN 2, 5, 6). The glTF loader calls it on every mesh it loads.
#pragma once

#include <mesotile/geometry/curvature.h>
#include <mesotile/geometry/mesh.h>
#include <mesotile/geometry/topology.h>

#include <cstddef>
#include <string>

namespace mesotile::geometry {

struct SurfaceOptions {
  WeldOptions weld;
  CurvatureOptions curvature;
  // Keep the mesh's own tangents (a glTF TANGENT attribute) when it has them.
  bool keep_mesh_tangents = true;
  // Log warnings for open / non-manifold surfaces and anisotropic UVs.
  bool warn = true;
};

struct Range {
  float min = 0, max = 0, median = 0;
};

struct SurfaceReport {
  Topology topology;
  bool has_uvs = false;
  bool tangents_generated = false;
  std::size_t handedness_splits = 0;  // vertices added to split mirrored charts
  std::size_t uv_charts = 0;          // triangles connected across welded edges with equal UVs
  std::size_t uv_seam_edges = 0;      // welded interior edges whose two sides have different UVs
  Range k1, k2;                       // principal curvatures over the vertices, 1/metres
  Range tile_scale;                   // metres per UV unit
  Range anisotropy;
  std::size_t anisotropic_vertices = 0;  // anisotropy above 1.5 (DESIGN 2)
};

// Fills tangents (generated unless kept), curvatures, tile_scales and tile_anisotropy of `mesh`.
// Needs per-vertex normals (see make_flat_normals). May add vertices (handedness splits).
// Throws Error(MeshInvalid) naming `what` for an index past the vertex count or missing normals.
SurfaceReport prepare_surface(TriangleMesh& mesh, const std::string& what, const SurfaceOptions& options = {});

// Logs the UV-anisotropy warning of prepare_surface (for callers that prepared without warnings
// and learn only later that the UVs are used: uv-mode tiling).
void warn_if_anisotropic_uvs(const SurfaceReport& report, std::size_t vertices, const std::string& what);

// Throws Error(MeshInvalid) naming `what` unless the mesh can carry a VDM material: it needs UVs
// (TEXCOORD_0), normals and tangents. Box.glb, which has no UVs, is the case this exists for.
void require_vdm_attributes(const TriangleMesh& mesh, const std::string& what);

}  // namespace mesotile::geometry
