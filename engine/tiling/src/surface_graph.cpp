#include "surface_graph.h"

#include <cmath>
#include <unordered_map>

namespace mesotile::tiling::detail {

namespace {

// Whether the edge that triangle f runs from corner i to i + 1 and triangle h runs back (from
// corner j) is a hard edge: split normals at an end, and a turn of at least kCreaseDegrees.
bool hard_edge(const geometry::TriangleMesh& mesh, const SurfaceGraph& g, std::size_t f, int i, std::size_t h, int j) {
  if (mesh.normals.size() != mesh.positions.size()) return false;
  const auto normal = [&](std::size_t face, int corner) {
    return glm::dvec3(mesh.normals[mesh.indices[3 * face + std::size_t((corner % 3 + 3) % 3)]]);
  };
  // f's corner i meets h's corner j + 1, f's corner i + 1 meets h's corner j.
  const double split = std::cos(glm::radians(1.0));
  const bool split_normals = glm::dot(normal(f, i), normal(h, j + 1)) < split || glm::dot(normal(f, i + 1), normal(h, j)) < split;
  if (!split_normals) return false;
  const auto face_normal = [&](std::size_t face) {
    const auto& v = g.faces[face];
    return glm::normalize(glm::cross(g.positions[v[1]] - g.positions[v[0]], g.positions[v[2]] - g.positions[v[0]]));
  };
  return glm::dot(face_normal(f), face_normal(h)) <= std::cos(glm::radians(kCreaseDegrees));
}

}  // namespace

SurfaceGraph build_surface_graph(const geometry::TriangleMesh& mesh, bool cut_hard_edges) {
  SurfaceGraph g;
  g.topology = geometry::weld(mesh);
  g.positions.assign(g.topology.welded_positions.begin(), g.topology.welded_positions.end());
  const std::size_t n = mesh.triangle_count();
  g.faces.resize(n);
  g.degenerate.assign(n, 0);
  g.face_edges.assign(n, {-1, -1, -1});
  const geometry::Bounds box = mesh.bounds();
  const double diagonal = box.empty() ? 0.0 : double(glm::length(box.max - box.min));
  // A triangle whose area is below this is a sliver no gradient can be taken on (1e-12 of the
  // bounding box's diagonal squared: far below any triangle a model means to draw).
  const double min_area = 1e-12 * diagonal * diagonal;
  std::unordered_map<std::uint64_t, std::int32_t> by_key;
  by_key.reserve(3 * n);
  for (std::size_t f = 0; f < n; ++f) {
    for (int i = 0; i < 3; ++i) g.faces[f][std::size_t(i)] = g.topology.triangles[3 * f + std::size_t(i)];
    const auto& v = g.faces[f];
    const glm::dvec3 e1 = g.positions[v[1]] - g.positions[v[0]], e2 = g.positions[v[2]] - g.positions[v[0]];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || 0.5 * glm::length(glm::cross(e1, e2)) <= min_area) {
      g.degenerate[f] = 1;
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      std::uint32_t a = v[std::size_t(i)], b = v[std::size_t((i + 1) % 3)];
      if (a > b) std::swap(a, b);
      const std::uint64_t key = (std::uint64_t(a) << 32) | b;
      const auto [it, inserted] = by_key.emplace(key, std::int32_t(g.edges.size()));
      if (inserted) {
        SurfaceGraph::Edge e;
        e.a = a;
        e.b = b;
        e.f0 = std::int32_t(f);
        e.c0 = i;
        g.edges.push_back(e);
        g.face_edges[f][std::size_t(i)] = it->second;
        continue;
      }
      SurfaceGraph::Edge& e = g.edges[std::size_t(it->second)];
      if (e.f1 >= 0 || e.crease) {  // a third face: leave it on its own side (a boundary edge for it)
        if (g.non_manifold_edges++ == 0) g.first_non_manifold = it->second;
        continue;
      }
      // Consistent orientation: the second face runs the edge the other way.
      if (g.faces[std::size_t(e.f0)][std::size_t(e.c0)] == v[std::size_t(i)]) {
        if (g.inconsistent_edges++ == 0) g.first_inconsistent = it->second;
        continue;
      }
      if (cut_hard_edges && hard_edge(mesh, g, std::size_t(e.f0), e.c0, f, i)) {
        // Cut open: this side becomes a boundary edge of its own.
        e.crease = true;
        e.twin = std::int32_t(g.edges.size());
        ++g.crease_edges;
        SurfaceGraph::Edge other;
        other.a = a;
        other.b = b;
        other.f0 = std::int32_t(f);
        other.c0 = i;
        other.crease = true;
        other.twin = it->second;
        g.face_edges[f][std::size_t(i)] = std::int32_t(g.edges.size());
        g.edges.push_back(other);
        continue;
      }
      e.f1 = std::int32_t(f);
      e.c1 = i;
      g.face_edges[f][std::size_t(i)] = it->second;
    }
  }
  return g;
}

std::vector<FaceFrame> face_frames(const SurfaceGraph& g) {
  std::vector<FaceFrame> frames(g.faces.size());
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    if (g.degenerate[f]) continue;
    const auto& v = g.faces[f];
    const glm::dvec3 p0 = g.positions[v[0]], a = g.positions[v[1]] - p0, b = g.positions[v[2]] - p0;
    FaceFrame& fr = frames[f];
    const glm::dvec3 c = glm::cross(a, b);
    fr.area = 0.5 * glm::length(c);
    fr.n = glm::normalize(c);
    fr.e1 = glm::normalize(a);
    fr.e2 = glm::cross(fr.n, fr.e1);
    fr.corners = {glm::dvec2(0.0), glm::dvec2(glm::length(a), 0.0), glm::dvec2(glm::dot(b, fr.e1), glm::dot(b, fr.e2))};
  }
  return frames;
}

}  // namespace mesotile::tiling::detail
