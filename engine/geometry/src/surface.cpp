#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/geometry/tangents.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace mesotile::geometry {

namespace {

Range range_of(std::vector<float> values) {
  Range r;
  values.erase(std::remove_if(values.begin(), values.end(), [](float x) { return !std::isfinite(x); }), values.end());
  if (values.empty()) return r;
  const auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  r.median = *mid;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  r.min = *lo;
  r.max = *hi;
  return r;
}

void validate(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.indices.size() % 3 != 0) {
    std::ostringstream out;
    out << "index count " << mesh.indices.size() << " is not a multiple of 3";
    throw Error(ErrorId::MeshInvalid, what, out.str());
  }
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.vertex_count()) {
      std::ostringstream out;
      out << "index " << i << " is " << mesh.indices[i] << ", past the vertex count " << mesh.vertex_count();
      throw Error(ErrorId::MeshInvalid, what, out.str(), "indices below the vertex count");
    }
  if (mesh.normals.size() != mesh.vertex_count())
    throw Error(ErrorId::MeshInvalid, what, "no per-vertex normals", "normals (make_flat_normals makes them)");
}

// Charts: triangles joined across a welded edge when both endpoints have the same UVs on both sides.
void count_charts(const TriangleMesh& mesh, const Topology& topology, SurfaceReport& report) {
  const std::size_t faces = mesh.triangle_count();
  std::vector<std::uint32_t> parent(faces);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  struct Side {
    std::uint32_t face;
    glm::vec2 uv_a, uv_b;
  };
  std::unordered_map<std::uint64_t, Side> first;
  first.reserve(mesh.indices.size());
  const float eps = 1e-6f;
  for (std::size_t f = 0; f < faces; ++f)
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t ia = mesh.indices[3 * f + j], ib = mesh.indices[3 * f + (j + 1) % 3];
      std::uint32_t a = topology.welded_index[ia], b = topology.welded_index[ib];
      glm::vec2 ua = mesh.uvs[ia], ub = mesh.uvs[ib];
      if (a == b) continue;
      if (a > b) {
        std::swap(a, b);
        std::swap(ua, ub);
      }
      const std::uint64_t key = (std::uint64_t(a) << 32) | b;
      const auto it = first.find(key);
      if (it == first.end()) {
        first.emplace(key, Side{std::uint32_t(f), ua, ub});
        continue;
      }
      const Side& s = it->second;
      if (glm::all(glm::lessThan(glm::abs(s.uv_a - ua), glm::vec2(eps))) &&
          glm::all(glm::lessThan(glm::abs(s.uv_b - ub), glm::vec2(eps))))
        parent[find(std::uint32_t(f))] = find(s.face);
      else
        ++report.uv_seam_edges;
    }
  for (std::size_t f = 0; f < faces; ++f)
    if (find(std::uint32_t(f)) == f) ++report.uv_charts;
}

}  // namespace

SurfaceReport prepare_surface(TriangleMesh& mesh, const std::string& what, const SurfaceOptions& options) {
  validate(mesh, what);
  SurfaceReport report;
  report.has_uvs = !mesh.uvs.empty() && mesh.uvs.size() == mesh.vertex_count();
  const bool file_tangents = options.keep_mesh_tangents && !mesh.tangents.empty() && mesh.tangents.size() == mesh.vertex_count();
  if (file_tangents) {
    orthonormalize_tangents(mesh);
  } else {
    report.handedness_splits = generate_tangents(mesh);
    report.tangents_generated = true;
  }
  report.topology = weld(mesh, options.weld);
  const auto tensors = estimate_curvature_tensors(mesh, report.topology, options.curvature);
  store_curvatures(mesh, tensors);
  store_curvature_rates(mesh, report.topology, tensors);
  compute_tile_scales(mesh);
  if (report.has_uvs) count_charts(mesh, report.topology, report);

  std::vector<float> k1(mesh.vertex_count()), k2(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const PrincipalCurvatures p = principal_curvatures(mesh.curvatures[v]);
    k1[v] = p.k1;
    k2[v] = p.k2;
  }
  report.k1 = range_of(k1);
  report.k2 = range_of(k2);
  if (report.has_uvs) {
    report.tile_scale = range_of(mesh.tile_scales);
    report.anisotropy = range_of(mesh.tile_anisotropy);
    report.anisotropic_vertices = std::size_t(
        std::count_if(mesh.tile_anisotropy.begin(), mesh.tile_anisotropy.end(), [](float a) { return a > 1.5f; }));
  } else {
    report.anisotropy = Range{1, 1, 1};
  }
  if (options.warn) {
    warn_if_not_closed_manifold(report.topology, what);
    warn_if_anisotropic_uvs(report, mesh.vertex_count(), what);
  }
  return report;
}

void warn_if_anisotropic_uvs(const SurfaceReport& report, std::size_t vertices, const std::string& what) {
  if (report.anisotropic_vertices > 0)
    log::warn(what, ": UV density differs by more than 1.5x between u and v at ", report.anisotropic_vertices, " of ",
              vertices, " vertices (max ", report.anisotropy.max,
              "); VDM assumes an isotropic tile, so tiles look stretched there (tiling.mode = \"auto\" makes its own coordinates)");
}

void require_vdm_attributes(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.uvs.empty() || mesh.uvs.size() != mesh.vertex_count())
    throw Error(ErrorId::MeshInvalid, what, "has no texture coordinates, so a VDM material cannot be bound to it",
                "TEXCOORD_0 on every primitive that uses a VDM material");
  if (mesh.normals.size() != mesh.vertex_count() || mesh.tangents.size() != mesh.vertex_count())
    throw Error(ErrorId::MeshInvalid, what, "has no normals or tangents", "a mesh passed through prepare_surface");
}

}  // namespace mesotile::geometry
