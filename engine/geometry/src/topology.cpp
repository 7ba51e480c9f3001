#include <mesotile/core/log.h>
#include <mesotile/geometry/topology.h>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace mesotile::geometry {

namespace {

using WeldedMesh = OpenMesh::TriMesh_ArrayKernelT<>;

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

// Grid hashing with cells of the tolerance's size; a vertex welds to the first representative
// within the tolerance in its own or a neighbouring cell.
std::vector<std::uint32_t> weld_positions(const std::vector<glm::vec3>& positions, float tolerance,
                                          std::vector<glm::vec3>& welded) {
  std::vector<std::uint32_t> index(positions.size());
  if (!(tolerance > 0.0f)) tolerance = 1e-12f;
  const float inv = 1.0f / tolerance;
  // Spatial hash of Teschner et al. 2003 ("Optimized spatial hashing for collision detection"),
  // in unsigned arithmetic: wrapping is intended, and defined only for unsigned integers.
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x) * 73856093u) ^ (std::uint64_t(y) * 19349663u) ^ (std::uint64_t(z) * 83492791u);
  };
  // Cell coordinates clamped to int64's range (a position / tolerance beyond it cannot convert).
  auto cell = [inv](float v) { return std::int64_t(std::clamp(std::floor(double(v) * double(inv)), -9e18, 9e18)); };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  cells.reserve(positions.size());
  const float tolerance2 = tolerance * tolerance;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const glm::vec3 p = positions[i];
    const std::int64_t cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
    std::int64_t found = -1;
    for (std::int64_t dx = -1; dx <= 1 && found < 0; ++dx)
      for (std::int64_t dy = -1; dy <= 1 && found < 0; ++dy)
        for (std::int64_t dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (std::uint32_t w : it->second) {
            const glm::vec3 d = welded[w] - p;
            if (glm::dot(d, d) <= tolerance2) {
              found = w;
              break;
            }
          }
        }
    if (found < 0) {
      found = std::int64_t(welded.size());
      welded.push_back(p);
      cells[key(cx, cy, cz)].push_back(std::uint32_t(found));
    }
    index[i] = std::uint32_t(found);
  }
  return index;
}

struct EdgeUse {
  std::uint32_t count = 0;
  int direction = 0;                  // +1 per use a->b (a < b), -1 per use b->a
  std::uint32_t mesh_a = 0, mesh_b = 0;  // mesh vertices of the first use, at welded a and b
  bool split = false;                 // a later use had different mesh vertices
};

}  // namespace

std::string Topology::summary() const {
  std::ostringstream out;
  if (closed())
    out << "closed";
  else
    out << "open (" << boundary_edges << " boundary edges in " << boundary_loops << " loops)";
  if (!manifold())
    out << ", non-manifold (" << non_manifold_edges << " edges with 3+ triangles, " << inconsistent_edges
        << " inconsistently oriented)";
  out << ", genus " << genus << ", " << components << (components == 1 ? " component" : " components")
      << ", Euler characteristic " << euler_characteristic << ", " << vertices << " vertices, " << faces
      << " triangles";
  return out.str();
}

Topology weld(const TriangleMesh& mesh, const WeldOptions& options) {
  Topology t;
  const Bounds bounds = mesh.bounds();
  const float diagonal = bounds.empty() ? 0.0f : glm::length(bounds.max - bounds.min);
  t.welded_index = weld_positions(mesh.positions, diagonal * options.relative_tolerance, t.welded_positions);
  t.triangles.resize(mesh.indices.size());
  for (std::size_t i = 0; i < mesh.indices.size(); ++i) t.triangles[i] = t.welded_index[mesh.indices[i]];

  const std::size_t nw = t.welded_positions.size();
  UnionFind components(nw);
  std::vector<bool> used(nw, false);
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.indices.size());
  for (std::size_t f = 0; f + 2 < t.triangles.size(); f += 3) {
    const std::uint32_t w[3] = {t.triangles[f], t.triangles[f + 1], t.triangles[f + 2]};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
      ++t.degenerate_triangles;
      continue;
    }
    ++t.faces;
    for (int j = 0; j < 3; ++j) {
      used[w[j]] = true;
      components.unite(w[j], w[(j + 1) % 3]);
      std::uint32_t a = w[j], b = w[(j + 1) % 3];
      std::uint32_t ma = mesh.indices[f + j], mb = mesh.indices[f + (j + 1) % 3];
      int direction = 1;
      if (a > b) {
        std::swap(a, b);
        std::swap(ma, mb);
        direction = -1;
      }
      EdgeUse& e = edges[(std::uint64_t(a) << 32) | b];
      if (e.count == 0) {
        e.mesh_a = ma;
        e.mesh_b = mb;
      } else if (e.mesh_a != ma || e.mesh_b != mb) {
        e.split = true;
      }
      ++e.count;
      e.direction += direction;
    }
  }
  t.edges = edges.size();
  UnionFind loops(nw);
  std::vector<bool> on_boundary(nw, false);
  for (const auto& [key, e] : edges) {
    if (e.count == 1) {
      ++t.boundary_edges;
      const auto a = std::uint32_t(key >> 32), b = std::uint32_t(key & 0xffffffffu);
      on_boundary[a] = on_boundary[b] = true;
      loops.unite(a, b);
    } else if (e.count == 2) {
      if (e.direction != 0) ++t.inconsistent_edges;
      if (e.split) ++t.seam_edges;
    } else {
      ++t.non_manifold_edges;
    }
  }
  for (std::size_t v = 0; v < nw; ++v) {
    if (!used[v]) continue;
    ++t.vertices;
    if (components.find(std::uint32_t(v)) == v) ++t.components;
    if (on_boundary[v] && loops.find(std::uint32_t(v)) == v) ++t.boundary_loops;
  }

  // The half-edge structure (OpenMesh) gives the boundary loops exactly where the surface is a
  // manifold: walk each boundary half-edge cycle once. Faces OpenMesh refuses (complex edges) are
  // left out of it; the counts above, from the edge table, cover them.
  if (t.manifold() && t.boundary_edges > 0) {
    WeldedMesh om;
    std::vector<WeldedMesh::VertexHandle> handles(nw);
    for (std::size_t v = 0; v < nw; ++v) {
      const glm::vec3 p = t.welded_positions[v];
      handles[v] = om.add_vertex(WeldedMesh::Point(p.x, p.y, p.z));
    }
    omerr().disable();
    for (std::size_t f = 0; f + 2 < t.triangles.size(); f += 3) {
      const std::uint32_t* w = &t.triangles[f];
      if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
      om.add_face(handles[w[0]], handles[w[1]], handles[w[2]]);
    }
    omerr().enable();
    std::vector<bool> visited(om.n_halfedges(), false);
    std::size_t loop_count = 0;
    for (auto h : om.halfedges()) {
      if (!h.is_boundary() || visited[h.idx()]) continue;
      ++loop_count;
      auto walk = h;
      do {
        visited[walk.idx()] = true;
        walk = walk.next();
      } while (walk != h && !visited[walk.idx()]);
    }
    t.boundary_loops = loop_count;
  }
  t.euler_characteristic = long(t.vertices) - long(t.edges) + long(t.faces);
  t.genus = (2 * long(t.components) - t.euler_characteristic - long(t.boundary_loops)) / 2;
  return t;
}

void warn_if_not_closed_manifold(const Topology& topology, const std::string& what) {
  if (topology.closed() && topology.manifold()) return;
  log::warn(what, ": welded surface is ", topology.summary(),
            "; it still loads and renders, but VDM silhouettes and curvature are only meaningful on closed "
            "manifolds");
}

}  // namespace mesotile::geometry
