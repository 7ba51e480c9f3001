// The welded surface as the tiling sees it: triangles in welded vertex ids, their edges with the
// two faces on either side, and which triangles are degenerate. Shared by parametrize() and
// measure(), so both judge continuity over the same edges.
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/geometry/topology.h>
#include <mesotile/tiling/tiling.h>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mesotile::tiling::detail {

struct SurfaceGraph {
  geometry::Topology topology;
  std::vector<glm::dvec3> positions;                  // welded vertices
  std::vector<std::array<std::uint32_t, 3>> faces;    // welded ids, one entry per mesh triangle
  std::vector<char> degenerate;                       // per mesh triangle: two corners welded or no area
  // An undirected edge a < b: f0 holds the half-edge in its corner order starting at corner c0,
  // f1 (or -1 on the boundary) the other. For consistently oriented manifolds f0 runs a->b or
  // b->a and f1 the reverse.
  struct Edge {
    std::uint32_t a = 0, b = 0;
    std::int32_t f0 = -1, f1 = -1;
    int c0 = 0, c1 = 0;  // corner of f0 / f1 at which the edge starts (the edge is corners c, c+1)
    bool crease = false; // a hard edge cut open: f0's side of it; `twin` is the other side's edge
    std::int32_t twin = -1;
    bool interior() const { return f1 >= 0; }
  };
  std::vector<Edge> edges;
  std::vector<std::array<std::int32_t, 3>> face_edges;  // edge of corners (i, i+1); -1 for degenerate faces
  std::size_t non_manifold_edges = 0;                   // edges with a third face (left out of `edges` sides)
  std::size_t inconsistent_edges = 0;                   // two faces run the edge the same way
  std::size_t crease_edges = 0;                         // hard edges cut open (each gives two boundary edges)
  std::int64_t first_non_manifold = -1, first_inconsistent = -1;  // an edge index, for errors
};

// A non-degenerate triangle in its own orthonormal frame: e1 along its first edge, n its normal.
struct FaceFrame {
  glm::dvec3 e1{0}, e2{0}, n{0};
  double area = 0;
  std::array<glm::dvec2, 3> corners{};  // the triangle in (e1, e2), counter-clockwise
};

// Builds the graph. Never throws for odd topology: parametrize() decides what to refuse.
// `cut_hard_edges`: an edge whose two triangles carry different normals at either end (by more
// than a degree) and meet at a dihedral angle of at least kCreaseDegrees becomes two boundary
// edges (TilingOptions::hard_edges).
SurfaceGraph build_surface_graph(const geometry::TriangleMesh& mesh, bool cut_hard_edges = false);

// Frames of the graph's faces (zero for degenerate ones).
std::vector<FaceFrame> face_frames(const SurfaceGraph& g);

// tiling::measure on a built graph; `defects` (if given) receives the defect edges as vertex pairs.
TilingStats measure_graph(const SurfaceGraph& g, const std::vector<FaceFrame>& frames,
                          const std::vector<glm::vec2>& corner_tiles, const TilingOptions& options,
                          std::vector<std::uint32_t>* defects, std::vector<std::uint32_t>* folded = nullptr);

}  // namespace mesotile::tiling::detail
