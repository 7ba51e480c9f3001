#include <mesotile/geometry/tangents.h>

#include <algorithm>
#include <cmath>

namespace mesotile::geometry {

namespace {

struct TriangleGradients {
  glm::vec3 pu{0}, pv{0};
  float handedness = 0;  // +1, -1, or 0 where the UVs are degenerate
};

TriangleGradients gradients(const TriangleMesh& mesh, std::size_t f) {
  TriangleGradients g;
  const std::uint32_t i0 = mesh.indices[f], i1 = mesh.indices[f + 1], i2 = mesh.indices[f + 2];
  const glm::vec3 e1 = mesh.positions[i1] - mesh.positions[i0], e2 = mesh.positions[i2] - mesh.positions[i0];
  const glm::vec2 d1 = mesh.uvs[i1] - mesh.uvs[i0], d2 = mesh.uvs[i2] - mesh.uvs[i0];
  const float det = d1.x * d2.y - d2.x * d1.y;
  const glm::vec3 face_normal = glm::cross(e1, e2);
  // Degenerate when the UV triangle has (relatively) no area.
  const float uv_scale = std::max(glm::dot(d1, d1), glm::dot(d2, d2));
  if (!(std::abs(det) > 1e-12f * uv_scale) || glm::dot(face_normal, face_normal) == 0.0f) return g;
  g.pu = (e1 * d2.y - e2 * d1.y) / det;
  g.pv = (e2 * d1.x - e1 * d2.x) / det;
  g.handedness = glm::dot(glm::cross(face_normal, g.pu), g.pv) >= 0.0f ? 1.0f : -1.0f;
  return g;
}

// Interior angle at corner j of triangle f (the MikkTSpace weight).
float corner_angle(const TriangleMesh& mesh, std::size_t f, int j) {
  const glm::vec3 p = mesh.positions[mesh.indices[f + j]];
  const glm::vec3 a = mesh.positions[mesh.indices[f + (j + 1) % 3]] - p;
  const glm::vec3 b = mesh.positions[mesh.indices[f + (j + 2) % 3]] - p;
  const float la = glm::length(a), lb = glm::length(b);
  if (la == 0.0f || lb == 0.0f) return 0.0f;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0f, 1.0f));
}

void duplicate_vertex(TriangleMesh& mesh, std::uint32_t v) {
  mesh.positions.push_back(mesh.positions[v]);
  if (v < mesh.normals.size()) mesh.normals.push_back(mesh.normals[v]);
  if (v < mesh.uvs.size()) mesh.uvs.push_back(mesh.uvs[v]);
  if (v < mesh.tangents.size()) mesh.tangents.push_back(mesh.tangents[v]);
  if (v < mesh.curvatures.size()) mesh.curvatures.push_back(mesh.curvatures[v]);
  if (v < mesh.curvature_rates.size()) mesh.curvature_rates.push_back(mesh.curvature_rates[v]);
  if (v < mesh.tile_scales.size()) mesh.tile_scales.push_back(mesh.tile_scales[v]);
  if (v < mesh.tile_anisotropy.size()) mesh.tile_anisotropy.push_back(mesh.tile_anisotropy[v]);
}

bool has_uvs(const TriangleMesh& mesh) { return !mesh.uvs.empty() && mesh.uvs.size() == mesh.positions.size(); }

}  // namespace

glm::vec3 any_perpendicular(const glm::vec3& n) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  return glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
}

std::size_t generate_tangents(TriangleMesh& mesh) {
  const std::size_t faces = mesh.triangle_count();
  mesh.tangents.assign(mesh.vertex_count(), glm::vec4(0));
  if (!has_uvs(mesh)) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) mesh.tangents[v] = glm::vec4(any_perpendicular(mesh.normals[v]), 1.0f);
    return 0;
  }
  std::vector<TriangleGradients> grad(faces);
  for (std::size_t f = 0; f < faces; ++f) grad[f] = gradients(mesh, 3 * f);

  // Split vertices shared by triangles of both handedness: the minority side gets a copy.
  std::vector<int> positive(mesh.vertex_count(), 0), negative(mesh.vertex_count(), 0);
  for (std::size_t f = 0; f < faces; ++f)
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t v = mesh.indices[3 * f + j];
      if (grad[f].handedness > 0) ++positive[v];
      if (grad[f].handedness < 0) ++negative[v];
    }
  std::size_t added = 0;
  std::vector<std::int64_t> copy_of(mesh.vertex_count(), -1);
  const std::size_t original_count = mesh.vertex_count();
  for (std::size_t f = 0; f < faces; ++f)
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t v = mesh.indices[3 * f + j];
      if (v >= original_count || positive[v] == 0 || negative[v] == 0) continue;
      const float minority = positive[v] >= negative[v] ? -1.0f : 1.0f;
      if (grad[f].handedness != minority) continue;
      if (copy_of[v] < 0) {
        copy_of[v] = std::int64_t(mesh.vertex_count());
        duplicate_vertex(mesh, v);
        ++added;
      }
      mesh.indices[3 * f + j] = std::uint32_t(copy_of[v]);
    }

  std::vector<glm::vec3> pu(mesh.vertex_count(), glm::vec3(0)), pv(mesh.vertex_count(), glm::vec3(0));
  for (std::size_t f = 0; f < faces; ++f) {
    if (grad[f].handedness == 0) continue;
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t v = mesh.indices[3 * f + j];
      const float w = corner_angle(mesh, 3 * f, j);
      // Unit gradients, so that a large UV-space triangle does not outweigh a small one.
      pu[v] += w * glm::normalize(grad[f].pu);
      pv[v] += w * glm::normalize(grad[f].pv);
    }
  }
  mesh.tangents.resize(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const glm::vec3 n = mesh.normals[v];
    glm::vec3 t = pu[v] - n * glm::dot(n, pu[v]);
    if (glm::dot(t, t) < 1e-20f) {
      // No usable u gradient: take it from v (rotated a quarter turn), else anything.
      const glm::vec3 b = pv[v] - n * glm::dot(n, pv[v]);
      t = glm::dot(b, b) > 1e-20f ? glm::cross(b, n) : any_perpendicular(n);
    }
    t = glm::normalize(t);
    // glTF's bitangent points toward decreasing v (up in the image: glTF's UV origin is the top
    // left, and exporters run MikkTSpace on flipped v), so w = +1 when cross(N, T) runs along -dP/dv.
    const float w = glm::dot(glm::cross(n, t), pv[v]) > 0.0f ? -1.0f : 1.0f;
    mesh.tangents[v] = glm::vec4(t, w);
  }
  return added;
}

void orthonormalize_tangents(TriangleMesh& mesh) {
  for (std::size_t v = 0; v < mesh.tangents.size() && v < mesh.normals.size(); ++v) {
    const glm::vec3 n = mesh.normals[v];
    glm::vec3 t = glm::vec3(mesh.tangents[v]);
    t -= n * glm::dot(n, t);
    t = glm::dot(t, t) > 1e-20f ? glm::normalize(t) : any_perpendicular(n);
    mesh.tangents[v] = glm::vec4(t, mesh.tangents[v].w < 0.0f ? -1.0f : 1.0f);
  }
}

void compute_tile_scales(TriangleMesh& mesh) {
  mesh.tile_scales.assign(mesh.vertex_count(), 0.0f);
  mesh.tile_anisotropy.assign(mesh.vertex_count(), 1.0f);
  if (!has_uvs(mesh)) return;
  // Mean metric per vertex: (G11, G12, G22) and the weight sum.
  std::vector<glm::dvec4> metric(mesh.vertex_count(), glm::dvec4(0));
  for (std::size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
    const TriangleGradients g = gradients(mesh, f);
    if (g.handedness == 0) continue;
    const glm::dvec3 m(glm::dot(g.pu, g.pu), glm::dot(g.pu, g.pv), glm::dot(g.pv, g.pv));
    for (int j = 0; j < 3; ++j) {
      const double w = corner_angle(mesh, f, j);
      metric[mesh.indices[f + j]] += glm::dvec4(w * m, w);
    }
  }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (metric[v].w <= 0.0) continue;
    const glm::dvec3 m = glm::dvec3(metric[v]) / metric[v].w;
    const double det = std::max(0.0, m.x * m.z - m.y * m.y);
    const double half_trace = 0.5 * (m.x + m.z);
    const double root = std::sqrt(std::max(0.0, half_trace * half_trace - det));
    const double lmax = half_trace + root, lmin = half_trace - root;
    mesh.tile_scales[v] = float(std::pow(det, 0.25));
    mesh.tile_anisotropy[v] = lmin > 0.0 ? float(std::sqrt(lmax / lmin)) : std::numeric_limits<float>::infinity();
  }
}

void make_flat_normals(TriangleMesh& mesh) {
  TriangleMesh flat;
  flat.name = mesh.name;
  const bool uv = has_uvs(mesh);
  const bool tangents = mesh.tangents.size() == mesh.positions.size() && !mesh.tangents.empty();
  for (std::size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
    const glm::vec3 p0 = mesh.positions[mesh.indices[f]], p1 = mesh.positions[mesh.indices[f + 1]],
                    p2 = mesh.positions[mesh.indices[f + 2]];
    glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
    n = glm::dot(n, n) > 0.0f ? glm::normalize(n) : glm::vec3(0, 1, 0);
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t v = mesh.indices[f + j];
      flat.indices.push_back(std::uint32_t(flat.positions.size()));
      flat.positions.push_back(mesh.positions[v]);
      flat.normals.push_back(n);
      if (uv) flat.uvs.push_back(mesh.uvs[v]);
      if (tangents) flat.tangents.push_back(mesh.tangents[v]);
    }
  }
  mesh = std::move(flat);
}

}  // namespace mesotile::geometry
