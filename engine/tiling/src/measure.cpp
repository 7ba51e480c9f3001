// What must hold of tile coordinates (docs/TILING.md), measured on any coordinates:
// continuity up to a lattice symmetry across every interior edge, tile width against tile_size,
// anisotropy (the ratio of the map's singular values) and orientation, per face, by area.
#include <mesotile/tiling/tiling.h>

#include "surface_graph.h"

#include <algorithm>
#include <cmath>

namespace mesotile::tiling {
namespace detail {
namespace {

glm::dvec2 turn(int q, glm::dvec2 v) {
  for (int i = 0; i < ((q % 4) + 4) % 4; ++i) v = glm::dvec2(-v.y, v.x);
  return v;
}

}  // namespace

TilingStats measure_graph(const SurfaceGraph& g, const std::vector<FaceFrame>& frames,
                          const std::vector<glm::vec2>& corner_tiles, const TilingOptions& options,
                          std::vector<std::uint32_t>* defects, std::vector<std::uint32_t>* folded) {
  TilingStats s;
  s.vertices = g.topology.vertices;
  s.euler_characteristic = int(g.topology.euler_characteristic);
  struct Sample {
    double anisotropy, area;
  };
  std::vector<Sample> samples;
  std::vector<std::pair<double, double>> widths;  // (width, area)
  double total_area = 0, within = 0;
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    if (g.degenerate[f]) continue;
    ++s.faces;
    const FaceFrame& fr = frames[f];
    const glm::dvec2 t0(corner_tiles[3 * f]), t1(corner_tiles[3 * f + 1]), t2(corner_tiles[3 * f + 2]);
    // J maps the face's frame to tile space: [t1 - t0, t2 - t0] = J [q1 - q0, q2 - q0].
    const glm::dmat2 q(fr.corners[1] - fr.corners[0], fr.corners[2] - fr.corners[0]);
    const glm::dmat2 t(t1 - t0, t2 - t0);
    const glm::dmat2 j = t * glm::inverse(q);
    const double det = glm::determinant(j);
    // Singular values of a 2x2 matrix: sqrt of the eigenvalues of J^T J.
    const glm::dmat2 m = glm::transpose(j) * j;
    const double tr = m[0][0] + m[1][1], dt = glm::determinant(m);
    const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - dt));
    const double s1 = std::sqrt(std::max(0.0, 0.5 * tr + disc)), s2 = std::sqrt(std::max(0.0, 0.5 * tr - disc));
    total_area += fr.area;
    if (s2 <= 1e-12 * std::max(s1, 1e-300) || std::abs(det) < 1e-300) {
      ++s.degenerate_faces;
      if (folded) folded->push_back(std::uint32_t(f));
      samples.push_back({1e9, fr.area});
      continue;
    }
    if (det < 0) {
      ++s.flipped_faces;
      if (folded) folded->push_back(std::uint32_t(f));
    }
    const double width = 1.0 / std::sqrt(s1 * s2);  // metres per tile
    widths.emplace_back(width, fr.area);
    if (std::abs(width - options.tile_size) <= 0.2 * options.tile_size) within += fr.area;
    samples.push_back({s1 / s2, fr.area});
  }
  s.scale_within_20 = total_area > 0 ? within / total_area : 0.0;
  std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.anisotropy < b.anisotropy; });
  double acc = 0;
  for (const Sample& x : samples) {
    acc += x.area;
    s.anisotropy_95 = x.anisotropy;
    if (acc >= 0.95 * total_area) break;
  }
  std::sort(widths.begin(), widths.end());
  acc = 0;
  for (const auto& [w, a] : widths) {
    acc += a;
    s.tile_width_median = w;
    if (acc >= 0.5 * total_area) break;
  }

  // Continuity: the two faces' coordinates of the shared vertices agree up to a rotation by a
  // multiple of 360/N degrees and a whole number of tiles (cut hard edges are boundaries: the
  // pattern starts again there by choice).
  s.crease_edges = g.crease_edges;
  const int step = 4 / options.symmetry;
  for (const auto& e : g.edges) {
    ++s.edges;
    if (!e.interior()) continue;
    const std::size_t f0 = std::size_t(e.f0), f1 = std::size_t(e.f1);
    // f0 runs the edge from corner c0 to c0 + 1, f1 the other way from c1 to c1 + 1.
    const glm::dvec2 a0(corner_tiles[3 * f0 + std::size_t(e.c0)]), b0(corner_tiles[3 * f0 + std::size_t((e.c0 + 1) % 3)]);
    const glm::dvec2 b1(corner_tiles[3 * f1 + std::size_t(e.c1)]), a1(corner_tiles[3 * f1 + std::size_t((e.c1 + 1) % 3)]);
    double best = 1e300;
    int best_q = 0;
    for (int q = 0; q < 4; q += step) {
      const glm::dvec2 m = glm::round(a1 - turn(q, a0));
      const glm::dvec2 ea = a1 - turn(q, a0) - m, eb = b1 - turn(q, b0) - m;
      const double err = std::max({std::abs(ea.x), std::abs(ea.y), std::abs(eb.x), std::abs(eb.y)});
      if (err < best) {
        best = err;
        best_q = q;
      }
    }
    const bool same = glm::length(a1 - a0) < 1e-6 && glm::length(b1 - b0) < 1e-6;
    if (!same) {
      ++s.cut_edges;
      if (best_q != 0) ++s.rotation_seams;
    }
    if (best > 1e-4) {
      ++s.defect_edges;
      if (defects) {
        defects->push_back(e.a);
        defects->push_back(e.b);
      }
    } else {
      s.max_transition_error = std::max(s.max_transition_error, best);
    }
  }
  return s;
}

}  // namespace detail

TilingStats measure(const geometry::TriangleMesh& mesh, const std::vector<glm::vec2>& corner_tiles, const TilingOptions& options) {
  const detail::SurfaceGraph g = detail::build_surface_graph(mesh, options.cuts_hard_edges());
  return detail::measure_graph(g, detail::face_frames(g), corner_tiles, options, nullptr);
}

}  // namespace mesotile::tiling
