#include <mesotile/core/error.h>
#include <mesotile/geometry/procedural.h>

#include <glm/gtc/constants.hpp>

namespace mesotile::geometry {

TriangleMesh make_uv_sphere(float radius, int segments, int rings) {
  MESOTILE_ASSERT(radius > 0.0f && segments >= 3 && rings >= 2, "sphere parameters");
  TriangleMesh mesh;
  mesh.name = "uv_sphere";
  const float pi = glm::pi<float>();
  // Vertices on a (segments + 1) x (rings + 1) grid; the first and last columns coincide in
  // position (the wrap seam) and differ in u by exactly 1.
  for (int j = 0; j <= rings; ++j) {
    const float v = float(j) / float(rings);
    const float latitude = (v - 0.5f) * pi;  // -pi/2 at the south pole
    for (int i = 0; i <= segments; ++i) {
      const float u = float(i) / float(segments);
      const float longitude = u * 2.0f * pi;
      // Longitude runs from +Z toward +X, so that with v up (+Y) the surface is seen from outside
      // with u increasing to the right: the tangent is dP/du, the bitangent dP/dv.
      const glm::vec3 n(std::cos(latitude) * std::sin(longitude), std::sin(latitude),
                        std::cos(latitude) * std::cos(longitude));
      mesh.positions.push_back(radius * n);
      mesh.normals.push_back(n);
      mesh.uvs.push_back({u, v});
      mesh.tangents.push_back({std::cos(longitude), 0.0f, -std::sin(longitude), 1.0f});
    }
  }
  const int stride = segments + 1;
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const std::uint32_t a = j * stride + i, b = a + 1, c = a + stride, d = c + 1;
      if (j != 0) mesh.indices.insert(mesh.indices.end(), {a, b, d});          // skip degenerate pole triangles
      if (j != rings - 1) mesh.indices.insert(mesh.indices.end(), {a, d, c});
    }
  return mesh;
}

TriangleMesh make_ground_plane(float size) {
  TriangleMesh mesh;
  mesh.name = "ground_plane";
  const float h = 0.5f * size;
  mesh.positions = {{-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}};
  mesh.normals.assign(4, {0, 1, 0});
  mesh.tangents.assign(4, {1, 0, 0, 1});
  mesh.uvs = {{0, 0}, {size, 0}, {size, size}, {0, size}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

}  // namespace mesotile::geometry
