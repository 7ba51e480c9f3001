// Rusinkiewicz, "Estimating curvatures and their derivatives on triangle meshes", Symposium on
// 3D Data Processing, Visualization and Transmission, 2004. Per triangle, the second fundamental
// form (e, f, g) in the triangle's own frame is the least-squares fit of II(edge) = difference of
// the vertex normals along that edge, over its three edges; it is rotated into each corner's
// tangent plane and averaged with the corner's Voronoi area (Meyer et al. 2003, mixed areas).
// Here the per-triangle tensor is kept as a world-space 3x3 matrix, which makes "rotate into the
// vertex frame" a rotation R S R^T taking the face normal to the vertex normal.
#include <mesotile/geometry/curvature.h>
#include <mesotile/geometry/tangents.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace mesotile::geometry {

namespace {

// The rotation taking unit a to unit b (Rodrigues), identity when they (nearly) coincide.
glm::dmat3 rotation_between(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 axis = glm::cross(a, b);
  const double c = glm::dot(a, b);
  if (c <= -0.999999) return glm::dmat3(1.0);  // opposite normals: leave it (a fold)
  const glm::dmat3 k(0, axis.z, -axis.y, -axis.z, 0, axis.x, axis.y, -axis.x, 0);  // column-major
  return glm::dmat3(1.0) + k + k * k * (1.0 / (1.0 + c));
}

// Corner areas of a triangle (trimesh2's TriMesh_pointareas, after Meyer et al. 2003).
void corner_areas(const glm::dvec3 e[3], double area, double out[3]) {
  const double l2[3] = {glm::dot(e[0], e[0]), glm::dot(e[1], e[1]), glm::dot(e[2], e[2])};
  const double ew[3] = {l2[0] * (l2[1] + l2[2] - l2[0]), l2[1] * (l2[2] + l2[0] - l2[1]),
                        l2[2] * (l2[0] + l2[1] - l2[2])};
  if (ew[0] <= 0.0) {
    out[1] = -0.25 * l2[2] * area / glm::dot(e[0], e[2]);
    out[2] = -0.25 * l2[1] * area / glm::dot(e[0], e[1]);
    out[0] = area - out[1] - out[2];
  } else if (ew[1] <= 0.0) {
    out[2] = -0.25 * l2[0] * area / glm::dot(e[1], e[0]);
    out[0] = -0.25 * l2[2] * area / glm::dot(e[1], e[2]);
    out[1] = area - out[2] - out[0];
  } else if (ew[2] <= 0.0) {
    out[0] = -0.25 * l2[1] * area / glm::dot(e[2], e[1]);
    out[1] = -0.25 * l2[0] * area / glm::dot(e[2], e[0]);
    out[2] = area - out[0] - out[1];
  } else {
    const double scale = 0.5 * area / (ew[0] + ew[1] + ew[2]);
    for (int j = 0; j < 3; ++j) out[j] = scale * (ew[(j + 1) % 3] + ew[(j + 2) % 3]);
  }
}

}  // namespace

std::vector<glm::mat3> estimate_curvature_tensors(const TriangleMesh& mesh, const Topology& topology,
                                                  const CurvatureOptions& options) {
  const std::size_t nv = mesh.vertex_count();
  const std::size_t nw = topology.welded_positions.size();
  const bool use_mesh_normals = options.normals == CurvatureOptions::Normals::Mesh && mesh.normals.size() == nv;

  // Geometric normals per welded vertex (Max 1999: face normals weighted by 1 / (|e1|^2 |e2|^2)).
  std::vector<glm::dvec3> geometric(nw, glm::dvec3(0));
  for (std::size_t f = 0; f + 2 < topology.triangles.size(); f += 3) {
    const std::uint32_t* w = &topology.triangles[f];
    for (int j = 0; j < 3; ++j) {
      const glm::dvec3 p = topology.welded_positions[w[j]];
      const glm::dvec3 a = glm::dvec3(topology.welded_positions[w[(j + 1) % 3]]) - p;
      const glm::dvec3 b = glm::dvec3(topology.welded_positions[w[(j + 2) % 3]]) - p;
      const double l = glm::dot(a, a) * glm::dot(b, b);
      if (l > 0.0) geometric[w[j]] += glm::cross(a, b) / l;
    }
  }

  // Normal groups: mesh vertices that weld together and (in Mesh mode) share a normal.
  std::vector<std::uint32_t> group(nv);
  std::vector<glm::dvec3> group_normal;
  {
    const double crease_cos = std::cos(double(options.crease_degrees) * 3.14159265358979323846 / 180.0);
    std::vector<std::vector<std::uint32_t>> groups_at(nw);
    for (std::size_t v = 0; v < nv; ++v) {
      const std::uint32_t w = topology.welded_index[v];
      std::int64_t found = -1;
      if (use_mesh_normals) {
        for (std::uint32_t g : groups_at[w])
          if (glm::dot(glm::normalize(group_normal[g]), glm::dvec3(mesh.normals[v])) >= crease_cos) {
            found = g;
            break;
          }
      } else if (!groups_at[w].empty()) {
        found = groups_at[w].front();
      }
      if (found < 0) {
        found = std::int64_t(group_normal.size());
        group_normal.push_back(glm::dvec3(0));
        groups_at[w].push_back(std::uint32_t(found));
      }
      group[v] = std::uint32_t(found);
      if (use_mesh_normals) group_normal[std::size_t(found)] += glm::dvec3(mesh.normals[v]);
    }
    if (!use_mesh_normals)
      for (std::size_t w = 0; w < nw; ++w)
        for (std::uint32_t g : groups_at[w]) group_normal[g] = geometric[w];
    for (auto& n : group_normal) {
      const double l = glm::length(n);
      n = l > 0.0 ? n / l : glm::dvec3(0, 0, 1);
    }
  }

  std::vector<glm::dmat3> sum(group_normal.size(), glm::dmat3(0.0));
  std::vector<double> weight(group_normal.size(), 0.0);
  for (std::size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
    const std::uint32_t g[3] = {group[mesh.indices[f]], group[mesh.indices[f + 1]], group[mesh.indices[f + 2]]};
    const std::uint32_t* w = &topology.triangles[f];
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
    const glm::dvec3 p[3] = {topology.welded_positions[w[0]], topology.welded_positions[w[1]],
                             topology.welded_positions[w[2]]};
    const glm::dvec3 n[3] = {group_normal[g[0]], group_normal[g[1]], group_normal[g[2]]};
    // Edge j is opposite corner j, from corner j+1 to corner j+2 (trimesh2's e[j] = v[PREV] - v[NEXT]).
    const glm::dvec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const glm::dvec3 face_cross = glm::cross(e[0], e[1]);
    const double area2 = glm::length(face_cross);
    if (!(area2 > 0.0)) continue;
    const glm::dvec3 t = glm::normalize(e[0]);
    const glm::dvec3 nf = face_cross / area2;
    const glm::dvec3 b = glm::cross(nf, t);
    // Least squares for (e, f, g) from II(e_j) = n[j+2] - n[j+1] (3 edges x 2 equations).
    double m[3] = {0, 0, 0};
    double wm[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int j = 0; j < 3; ++j) {
      const double u = glm::dot(e[j], t), v = glm::dot(e[j], b);
      wm[0][0] += u * u;
      wm[0][1] += u * v;
      wm[2][2] += v * v;
      const glm::dvec3 dn = n[(j + 2) % 3] - n[(j + 1) % 3];
      const double dnu = glm::dot(dn, t), dnv = glm::dot(dn, b);
      m[0] += dnu * u;
      m[1] += dnu * v + dnv * u;
      m[2] += dnv * v;
    }
    wm[1][1] = wm[0][0] + wm[2][2];
    wm[1][2] = wm[0][1];
    wm[1][0] = wm[0][1];
    wm[2][1] = wm[1][2];
    // Solve the symmetric 3x3 system (Cramer; it is well conditioned for non-degenerate triangles).
    const glm::dmat3 a(wm[0][0], wm[1][0], wm[2][0], wm[0][1], wm[1][1], wm[2][1], wm[0][2], wm[1][2], wm[2][2]);
    const double det = glm::determinant(a);
    if (!(std::abs(det) > 1e-30)) continue;
    const glm::dvec3 x = glm::inverse(a) * glm::dvec3(m[0], m[1], m[2]);
    const glm::dmat3 face_tensor = x.x * glm::outerProduct(t, t) + x.y * (glm::outerProduct(t, b) + glm::outerProduct(b, t)) +
                                   x.z * glm::outerProduct(b, b);
    double areas[3];
    corner_areas(e, 0.5 * area2, areas);
    for (int j = 0; j < 3; ++j) {
      const glm::dmat3 r = rotation_between(nf, n[j]);
      sum[g[j]] += areas[j] * (r * face_tensor * glm::transpose(r));
      weight[g[j]] += areas[j];
    }
  }

  std::vector<glm::mat3> out(nv, glm::mat3(0.0f));
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t gi = group[v];
    if (weight[gi] <= 0.0) continue;
    glm::dmat3 s = sum[gi] / weight[gi];
    // Project onto the tangent plane of the group normal and symmetrize (P S P).
    const glm::dmat3 proj = glm::dmat3(1.0) - glm::outerProduct(group_normal[gi], group_normal[gi]);
    s = proj * (0.5 * (s + glm::transpose(s))) * proj;
    out[v] = glm::mat3(s);
  }
  return out;
}

glm::vec3 tensor_in_frame(const glm::mat3& s, const glm::vec3& t, const glm::vec3& b) {
  return {glm::dot(t, s * t), glm::dot(t, s * b), glm::dot(b, s * b)};
}

glm::mat3 tensor_from_frame(const glm::vec3& k, const glm::vec3& t, const glm::vec3& b) {
  return k.x * glm::outerProduct(t, t) + k.y * (glm::outerProduct(t, b) + glm::outerProduct(b, t)) +
         k.z * glm::outerProduct(b, b);
}

void tangent_frame(const glm::vec3& normal, const glm::vec4& tangent, glm::vec3& t, glm::vec3& b) {
  t = glm::vec3(tangent) - normal * glm::dot(normal, glm::vec3(tangent));
  t = glm::dot(t, t) > 1e-20f ? glm::normalize(t) : any_perpendicular(normal);
  b = glm::cross(normal, t) * (tangent.w < 0.0f ? -1.0f : 1.0f);
}

void store_curvatures(TriangleMesh& mesh, const std::vector<glm::mat3>& tensors) {
  mesh.curvatures.assign(mesh.vertex_count(), glm::vec3(0));
  for (std::size_t v = 0; v < mesh.vertex_count() && v < tensors.size(); ++v) {
    glm::vec3 t, b;
    tangent_frame(mesh.normals[v], mesh.tangents[v], t, b);
    mesh.curvatures[v] = tensor_in_frame(tensors[v], t, b);
  }
}

float cubic_form(const glm::vec4& c, const glm::vec2& x, const glm::vec2& y, const glm::vec2& z) {
  // The symmetric tensor's components by how many of the three indices are 2: c111, c112, c122, c222.
  float sum = 0.0f;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) sum += c[i + j + k] * x[i] * y[j] * z[k];
  return sum;
}

void store_curvature_rates(TriangleMesh& mesh, const Topology& topology, const std::vector<glm::mat3>& tensors) {
  const std::size_t welded = topology.welded_positions.size();
  // Per welded vertex, the area-weighted sum of its triangles' forms as a world-space 3x3x3 tensor.
  std::vector<std::array<double, 27>> sum(welded);
  for (auto& s : sum) s.fill(0.0);
  std::vector<double> weight(welded, 0.0);
  for (std::size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
    const std::uint32_t v[3] = {mesh.indices[f], mesh.indices[f + 1], mesh.indices[f + 2]};
    if (v[0] >= tensors.size() || v[1] >= tensors.size() || v[2] >= tensors.size()) continue;
    const glm::dvec3 p0 = mesh.positions[v[0]], p1 = mesh.positions[v[1]], p2 = mesh.positions[v[2]];
    const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0);
    const double area = 0.5 * glm::length(cross);
    if (!(area > 1e-20)) continue;
    const glm::dvec3 n = cross / (2.0 * area), e1 = glm::normalize(p1 - p0), e2 = glm::cross(n, e1);
    glm::dvec3 ii[3];  // each corner's (k11, k12, k22) in the triangle's frame (e1, e2)
    for (int c = 0; c < 3; ++c) {
      const glm::dmat3 s = tensors[v[c]];
      ii[c] = {glm::dot(e1, s * e1), glm::dot(e1, s * e2), glm::dot(e2, s * e2)};
    }
    // dII along edge (x, y): (a x + b y, b x + c y, c x + d y) for C = (a, b, c, d); normal equations.
    glm::dmat4 ata(0.0);
    glm::dvec4 atb(0.0);
    for (int c = 0; c < 3; ++c) {
      const int from = c, to = (c + 1) % 3;
      const glm::dvec3 e = glm::dvec3(mesh.positions[v[to]]) - glm::dvec3(mesh.positions[v[from]]);
      const double x = glm::dot(e, e1), y = glm::dot(e, e2);
      const glm::dvec3 d = ii[to] - ii[from];
      const glm::dvec4 rows[3] = {{x, y, 0, 0}, {0, x, y, 0}, {0, 0, x, y}};
      for (int r = 0; r < 3; ++r) {
        ata += glm::outerProduct(rows[r], rows[r]);
        atb += rows[r] * d[r];
      }
    }
    if (!(std::abs(glm::determinant(ata)) > 1e-30)) continue;
    const glm::dvec4 form = glm::inverse(ata) * atb;
    // The form in world space: T_ijk = sum over frame indices of C_abc e_a,i e_b,j e_c,k.
    const glm::dvec3 basis[2] = {e1, e2};
    std::array<double, 27> world{};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) {
          const double value = form[a + b + c];
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              for (int k = 0; k < 3; ++k) world[std::size_t(9 * i + 3 * j + k)] += value * basis[a][i] * basis[b][j] * basis[c][k];
        }
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t w = topology.welded_index[v[c]];
      for (std::size_t q = 0; q < 27; ++q) sum[w][q] += area * world[q];
      weight[w] += area;
    }
  }
  mesh.curvature_rates.assign(mesh.vertex_count(), glm::vec4(0.0f));
  for (std::size_t v = 0; v < mesh.vertex_count() && v < topology.welded_index.size(); ++v) {
    const std::uint32_t w = topology.welded_index[v];
    if (!(weight[w] > 0.0) || v >= mesh.tangents.size()) continue;
    glm::vec3 t, b;
    tangent_frame(mesh.normals[v], mesh.tangents[v], t, b);
    const auto at = [&](const glm::dvec3& x, const glm::dvec3& y, const glm::dvec3& z) {
      double s = 0.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) s += sum[w][std::size_t(9 * i + 3 * j + k)] * x[i] * y[j] * z[k];
      return float(s / weight[w]);
    };
    const glm::dvec3 tt = t, bb = b;
    mesh.curvature_rates[v] = {at(tt, tt, tt), at(tt, tt, bb), at(tt, bb, bb), at(bb, bb, bb)};
  }
}

PrincipalCurvatures principal_curvatures(const glm::vec3& k) {
  PrincipalCurvatures p;
  const float mean = 0.5f * (k.x + k.z);
  const float half_diff = 0.5f * (k.x - k.z);
  const float root = std::sqrt(half_diff * half_diff + k.y * k.y);
  p.k1 = mean + root;
  p.k2 = mean - root;
  const float angle = 0.5f * std::atan2(2.0f * k.y, k.x - k.z);
  p.direction1 = {std::cos(angle), std::sin(angle)};
  return p;
}

float normal_curvature(const glm::vec3& k, float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return k.x * c * c + 2.0f * k.y * c * s + k.z * s * s;
}

}  // namespace mesotile::geometry
