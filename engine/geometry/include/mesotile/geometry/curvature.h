// Curvature tensors per vertex: the estimator of Rusinkiewicz, "Estimating curvatures and their
// derivatives on triangle meshes" (3DPVT 2004), on the welded surface (topology.h).
//
// Convention (DESIGN 2): the second fundamental form in a vertex's tangent frame (T, B), as the
// symmetric 2x2 tensor K = [[k11, k12], [k12, k22]] stored as vec3(k11, k12, k22), 1/metres,
// positive = convex (the surface bends away from its normal: a sphere with outward normals has
// k11 = k22 = 1/r). Normal curvature along (cos a, sin a): k11 cos^2 a + 2 k12 cos a sin a + k22 sin^2 a.
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/geometry/topology.h>

#include <glm/glm.hpp>

#include <vector>

namespace mesotile::geometry {

struct CurvatureOptions {
  // Which normals the estimator differentiates. Mesh: the mesh's own (shading) normals, averaged
  // over the welded vertex where they agree; where they differ by more than `crease_degrees` (a
  // hard edge) each side keeps its own normal and gets its own tensor. Geometric: normals from the
  // welded positions alone (Max 1999 weights), ignoring the mesh's normals.
  enum class Normals { Mesh, Geometric };
  Normals normals = Normals::Mesh;
  float crease_degrees = 2.0f;
};

// The estimate per mesh vertex as a world-space symmetric 3x3 tensor S (S n = 0 for the vertex's
// estimator normal): the normal curvature along a unit tangent d is dot(d, S d). Vertices that
// weld together and share a normal get the same tensor, so it is continuous across UV seams.
std::vector<glm::mat3> estimate_curvature_tensors(const TriangleMesh& mesh, const Topology& topology,
                                                  const CurvatureOptions& options = {});

// (k11, k12, k22) of a world tensor in the frame (t, b): k11 = t.S.t, k12 = t.S.b, k22 = b.S.b.
glm::vec3 tensor_in_frame(const glm::mat3& tensor, const glm::vec3& t, const glm::vec3& b);
// The world tensor of (k11, k12, k22) given in the orthonormal frame (t, b).
glm::mat3 tensor_from_frame(const glm::vec3& k, const glm::vec3& t, const glm::vec3& b);

// Writes mesh.curvatures: each vertex's tensor in its tangent frame (needs normals and tangents).
void store_curvatures(TriangleMesh& mesh, const std::vector<glm::mat3>& tensors);

// Writes mesh.curvature_rates from the tensors of estimate_curvature_tensors, after Rusinkiewicz
// 2004 (section 5, the derivatives): per triangle, the cubic form C whose change of the tensor
// along each edge, dII(e) = C(e, ., .), fits the three corners' tensors (projected into the
// triangle's plane) in least squares; per welded vertex, the area-weighted mean of its triangles'
// forms (kept in world space, so that vertices split at seams agree); then each vertex's form in
// its tangent frame. Zero where a vertex has no triangle with area.
void store_curvature_rates(TriangleMesh& mesh, const Topology& topology, const std::vector<glm::mat3>& tensors);

// C(x, y, z) of the cubic form (c111, c112, c122, c222) at frame coordinates x, y, z.
float cubic_form(const glm::vec4& c, const glm::vec2& x, const glm::vec2& y, const glm::vec2& z);

struct PrincipalCurvatures {
  float k1 = 0, k2 = 0;            // k1 >= k2
  glm::vec2 direction1{1, 0};      // unit direction of k1 in the tangent frame (T, B)
};
PrincipalCurvatures principal_curvatures(const glm::vec3& k11_k12_k22);

// Euler's formula: normal curvature along the tangent-frame direction at `angle` radians from T.
float normal_curvature(const glm::vec3& k11_k12_k22, float angle);

// The tangent frame of a vertex per glTF: T = tangent.xyz made orthonormal to n, B = cross(n, T) * w.
void tangent_frame(const glm::vec3& normal, const glm::vec4& tangent, glm::vec3& t, glm::vec3& b);

}  // namespace mesotile::geometry
