// Fold removal and symmetric Dirichlet relaxation of seamless tile coordinates, transitions and
// cones kept (injective.h has the method and its papers: SLIM, Rabinovich et al. 2017, with the
// flip-preventing line search of Smith and Schaefer 2015).
#include "injective.h"

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

namespace mesotile::tiling::detail {
namespace {

// Rotation by q quarter turns (counter-clockwise).
glm::dvec2 turn(int q, glm::dvec2 v) {
  switch (((q % 4) + 4) % 4) {
    case 1: return {-v.y, v.x};
    case 2: return {-v.x, -v.y};
    case 3: return {v.y, -v.x};
    default: return v;
  }
}

// A 2x2 matrix, rows (a b) (c d).
struct M2 {
  double a = 0, b = 0, c = 0, d = 0;
  double det() const { return a * d - b * c; }
  double frob2() const { return a * a + b * b + c * c + d * d; }
};

// Symmetric Dirichlet |J|^2 + |J^-1|^2 = |J|^2 (1 + 1 / det^2) for 2x2; infinite when folded.
double symmetric_dirichlet(const M2& j) {
  const double det = j.det();
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  return j.frob2() * (1.0 + 1.0 / (det * det));
}

// Closed-form SVD of a 2x2 matrix: J = Rot(phi) diag(s1, s2) Rot(theta), s1 >= |s2|, s2 < 0 when
// J reverses orientation.
struct Svd2 {
  double s1, s2, phi, theta;
};
Svd2 svd2(const M2& m) {
  const double e = 0.5 * (m.a + m.d), f = 0.5 * (m.a - m.d), g = 0.5 * (m.c + m.b), h = 0.5 * (m.c - m.b);
  const double q = std::hypot(e, h), r = std::hypot(f, g);
  const double a1 = std::atan2(g, f), a2 = std::atan2(h, e);
  return {q + r, q - r, 0.5 * (a2 + a1), 0.5 * (a2 - a1)};
}

struct Problem {
  const SurfaceGraph& g;
  const TileStructure& s;
  std::vector<char> active;                         // per triangle: every corner on a node
  std::vector<std::array<glm::dvec2, 3>> gradient;  // barycentric gradients times tile_size
  std::vector<double> area;
  std::vector<glm::dvec2> position;                 // per node, the state
  std::vector<std::uint32_t> fan_start, fan;        // per node: its corners

  Problem(const SurfaceGraph& graph, const std::vector<FaceFrame>& frames, const TileStructure& st, double tile_size)
      : g(graph), s(st) {
    const std::size_t nf = g.faces.size();
    active.assign(nf, 0);
    gradient.resize(nf);
    area.assign(nf, 0.0);
    for (std::size_t f = 0; f < nf; ++f) {
      if (g.degenerate[f]) continue;
      bool ok = true;
      for (int i = 0; i < 3; ++i) ok &= s.corner_node[3 * f + std::size_t(i)] >= 0;
      if (!ok) continue;
      active[f] = 1;
      const FaceFrame& fr = frames[f];
      area[f] = fr.area;
      for (int i = 0; i < 3; ++i) {
        const glm::dvec2 edge = fr.corners[std::size_t((i + 2) % 3)] - fr.corners[std::size_t((i + 1) % 3)];
        gradient[f][std::size_t(i)] = glm::dvec2(-edge.y, edge.x) / (2.0 * fr.area) * tile_size;
      }
    }
    position = s.node_position;
    pinned.assign(s.node_position.size(), 0);
    const std::size_t nn = s.node_position.size();
    fan_start.assign(nn + 1, 0);
    for (std::size_t c = 0; c < s.corner_node.size(); ++c)
      if (active[c / 3]) ++fan_start[std::size_t(s.corner_node[c]) + 1];
    for (std::size_t n = 0; n < nn; ++n) fan_start[n + 1] += fan_start[n];
    fan.resize(fan_start.back());
    std::vector<std::uint32_t> fill(fan_start.begin(), fan_start.end() - 1);
    for (std::size_t c = 0; c < s.corner_node.size(); ++c)
      if (active[c / 3]) fan[fill[std::size_t(s.corner_node[c])]++] = std::uint32_t(c);
  }

  glm::dvec2 corner(std::size_t c) const {
    return turn(s.corner_turn[c], position[std::size_t(s.corner_node[c])]) + s.corner_shift[c];
  }
  // J of face f in tiles per tile_size (the identity is a tile of tile_size metres, unturned).
  M2 jacobian(std::size_t f) const {
    M2 j;
    for (int i = 0; i < 3; ++i) {
      const glm::dvec2 t = corner(3 * f + std::size_t(i)), gr = gradient[f][std::size_t(i)];
      j.a += t.x * gr.x;
      j.b += t.x * gr.y;
      j.c += t.y * gr.x;
      j.d += t.y * gr.y;
    }
    return j;
  }
  std::vector<char> pinned;  // free nodes whose fan no position can unfold (two fixed neighbours on one point)
  bool movable(std::size_t n) const { return !s.node_fixed[n] && !pinned[n]; }
};

// A convex polygon clipped by the half-plane a . x + b >= 0 (Sutherland-Hodgman).
using Polygon = std::vector<glm::dvec2>;
void clip(Polygon& poly, glm::dvec2 a, double b, Polygon& scratch) {
  scratch.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 p = poly[i], q = poly[(i + 1) % n];
    const double fp = glm::dot(a, p) + b, fq = glm::dot(a, q) + b;
    if (fp >= 0) scratch.push_back(p);
    if ((fp >= 0) != (fq >= 0)) scratch.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  poly.swap(scratch);
}

// Moves node n to the point of its fan's kernel where the smallest determinant of its faces is
// largest: with the other corners fixed, det J_f(p + x) = det J_f + g_i^T adj(J_f) R_i x is affine
// in x, so the best x solves max_x min_f (a_f . x + b_f), a 2D linear programme, here by
// bisection on its value with the feasible polygon clipped face by face. Returns the new minimum, or infinity where the node stays.
struct Plane {
  glm::dvec2 a;
  double b;
};
double untangle_node(Problem& pb, std::size_t n, double level, std::vector<Plane>& planes, Polygon& poly, Polygon& scratch) {
  planes.clear();
  double radius = 0;
  const glm::dvec2 here = pb.position[n];
  for (std::uint32_t k = pb.fan_start[n]; k < pb.fan_start[n + 1]; ++k) {
    const std::uint32_t c = pb.fan[k];
    const std::size_t f = c / 3;
    const int i = int(c % 3);
    const M2 j = pb.jacobian(f);
    const glm::dvec2 gr = pb.gradient[f][std::size_t(i)];
    // adj(J)^T g, turned back into the node's chart: R^T adj(J)^T g.
    const glm::dvec2 v(j.d * gr.x - j.c * gr.y, -j.b * gr.x + j.a * gr.y);
    const glm::dvec2 self = pb.corner(c);
    // A face whose other two corners coincide has a determinant this node cannot change.
    if (glm::length(pb.corner(3 * f + std::size_t((i + 1) % 3)) - pb.corner(3 * f + std::size_t((i + 2) % 3))) < 1e-9) continue;
    planes.push_back({turn(-int(pb.s.corner_turn[c]), v), j.det()});
    for (int o = 1; o < 3; ++o) radius = std::max(radius, glm::length(pb.corner(3 * f + std::size_t((i + o) % 3)) - self));
  }
  if (planes.empty()) return std::numeric_limits<double>::infinity();  // nothing it can change
  double lo = std::numeric_limits<double>::infinity(), hi = lo;
  for (const Plane& p : planes) {
    lo = std::min(lo, p.b);
    hi = std::min(hi, p.b + radius * (std::abs(p.a.x) + std::abs(p.a.y)));
  }
  const double start = lo;
  auto feasible = [&](double value) {
    poly = {{-radius, -radius}, {radius, -radius}, {radius, radius}, {-radius, radius}};
    for (const Plane& p : planes) {
      clip(poly, p.a, p.b - value, scratch);
      if (poly.size() < 3) return false;
    }
    return true;
  };
  Polygon best;
  for (int it = 0; it < 40 && hi - lo > 1e-9 * std::max(1.0, std::abs(lo)); ++it) {
    const double mid = 0.5 * (lo + hi);
    if (feasible(mid)) {
      lo = mid;
      best = poly;
    } else {
      hi = mid;
    }
  }
  if (best.empty()) return std::numeric_limits<double>::infinity();
  // The least move that reaches the level: where the best level is above `level`, the point of
  // {min_f det_f >= level} nearest the node's position (so the untangler disturbs as little of
  // the map as it can); else the best level's polygon's centre.
  glm::dvec2 x(0.0);
  if (lo > level && feasible(level)) {
    double nearest = std::numeric_limits<double>::infinity();
    const std::size_t k = poly.size();
    bool inside = true;
    for (std::size_t i = 0; i < k; ++i) {
      const glm::dvec2 p = poly[i], q = poly[(i + 1) % k], e = q - p;
      inside &= e.x * (-p.y) - e.y * (-p.x) >= 0;  // counter-clockwise: the origin left of every edge
      const double len2 = glm::dot(e, e);
      const double u = len2 > 0 ? std::clamp(-glm::dot(p, e) / len2, 0.0, 1.0) : 0.0;
      const glm::dvec2 c = p + u * e;
      if (glm::dot(c, c) < nearest) {
        nearest = glm::dot(c, c);
        x = c;
      }
    }
    if (inside) return std::numeric_limits<double>::infinity();  // already there
  } else {
    for (const glm::dvec2& p : best) x += p;
    x /= double(best.size());
  }
  double value = std::numeric_limits<double>::infinity();
  for (const Plane& p : planes) value = std::min(value, glm::dot(p.a, x) + p.b);
  if (!(value > start + 1e-12)) return std::numeric_limits<double>::infinity();  // no gain: stays
  pb.position[n] = here + x;
  return value;
}

// Grows `region` (its faces flagged in `in_region`) by `rings` rings: the faces of the fans of
// every node of its faces, ring after ring.
void grow_region(const Problem& pb, int rings, std::vector<std::uint32_t>& region, std::vector<char>& in_region) {
  std::vector<char> node_seen(pb.position.size(), 0);
  for (int r = 0; r < rings; ++r) {
    const std::size_t count = region.size();
    for (std::size_t k = 0; k < count; ++k)
      for (int i = 0; i < 3; ++i) {
        const std::size_t n = std::size_t(pb.s.corner_node[3 * region[k] + std::size_t(i)]);
        if (node_seen[n]) continue;
        node_seen[n] = 1;
        for (std::uint32_t x = pb.fan_start[n]; x < pb.fan_start[n + 1]; ++x) {
          const std::uint32_t f = pb.fan[x] / 3;
          if (!in_region[f]) {
            in_region[f] = 1;
            region.push_back(f);
          }
        }
      }
  }
}

// The faces of the fans of `nodes`, each once, in the order first reached, without those flagged
// in `skip`.
std::vector<std::uint32_t> fan_faces(const Problem& pb, const std::vector<std::uint32_t>& nodes, const std::vector<char>& skip) {
  std::vector<std::uint32_t> faces;
  std::vector<char> seen(pb.g.faces.size(), 0);
  for (std::uint32_t n : nodes)
    for (std::uint32_t x = pb.fan_start[n]; x < pb.fan_start[n + 1]; ++x) {
      const std::uint32_t f = pb.fan[x] / 3;
      if (!seen[f] && !skip[f]) {
        seen[f] = 1;
        faces.push_back(f);
      }
    }
  return faces;
}

// Untangling of a region by the foldover-free energy of Garanzha, Kaporin, Kudryavtseva, Protais,
// Ray, Sokolov, "Foldover-free maps in 50 lines of code" (ACM TOG 2021):
//   E = sum_f A_f [(1 - theta) |J|^2 / chi(D, eps) + theta (D^2 + 1) / chi(D, eps)],
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,  D = det J,
// which is finite for folded faces and, as eps goes to 0 with the smallest determinant (their
// section 3 schedule), becomes a barrier: minimised by L-BFGS, folded faces unfold while the rest
// keep their shape and area. The region: the faces within `rings` of the seeds; its free nodes
// move, everything else is fixed. Returns the smallest determinant reached on the region.
double untangle_region(Problem& pb, const std::vector<std::uint32_t>& seeds, int rings, const std::vector<char>& hopeless,
                       std::vector<char>& moved) {
  const std::size_t nf = pb.g.faces.size(), nn = pb.position.size();
  std::vector<char> in_region(nf, 0);
  std::vector<std::uint32_t> region;
  for (std::uint32_t f : seeds)
    if (!in_region[f]) {
      in_region[f] = 1;
      region.push_back(f);
    }
  grow_region(pb, rings, region, in_region);
  std::vector<std::int32_t> column(nn, -1);
  std::vector<std::uint32_t> free_nodes;
  for (std::uint32_t f : region)
    for (int i = 0; i < 3; ++i) {
      const std::size_t n = std::size_t(pb.s.corner_node[3 * f + std::size_t(i)]);
      if (pb.movable(n) && column[n] < 0) {
        column[n] = std::int32_t(free_nodes.size());
        free_nodes.push_back(std::uint32_t(n));
      }
    }
  const std::vector<std::uint32_t> faces = fan_faces(pb, free_nodes, hopeless);
  const std::size_t dim = 2 * free_nodes.size();
  auto min_det = [&]() {
    double m = std::numeric_limits<double>::infinity();
    for (std::uint32_t f : faces) m = std::min(m, pb.jacobian(f).det());
    return m;
  };
  if (dim == 0 || faces.empty()) return min_det();
  double area = 0;
  for (std::uint32_t f : faces) area += pb.area[f];
  constexpr double kTheta = 0.5;  // shape and area alike: the tile's size matters as much as its shape
  auto set = [&](const std::vector<double>& x) {
    for (std::size_t k = 0; k < free_nodes.size(); ++k) pb.position[free_nodes[k]] = glm::dvec2(x[2 * k], x[2 * k + 1]);
  };
  auto evaluate = [&](const std::vector<double>& x, double eps, std::vector<double>* grad) {
    set(x);
    if (grad) grad->assign(dim, 0.0);
    double e = 0;
    for (std::uint32_t f : faces) {
      const M2 j = pb.jacobian(f);
      const double d = j.det(), root = std::sqrt(eps * eps + d * d), chi = 0.5 * (d + root);
      const double dchi = 0.5 * (1.0 + d / root), fr = j.frob2();
      const double a = pb.area[f] / area;
      e += a * ((1 - kTheta) * fr + kTheta * (d * d + 1)) / chi;
      if (!grad) continue;
      // dE/dJ = (1 - theta) (2 J / chi - |J|^2 chi' / chi^2 cof J) + theta (2 D / chi - (D^2 + 1) chi' / chi^2) cof J.
      const double ccof = -(1 - kTheta) * fr * dchi / (chi * chi) + kTheta * (2 * d / chi - (d * d + 1) * dchi / (chi * chi));
      const double cj = (1 - kTheta) * 2 / chi;
      const M2 gj{a * (cj * j.a + ccof * j.d), a * (cj * j.b - ccof * j.c), a * (cj * j.c - ccof * j.b), a * (cj * j.d + ccof * j.a)};
      for (int i = 0; i < 3; ++i) {
        const std::size_t c = 3 * std::size_t(f) + std::size_t(i);
        const int col = column[std::size_t(pb.s.corner_node[c])];
        if (col < 0) continue;
        const glm::dvec2 gr = pb.gradient[f][std::size_t(i)];
        const glm::dvec2 gt(gj.a * gr.x + gj.b * gr.y, gj.c * gr.x + gj.d * gr.y);  // dE/dt_c
        const glm::dvec2 gp = turn(-int(pb.s.corner_turn[c]), gt);               // dE/dp = R^T dE/dt
        (*grad)[2 * std::size_t(col)] += gp.x;
        (*grad)[2 * std::size_t(col) + 1] += gp.y;
      }
    }
    return e;
  };
  std::vector<double> x(dim);
  for (std::size_t k = 0; k < free_nodes.size(); ++k) {
    x[2 * k] = pb.position[free_nodes[k]].x;
    x[2 * k + 1] = pb.position[free_nodes[k]].y;
  }
  double mindet = min_det();
  double eps = mindet > 0 ? 1e-10 : std::sqrt(1e-8 + 0.04 * mindet * mindet);
  std::vector<double> g(dim), xn(dim), gn(dim), dir(dim);
  constexpr int kHistory = 8, kOuter = 40, kInner = 40;
  double e_prev = evaluate(x, eps, nullptr);
  for (int outer = 0; outer < kOuter; ++outer) {
    // L-BFGS (two-loop recursion) at this eps.
    std::vector<std::vector<double>> ss, ys;
    std::vector<double> rho;
    double e = evaluate(x, eps, &g);
    for (int it = 0; it < kInner; ++it) {
      dir = g;
      std::vector<double> alpha(ss.size());
      for (int k = int(ss.size()) - 1; k >= 0; --k) {
        double dot = 0;
        for (std::size_t i = 0; i < dim; ++i) dot += ss[std::size_t(k)][i] * dir[i];
        alpha[std::size_t(k)] = rho[std::size_t(k)] * dot;
        for (std::size_t i = 0; i < dim; ++i) dir[i] -= alpha[std::size_t(k)] * ys[std::size_t(k)][i];
      }
      double gamma = 1e-2;
      if (!ss.empty()) {
        double sy = 0, yy = 0;
        for (std::size_t i = 0; i < dim; ++i) {
          sy += ss.back()[i] * ys.back()[i];
          yy += ys.back()[i] * ys.back()[i];
        }
        gamma = sy / std::max(yy, 1e-300);
      } else {
        double gg = 0;
        for (double v : g) gg += v * v;
        gamma = 1e-2 / std::max(std::sqrt(gg), 1e-12);
      }
      for (double& v : dir) v *= gamma;
      for (std::size_t k = 0; k < ss.size(); ++k) {
        double dot = 0;
        for (std::size_t i = 0; i < dim; ++i) dot += ys[k][i] * dir[i];
        const double beta = rho[k] * dot;
        for (std::size_t i = 0; i < dim; ++i) dir[i] += (alpha[k] - beta) * ss[k][i];
      }
      double slope = 0;
      for (std::size_t i = 0; i < dim; ++i) slope -= g[i] * dir[i];
      if (!(slope < 0)) break;
      double t = 1, en = 0;
      bool accepted = false;
      for (int back = 0; back < 30; ++back) {
        for (std::size_t i = 0; i < dim; ++i) xn[i] = x[i] - t * dir[i];
        en = evaluate(xn, eps, nullptr);
        if (en <= e + 1e-4 * t * slope) {
          accepted = true;
          break;
        }
        t *= 0.5;
      }
      if (!accepted) break;
      evaluate(xn, eps, &gn);
      std::vector<double> sv(dim), yv(dim);
      double sy = 0;
      for (std::size_t i = 0; i < dim; ++i) {
        sv[i] = xn[i] - x[i];
        yv[i] = gn[i] - g[i];
        sy += sv[i] * yv[i];
      }
      x = xn;
      g = gn;
      const double gain = e - en;
      e = en;
      if (sy > 1e-300) {
        ss.push_back(std::move(sv));
        ys.push_back(std::move(yv));
        rho.push_back(1.0 / sy);
        if (int(ss.size()) > kHistory) {
          ss.erase(ss.begin());
          ys.erase(ys.begin());
          rho.erase(rho.begin());
        }
      }
      if (gain < 1e-9 * std::abs(e)) break;
    }
    set(x);
    mindet = min_det();
    const double e_now = evaluate(x, eps, nullptr);
    if (mindet > 0 && outer > 0 && std::abs(e_prev - e_now) < 1e-5 * std::abs(e_now)) break;
    const double sigma = std::max(1.0 - e_now / e_prev, 1e-1);
    const double mu = (1 - sigma) * 0.5 * (mindet + std::sqrt(eps * eps + mindet * mindet));
    eps = mindet < mu ? 2 * std::sqrt(mu * (mu - mindet)) : 1e-10;
    e_prev = evaluate(x, eps, nullptr);
  }
  set(x);
  for (std::uint32_t n : free_nodes) moved[n] = 1;
  return min_det();
}

// A determinant at or below this (in tile_size units: 1 is a tile of the right area) counts as
// folded for the untangler, which then pushes it well above.
constexpr double kFolded = 1e-3;
// The level the untangler lifts a folded fan to, with the least move: a fifth of the right area.
// (Lifting every fan to its best level, the kernel's deepest point, moved the torus knot's
// anisotropy p95 from 1.38 to 1.60 to unfold 2 triangles.) Nodes of the widening rings, moved
// only where the folded ones are stuck, go to at most kRingLevel (to their best level moved more
// of the map for no fewer folds).
constexpr double kLevel = 0.2, kRingLevel = 0.5;

}  // namespace

TileStructure recover_structure(const SurfaceGraph& g, const std::vector<glm::dvec2>& corners, int symmetry,
                                const std::vector<std::uint32_t>& cone_vertices) {
  TileStructure s;
  const std::size_t nf = g.faces.size();
  const int step = 4 / std::max(1, symmetry);
  // Per edge: the symmetry from f0's corners to f1's, or none (a defect).
  struct Fit {
    std::int8_t q = -1;  // -1: no lattice symmetry fits (or a boundary edge)
    glm::dvec2 m{0.0};
  };
  std::vector<Fit> fit(g.edges.size());
  std::vector<char> vertex_fixed(g.positions.size(), 0);
  for (std::uint32_t v : cone_vertices)
    if (v < vertex_fixed.size()) vertex_fixed[v] = 1;
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    const auto& ed = g.edges[e];
    if (!ed.interior()) continue;
    const std::size_t f0 = std::size_t(ed.f0), f1 = std::size_t(ed.f1);
    const glm::dvec2 a0 = corners[3 * f0 + std::size_t(ed.c0)], b0 = corners[3 * f0 + std::size_t((ed.c0 + 1) % 3)];
    const glm::dvec2 b1 = corners[3 * f1 + std::size_t(ed.c1)], a1 = corners[3 * f1 + std::size_t((ed.c1 + 1) % 3)];
    double best = 1e300;
    for (int q = 0; q < 4; q += step) {
      const glm::dvec2 m = glm::round(a1 - turn(q, a0));
      const glm::dvec2 ea = a1 - turn(q, a0) - m, eb = b1 - turn(q, b0) - m;
      const double err = std::max({std::abs(ea.x), std::abs(ea.y), std::abs(eb.x), std::abs(eb.y)});
      // The identity first: an uncut edge whose tile edge has collapsed fits every turn.
      if (err < best - 1e-12) {
        best = err;
        fit[e].q = std::int8_t(q);
        fit[e].m = m;
      }
    }
    // Float storage of coordinates up to a few hundred tiles: 1e-3 tiles is far above its error.
    if (best > 1e-3) {
      fit[e].q = -1;
      ++s.defect_edges;
      vertex_fixed[ed.a] = vertex_fixed[ed.b] = 1;
    }
  }

  // Nodes: a search over each vertex's corners across fitted edges, carrying each corner's
  // transform from the node's first corner.
  s.corner_node.assign(3 * nf, -1);
  s.corner_turn.assign(3 * nf, 0);
  s.corner_shift.assign(3 * nf, glm::dvec2(0.0));
  std::vector<std::uint32_t> stack;
  for (std::size_t root = 0; root < 3 * nf; ++root) {
    if (g.degenerate[root / 3] || s.corner_node[root] >= 0) continue;
    const std::int32_t node = std::int32_t(s.node_position.size());
    const std::uint32_t vertex = g.faces[root / 3][root % 3];
    s.node_position.push_back(corners[root]);
    s.node_vertex.push_back(vertex);
    s.node_fixed.push_back(vertex_fixed[vertex]);
    s.corner_node[root] = node;
    stack.assign(1, std::uint32_t(root));
    while (!stack.empty()) {
      const std::uint32_t c = stack.back();
      stack.pop_back();
      const std::size_t f = c / 3;
      const int i = int(c % 3);
      for (const int side : {i, (i + 2) % 3}) {  // the face's two edges at this corner
        const std::int32_t e = g.face_edges[f][std::size_t(side)];
        if (e < 0) continue;
        const auto& ed = g.edges[std::size_t(e)];
        if (!ed.interior() || fit[std::size_t(e)].q < 0) continue;
        const bool from_f0 = ed.f0 == std::int32_t(f);
        const std::size_t o = std::size_t(from_f0 ? ed.f1 : ed.f0);
        int j = 0;
        while (j < 3 && g.faces[o][std::size_t(j)] != vertex) ++j;
        if (j == 3) continue;
        // t_f1 = R(q) t_f0 + m; the other way t_f0 = R(-q) (t_f1 - m).
        const int q = fit[std::size_t(e)].q;
        const glm::dvec2 m = fit[std::size_t(e)].m;
        const int qc = s.corner_turn[c];
        const glm::dvec2 sc = s.corner_shift[c];
        const int q2 = from_f0 ? (qc + q) % 4 : ((qc - q) % 4 + 4) % 4;
        const glm::dvec2 s2 = from_f0 ? turn(q, sc) + m : turn(-q, sc - m);
        const std::size_t c2 = 3 * o + std::size_t(j);
        if (s.corner_node[c2] < 0) {
          s.corner_node[c2] = node;
          s.corner_turn[c2] = std::uint8_t(q2);
          s.corner_shift[c2] = s2;
          stack.push_back(std::uint32_t(c2));
        } else if (s.corner_turn[c2] != q2 || glm::length(s.corner_shift[c2] - s2) > 0.5) {
          s.node_fixed[std::size_t(node)] = 1;  // the transitions turn (or shift) around it: a cone
        }
      }
    }
  }
  return s;
}

namespace {

// The do-no-harm rule, cluster by cluster (docs/TILING.md, "Folds", step 4). `pb.position` holds
// the input; `result` the untangled positions; `moved` the nodes the untangler moved, cleared
// for every node of a cluster that is not kept. A cluster's harm is the area of its faces whose
// anisotropy is above the input's p95 after the move, less the same before; clusters that remove
// no fold are dropped, the rest taken in order of harm per fold removed, each kept where the
// whole map then has its anisotropy p95 at most `p95_limit` (at most 64 tries).
template <class QualityFn>
void keep_clusters(Problem& pb, const TileStructure& st, const std::vector<glm::dvec2>& result, std::vector<char>& moved,
                   std::size_t folded_input, double p95_input, double p95_limit, QualityFn& quality, InjectiveReport& report) {
  const std::size_t nn = moved.size(), nf = pb.active.size();
  // Union-find over the moved nodes, joined through the faces they share.
  std::vector<std::uint32_t> parent(nn);
  for (std::size_t n = 0; n < nn; ++n) parent[n] = std::uint32_t(n);
  auto root = [&](std::uint32_t n) {
    while (parent[n] != n) n = parent[n] = parent[parent[n]];
    return n;
  };
  for (std::size_t f = 0; f < nf; ++f) {
    if (!pb.active[f]) continue;
    std::int64_t first = -1;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t n = std::uint32_t(st.corner_node[3 * f + std::size_t(i)]);
      if (!moved[n]) continue;
      if (first < 0) first = std::int64_t(root(n));
      else parent[root(n)] = std::uint32_t(first);
    }
  }
  // Per cluster: its nodes, and its faces (those with a moved corner: only it decides them).
  std::vector<std::int32_t> cluster_of(nn, -1);
  std::vector<std::vector<std::uint32_t>> nodes;
  for (std::size_t n = 0; n < nn; ++n) {
    if (!moved[n]) continue;
    const std::uint32_t r = root(std::uint32_t(n));
    if (cluster_of[r] < 0) {
      cluster_of[r] = std::int32_t(nodes.size());
      nodes.emplace_back();
    }
    nodes[std::size_t(cluster_of[r])].push_back(std::uint32_t(n));
  }
  struct Cluster {
    double harm = 0;
    std::int64_t unfolded = 0;
  };
  std::vector<Cluster> clusters(nodes.size());
  auto anisotropy = [&](std::size_t f) {
    const Svd2 d = svd2(pb.jacobian(f));
    return d.s2 > 1e-12 * d.s1 ? d.s1 / d.s2 : 1e9;  // folded or of no area: worst
  };
  const std::vector<glm::dvec2> input(pb.position);
  std::vector<double> before(nf, 0);
  std::vector<char> folded_before(nf, 0);
  for (std::size_t f = 0; f < nf; ++f)
    if (pb.active[f]) {
      before[f] = anisotropy(f);
      folded_before[f] = !(pb.jacobian(f).det() > 0);
    }
  pb.position = result;
  for (std::size_t f = 0; f < nf; ++f) {
    if (!pb.active[f]) continue;
    std::int32_t c = -1;
    for (int i = 0; i < 3 && c < 0; ++i) {
      const std::uint32_t n = std::uint32_t(st.corner_node[3 * f + std::size_t(i)]);
      if (moved[n]) c = cluster_of[root(n)];
    }
    if (c < 0) continue;
    const double after = anisotropy(f);
    Cluster& k = clusters[std::size_t(c)];
    k.harm += pb.area[f] * (double(after > p95_input) - double(before[f] > p95_input));
    k.unfolded += std::int64_t(folded_before[f]) - std::int64_t(!(pb.jacobian(f).det() > 0));
  }
  pb.position = input;
  std::vector<std::uint32_t> order;
  for (std::size_t c = 0; c < clusters.size(); ++c)
    if (clusters[c].unfolded > 0) order.push_back(std::uint32_t(c));
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return clusters[a].harm / double(clusters[a].unfolded) < clusters[b].harm / double(clusters[b].unfolded);
  });
  // Each try costs one quality(): a pass of SVDs and a sort over the faces.
  constexpr std::size_t kMaxTries = 64;
  if (order.size() > kMaxTries) order.resize(kMaxTries);
  std::vector<char> kept(nodes.size(), 0);
  for (std::uint32_t c : order) {
    ++report.clusters_tried;
    for (std::uint32_t n : nodes[c]) pb.position[n] = result[n];
    const auto q = quality();
    if (q.folded < folded_input && q.p95 <= p95_limit) {
      kept[c] = 1;
      ++report.clusters_kept;
    } else {
      for (std::uint32_t n : nodes[c]) pb.position[n] = input[n];
    }
  }
  for (std::size_t n = 0; n < nn; ++n)
    if (moved[n] && !kept[std::size_t(cluster_of[root(std::uint32_t(n))])]) moved[n] = 0;
}

}  // namespace

InjectiveReport make_injective(const SurfaceGraph& g, const std::vector<FaceFrame>& frames, std::vector<glm::dvec2>& corners,
                               const std::vector<std::uint32_t>& cone_vertices, const TilingOptions& options,
                               const InjectiveOptions& how) {
  const auto start = std::chrono::steady_clock::now();
  InjectiveReport report;
  const TileStructure st = recover_structure(g, corners, options.symmetry, cone_vertices);
  Problem pb(g, frames, st, options.tile_size);
  const std::size_t nf = g.faces.size(), nn = st.node_position.size();

  // Nothing folded and nothing to relax: nothing to do (the common case costs one pass of
  // determinants).
  if (!how.relax) {
    bool any = false;
    for (std::size_t f = 0; f < nf && !any; ++f) any = pb.active[f] && pb.jacobian(f).det() <= kFolded;
    if (!any) {
      report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return report;
    }
  }
  // A free node with two different fixed neighbours on one point of its chart (the rounding put two
  // cones a vertex apart onto one lattice point): its one-ring passes twice through that point, so
  // no position of the node sees every edge positively. It stays, and its fan counts as hopeless.
  std::vector<std::string> pinned_why;
  for (std::size_t n = 0; n < nn; ++n) {
    if (!pb.movable(n)) continue;
    std::vector<std::pair<glm::dvec2, std::size_t>> fixed_seen;
    for (std::uint32_t k = pb.fan_start[n]; k < pb.fan_start[n + 1] && !pb.pinned[n]; ++k) {
      const std::uint32_t c = pb.fan[k];
      const std::size_t f = c / 3;
      for (int o = 1; o < 3 && !pb.pinned[n]; ++o) {
        const std::size_t c2 = 3 * f + (c % 3 + std::size_t(o)) % 3;
        const std::size_t m = std::size_t(st.corner_node[c2]);
        if (pb.movable(m)) continue;
        const glm::dvec2 here = turn(-int(st.corner_turn[c]), pb.corner(c2) - st.corner_shift[c]);
        for (const auto& [p, other] : fixed_seen)
          if (other != m && glm::length(p - here) < 1e-9) {
            pb.pinned[n] = 1;
            std::ostringstream out;
            out << "vertex " << st.node_vertex[n] << " lies between cones " << st.node_vertex[other] << " and "
                << st.node_vertex[m] << ", both rounded to (" << pb.corner(c2).x << ", " << pb.corner(c2).y << ")";
            pinned_why.push_back(out.str());
          }
        fixed_seen.emplace_back(here, m);
      }
    }
  }
  // Faces that no move can unfold: every corner fixed, or two fixed corners on one point (the
  // rounding put two cones on one lattice point: the determinant is 0 wherever the third goes).
  std::vector<char> hopeless(nf, 0);
  std::vector<double> det(nf, 1.0);
  std::vector<std::uint32_t> bad;
  for (std::size_t f = 0; f < nf; ++f) {
    if (!pb.active[f]) continue;
    det[f] = pb.jacobian(f).det();
    if (det[f] <= 0) ++report.folded_before;
    int fixed = 0;
    for (int i = 0; i < 3; ++i) {
      const std::size_t c = 3 * f + std::size_t(i), c2 = 3 * f + std::size_t((i + 1) % 3);
      const bool fi = !pb.movable(std::size_t(st.corner_node[c])), fj = !pb.movable(std::size_t(st.corner_node[c2]));
      fixed += fi;
      if (fi && fj && glm::length(pb.corner(c) - pb.corner(c2)) < 1e-9) hopeless[f] = 1;
    }
    if (fixed == 3) hopeless[f] = 1;
    for (int i = 0; i < 3; ++i) hopeless[f] |= pb.pinned[std::size_t(st.corner_node[3 * f + std::size_t(i)])];
    if (det[f] <= kFolded && !hopeless[f]) bad.push_back(std::uint32_t(f));
  }
  // A map that reverses most of the surface (a mesh wound inside out, seen from its tiles) is
  // mirrored, not folded: nothing to untangle.
  {
    double folded_area = 0, total_area = 0;
    for (std::size_t f = 0; f < nf; ++f)
      if (pb.active[f]) {
        total_area += pb.area[f];
        if (det[f] <= 0) folded_area += pb.area[f];
      }
    if (folded_area > 0.5 * total_area) {
      report.folded_after = report.folded_before;
      report.reverted = true;
      report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return report;
    }
  }
  const std::vector<std::uint32_t> bad_at_start = bad;
  std::vector<char> moved(nn, 0);

  constexpr int kFirstRings = 1;  // 1, 2 and 3 rings measured: the least region disturbs the least area
  // Untangling: the foldover-free energy on the folded faces' neighbourhood (widened while a fold
  // stays), then what is left Gauss-Seidel, fan by fan.
  for (int rings = kFirstRings; rings <= 4 * kFirstRings && !bad.empty(); rings *= 2) {
    untangle_region(pb, bad, rings, hopeless, moved);
    std::vector<std::uint32_t> still;
    for (std::size_t f = 0; f < nf; ++f) {
      if (!pb.active[f]) continue;
      det[f] = pb.jacobian(f).det();
      if (det[f] <= kFolded && !hopeless[f]) still.push_back(std::uint32_t(f));
    }
    bad.swap(still);
    ++report.untangle_rounds;
  }
  // Untangling, Gauss-Seidel over the free nodes of the folded faces, widened by a ring of nodes
  // each time a round gains nothing.
  {
    std::vector<Plane> planes;
    Polygon poly, scratch;
    std::vector<int> mark(nn, -1);
    std::vector<std::uint32_t> nodes, ring;
    int rings = 0;
    constexpr int kMaxRounds = 50, kMaxRings = 2;
    for (int round = 0; round < kMaxRounds && !bad.empty(); ++round) {
      ++report.untangle_rounds;
      nodes.clear();
      for (std::uint32_t f : bad)
        for (int i = 0; i < 3; ++i) {
          const std::size_t n = std::size_t(st.corner_node[3 * f + std::size_t(i)]);
          if (pb.movable(n) && mark[n] != round) {
            mark[n] = round;
            nodes.push_back(std::uint32_t(n));
          }
        }
      const std::size_t first_ring = nodes.size();
      for (int r = 0; r < rings; ++r) {
        ring.clear();
        for (std::uint32_t n : nodes)
          for (std::uint32_t k = pb.fan_start[n]; k < pb.fan_start[n + 1]; ++k) {
            const std::size_t f = pb.fan[k] / 3;
            for (int i = 0; i < 3; ++i) {
              const std::size_t m = std::size_t(st.corner_node[3 * f + std::size_t(i)]);
              if (pb.movable(m) && mark[m] != round) {
                mark[m] = round;
                ring.push_back(std::uint32_t(m));
              }
            }
          }
        nodes.insert(nodes.end(), ring.begin(), ring.end());
      }
      if (nodes.empty()) break;  // every corner of every folded face is fixed
      // Progress: fewer folded faces, or their worst determinants higher.
      auto deficit = [&]() {
        double sum = 0;
        for (std::uint32_t f : bad) sum += kFolded - std::min(det[f], kFolded);
        return sum;
      };
      const std::size_t bad_before = bad.size();
      const double deficit_before = deficit();
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        const std::uint32_t n = nodes[k];
        const double after = untangle_node(pb, n, k < first_ring ? kLevel : kRingLevel, planes, poly, scratch);
        if (after == std::numeric_limits<double>::infinity()) continue;
        moved[n] = 1;
        for (std::uint32_t k = pb.fan_start[n]; k < pb.fan_start[n + 1]; ++k) {
          const std::size_t f = pb.fan[k] / 3;
          det[f] = pb.jacobian(f).det();
          if (det[f] <= kFolded && !hopeless[f]) bad.push_back(std::uint32_t(f));
        }
      }
      std::sort(bad.begin(), bad.end());
      bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
      bad.erase(std::remove_if(bad.begin(), bad.end(), [&](std::uint32_t f) { return det[f] > kFolded; }), bad.end());
      const bool gained = bad.size() < bad_before || deficit() < deficit_before - 1e-6 * std::max(1.0, deficit_before);
      if (!gained && rings < kMaxRings) ++rings;
      else if (!gained) break;
    }
  }

  // Relaxation: SLIM on the symmetric Dirichlet energy, over the free nodes of the faces that are
  // stretched (or were folded), two rings out.
  // The measures the issue sets (tiling::measure takes them the same way): folded triangles, the
  // area 95th percentile of the anisotropy, the area share within 20% of the tile size.
  struct Quality {
    std::size_t folded = 0;
    double p95 = 1, within = 0;
  };
  auto quality = [&]() {
    Quality q;
    std::vector<std::pair<double, double>> samples;
    samples.reserve(nf);
    double total = 0;
    for (std::size_t f = 0; f < nf; ++f) {
      if (!pb.active[f]) continue;
      const Svd2 d = svd2(pb.jacobian(f));
      q.folded += !(d.s2 > 0);
      samples.emplace_back(d.s2 > 1e-12 * d.s1 ? d.s1 / d.s2 : 1e9, pb.area[f]);
      total += pb.area[f];
      if (d.s2 > 0 && std::abs(1.0 / std::sqrt(d.s1 * d.s2) - 1.0) <= 0.2) q.within += pb.area[f];
    }
    q.within /= std::max(total, 1e-300);
    std::sort(samples.begin(), samples.end());
    double acc = 0;
    for (const auto& [a, w] : samples) {
      acc += w;
      q.p95 = a;
      if (acc >= 0.95 * total) break;
    }
    return q;
  };
  report.seconds_untangle = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<char> still_bad(nf, 0);
  for (std::uint32_t f : bad) still_bad[f] = 1;
  if (how.relax) {
    const Quality untangled = quality();
    const std::vector<glm::dvec2> untangled_positions = pb.position;
    const std::vector<char> untangled_moved = moved;
    // A face is stretched past the bounds well before 4.15 (an isotropic 1.12 scale, or
    // singular values 1.16 / 0.86 at the right area, give it).
    constexpr double kStretched = 4.15;
    constexpr int kRings = 2;
    std::vector<char> in_region(nf, 0);
    std::vector<std::uint32_t> region;
    // Seeds: the stretched faces, and (relax_folds) the faces that were folded and every face the
    // untangler moved a corner of.
    if (how.relax_folds)
    for (std::uint32_t f : bad_at_start)
      if (!in_region[f]) {
        in_region[f] = 1;
        region.push_back(f);
      }
    for (std::size_t n = 0; n < nn; ++n)
      if (moved[n] && how.relax_folds)
        for (std::uint32_t x = pb.fan_start[n]; x < pb.fan_start[n + 1]; ++x) {
          const std::uint32_t f = pb.fan[x] / 3;
          if (!in_region[f]) {
            in_region[f] = 1;
            region.push_back(f);
          }
        }
    const bool stretched = how.relax_stretched && options.align == Alignment::Smooth;
    if (stretched)
      for (std::size_t f = 0; f < nf; ++f)
        if (pb.active[f] && !in_region[f] && symmetric_dirichlet(pb.jacobian(f)) > kStretched) {
          in_region[f] = 1;
          region.push_back(std::uint32_t(f));
        }
    grow_region(pb, kRings, region, in_region);
    // Free nodes: movable nodes of region faces, none on a face still folded.
    std::vector<std::int32_t> column(nn, -1);
    std::vector<std::uint32_t> free_nodes;
    std::vector<char> blocked(nn, 0);
    for (std::size_t f = 0; f < nf; ++f)
      if (still_bad[f])
        for (int i = 0; i < 3; ++i) blocked[std::size_t(st.corner_node[3 * f + std::size_t(i)])] = 1;
    for (std::uint32_t f : region)
      for (int i = 0; i < 3; ++i) {
        const std::size_t n = std::size_t(st.corner_node[3 * f + std::size_t(i)]);
        if (pb.movable(n) && !blocked[n] && column[n] < 0) {
          column[n] = std::int32_t(free_nodes.size());
          free_nodes.push_back(std::uint32_t(n));
        }
      }
    // Energy faces: every face with a free corner.
    std::vector<std::uint32_t> faces = fan_faces(pb, free_nodes, hopeless);
    std::sort(faces.begin(), faces.end());
    report.relaxed_faces = faces.size();
    const int unknowns = int(2 * free_nodes.size());
    if (unknowns > 0) {
      double total_area = 0;
      for (std::uint32_t f : faces) total_area += pb.area[f];
      auto energy = [&]() {
        double e = 0;
        for (std::uint32_t f : faces) e += pb.area[f] * symmetric_dirichlet(pb.jacobian(f));
        return e / total_area;
      };
      // The pattern of the proxy's normal matrix, and where each face's 6x6 block lands in it.
      using SparseMatrix = Eigen::SparseMatrix<double>;
      std::vector<Eigen::Triplet<double>> pattern;
      pattern.reserve(faces.size() * 36 + std::size_t(unknowns));
      for (int k = 0; k < unknowns; ++k) pattern.emplace_back(k, k, 1.0);
      // Calls visit(i, j, ci, cj) for each pair of face f's corners whose nodes are both free
      // (ci, cj: their columns): the 2x2 blocks of its 6x6 block that reach the matrix.
      auto for_free_corner_pairs = [&](std::uint32_t f, auto&& visit) {
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const int ci = column[std::size_t(st.corner_node[3 * f + std::size_t(i)])];
            const int cj = column[std::size_t(st.corner_node[3 * f + std::size_t(j)])];
            if (ci >= 0 && cj >= 0) visit(i, j, ci, cj);
          }
      };
      for (std::uint32_t f : faces)
        for_free_corner_pairs(f, [&](int, int, int ci, int cj) {
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) pattern.emplace_back(2 * ci + a, 2 * cj + b, 1.0);
        });
      SparseMatrix h(unknowns, unknowns);
      h.setFromTriplets(pattern.begin(), pattern.end());
      h.makeCompressed();
      auto slot = [&](int row, int col) {
        const int* begin = h.innerIndexPtr() + h.outerIndexPtr()[col];
        const int* end = h.innerIndexPtr() + h.outerIndexPtr()[col + 1];
        return int(std::lower_bound(begin, end, row) - h.innerIndexPtr());
      };
      std::vector<int> diagonal_slot(static_cast<std::size_t>(unknowns));
      for (int k = 0; k < unknowns; ++k) diagonal_slot[std::size_t(k)] = slot(k, k);
      std::vector<std::array<int, 36>> face_slot(faces.size());
      for (std::size_t x = 0; x < faces.size(); ++x) {
        const std::uint32_t f = faces[x];
        face_slot[x].fill(-1);
        for_free_corner_pairs(f, [&](int i, int j, int ci, int cj) {
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) face_slot[x][std::size_t((2 * i + a) * 6 + 2 * j + b)] = slot(2 * ci + a, 2 * cj + b);
        });
      }
      Eigen::CholmodSupernodalLLT<SparseMatrix> solver;
      solver.analyzePattern(h);
      Eigen::VectorXd rhs(unknowns), step(unknowns);
      std::vector<M2> jac(faces.size()), dir(faces.size());
      std::vector<glm::dvec2> start_position(free_nodes.size());
      double e = energy();
      report.energy_before = e;
      for (int it = 0; it < how.max_relax_iterations; ++it) {
        // Local step: per face the closest rotation R and the weights W = U diag(w) U^T, with
        // w_i^2 = E'(s_i) / (2 (s_i - 1)) = (s_i + 1)(s_i^2 + 1) / s_i^3 for E = s^2 + s^-2
        // (Rabinovich et al. 2017, section 4).
        std::fill(h.valuePtr(), h.valuePtr() + h.nonZeros(), 0.0);
        rhs.setZero();
        double trace = 0;
        for (std::size_t x = 0; x < faces.size(); ++x) {
          const std::uint32_t f = faces[x];
          const M2 j = pb.jacobian(f);
          const Svd2 d = svd2(j);
          const double s1 = std::max(d.s1, 1e-8), s2 = std::max(d.s2, 1e-8);
          auto weight = [](double sv) {
            return std::abs(sv - 1.0) < 1e-6 ? 2.0 : std::sqrt((sv + 1.0) * (sv * sv + 1.0) / (sv * sv * sv));
          };
          const double w1 = weight(s1), w2 = weight(s2);
          const double cu = std::cos(d.phi), su = std::sin(d.phi);
          // W = U diag(w1, w2) U^T, U = Rot(phi).
          M2 w;
          w.a = w1 * cu * cu + w2 * su * su;
          w.b = (w1 - w2) * cu * su;
          w.c = w.b;
          w.d = w1 * su * su + w2 * cu * cu;
          const double angle = d.phi + d.theta, cr = std::cos(angle), sr = std::sin(angle);
          // Residual r0 = W (J - R), as a 4-vector (row-major).
          const M2 diff{j.a - cr, j.b + sr, j.c - sr, j.d - cr};
          const double r0[4] = {w.a * diff.a + w.b * diff.c, w.a * diff.b + w.b * diff.d, w.c * diff.a + w.d * diff.c,
                                w.c * diff.b + w.d * diff.d};
          // B: d vec(W J) / d x, columns (corner i, coordinate k): W R_i e_k g_i^T.
          double bm[4][6];
          for (int i = 0; i < 3; ++i) {
            const std::size_t c = 3 * std::size_t(f) + std::size_t(i);
            const glm::dvec2 gr = pb.gradient[f][std::size_t(i)];
            for (int k = 0; k < 2; ++k) {
              const glm::dvec2 u = turn(st.corner_turn[c], k == 0 ? glm::dvec2(1, 0) : glm::dvec2(0, 1));
              const glm::dvec2 wu(w.a * u.x + w.b * u.y, w.c * u.x + w.d * u.y);
              bm[0][2 * i + k] = wu.x * gr.x;
              bm[1][2 * i + k] = wu.x * gr.y;
              bm[2][2 * i + k] = wu.y * gr.x;
              bm[3][2 * i + k] = wu.y * gr.y;
            }
          }
          const double a = pb.area[f];
          for (int i = 0; i < 3; ++i) {
            const int ci = column[std::size_t(st.corner_node[3 * f + std::size_t(i)])];
            if (ci < 0) continue;
            for (int k = 0; k < 2; ++k) {
              double g = 0;
              for (int r = 0; r < 4; ++r) g += bm[r][2 * i + k] * r0[r];
              rhs[2 * ci + k] -= a * g;
              for (int j2 = 0; j2 < 3; ++j2)
                for (int l = 0; l < 2; ++l) {
                  const int sl = face_slot[x][std::size_t((2 * i + k) * 6 + 2 * j2 + l)];
                  if (sl < 0) continue;
                  double v = 0;
                  for (int r = 0; r < 4; ++r) v += bm[r][2 * i + k] * bm[r][2 * j2 + l];
                  h.valuePtr()[sl] += a * v;
                }
            }
          }
          trace += a * (w1 * w1 + w2 * w2);
        }
        // A whisper of regularisation: a free node that no energy face pins (a translation of a
        // whole cone-free component) keeps the system definite.
        const double reg = 1e-9 * trace / double(unknowns);
        for (int k = 0; k < unknowns; ++k) h.valuePtr()[diagonal_slot[std::size_t(k)]] += reg;
        solver.factorize(h);
        if (solver.info() != Eigen::Success) break;
        step = solver.solve(rhs);
        if (!step.allFinite()) break;
        // Flip-preventing line search (Smith and Schaefer 2015, section 4): the largest step at
        // which no face's determinant reaches 0, det(J + t D) = det J + t c1 + t^2 det D.
        double t_max = 1e300;
        for (std::size_t x = 0; x < faces.size(); ++x) {
          const std::uint32_t f = faces[x];
          M2 dd;
          for (int i = 0; i < 3; ++i) {
            const std::size_t c = 3 * std::size_t(f) + std::size_t(i);
            const int ci = column[std::size_t(st.corner_node[c])];
            if (ci < 0) continue;
            const glm::dvec2 u = turn(st.corner_turn[c], glm::dvec2(step[2 * ci], step[2 * ci + 1]));
            const glm::dvec2 gr = pb.gradient[f][std::size_t(i)];
            dd.a += u.x * gr.x;
            dd.b += u.x * gr.y;
            dd.c += u.y * gr.x;
            dd.d += u.y * gr.y;
          }
          const M2 j = pb.jacobian(f);
          jac[x] = j;
          dir[x] = dd;
          const double c0 = j.det(), c1 = j.a * dd.d + j.d * dd.a - j.b * dd.c - j.c * dd.b, c2 = dd.det();
          // Smallest positive root of c2 t^2 + c1 t + c0 (c0 > 0).
          if (std::abs(c2) < 1e-14 * std::max(1.0, std::abs(c1))) {
            if (c1 < 0) t_max = std::min(t_max, -c0 / c1);
          } else {
            const double disc = c1 * c1 - 4 * c2 * c0;
            if (disc >= 0) {
              const double sq = std::sqrt(disc);
              const double q = -0.5 * (c1 + (c1 >= 0 ? sq : -sq));
              for (const double root : {q / c2, q != 0 ? c0 / q : -1.0})
                if (root > 0) t_max = std::min(t_max, root);
            }
          }
        }
        double t = std::min(1.0, 0.9 * t_max);
        for (std::size_t k = 0; k < free_nodes.size(); ++k) start_position[k] = pb.position[free_nodes[k]];
        auto energy_at = [&](double tt) {
          double sum = 0;
          for (std::size_t x = 0; x < faces.size(); ++x) {
            const M2& j = jac[x];
            const M2& dd = dir[x];
            sum += pb.area[faces[x]] * symmetric_dirichlet({j.a + tt * dd.a, j.b + tt * dd.b, j.c + tt * dd.c, j.d + tt * dd.d});
          }
          return sum / total_area;
        };
        double e_new = energy_at(t);
        for (int back = 0; back < 30 && !(e_new < e); ++back) {
          t *= 0.5;
          e_new = energy_at(t);
        }
        if (!(e_new < e)) break;
        for (std::size_t k = 0; k < free_nodes.size(); ++k) {
          pb.position[free_nodes[k]] = start_position[k] + t * glm::dvec2(step[2 * int(k)], step[2 * int(k) + 1]);
          moved[free_nodes[k]] = 1;
        }
        ++report.relax_iterations;
        const double gain = e - e_new;
        e = e_new;
        if (gain < 1e-4 * (e - 4.0 + 1e-12)) break;
      }
      report.energy_after = e;
    }
    // Kept only where it serves the measures: lower anisotropy p95, no area lost from the
    // scale bound. Symmetric Dirichlet spreads a cone's stretch over its neighbourhood, which lowers
    // the energy but can raise the p95 (measured: on Spot and genus2 it does; docs/TILING.md).
    const Quality relaxed = quality();
    report.relax_kept = relaxed.folded <= untangled.folded && relaxed.p95 < untangled.p95 && relaxed.within >= untangled.within - 1e-3;
    if (!report.relax_kept) {
      pb.position = untangled_positions;
      moved = untangled_moved;
    }
  }
  report.seconds_relax = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - report.seconds_untangle;
  // Do no harm: the result is kept only where it has fewer folded triangles than the input and
  // its anisotropy (area 95th percentile, as tiling::measure takes it) is not much worse.
  const Quality final_quality = quality();
  const std::size_t folded_after = final_quality.folded;
  const double p95_after = final_quality.p95;
  const std::vector<glm::dvec2> result_positions = pb.position;
  pb.position = st.node_position;
  const Quality input_quality = quality();
  const std::size_t folded_input = input_quality.folded;
  const double p95_input = input_quality.p95;
  report.anisotropy_before = p95_input;
  report.anisotropy_after = p95_after;
  const bool keep = folded_after < folded_input ? p95_after <= kWorstAnisotropyGrowth * p95_input
                                                : folded_after == folded_input && p95_after <= p95_input;
  if (keep) {
    pb.position = result_positions;
  } else {
    // Unfold locally: the moves fall apart into clusters (moved nodes that share a face), each
    // deciding its own faces' folds. Taken one at a time, least harm per fold removed first, each
    // kept where the whole map still meets the rule above (pb.position holds the input here).
    keep_clusters(pb, st, result_positions, moved, folded_input, p95_input, kWorstAnisotropyGrowth * p95_input, quality, report);
    report.reverted = report.clusters_kept == 0;
  }
  // Write the moved nodes' corners: R(q_c) p + s_c exactly, so every transition is the one found.
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const std::int32_t n = st.corner_node[c];
    if (n >= 0 && moved[std::size_t(n)]) corners[c] = pb.corner(c);
  }
  for (std::size_t n = 0; n < nn; ++n) report.moved_nodes += moved[n];
  for (std::size_t f = 0; f < nf; ++f) {
    if (!pb.active[f]) continue;
    const double d = pb.jacobian(f).det();
    if (!(d > 0)) {
      ++report.folded_after;
      // Why nothing could move it: say which corners are fixed, and where they sit.
      std::ostringstream out;
      out << "triangle " << f << " stays folded (det " << d << "):";
      for (int i = 0; i < 3; ++i) {
        const std::size_t c = 3 * f + std::size_t(i);
        const std::size_t n = std::size_t(st.corner_node[c]);
        const glm::dvec2 t = pb.corner(c);
        const bool cone = std::find(cone_vertices.begin(), cone_vertices.end(), st.node_vertex[n]) != cone_vertices.end();
        out << " vertex " << st.node_vertex[n] << (cone ? " (cone)" : st.node_fixed[n] ? " (fixed)" : pb.pinned[n] ? " (pinned)" : " (free)") << " at ("
            << t.x << ", " << t.y << ")";
      }
      const glm::dvec2 t0 = pb.corner(3 * f), t1 = pb.corner(3 * f + 1), t2 = pb.corner(3 * f + 2);
      if (glm::length(t0 - t1) < 1e-6 || glm::length(t1 - t2) < 1e-6 || glm::length(t0 - t2) < 1e-6)
        out << "; two corners on one lattice point";
      report.unresolved.push_back(out.str());
    }
  }
  report.pinned = std::move(pinned_why);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void make_injective(const SurfaceGraph& g, const std::vector<FaceFrame>& frames, TileParametrization& result,
                    const std::string& what) {
  std::vector<glm::dvec2> corners(result.corner_tiles.begin(), result.corner_tiles.end());
  std::vector<std::uint32_t> cones;
  for (const Cone& c : result.cones) cones.push_back(c.vertex);
  std::sort(cones.begin(), cones.end());
  const InjectiveOptions how;  // untangling only: the relaxation measured no better on the measures (docs/TILING.md)
  const InjectiveReport r = make_injective(g, frames, corners, cones, result.options, how);
  for (std::size_t c = 0; c < corners.size(); ++c) result.corner_tiles[c] = glm::vec2(corners[c]);
  if (r.reverted && r.folded_before > 0) {
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, "%zu folded triangles are left as the solve made them: unfolding them raised the anisotropy p95 from %.2f to %.2f",
                  r.folded_before, r.anisotropy_before, r.anisotropy_after);
    result.warnings.push_back(what + ": " + numbers + " (cones the rounding put too close; docs/TILING.md)");
  } else if (!r.unresolved.empty()) {
    std::string text = what + ": " + std::to_string(r.unresolved.size());
    if (r.clusters_tried > r.clusters_kept) {
      // Some of them could move, but not within the anisotropy limit.
      char numbers[240];
      std::snprintf(numbers, sizeof numbers,
                    " folded triangles are left as the solve made them: unfolding all %zu raised the anisotropy p95 from "
                    "%.2f to %.2f, so they were unfolded cluster by cluster (%zu of %zu clusters kept within %.0f%%): ",
                    r.folded_before, r.anisotropy_before, r.anisotropy_after, r.clusters_kept, r.clusters_tried,
                    100.0 * (kWorstAnisotropyGrowth - 1.0));
      text += numbers;
    } else {
      text += " triangles stay folded next to cones the rounding put on one lattice point or too close to "
              "their neighbours for any move of the free vertices: ";
    }
    text += r.unresolved.front();
    if (r.unresolved.size() > 1) text += " (and " + std::to_string(r.unresolved.size() - 1) + " more)";
    result.warnings.push_back(std::move(text));
  }
  char line[480];
  std::snprintf(line, sizeof line,
                ": folded %zu -> %zu, moved %zu nodes, %zu untangle rounds, %zu relax iterations on %zu faces, "
                "symmetric Dirichlet %.4f -> %.4f, anisotropy p95 %.3f -> %.3f%s, clusters kept %zu of %zu, %.3f s (structure and untangling %.3f, relaxation %.3f)",
                r.folded_before, r.folded_after, r.moved_nodes, r.untangle_rounds, r.relax_iterations, r.relaxed_faces,
                r.energy_before, r.energy_after, r.anisotropy_before, r.anisotropy_after, r.reverted ? " (worse: given up)" : "", r.clusters_kept, r.clusters_tried, r.seconds,
                r.seconds_untangle, r.seconds_relax);
  log::debug(what, line);
  for (const auto& u : r.unresolved) log::debug(what, ": ", u);
}

}  // namespace mesotile::tiling::detail
