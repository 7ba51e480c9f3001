#include <mesotile/geometry/mesh.h>

#include <cmath>

namespace mesotile::geometry {

Bounds TriangleMesh::bounds() const {
  Bounds b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

void TriangleMesh::transform(const glm::mat4& matrix) {
  const glm::mat3 linear(matrix);
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
  const bool mirrored = glm::determinant(linear) < 0.0f;
  for (auto& p : positions) p = glm::vec3(matrix * glm::vec4(p, 1.0f));
  for (auto& n : normals) n = glm::normalize(normal_matrix * n);
  for (auto& t : tangents) t = glm::vec4(glm::normalize(linear * glm::vec3(t)), mirrored ? -t.w : t.w);
  // Curvature and tile scale follow a similarity transform exactly (curvature / scale, tile scale
  // * scale; frames map to frames, a mirror included since w flips). After a non-uniform scale they
  // are only approximate: recompute them with prepare_surface.
  const float scale = std::cbrt(std::abs(glm::determinant(linear)));
  if (scale > 0.0f) {
    for (auto& k : curvatures) k /= scale;
    for (auto& s : tile_scales) s *= scale;
  }
  if (mirrored)
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);
}

}  // namespace mesotile::geometry
