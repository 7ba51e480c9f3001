#include <mesotile/core/error.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/geometry/subdivision.h>
#include <mesotile/geometry/tangents.h>

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <tuple>

namespace mesotile::geometry {

namespace {

constexpr float pi = glm::pi<float>();

// A (columns + 1) x (rows + 1) vertex grid from a surface function f(i, j) -> (position, normal,
// uv), with triangles (a, b, d), (a, d, c) counter-clockwise in (u, v). Triangles with a
// degenerate (collapsed) edge at a pole are skipped: `skip_first_row` / `skip_last_row`.
using GridVertex = std::tuple<glm::vec3, glm::vec3, glm::vec2>;
TriangleMesh grid(const std::string& name, int columns, int rows, const std::function<GridVertex(int, int)>& f,
                  bool skip_first_row = false, bool skip_last_row = false) {
  TriangleMesh mesh;
  mesh.name = name;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) {
      const auto [p, n, uv] = f(i, j);
      mesh.positions.push_back(p);
      mesh.normals.push_back(glm::normalize(n));
      mesh.uvs.push_back(uv);
    }
  const int stride = columns + 1;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const auto a = std::uint32_t(j * stride + i), b = a + 1, c = a + std::uint32_t(stride), d = c + 1;
      if (!(skip_first_row && j == 0)) mesh.indices.insert(mesh.indices.end(), {a, b, d});
      if (!(skip_last_row && j == rows - 1)) mesh.indices.insert(mesh.indices.end(), {a, d, c});
    }
  return mesh;
}

// Flips v (v' = v_max - v) so that the texture is upright seen from outside with v_max whole: glTF's
// v runs down the image, so B = cross(N, T) (w = +1) points toward -v. Then tangents along +u.
TriangleMesh upright_with_tangents(TriangleMesh mesh) {
  float v_max = 0.0f;
  for (const auto& uv : mesh.uvs) v_max = std::max(v_max, uv.y);
  for (auto& uv : mesh.uvs) uv.y = v_max - uv.y;
  generate_tangents(mesh);
  return mesh;
}

}  // namespace

TriangleMesh make_uv_sphere(float radius, int segments, int rings, float u_tiles, float v_tiles) {
  MESOTILE_ASSERT(radius > 0.0f && segments >= 3 && rings >= 2, "sphere parameters");
  TriangleMesh mesh;
  mesh.name = "uv_sphere";
  // Vertices on a (segments + 1) x (rings + 1) grid; the first and last columns coincide in
  // position (the wrap seam) and differ in u by exactly u_tiles.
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
      mesh.uvs.push_back({u * u_tiles, v * v_tiles});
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

TriangleMesh make_torus(float major_radius, float minor_radius, int segments, int sides, int u_tiles, int v_tiles) {
  MESOTILE_ASSERT(major_radius > minor_radius && minor_radius > 0.0f && segments >= 3 && sides >= 3, "torus parameters");
  auto mesh = grid("torus", segments, sides, [&](int i, int j) {
    // Exact angles at the seam (i = segments, j = sides) so welded positions coincide.
    const float theta = i == segments ? 0.0f : 2.0f * pi * float(i) / float(segments);
    const float phi = j == sides ? 0.0f : 2.0f * pi * float(j) / float(sides);
    const glm::vec3 n(std::cos(phi) * std::sin(theta), std::sin(phi), std::cos(phi) * std::cos(theta));
    const glm::vec3 center(major_radius * std::sin(theta), 0.0f, major_radius * std::cos(theta));
    const glm::vec2 uv(float(u_tiles) * float(i) / float(segments), float(v_tiles) * float(j) / float(sides));
    return GridVertex{center + minor_radius * n, n, uv};
  });
  return upright_with_tangents(std::move(mesh));
}

TriangleMesh make_cylinder(float radius, float height, int segments, int rows, int u_tiles) {
  MESOTILE_ASSERT(radius > 0.0f && height > 0.0f && segments >= 3 && rows >= 1, "cylinder parameters");
  const float tile = 2.0f * pi * radius / float(u_tiles);
  auto mesh = grid("cylinder", segments, rows, [&](int i, int j) {
    const float theta = i == segments ? 0.0f : 2.0f * pi * float(i) / float(segments);
    const float y = height * float(j) / float(rows);
    const glm::vec3 n(std::sin(theta), 0.0f, std::cos(theta));
    return GridVertex{radius * n + glm::vec3(0, y, 0), n, {float(u_tiles) * float(i) / float(segments), y / tile}};
  });
  return upright_with_tangents(std::move(mesh));
}

TriangleMesh make_torus_knot(int p, int q, float radius, float amplitude, float tube_radius, int segments, int sides,
                             int v_tiles) {
  MESOTILE_ASSERT(segments >= 8 && sides >= 3 && tube_radius > 0.0f, "torus knot parameters");
  auto curve = [&](double t) {
    const double r = radius + amplitude * std::cos(q * t);
    return glm::dvec3(r * std::cos(p * t), amplitude * std::sin(q * t), r * std::sin(p * t));
  };
  const double two_pi = 2.0 * 3.14159265358979323846;
  std::vector<glm::dvec3> c(std::size_t(segments) + 1), t(c.size()), n(c.size());
  double length = 0.0;
  for (int i = 0; i <= segments; ++i) {
    const double s = two_pi * i / segments;
    c[std::size_t(i)] = curve(s);
    t[std::size_t(i)] = glm::normalize(curve(s + 1e-4) - curve(s - 1e-4));
    if (i > 0) length += glm::length(c[std::size_t(i)] - c[std::size_t(i) - 1]);
  }
  // Rotation-minimizing frame by double reflection (Wang, Juettler, Zheng, Liu 2008).
  n[0] = glm::normalize(glm::cross(t[0], glm::dvec3(0, 1, 0)));
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const glm::dvec3 v1 = c[i + 1] - c[i];
    const double c1 = glm::dot(v1, v1);
    const glm::dvec3 rl = n[i] - (2.0 / c1) * glm::dot(v1, n[i]) * v1;
    const glm::dvec3 tl = t[i] - (2.0 / c1) * glm::dot(v1, t[i]) * v1;
    const glm::dvec3 v2 = t[i + 1] - tl;
    const double c2 = glm::dot(v2, v2);
    n[i + 1] = c2 > 0.0 ? rl - (2.0 / c2) * glm::dot(v2, rl) * v2 : rl;
  }
  // Spread the closing twist (angle from the last frame to the first) evenly along the curve.
  const glm::dvec3 last = n.back(), first = n.front();
  const double twist = std::atan2(glm::dot(glm::cross(last, first), t.front()), glm::dot(last, first));
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double a = twist * double(i) / segments;
    const glm::dvec3 b = glm::cross(t[i], n[i]);
    n[i] = std::cos(a) * n[i] + std::sin(a) * b;
  }
  n.back() = n.front();
  c.back() = c.front();
  const int u_tiles = std::max(1, int(std::lround(length / (two_pi * tube_radius) * v_tiles)));
  auto mesh = grid("torus_knot", segments, sides, [&](int i, int j) {
    // phi runs from -B toward N-... chosen so that cross(dP/du, dP/dv) is outward.
    const double phi = j == sides ? 0.0 : -two_pi * j / sides;
    const std::size_t k = std::size_t(i);
    const glm::dvec3 b = glm::cross(t[k], n[k]);
    const glm::dvec3 normal = std::cos(phi) * n[k] + std::sin(phi) * b;
    const glm::vec2 uv(float(u_tiles) * float(i) / float(segments), float(v_tiles) * float(j) / float(sides));
    return GridVertex{glm::vec3(c[k] + double(tube_radius) * normal), glm::vec3(normal), uv};
  });
  mesh.name = "torus_knot";
  return upright_with_tangents(std::move(mesh));
}

TriangleMesh make_capsule(float radius, float length, int segments, int rings, int rows, int u_tiles) {
  MESOTILE_ASSERT(radius > 0.0f && length >= 0.0f && segments >= 3 && rings >= 2 && rows >= 1, "capsule parameters");
  const float tile = 2.0f * pi * radius / float(u_tiles);  // metres per UV unit
  const int total = 2 * rings + rows;
  auto mesh = grid("capsule", segments, total, [&](int i, int j) {
    const float theta = i == segments ? 0.0f : 2.0f * pi * float(i) / float(segments);
    float latitude, y, arc;
    if (j <= rings) {  // south hemisphere
      latitude = -0.5f * pi + 0.5f * pi * float(j) / float(rings);
      y = -0.5f * length;
      arc = radius * (latitude + 0.5f * pi);
    } else if (j <= rings + rows) {
      latitude = 0.0f;
      y = -0.5f * length + length * float(j - rings) / float(rows);
      arc = radius * 0.5f * pi + (y + 0.5f * length);
    } else {
      latitude = 0.5f * pi * float(j - rings - rows) / float(rings);
      y = 0.5f * length;
      arc = radius * 0.5f * pi + length + radius * latitude;
    }
    const glm::vec3 n(std::cos(latitude) * std::sin(theta), std::sin(latitude), std::cos(latitude) * std::cos(theta));
    const glm::vec3 pos = (j == 0 || j == total) ? glm::vec3(0, y + radius * n.y, 0) : radius * n + glm::vec3(0, y, 0);
    return GridVertex{pos, n, {float(u_tiles) * float(i) / float(segments), arc / tile}};
  }, true, true);
  return upright_with_tangents(std::move(mesh));
}

TriangleMesh make_rounded_box(const glm::vec3& half_extents, float radius, float resolution, float tile_size) {
  MESOTILE_ASSERT(radius > 0.0f && glm::all(glm::greaterThan(half_extents, glm::vec3(radius))), "rounded box parameters");
  const glm::vec3 inner = half_extents - radius;
  // Per axis: samples of the arc-length coordinate a in [-A, A], A = inner + radius pi / 4 (each
  // face covers half of each rounded edge), and the grid coordinate g on the face plane that
  // projects to the arc point at a.
  struct Axis {
    std::vector<float> arc, g;
    int tiles = 1;
    float extent = 0;
  };
  Axis axes[3];
  for (int k = 0; k < 3; ++k) {
    Axis& ax = axes[k];
    ax.extent = inner[k] + radius * 0.25f * pi;
    const int n = std::max(4, int(std::ceil(2.0f * ax.extent * resolution)));
    ax.tiles = std::max(1, int(std::lround(2.0f * ax.extent / tile_size)));
    for (int i = 0; i <= n; ++i) {
      const float a = -ax.extent + 2.0f * ax.extent * float(i) / float(n);
      const float m = std::abs(a);
      const float g = m <= inner[k] ? m : inner[k] + radius * std::tan(std::min((m - inner[k]) / radius, 0.25f * pi));
      ax.arc.push_back(a);
      ax.g.push_back(std::copysign(g, a));
    }
  }
  TriangleMesh mesh;
  mesh.name = "rounded_box";
  // Faces: normal axis, u axis, v axis with signs such that cross(u, v) = normal.
  struct Face {
    int axis;
    float sign;
    int u_axis;
    float u_sign;
    int v_axis;
    float v_sign;
  };
  const Face faces[6] = {{0, 1, 2, -1, 1, 1}, {0, -1, 2, 1, 1, 1}, {1, 1, 0, 1, 2, -1},
                         {1, -1, 0, 1, 2, 1}, {2, 1, 0, 1, 1, 1},  {2, -1, 0, -1, 1, 1}};
  for (const Face& face : faces) {
    const Axis& au = axes[face.u_axis];
    const Axis& av = axes[face.v_axis];
    const auto base = std::uint32_t(mesh.positions.size());
    const int nu = int(au.arc.size()) - 1, nv = int(av.arc.size()) - 1;
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) {
        // Walk u and v in their signed directions so that (i, j) increases along +u, +v.
        const int iu = face.u_sign > 0 ? i : nu - i;
        const int jv = face.v_sign > 0 ? j : nv - j;
        glm::vec3 g(0);
        g[face.axis] = face.sign * half_extents[face.axis];
        g[face.u_axis] = au.g[std::size_t(iu)];
        g[face.v_axis] = av.g[std::size_t(jv)];
        const glm::vec3 c = glm::clamp(g, -inner, inner);
        const glm::vec3 n = glm::normalize(g - c);
        mesh.positions.push_back(c + radius * n);
        mesh.normals.push_back(n);
        const float u = (face.u_sign * au.arc[std::size_t(iu)] + au.extent) / (2.0f * au.extent) * float(au.tiles);
        const float v = (face.v_sign * av.arc[std::size_t(jv)] + av.extent) / (2.0f * av.extent) * float(av.tiles);
        mesh.uvs.push_back({u, v});
      }
    const auto stride = std::uint32_t(nu + 1);
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const std::uint32_t a = base + std::uint32_t(j) * stride + std::uint32_t(i), b = a + 1, c = a + stride, d = c + 1;
        mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
      }
  }
  return upright_with_tangents(std::move(mesh));
}

TriangleMesh make_genus2(int level, float scale) {
  // Voxels of a 5 x 1 x 3 slab with two holes; the boundary faces of their union form a closed
  // quad mesh of genus 2.
  const int nx = 5, nz = 3;
  auto solid = [&](int x, int y, int z) {
    if (x < 0 || x >= nx || y != 0 || z < 0 || z >= nz) return false;
    return !(z == 1 && (x == 1 || x == 3));
  };
  PolygonMesh poly;
  std::map<std::tuple<int, int, int>, int> vertex_index;
  auto vertex = [&](int x, int y, int z) {
    const auto key = std::make_tuple(x, y, z);
    const auto it = vertex_index.find(key);
    if (it != vertex_index.end()) return it->second;
    const int index = int(poly.positions.size());
    vertex_index.emplace(key, index);
    poly.positions.push_back(glm::vec3(float(x) - 0.5f * nx, float(y) - 0.5f, float(z) - 0.5f * nz));
    return index;
  };
  const glm::ivec3 axis[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int x = 0; x < nx; ++x)
    for (int z = 0; z < nz; ++z) {
      if (!solid(x, 0, z)) continue;
      const glm::ivec3 cell(x, 0, z);
      for (int a = 0; a < 3; ++a)
        for (int s = -1; s <= 1; s += 2) {
          const glm::ivec3 nb = cell + s * axis[a];
          if (solid(nb.x, nb.y, nb.z)) continue;
          // The face's corner at the cell's min corner plus the face offset, and two in-plane axes
          // ordered so that cross(e1, e2) points along s * axis[a] (outward).
          const glm::ivec3 e1 = axis[(a + 1) % 3], e2 = axis[(a + 2) % 3];
          const glm::ivec3 o = cell + (s > 0 ? axis[a] : glm::ivec3(0));
          glm::ivec3 corners[4] = {o, o + e1, o + e1 + e2, o + e2};
          if (s < 0) std::swap(corners[1], corners[3]);
          poly.face_sizes.push_back(4);
          const glm::vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
          for (int k = 0; k < 4; ++k) {
            poly.face_vertices.push_back(vertex(corners[k].x, corners[k].y, corners[k].z));
            poly.face_uvs.push_back(int(poly.uvs.size()));
            poly.uvs.push_back(uv[k]);
          }
        }
    }
  TriangleMesh mesh = subdivide(poly, SubdivisionScheme::CatmullClark, level);
  for (auto& p : mesh.positions) p *= scale;
  mesh.name = "genus2";
  return upright_with_tangents(std::move(mesh));
}

std::vector<ProceduralAsset> procedural_assets() {
  std::vector<ProceduralAsset> assets;
  TriangleMesh sphere = make_uv_sphere(1.0f, 64, 32, 4.0f, 2.0f);
  sphere.tangents.clear();  // regenerated for upright (glTF) UVs
  assets.push_back({"uv_sphere.glb", upright_with_tangents(std::move(sphere)), 0});
  assets.push_back({"torus.glb", make_torus(1.0f, 0.35f, 96, 36, 9, 3), 1});
  assets.push_back({"torus_knot.glb", make_torus_knot(2, 3, 1.0f, 0.4f, 0.18f, 384, 24, 2), 1});
  assets.push_back({"genus2.glb", make_genus2(3, 0.4f), 2});
  assets.push_back({"rounded_box.glb", make_rounded_box({1.0f, 0.6f, 0.6f}, 0.2f, 24.0f, 0.4f), 0, true});
  assets.push_back({"capsule.glb", make_capsule(0.5f, 1.0f, 64, 12, 16, 4), 0});
  // The gallery of assets/scenes/gallery.toml (mesotile-game's default scene): a floor slab, a
  // wall and a pedestal, closed rounded boxes with about one UV unit per metre, so that a material's
  // `repeat` is its tiles per metre on every face. Edges are rounded so that normals and VDM's
  // curvature term see a bend, not a crease; the floor and walls are sampled coarsely (the grid
  // is uniform in arc length and files stay under 1 MB), the pedestal finely.
  assets.push_back({"gallery_floor.glb", make_rounded_box({6.0f, 0.2f, 6.0f}, 0.15f, 6.0f, 1.0f), 0});
  assets.push_back({"gallery_wall.glb", make_rounded_box({6.0f, 1.6f, 0.15f}, 0.1f, 10.0f, 1.0f), 0});
  assets.push_back({"pedestal.glb", make_rounded_box({0.35f, 0.5f, 0.35f}, 0.06f, 40.0f, 1.0f), 0});
  return assets;
}

}  // namespace mesotile::geometry
