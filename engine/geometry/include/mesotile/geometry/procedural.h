// Procedural closed meshes with UVs and tangents.
#pragma once

#include <mesotile/geometry/mesh.h>

namespace mesotile::geometry {

// UV sphere centred at the origin: u = longitude / 2pi (from +X toward -Z... see procedural.cpp),
// v = latitude from the south pole (0) to the north pole (1). Smooth analytic normals.
TriangleMesh make_uv_sphere(float radius, int segments, int rings);

// A square in the XZ plane centred at the origin, normal +Y, UVs over [0, size] x [0, size] (one
// UV unit per metre).
TriangleMesh make_ground_plane(float size);

}  // namespace mesotile::geometry
