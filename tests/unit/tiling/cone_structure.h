// What the tiling tests read of a parametrization's cones from its coordinates alone, as the
// post-process (injective.h) reads them: the welded surface, each corner's tile coordinates, the
// cones (sorted by vertex, and a flag per vertex) and the structure recover_structure finds from
// the corners (each corner's node, quarter turn and shift). Shared by the tests that check cones
// on distinct lattice points (tiling_test.cpp, shared_models_tiling_test.cpp).
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/tiling/tiling.h>

#include "injective.h"
#include "surface_graph.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace mesotile::tiling::test {

struct ConeStructure {
  detail::SurfaceGraph g;
  std::vector<glm::dvec2> corners;
  std::vector<std::uint32_t> cones;
  std::vector<char> is_cone;
  detail::TileStructure st;
};

inline ConeStructure cone_structure(const geometry::TriangleMesh& mesh, const TileParametrization& t, int symmetry) {
  ConeStructure s;
  s.g = detail::build_surface_graph(mesh);
  s.corners.assign(t.corner_tiles.begin(), t.corner_tiles.end());
  s.is_cone.assign(s.g.positions.size(), 0);
  for (const Cone& c : t.cones) {
    s.cones.push_back(c.vertex);
    s.is_cone[c.vertex] = 1;
  }
  std::sort(s.cones.begin(), s.cones.end());
  s.st = detail::recover_structure(s.g, s.corners, symmetry, s.cones);
  return s;
}

}  // namespace mesotile::tiling::test
