// Tangent frames and UV density per vertex, from UV gradients.
//
// A triangle's UV gradients are Pu = dP/du and Pv = dP/dv (solving the 2x2 system of its edges).
// glTF's convention: T = tangent.xyz (along +u, orthonormal to N), B = cross(N, T) * tangent.w
// along -v, i.e. "up" in the image, since glTF's UV origin is the image's top left and exporters
// compute MikkTSpace tangents on flipped v (checked against NormalTangentMirrorTest's supplied
// tangents). So w = +1 where dot(cross(N, Pu), Pv) < 0 (an upright texture), -1 on mirrored charts.
#pragma once

#include <mesotile/geometry/mesh.h>

#include <cstddef>

namespace mesotile::geometry {

// Generates mesh.tangents from UV gradients, angle-weighted per vertex (as MikkTSpace does), and
// splits a vertex whose triangles disagree on handedness (a mirror seam that shares vertices) so
// that each side gets its own w. Returns the number of vertices added by such splits. Without
// UVs every vertex gets an arbitrary frame orthonormal to its normal, w = +1.
std::size_t generate_tangents(TriangleMesh& mesh);

// Makes existing tangents (a file's TANGENT) orthonormal to the normals and w = +-1.
void orthonormalize_tangents(TriangleMesh& mesh);

// Writes mesh.tile_scales and mesh.tile_anisotropy from the angle-weighted mean UV metric
// G = J^T J, J = [Pu Pv], of each vertex's triangles: tile scale s = (det G)^(1/4) (the geometric
// mean of the two principal UV densities, metres per UV unit: |dP/du| when u and v are
// orthogonal and equally dense), anisotropy = sqrt(lambda_max / lambda_min) of G (1 = isotropic).
// Zero scale and anisotropy 1 where there are no UVs.
void compute_tile_scales(TriangleMesh& mesh);

// Flat normals as glTF asks when NORMAL is missing: every triangle gets its own three vertices.
void make_flat_normals(TriangleMesh& mesh);

// A unit vector orthogonal to unit `n` (Duff et al. 2017, "Building an orthonormal basis, revisited").
glm::vec3 any_perpendicular(const glm::vec3& n);

}  // namespace mesotile::geometry
