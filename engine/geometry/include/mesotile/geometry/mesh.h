// The triangle mesh every other module exchanges: indexed triangles with per-vertex attributes.
// Conventions (../shared/docs/DESIGN.md section 2): right-handed, Y up, metres; tangents as glTF
// (xyz along +u, w = handedness so that B = cross(N, T) * w).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mesotile::geometry {

struct Bounds {
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{std::numeric_limits<float>::lowest()};

  bool empty() const { return min.x > max.x; }
  void extend(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
  void extend(const Bounds& b) { if (!b.empty()) { extend(b.min); extend(b.max); } }
  glm::vec3 center() const { return 0.5f * (min + max); }
  float radius() const { return 0.5f * glm::length(max - min); }  // of the bounding sphere
};

struct TriangleMesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;   // unit, per vertex
  std::vector<glm::vec4> tangents;  // per vertex, may be empty
  std::vector<glm::vec2> uvs;       // per vertex, may be empty
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise seen from outside

  // Surface attributes for VDM (DESIGN 2), filled by geometry::prepare_surface; empty until then.
  // curvatures[i] = (k11, k12, k22): the second fundamental form at vertex i in that vertex's
  // tangent frame (T = tangent.xyz, B = cross(N, T) * tangent.w), 1/metres, positive = convex.
  std::vector<glm::vec3> curvatures;
  // curvature_rates[i] = (c111, c112, c122, c222): the derivative of the second fundamental form
  // at vertex i, a symmetric cubic form in the same frame (Codazzi), 1/metres^2: the normal
  // curvature along the unit tangent d changes by C(u, d, d) per metre moved along u.
  std::vector<glm::vec4> curvature_rates;
  // tile_scales[i] = |dP/du| at vertex i in metres per UV unit (geometric mean of the u and v
  // densities); the renderer divides by the material's `repeat`. 0 where the mesh has no UVs.
  std::vector<float> tile_scales;
  // tile_anisotropy[i] = max(|dP/du|, |dP/dv|) / min(...) >= 1; VDM assumes 1 (warn above 1.5).
  std::vector<float> tile_anisotropy;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return indices.size() / 3; }
  Bounds bounds() const;
  // Applies an affine transform to positions, and its inverse transpose to normals / tangents.
  void transform(const glm::mat4& matrix);
};

}  // namespace mesotile::geometry
