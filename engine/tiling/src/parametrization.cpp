// The seamless tile parametrization of tiling.h, after Bommes, Zimmer, Kobbelt, "Mixed-Integer
// Quadrangulation" (SIGGRAPH 2009), written from the paper's description:
//   field:  per face a unit complex number u = exp(i N theta) (theta: the tile's x axis in the
//           face's frame); smoothness sum |u_g - r_fg u_f|^2 over interior edges, r_fg the
//           discrete Levi-Civita transport across the edge (the angle of the shared edge in each
//           face's frame), plus soft alignment c_f |u_f - q_f|^2 (curvature or up), or the
//           smoothest field (inverse power iteration) when nothing aligns it (Ray et al.,
//           "N-Symmetry Direction Field Design", 2008, for the complex representation).
//   cones:  the field's index at vertex v is (K_v + sum of the field's turn across v's edges) / 2 pi,
//           K_v the angle defect (Poincare-Hopf: the indices add up to the Euler characteristic).
//   cut:    a dual spanning tree combs the field (period jump 0 across tree edges); the other edges
//           form a graph that is pruned of dangling branches that end at no cone.
//   solve:  per wedge (a vertex's corners between two cut edges) one tile position; across a cut
//           edge t_right = R(2 pi k / N) t_left + m, one translation m per cut path; the Poisson
//           energy sum_f A_f |grad t - F_f / tile_size|^2 is minimised with those constraints by
//           eliminating them (a cone's rotation fixes its position as a function of the m's, a
//           branch point of the cut ties its paths' m's), then every m is rounded to whole
//           tiles and the positions solved again. Rounded m's make every transition a lattice
//           symmetry, so the tile's pattern continues across every edge. Where the rounding put
//           two neighbouring cones on one lattice point, m's are moved to their second-nearest
//           integer (separate_cones: ours, not MIQ's).
#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/geometry/curvature.h>
#include <mesotile/tiling/tiling.h>

#include "injective.h"
#include "surface_graph.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/CholmodSupport>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <thread>

// OpenBLAS's own thread count (declared weak: CHOLMOD may run on another BLAS, which lacks it).
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace mesotile::tiling {
namespace {

using detail::FaceFrame;
using detail::SurfaceGraph;
using detail::face_frames;
using SparseMatrix = Eigen::SparseMatrix<double>;

// CHOLMOD's supernodal factorizations call the BLAS, and OpenBLAS starts a thread per core. On
// these systems (factors of a few million nonzeros, supernodes of tens of columns) a second
// thread throughout costs more than it gives: at 100k triangles on 2 cores, nearly idle, the
// bench's tiling took 40 CPU s against 22 with one thread, 15 s of it in the kernel, and no less
// wall time (docs/TILING.md "Time"), most of it lost in the solves, one vector each. So the
// tiling pins OpenBLAS to one thread once, unless the user chose a count (OPENBLAS_NUM_THREADS,
// or OMP_NUM_THREADS, which OpenBLAS also reads); its own concurrent parts use the cores instead.
// Process-wide, and the tiling is OpenBLAS's only user in the engine.
std::atomic<bool> blas_pinned{false};
std::atomic<int> parametrizations_running{0};

void pin_blas_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (openblas_set_num_threads && !std::getenv("OPENBLAS_NUM_THREADS") && !std::getenv("OMP_NUM_THREADS")) {
      openblas_set_num_threads(1);
      blas_pinned = true;
    }
  });
}

// The two numeric factorizations (the field's and the positions') are where a second BLAS thread
// pays: their top supernodes are dense blocks of hundreds of columns. Within this scope OpenBLAS
// runs on two threads, where the tiling pinned it, has two cores, and nothing else may call the
// BLAS meanwhile: this parametrize() is the process's only one and `alone` says that no try of
// its own runs beside it (the count is global in OpenBLAS). Measured 2026-12-25 (docs/TILING.md
// "Time"): the factorizations 0.40-0.59 s -> 0.29-0.46 s at 100k triangles, every statistic of
// the bench's 15 rows the same to the last digit.
class FactorizationThreads {
 public:
  explicit FactorizationThreads(bool alone)
      : on_(alone && blas_pinned && parametrizations_running.load() == 1 && std::thread::hardware_concurrency() >= 2) {
    if (on_) openblas_set_num_threads(2);
  }
  ~FactorizationThreads() {
    if (on_) openblas_set_num_threads(1);
  }
  FactorizationThreads(const FactorizationThreads&) = delete;
  FactorizationThreads& operator=(const FactorizationThreads&) = delete;

 private:
  bool on_;
};

// CHOLMOD's supernodal Cholesky (with OpenBLAS: the reference BLAS halves its speed). The
// translation columns couple whole cut paths and fill the factor; supernodes turn that fill into
// dense blocks. A 90k-triangle torus: 12.1 s with Eigen's SimplicialLDLT and a factorization per
// solve, 3.1 s with CHOLMOD, one symbolic analysis for every position solve and the field in
// complex arithmetic (2 cores, docs/PERFORMANCE.md).
using CholeskyBase = Eigen::CholmodSupernodalLLT<SparseMatrix>;
using ComplexMatrix = Eigen::SparseMatrix<std::complex<double>>;
using ComplexCholesky = Eigen::CholmodSupernodalLLT<ComplexMatrix>;
// CHOLMOD's default ordering (AMD, then METIS where AMD fills much) measured best overall on
// the 90k torus with five factorizations: AMD alone factors faster but solves slower, METIS
// alone is slower at both. With one factorization the position system takes AMD alone, now
// CAMD with the translations last (PositionCholesky); the field keeps the default (AMD or METIS
// alone measured no better).

// The position system's factor P A P^T = L L^T, opened up for the rounding's exactly fixed
// translations (solve_positions): analysed with the translation columns constrained to the end
// of the ordering (CAMD), so that a unit vector of a translation has its forward solve L^-1 P e_m
// inside L's dense trailing block T, and the two half-solves apart. With those,
// (A^-1)_mm = (L_TT L_TT^T)^-1 at the m's (the inverse of the Schur complement of the roots) and
// a solve with fixed m's is one forward and one backward half-solve with a small dense step
// between them, instead of a multi-column solve for A^-1 E_m.
class PositionCholesky : public CholeskyBase {
 public:
  // Orders `a` (lower triangle used) with CAMD, the columns from `first_last` on in a last
  // constraint set, and analyses it with that ordering. CHOLMOD's postorder of the elimination
  // tree (better supernodes) is kept unless it moved a column before the last set into it;
  // then the analysis is redone without it, so that the trailing block holds the last set
  // alone. Against AMD alone (measured 2026-12-21, the bench's 100k meshes): the same factor
  // on the torus, the sphere and the knot, 3% more nonzeros and 11% more flops on Spot (94k).
  void analyze_with_last(const SparseMatrix& a, int first_last) {
    if (m_cholmodFactor) cholmod_free_factor(&m_cholmodFactor, &common());
    cholmod_sparse view = Eigen::viewAsCholmod(a.selfadjointView<Eigen::Lower>());
    const int n = int(a.cols());
    std::vector<int> member(static_cast<std::size_t>(n)), perm(static_cast<std::size_t>(n));
    cholmod_common& c = common();
    for (int j = 0; j < n; ++j) member[std::size_t(j)] = j >= first_last ? 1 : 0;
    if (!cholmod_camd(&view, nullptr, 0, member.data(), perm.data(), &c))
      throw Error(ErrorId::MeshInvalid, "tiling", "the tile coordinates' system could not be ordered (CAMD: out of memory?)");
    const int nmethods = c.nmethods, ordering = c.method[0].ordering, postorder = c.postorder;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    m_cholmodFactor = cholmod_analyze_p(&view, perm.data(), nullptr, 0, &c);
    if (m_cholmodFactor && n - trailing_start(first_last) > n - first_last) {
      cholmod_free_factor(&m_cholmodFactor, &c);
      c.postorder = 0;
      m_cholmodFactor = cholmod_analyze_p(&view, perm.data(), nullptr, 0, &c);
    }
    c.nmethods = nmethods;
    c.method[0].ordering = ordering;
    c.postorder = postorder;
    this->m_isInitialized = true;
    this->m_info = m_cholmodFactor ? Eigen::Success : Eigen::NumericalIssue;
    this->m_analysisIsOk = m_cholmodFactor != nullptr;
    this->m_factorizationIsOk = false;
  }

  // The first position in the factor's ordering of a column from `first_last` on.
  int trailing_start(int first_last) const {
    const int* perm = static_cast<const int*>(m_cholmodFactor->Perm);
    const int n = int(m_cholmodFactor->n);
    for (int k = 0; k < n; ++k)
      if (perm[k] >= first_last) return k;
    return n;
  }

  // Position in the factor's ordering of each column.
  std::vector<int> positions() const {
    const int* perm = static_cast<const int*>(m_cholmodFactor->Perm);
    std::vector<int> at(m_cholmodFactor->n);
    for (std::size_t k = 0; k < at.size(); ++k) at[std::size_t(perm[k])] = int(k);
    return at;
  }

  // L's rows and columns from `first` on, dense (lower triangular), from the supernodes.
  Eigen::MatrixXd trailing_block(int first) const {
    const cholmod_factor& f = *m_cholmodFactor;
    MESOTILE_ASSERT(f.is_super && f.is_ll, "the position factor is not a supernodal LL^T");
    const int n = int(f.n), k = n - first;
    const int *super = static_cast<const int*>(f.super), *pi = static_cast<const int*>(f.pi), *px = static_cast<const int*>(f.px),
              *rows = static_cast<const int*>(f.s);
    const double* x = static_cast<const double*>(f.x);
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(k, k);
    for (std::size_t s = f.nsuper; s-- > 0;) {
      const int k1 = super[s], k2 = super[s + 1], nrow = pi[s + 1] - pi[s];
      if (k2 <= first) break;  // supernodes are in column order
      for (int j = std::max(k1, first); j < k2; ++j)
        for (int r = j - k1; r < nrow; ++r)  // rows of column j from its diagonal down
          out(rows[pi[s] + r] - first, j - first) = x[px[s] + std::ptrdiff_t(j - k1) * nrow + r];
    }
    return out;
  }

  // y = L^-1 P b and x = P^T L^-T y: the two halves of solve().
  Eigen::MatrixXd forward(const Eigen::MatrixXd& b) const { return half_solve(half_solve(b, CHOLMOD_P), CHOLMOD_L); }
  Eigen::MatrixXd backward(const Eigen::MatrixXd& y) const { return half_solve(half_solve(y, CHOLMOD_Lt), CHOLMOD_Pt); }
  // The same backward half-solve with another thread's workspace: CHOLMOD's solves only read the
  // factor, and are thread-safe with a cholmod_common each (its workspace and statistics).
  Eigen::MatrixXd backward(const Eigen::MatrixXd& y, cholmod_common& c) const {
    return half_solve(half_solve(y, CHOLMOD_Lt, c), CHOLMOD_Pt, c);
  }

 private:
  // CHOLMOD's workspace and settings; its solves write statistics into it even when const.
  cholmod_common& common() const { return const_cast<PositionCholesky*>(this)->cholmod(); }
  Eigen::MatrixXd half_solve(const Eigen::MatrixXd& b, int system) const { return half_solve(b, system, common()); }
  Eigen::MatrixXd half_solve(const Eigen::MatrixXd& b, int system, cholmod_common& c) const {
    cholmod_dense view = Eigen::viewAsCholmod(const_cast<Eigen::MatrixXd&>(b));
    cholmod_dense* x = cholmod_solve(system, m_cholmodFactor, &view, &c);
    if (!x) throw Error(ErrorId::MeshInvalid, "tiling", "the tile coordinates' system could not be solved");
    Eigen::MatrixXd out = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), b.rows(), b.cols());
    cholmod_free_dense(&x, &c);
    return out;
  }
};

// A cholmod_common of its own, for a solve on another thread (PositionCholesky::backward).
class CholmodWorkspace {
 public:
  CholmodWorkspace() { cholmod_start(&c_); }
  ~CholmodWorkspace() { cholmod_finish(&c_); }
  CholmodWorkspace(const CholmodWorkspace&) = delete;
  CholmodWorkspace& operator=(const CholmodWorkspace&) = delete;
  cholmod_common& common() { return c_; }

 private:
  cholmod_common c_{};
};
using Triplet = Eigen::Triplet<double>;
using Mat2 = Eigen::Matrix2d;
constexpr double kPi = 3.14159265358979323846;

// Rotation by q quarter turns: the only rotations the lattice has (N = 1, 2, 4 use q = 0; 0, 2; 0..3).
Mat2 quarter_turn(int q) {
  static const double c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
  q = ((q % 4) + 4) % 4;
  Mat2 m;
  m << c[q], -s[q], s[q], c[q];
  return m;
}

// x reduced to [-period/2, period/2].
double wrap(double x, double period) { return x - period * std::round(x / period); }

std::string at(const glm::dvec3& p) {
  std::ostringstream out;
  out << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return out.str();
}


// Time per phase of parametrize(), summed over components, logged at debug level
// (MESOTILE_LOG=debug) so that docs/TILING.md's breakdown can be reproduced. Each phase: wall
// seconds, then the process's CPU seconds (all threads: OpenBLAS's included), which a loaded
// machine changes far less than the wall time.
class PhaseTimer {
 public:
  void mark(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    const double cpu_now = process_cpu();
    const double s = std::chrono::duration<double>(now - last_).count(), c = cpu_now - last_cpu_;
    last_ = now;
    last_cpu_ = cpu_now;
    for (auto& p : phases_)
      if (p.name == name) {
        p.wall += s;
        p.cpu += c;
        return;
      }
    phases_.push_back({name, s, c});
  }
  std::string str() const {
    std::ostringstream out;
    out.precision(3);
    for (const auto& p : phases_) out << " " << p.name << " " << std::fixed << p.wall << "/" << p.cpu;
    return out.str();
  }

 private:
  static double process_cpu() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }
  struct Phase {
    std::string name;
    double wall = 0, cpu = 0;
  };
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  double last_cpu_ = process_cpu();
  std::vector<Phase> phases_;
};

// Runs body(0) .. body(n - 1), on every core when `threads` (this thread one of them; the
// order of the calls is not defined), else here in order.
void for_each_index(std::size_t n, bool threads, const std::function<void(std::size_t)>& body) {
  const std::size_t workers = threads ? std::min<std::size_t>(n, std::max(1u, std::thread::hardware_concurrency())) : 1;
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) body(i);
  };
  std::vector<std::future<void>> others;
  for (std::size_t w = 1; w < workers; ++w) others.push_back(std::async(std::launch::async, work));
  work();
  for (auto& f : others) f.get();
}

// A linear form over the solve's unknowns.
using Form = std::vector<std::pair<int, double>>;

void add_scaled(Form& out, const Form& f, double s) {
  if (s == 0.0) return;
  for (const auto& [col, v] : f) out.emplace_back(col, v * s);
}

void compact(Form& f) {
  std::sort(f.begin(), f.end());
  std::size_t w = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (w > 0 && f[w - 1].first == f[i].first) f[w - 1].second += f[i].second;
    else f[w++] = f[i];
  }
  f.resize(w);
  f.erase(std::remove_if(f.begin(), f.end(), [](const auto& e) { return std::abs(e.second) < 1e-12; }), f.end());
}

// A wedge's position: R(q) root(v) + sum sign R(q_i) m_{segment_i}.
struct WedgeExpression {
  bool set = false;
  int q = 0;
  struct Term {
    int segment, q, sign;
  };
  std::vector<Term> terms;
};

// 2x2 blocks per segment, as the constraint of a closure around a vertex.
using BlockMap = std::map<int, Mat2>;

// Tiles: the merge radii tried in turn where the coordinates fold, up to TilingOptions::cone_merge,
// first near the folds only (within kConeMergeReach of a folded triangle), then everywhere.
constexpr double kConeMergeRadii[] = {0.25, 0.35, 0.5, 0.7};
constexpr double kConeMergeReach = 0.5;

// One try of merge_close_cones: its radius (tiles), near the folds only or everywhere.
struct Try {
  double merge;
  bool near_folds;
};

class ComponentSolver {
 public:
  ComponentSolver(const SurfaceGraph& g, const std::vector<FaceFrame>& frames, const std::vector<std::uint32_t>& faces,
                  const TilingOptions& options, const std::vector<std::complex<double>>* targets,
                  const std::vector<double>* confidence, TileParametrization& out, std::vector<glm::vec2>& greedy_tiles,
                  const std::string& what, PhaseTimer& timer, double merge = 0.0,
                  const std::vector<glm::dvec3>* folds = nullptr)
      : g_(g), frames_(frames), faces_(faces), options_(options), targets_(targets), confidence_(confidence), out_(out),
        greedy_tiles_(greedy_tiles), what_(what), timer_(timer), merge_(merge), folds_(folds) {}

  // separate_cones changed a rounded translation: greedy_tiles holds the coordinates without it.
  bool separated() const { return separated_; }
  // merge_close_cones changed the field's cones.
  bool merged() const { return merged_; }
  std::uint64_t cones_hash() const { return cones_hash_; }
  // No other solve of this parametrize() runs beside this one (FactorizationThreads).
  void set_alone(bool alone) { alone_ = alone; }

  // only_if_merged: stop after the field where nothing was merged (the rest would repeat the
  // solve without merging) or where `tried` (the hashes of earlier tries' merged cones) holds
  // these merged cones (another radius that merged the same clusters: this would repeat its try).
  void run(bool only_if_merged = false, const std::set<std::uint64_t>* tried = nullptr) {
    index_local();
    timer_.mark("index");
    solve_field();
    if (only_if_merged && !merged_) return;
    if (only_if_merged && tried && tried->count(cones_hash_)) {
      merged_ = false;
      return;
    }
    comb();
    find_cones();
    cut();
    trace_segments();
    build_wedges();
    timer_.mark("comb+cones+cut+wedges");
    solve_positions();
  }

 private:
  const SurfaceGraph& g_;
  const std::vector<FaceFrame>& frames_;
  const std::vector<std::uint32_t>& faces_;  // mesh triangles of this component
  const TilingOptions& options_;
  const std::vector<std::complex<double>>* targets_;  // per mesh triangle, or null: smoothest field
  const std::vector<double>* confidence_;
  TileParametrization& out_;
  std::vector<glm::vec2>& greedy_tiles_;  // out_.corner_tiles as the greedy rounding alone made them
  bool separated_ = false;
  const std::string& what_;
  PhaseTimer& timer_;
  double merge_ = 0.0;  // tiles: cones nearer each other than this are merged (0: none)
  const std::vector<glm::dvec3>* folds_;  // merge only near these (centroids of folded triangles); null: everywhere
  bool merged_ = false;

  int n_ = 4;  // symmetry
  std::vector<std::int32_t> local_;           // mesh triangle -> local face, -1 outside
  std::vector<std::uint32_t> vertices_;       // welded vertices of the component
  std::vector<std::int32_t> vertex_local_;    // welded -> local vertex
  std::vector<std::uint32_t> edges_;          // graph edges of the component
  std::vector<double> theta_;                 // per local face
  std::vector<std::array<double, 2>> alpha_;  // per graph edge: the edge's angle in f0's and f1's frame
  std::vector<int> jump_;                     // per graph edge: period jump f0 -> f1, in 0..N-1
  std::vector<char> tree_, cut_;              // per graph edge
  std::vector<char> boundary_;                // per local vertex
  std::vector<int> cone_quarters_;            // per local vertex
  std::vector<int> segment_of_;               // per graph edge on the cut
  std::vector<char> segment_forward_;         // the segment runs a -> b along the edge
  struct Segment {
    int q = 0;  // quarter turns from its left side to its right side
  };
  std::vector<Segment> segments_;
  std::vector<std::int32_t> corner_wedge_;  // per local face * 3
  std::vector<std::uint32_t> wedge_vertex_;  // local vertex of each wedge
  std::vector<WedgeExpression> wedges_;

  double phi() const { return 2.0 * kPi / n_; }
  int quarters(int jump) const { return jump * (4 / n_); }

  void index_local() {
    n_ = options_.symmetry;
    local_.assign(g_.faces.size(), -1);
    for (std::size_t i = 0; i < faces_.size(); ++i) local_[faces_[i]] = std::int32_t(i);
    vertex_local_.assign(g_.positions.size(), -1);
    std::vector<char> edge_seen(g_.edges.size(), 0);
    for (std::uint32_t f : faces_)
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t v = g_.faces[f][std::size_t(i)];
        if (vertex_local_[v] < 0) {
          vertex_local_[v] = std::int32_t(vertices_.size());
          vertices_.push_back(v);
        }
        const std::int32_t e = g_.face_edges[f][std::size_t(i)];
        if (e >= 0 && !edge_seen[std::size_t(e)]) {
          edge_seen[std::size_t(e)] = 1;
          edges_.push_back(std::uint32_t(e));
        }
      }
    boundary_.assign(vertices_.size(), 0);
    // A vertex on an edge with one face (the boundary, or a face's side of a refused edge).
    for (std::uint32_t f : faces_)
      for (int i = 0; i < 3; ++i) {
        const std::int32_t e = g_.face_edges[f][std::size_t(i)];
        if (e < 0 || !g_.edges[std::size_t(e)].interior()) {
          boundary_[std::size_t(vertex_local_[g_.faces[f][std::size_t(i)]])] = 1;
          boundary_[std::size_t(vertex_local_[g_.faces[f][std::size_t((i + 1) % 3)]])] = 1;
        }
      }
    alpha_.assign(g_.edges.size(), {0.0, 0.0});
    for (std::uint32_t e : edges_) {
      const auto& edge = g_.edges[e];
      const glm::dvec3 d = g_.positions[edge.b] - g_.positions[edge.a];
      const FaceFrame& f0 = frames_[std::size_t(edge.f0)];
      alpha_[e][0] = std::atan2(glm::dot(d, f0.e2), glm::dot(d, f0.e1));
      if (edge.interior()) {
        const FaceFrame& f1 = frames_[std::size_t(edge.f1)];
        alpha_[e][1] = std::atan2(glm::dot(d, f1.e2), glm::dot(d, f1.e1));
      }
    }
  }

  // The smoothness weight of an edge: |e|^2 / (A_f + A_g), the dual-edge over primal-edge ratio of
  // the face-based connection Laplacian, so that the energy measures the field's turn per area and
  // not per triangle (uniform weights let fans of thin triangles hide singularities).
  double edge_weight(std::uint32_t e) const {
    const auto& ed = g_.edges[e];
    const glm::dvec3 d = g_.positions[ed.b] - g_.positions[ed.a];
    const double area = frames_[std::size_t(ed.f0)].area + frames_[std::size_t(ed.f1)].area;
    return 3.0 * glm::dot(d, d) / std::max(area, 1e-300);
  }

  // Curvature smoothing at the scale of a tile. On a coarse model the angle defect sits on single
  // vertices (a fox's ear tips, a cow's hooves), and the smoothest field puts a cone on each:
  // dozens of cones a few tiles apart, each pinned to the lattice by the rounding, which shears
  // everything between them. The field is solved instead for a connection whose curvature is the
  // defect diffused over about a tile, (M + l^2 L) k' = M k (cotangent Laplacian L, lumped mass
  // M, density k = K / A), with the least rotation per edge that gives each vertex its smoothed
  // holonomy: phi = d psi with L_graph psi = K' - K (the adjustment of Crane, Desbrun, Schroeder,
  // "Trivial Connections on Discrete Surfaces", 2010, section 4, for a prescribed curvature).
  // Cones then gather where curvature does over a tile; the parametrization still follows the
  // true geometry, so what the smoothing removes shows as stretch (docs/TILING.md).
  std::vector<double> adjust_;  // per graph edge: added to the transport from f0 into f1
  void smooth_curvature() {
    adjust_.assign(g_.edges.size(), 0.0);
    const double length = options_.cone_smoothing * options_.tile_size;
    if (length <= 0) return;
    const int nv = int(vertices_.size());
    std::vector<double> defect(vertices_.size(), 2.0 * kPi), area(vertices_.size(), 0.0);
    std::vector<Triplet> lt;
    for (std::uint32_t f : faces_) {
      const FaceFrame& fr = frames_[f];
      for (int i = 0; i < 3; ++i) {
        const glm::dvec2 p = fr.corners[std::size_t(i)], a = fr.corners[std::size_t((i + 1) % 3)] - p,
                         b = fr.corners[std::size_t((i + 2) % 3)] - p;
        const int v = vertex_local_[g_.faces[f][std::size_t(i)]];
        defect[std::size_t(v)] -= std::atan2(a.x * b.y - a.y * b.x, glm::dot(a, b));
        area[std::size_t(v)] += fr.area / 3.0;
        // The corner's cotangent weighs the opposite edge (clamped: obtuse slivers stay positive).
        const double cot = std::clamp(glm::dot(a, b) / std::max(std::abs(a.x * b.y - a.y * b.x), 1e-300), 0.0, 1e3);
        const int u = vertex_local_[g_.faces[f][std::size_t((i + 1) % 3)]], w = vertex_local_[g_.faces[f][std::size_t((i + 2) % 3)]];
        const double c = 0.5 * cot * length * length;
        lt.emplace_back(u, u, c);
        lt.emplace_back(w, w, c);
        lt.emplace_back(u, w, -c);
        lt.emplace_back(w, u, -c);
      }
    }
    // (M + l^2 L) k' = M k with M k = K: the right-hand side is the defect itself.
    Eigen::VectorXd mass_density(nv);
    for (int v = 0; v < nv; ++v) {
      if (boundary_[std::size_t(v)]) defect[std::size_t(v)] = 0;  // no holonomy to keep at a boundary
      mass_density[v] = defect[std::size_t(v)];
      lt.emplace_back(v, v, area[std::size_t(v)]);
    }
    SparseMatrix heat(nv, nv);
    heat.setFromTriplets(lt.begin(), lt.end());
    Eigen::SimplicialLDLT<SparseMatrix> diffuse(heat);
    if (diffuse.info() != Eigen::Success) return;
    const Eigen::VectorXd smoothed = diffuse.solve(mass_density);  // density k'
    Eigen::VectorXd change(nv);
    for (int v = 0; v < nv; ++v) change[v] = boundary_[std::size_t(v)] ? 0.0 : smoothed[v] * area[std::size_t(v)] - defect[std::size_t(v)];
    change.array() -= change.mean();  // what diffusion moved to boundary vertices, spread back evenly
    adjust_holonomy(change);
  }

  // The least rotation per edge that changes each vertex's holonomy by `change` (per local
  // vertex, summing to 0): phi = d psi with L_graph psi = change (Crane, Desbrun, Schroeder 2010,
  // section 4), added to the transport from f0 into f1 of every interior edge.
  void adjust_holonomy(const Eigen::VectorXd& change) {
    const int nv = int(vertices_.size());
    std::vector<Triplet> gt;
    for (std::uint32_t e : edges_) {
      const auto& ed = g_.edges[e];
      if (!ed.interior()) continue;
      const int a = vertex_local_[ed.a], b = vertex_local_[ed.b];
      gt.emplace_back(a, a, 1.0);
      gt.emplace_back(b, b, 1.0);
      gt.emplace_back(a, b, -1.0);
      gt.emplace_back(b, a, -1.0);
    }
    for (int v = 0; v < nv; ++v) gt.emplace_back(v, v, 1e-9);
    SparseMatrix graph(nv, nv);
    graph.setFromTriplets(gt.begin(), gt.end());
    Eigen::SimplicialLDLT<SparseMatrix> potential(graph);
    if (potential.info() != Eigen::Success) return;
    const Eigen::VectorXd psi = potential.solve(change);
    for (std::uint32_t e : edges_) {
      const auto& ed = g_.edges[e];
      if (!ed.interior()) continue;
      const std::uint32_t start = g_.faces[std::size_t(ed.f0)][std::size_t(ed.c0)];
      const std::uint32_t end = start == ed.a ? ed.b : ed.a;
      adjust_[e] = psi[vertex_local_[end]] - psi[vertex_local_[start]];
    }
  }

  void solve_field() {
    smooth_curvature();
    solve_field_for_transport();
    if (merge_ > 0 && merge_close_cones()) {
      merged_ = true;
      solve_field_for_transport();
      timer_.mark("field:merged");
    }
  }

  // Cones nearer each other than merge_ tiles (one try of TilingOptions::cone_merge's ladder,
  // parametrize() below). Two quarter-turn cones on distinct lattice points lie at least
  // 1/sqrt(2) tiles apart, so the rounding either puts a pair much nearer than that on one point
  // (the triangles between them collapse: folds no move of a free vertex undoes, "Cones kept
  // apart" in docs/TILING.md) or pulls it apart (stretch). Such a cluster of cones is replaced by
  // its sum: a pair of opposite indices cancels, a pair of +1/4 becomes one cone of +1/2 on the
  // cluster's medoid (index at most 1/2 in magnitude, so the cone angle stays at least pi), and
  // the field is solved again for the trivial connection with exactly those cones (Crane,
  // Desbrun, Schroeder 2010: every vertex's holonomy set to its cone's angle, the adjustment of
  // least norm). Distances are along the mesh's edges (an upper bound of the geodesic one).
  // Clusters are complete-linkage: every two cones of one lie within the radius.
  // The prescribed holonomy replaces cone_smoothing's adjustment where both are asked for.
  // Returns whether anything was merged (else the field stays as it was, bit for bit).
  bool merge_close_cones() {
    const int most = n_ / 2;  // |sum| in units of 1/N: index at most 1/2
    const double radius = merge_ * options_.tile_size;
    const std::vector<int> k = vertex_indices(theta_);
    std::vector<int> cone, cone_of(vertices_.size(), -1);
    for (std::size_t v = 0; v < vertices_.size(); ++v)
      if (k[v] != 0 && !boundary_[v]) {
        cone_of[v] = int(cone.size());
        cone.push_back(int(v));
      }
    if (cone.size() < 2) return false;
    // Bounded Dijkstra from each cone along the edges: the cones within the radius, and how far.
    std::map<std::pair<int, int>, double> near;
    std::vector<double> dist(vertices_.size(), std::numeric_limits<double>::infinity());
    std::vector<int> touched;
    using Item = std::pair<double, int>;
    for (std::size_t i = 0; i < cone.size(); ++i) {
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
      dist[std::size_t(cone[i])] = 0;
      touched.assign(1, cone[i]);
      queue.emplace(0.0, cone[i]);
      while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > dist[std::size_t(v)]) continue;
        const int j = cone_of[std::size_t(v)];
        if (j > int(i)) near[{int(i), j}] = d;
        const glm::dvec3 p = g_.positions[vertices_[std::size_t(v)]];
        for (std::uint32_t x = vertex_edge_start_[std::size_t(v)]; x < vertex_edge_start_[std::size_t(v) + 1]; ++x) {
          const auto& ed = g_.edges[vertex_edges_[x]];
          const std::uint32_t other = vertex_local_[ed.a] == v ? ed.b : ed.a;
          const int w = vertex_local_[other];
          const double nd = d + glm::length(g_.positions[other] - p);
          if (nd < radius && nd < dist[std::size_t(w)]) {
            if (std::isinf(dist[std::size_t(w)])) touched.push_back(w);
            dist[std::size_t(w)] = nd;
            queue.emplace(nd, w);
          }
        }
      }
      for (int v : touched) dist[std::size_t(v)] = std::numeric_limits<double>::infinity();
    }
    if (near.empty()) return false;
    std::vector<std::pair<double, std::pair<int, int>>> pairs;
    for (const auto& [ij, d] : near) pairs.push_back({d, ij});
    std::sort(pairs.begin(), pairs.end());
    std::vector<int> cluster(cone.size()), sum(cone.size());
    std::vector<std::vector<int>> members(cone.size());
    for (std::size_t i = 0; i < cone.size(); ++i) {
      cluster[i] = int(i);
      members[i] = {int(i)};
      sum[i] = k[std::size_t(cone[i])];
    }
    bool merged = false;
    for (const auto& pair : pairs) {
      const int a = cluster[std::size_t(pair.second.first)], b = cluster[std::size_t(pair.second.second)];
      if (a == b || std::abs(sum[std::size_t(a)] + sum[std::size_t(b)]) > most) continue;
      bool complete = true;
      for (int x : members[std::size_t(a)])
        for (int y : members[std::size_t(b)]) complete = complete && near.count({std::min(x, y), std::max(x, y)}) > 0;
      if (!complete) continue;
      for (int y : members[std::size_t(b)]) cluster[std::size_t(y)] = a;
      members[std::size_t(a)].insert(members[std::size_t(a)].end(), members[std::size_t(b)].begin(), members[std::size_t(b)].end());
      members[std::size_t(b)].clear();
      sum[std::size_t(a)] += sum[std::size_t(b)];
      merged = true;
    }
    if (!merged) return false;
    // Near folds only: the clusters with a cone within kConeMergeReach tiles (3D) of a folded
    // triangle are merged, every other cone stays where the field put it.
    std::vector<char> apply(cone.size(), 1);
    if (folds_) {
      merged = false;
      const double r2 = (kConeMergeReach * options_.tile_size) * (kConeMergeReach * options_.tile_size);
      for (std::size_t c = 0; c < cone.size(); ++c) {
        bool near_fold = false;
        for (int x : members[c]) {
          const glm::dvec3 p = g_.positions[vertices_[std::size_t(cone[std::size_t(x)])]];
          for (const glm::dvec3& q : *folds_) near_fold = near_fold || glm::dot(p - q, p - q) < r2;
        }
        apply[c] = near_fold;
        merged = merged || (near_fold && members[c].size() > 1);
      }
      if (!merged) return false;
    }
    std::vector<int> target = k;
    const auto between = [&](int x, int y) { return x == y ? 0.0 : near.at({std::min(x, y), std::max(x, y)}); };
    for (std::size_t c = 0; c < cone.size(); ++c) {
      const auto& m = members[c];
      if (m.size() < 2 || !apply[c]) continue;
      int best = -1;
      double best_total = 0;
      for (int x : m) {
        if (sum[c] == 0 || (k[std::size_t(cone[std::size_t(x)])] > 0) != (sum[c] > 0)) continue;
        double total = 0;
        for (int y : m) total += between(x, y);
        if (best < 0 || total < best_total) best = x, best_total = total;
      }
      std::ostringstream list;  // (a stream: GCC 12 misreads chains of string additions, -Wrestrict)
      for (int x : m) {
        target[std::size_t(cone[std::size_t(x)])] = 0;
        list << " " << vertices_[std::size_t(cone[std::size_t(x)])] << " (" << k[std::size_t(cone[std::size_t(x)])] << "/" << n_ << ")";
      }
      list << " within " << merge_ << " tiles become ";
      if (best >= 0) {
        target[std::size_t(cone[std::size_t(best)])] = sum[c];
        list << sum[c] << "/" << n_ << " at " << vertices_[std::size_t(cone[std::size_t(best)])];
      } else {
        list << "none";
      }
      log::debug(what_, ": cones", list.str());
    }
    // Every vertex's holonomy set to its cone's angle (2 pi / N per unit of index): the change from
    // the angle defect K_v = 2 pi - (the angles at v).
    const std::vector<double> defect = angle_defects();
    Eigen::VectorXd change = Eigen::VectorXd::Zero(Eigen::Index(vertices_.size()));
    for (std::size_t v = 0; v < vertices_.size(); ++v)
      if (!boundary_[v]) change[Eigen::Index(v)] = phi() * target[v] - defect[v];
    change.array() -= change.mean();
    adjust_holonomy(change);
    cones_hash_ = 1469598103934665603ull;  // FNV-1a over the cone index of every vertex
    for (int x : target) cones_hash_ = (cones_hash_ ^ std::uint64_t(std::uint32_t(x))) * 1099511628211ull;
    return true;
  }
  std::uint64_t cones_hash_ = 0;
  bool alone_ = false;

  // How much conformal scale a seamless map with given cones needs: the log scale phi of the
  // flattening with those cone angles solves L phi = K - K~ (cotangent Laplacian L, angle defects
  // K, the cones' defects K~ = k 2 pi / N; Ben-Chen, Gotsman, Bunin, "Conformal Flattening by
  // Curvature Prescription and Metric Scaling", 2008), and its spread is the area-weighted
  // variance of phi. A map of one tile size has to turn that scale into stretch. Constructed (the
  // Laplacian factored) beside the field's solves, used once both fields' cones are known.
  class ConformalScale {
   public:
    explicit ConformalScale(const ComponentSolver& c) : c_(c), defect_(c.angle_defects()), area_(c.vertices_.size(), 0.0) {
      const int nv = int(c.vertices_.size());
      std::vector<Triplet> t;
      for (std::uint32_t f : c.faces_) {
        const FaceFrame& fr = c.frames_[f];
        for (int i = 0; i < 3; ++i) {
          const glm::dvec2 p = fr.corners[std::size_t(i)], a = fr.corners[std::size_t((i + 1) % 3)] - p,
                           b = fr.corners[std::size_t((i + 2) % 3)] - p;
          area_[std::size_t(c.vertex_local_[c.g_.faces[f][std::size_t(i)]])] += fr.area / 3.0;
          // The corner's cotangent weighs the opposite edge (clamped as in smooth_curvature).
          const double w = 0.5 * std::clamp(glm::dot(a, b) / std::max(std::abs(a.x * b.y - a.y * b.x), 1e-300), 0.0, 1e3);
          const int u = c.vertex_local_[c.g_.faces[f][std::size_t((i + 1) % 3)]];
          const int v = c.vertex_local_[c.g_.faces[f][std::size_t((i + 2) % 3)]];
          t.emplace_back(u, u, w);
          t.emplace_back(v, v, w);
          t.emplace_back(u, v, -w);
          t.emplace_back(v, u, -w);
        }
      }
      for (int v = 0; v < nv; ++v) t.emplace_back(v, v, 1e-9);  // the constants' null space
      for (double x : area_) total_area_ += x;
      SparseMatrix laplacian(nv, nv);
      laplacian.setFromTriplets(t.begin(), t.end());
      solver_.compute(laplacian);
    }
    // The spread for cones `k` (per local vertex, in units of 1/N); nullopt where L did not factor.
    std::optional<double> spread(const std::vector<int>& k) {
      if (solver_.info() != Eigen::Success) return std::nullopt;
      const int nv = int(area_.size());
      Eigen::VectorXd rhs(nv);
      for (int v = 0; v < nv; ++v) rhs[v] = c_.boundary_[std::size_t(v)] ? 0.0 : defect_[std::size_t(v)] - c_.phi() * k[std::size_t(v)];
      rhs.array() -= rhs.mean();
      const Eigen::VectorXd x = solver_.solve(rhs);
      double mean = 0, variance = 0;
      for (int v = 0; v < nv; ++v) mean += area_[std::size_t(v)] * x[v];
      mean /= total_area_;
      for (int v = 0; v < nv; ++v) variance += area_[std::size_t(v)] * (x[v] - mean) * (x[v] - mean);
      return variance / total_area_;
    }

   private:
    const ComponentSolver& c_;
    std::vector<double> defect_, area_;
    double total_area_ = 0;
    CholeskyBase solver_;
  };

  // The regular tetrahedron at alternate corners of the world's cube; face k lies opposite corner k.
  static constexpr std::array<glm::dvec3, 4> kTetrahedron = {glm::dvec3(1, 1, 1), glm::dvec3(1, -1, -1), glm::dvec3(-1, 1, -1),
                                                             glm::dvec3(-1, -1, 1)};

  // A parallel line field on the tetrahedron, one direction per face (face k opposite corner k):
  // unfolded into the plane of face 3 across its three edges, the surface is a triangle twice the
  // size whose boundary halves are glued by half turns about their midpoints, so one constant
  // direction there is a line field continuous across every edge, turning by pi around each
  // corner (an angle deficit of pi: a half cone). Folding face 3's plane onto face k about their
  // edge keeps a direction's part along the edge and carries the perpendicular that leaves face 3
  // to the perpendicular that enters face k.
  static std::array<glm::dvec3, 4> tetrahedron_line_field() {
    const auto corner = [](int k) { return glm::normalize(kTetrahedron[std::size_t(k)]); };
    const glm::dvec3 c3 = corner(3);
    const glm::dvec3 u = glm::normalize(corner(1) - corner(0));  // in face 3 (corners 0, 1, 2), along an edge
    std::array<glm::dvec3, 4> out{};
    out[3] = u;
    for (int k = 0; k < 3; ++k) {
      // Face k shares with face 3 the edge of the two corners other than k and 3.
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const glm::dvec3 pa = corner(a), pb = corner(b), along = glm::normalize(pb - pa);
      const auto inward = [&](const glm::dvec3& opposite) {
        const glm::dvec3 d = opposite - pa;
        return glm::normalize(d - glm::dot(d, along) * along);
      };
      const glm::dvec3 leaving3 = -inward(corner(k));  // face 3's perpendicular away from its corner k
      const glm::dvec3 entering_k = inward(c3);        // face k's perpendicular toward its corner 3
      out[std::size_t(k)] = glm::dot(u, along) * along + glm::dot(u, leaving3) * entering_k;
    }
    return out;
  }

  void solve_field_for_transport() {
    const int faces = int(faces_.size());
    // The Hermitian form in complex arithmetic (half the unknowns of its real embedding: the
    // ordering and the supernodes of the factorization are those of the face graph itself).
    using Complex = std::complex<double>;
    std::vector<Eigen::Triplet<Complex>> t;
    t.reserve(std::size_t(4) * edges_.size() + std::size_t(faces));
    for (std::uint32_t e : edges_) {
      const auto& edge = g_.edges[e];
      if (!edge.interior()) continue;
      const int i = local_[std::size_t(edge.f0)], j = local_[std::size_t(edge.f1)];
      const Complex r = std::polar(1.0, n_ * (alpha_[e][1] - alpha_[e][0] + adjust_[e]));
      const double w = edge_weight(e);
      t.emplace_back(i, i, w);
      t.emplace_back(j, j, w);
      t.emplace_back(j, i, -w * r);
      t.emplace_back(i, j, -w * std::conj(r));
    }
    Eigen::VectorXcd u(faces);
    double total_confidence = 0;
    if (targets_) {
      for (std::uint32_t f : faces_) total_confidence += (*confidence_)[f];
    }
    // A component with no direction of its own (a box's lid, cut off at its hard edges, under
    // align = "up") takes the smoothest field; parametrize() warns when the whole mesh has none.
    const bool aligned = targets_ && total_confidence > 1e-3 * faces;
    ComplexMatrix h(faces, faces);
    if (aligned) {
      // (H + lambda C) u = lambda C q: the smoothest field that follows the targets where they are confident.
      const double lambda = options_.align == Alignment::Up ? 1.0 : 0.2;
      Eigen::VectorXcd rhs(faces);
      for (int i = 0; i < faces; ++i) {
        const std::uint32_t f = faces_[std::size_t(i)];
        const double c = lambda * (*confidence_)[f] + 1e-9;
        t.emplace_back(i, i, c);
        rhs[i] = c * (*targets_)[f];
      }
      h.setFromTriplets(t.begin(), t.end());
      timer_.mark("field:assemble");
      ComplexCholesky solver;
      {
        const FactorizationThreads threads(alone_);
        solver.compute(h);
      }
      if (solver.info() != Eigen::Success) throw Error(ErrorId::MeshInvalid, what_, "the orientation field's system is singular");
      timer_.mark("field:factor");
      u = solver.solve(rhs);
    } else {
      // The smoothest field: the eigenvector of H with the smallest eigenvalue, by inverse power
      // iteration from the world x axis projected on each face (deterministic, and already
      // smooth where the surface is nearly flat).
      for (int i = 0; i < faces; ++i) {
        const FaceFrame& fr = frames_[faces_[std::size_t(i)]];
        glm::dvec3 axis(1, 0, 0);
        if (std::abs(glm::dot(axis, fr.n)) > 0.9) axis = glm::dvec3(0, 0, 1);
        u[i] = std::polar(1.0, n_ * std::atan2(glm::dot(axis, fr.e2), glm::dot(axis, fr.e1)));
      }
      for (int i = 0; i < faces; ++i) t.emplace_back(i, i, 1e-6);
      h.setFromTriplets(t.begin(), t.end());
      timer_.mark("field:assemble");
      ComplexCholesky solver;
      {
        const FactorizationThreads threads(alone_);
        solver.compute(h);
      }
      if (solver.info() != Eigen::Success) throw Error(ErrorId::MeshInvalid, what_, "the orientation field's system is singular");
      timer_.mark("field:factor");
      log::debug(what_, ": field system ", faces, " columns, factor ", solver.cholmod().lnz, " nonzeros, ", solver.cholmod().fl, " flops");
      // The second start's conformal scale (below), factored on the other core while this one
      // solves, where this parametrization runs alone; else only when it is needed.
      const bool sphere = std::none_of(boundary_.begin(), boundary_.end(), [](char b) { return b != 0; }) &&
                          std::ptrdiff_t(vertices_.size()) - std::ptrdiff_t(edges_.size()) + faces == 2;
      std::future<std::unique_ptr<ConformalScale>> conformal;
      if ((n_ == 4 || n_ == 2) && sphere && !merged_)
        conformal = std::async(alone_ ? std::launch::async : std::launch::deferred,
                               [this] { return std::make_unique<ConformalScale>(*this); });
      const auto diffuse = [&](Eigen::VectorXcd& v) {
        v = solver.solve(v);
        v /= std::max(v.norm(), 1e-300);
        v *= std::sqrt(double(faces));
      };
      // Twelve iterations, not "until converged": on a torus the two smallest eigenvalues are
      // nearly equal and the iterate still moves by 0.07 per face in the twelfth (measured
      // 2026-12-21), so the count is part of the method's definition; changing it moves cones.
      for (int it = 0; it < 12; ++it) diffuse(u);
      // Then kUnitLengthSteps rounds that set every face's value to unit length before the solve:
      // diffuse and renormalise, the threshold dynamics of Merriman, Bence and Osher (1992) as
      // Viertel and Osting (2019, "An approach to quad meshing based on harmonic cross-valued
      // maps and the Ginzburg-Landau theory") use it for cross fields. The eigenvector is the
      // relaxation of the unit-length problem (Knoppel et al. 2013), and where the smallest
      // eigenvalues are nearly equal (a capsule, a sphere: fields with different zeros and
      // nearly the same energy) inverse iteration returns whatever the start projects to: the
      // capsule's eight cones within 0.06 of its poles, which no tile size fits (14.6% of its
      // area within 20% of it). Renormalised, the iterate moves toward the field nearest to unit
      // length everywhere, whose zeros keep apart (the capsule's at 0.8 of its poles' height, 0.5
      // apart: 98.9% within 20%, anisotropy p95 1.82 -> 1.22). Where one eigenvector dominates
      // it changes little. Measured with 2 to 12 rounds and 6 to 20 iterations before them over
      // the 15 models of docs/TILING.md (2026-12-25, "The field's renormalised rounds"): three
      // is the fewest that fixes the capsule, and the rest moves by what any change of the field
      // moves (Spot's p95 1.44-1.53).
      constexpr int kUnitLengthSteps = 3;
      for (int it = 0; it < kUnitLengthSteps; ++it) {
        for (int i = 0; i < faces; ++i) u[i] /= std::max(std::abs(u[i]), 1e-12);
        diffuse(u);
      }
      // A second start for quarter-turn tiles, the world's cube (docs/TILING.md, "Two starts for
      // the smooth field"). On a mesh symmetric about an axis the smallest eigenvalues are nearly
      // equal and the eigenvector is the mesh's choice: a uv sphere's has its eight cones on the
      // equator, a regular octagon, from any start that iterates, and with the caps two flat
      // squares its tiles stretch (anisotropy p95 1.46 at 64 x 32). Each face takes the cube face
      // its normal points to and that face's next axis, so the start's zeros sit where the
      // normal points to a cube's corner. One solve smooths it (a renormalised round: the start
      // has unit length); every further round drifts its cones toward the same eigenvector (on
      // the uv sphere from 39 degrees of latitude to 28 after one, 22 after two or three). It is
      // kept where it has no more cones (the sum of their indices' sizes) and a seamless map with
      // its cones needs less conformal scale (ConformalScale). Only on a closed component with a
      // sphere's topology, where eight quarter cones can sit at a cube's corners: on genus 2 at
      // coarse tiles the cube's field measured smoother and folded more (75 triangles against 18
      // at 0.45 m). Not where merged cones are prescribed (merge_close_cones): both starts give them.
      // For half-turn tiles the same trap puts a uv sphere's four half cones on its equator and a
      // geosphere's in one plane (anisotropy p95 1.76 and 1.93 at 0.1 m), and the second start is
      // the regular tetrahedron's: its four corners are cones of angle pi, where half cones sit.
      if (conformal.valid()) {
        timer_.mark("field:solve");
        const std::array<glm::dvec3, 4> tetra_face_direction = tetrahedron_line_field();
        // The start: the cube (N = 4), or the tetrahedron at alternate corners of the world's cube
        // (sign +1) or at the other four (-1) (N = 2: a sphere turned against the world is served
        // by one of the two better than by the other, the conformal scale says which).
        const auto polyhedron_start = [&](double sign) {
          Eigen::VectorXcd v(faces);
          for (int i = 0; i < faces; ++i) {
            const FaceFrame& fr = frames_[faces_[std::size_t(i)]];
            glm::dvec3 axis(0);
            if (n_ == 4) {
              const glm::dvec3 a = glm::abs(fr.n);
              const int major = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
              axis[(major + 1) % 3] = 1;
            } else {
              // The tetrahedron's face the normal points to (the corner it points away from).
              const glm::dvec3 n = sign * fr.n;
              int face = 0;
              for (int k = 1; k < 4; ++k)
                if (glm::dot(n, kTetrahedron[std::size_t(k)]) < glm::dot(n, kTetrahedron[std::size_t(face)])) face = k;
              axis = sign * tetra_face_direction[std::size_t(face)];
            }
            v[i] = std::polar(1.0, n_ * std::atan2(glm::dot(axis, fr.e2), glm::dot(axis, fr.e1)));
          }
          diffuse(v);
          return v;
        };
        const auto cones_of = [&](const Eigen::VectorXcd& v) {
          std::vector<double> angles(static_cast<std::size_t>(faces));
          for (int i = 0; i < faces; ++i) angles[std::size_t(i)] = std::arg(v[i]) / n_;
          return vertex_indices(angles);
        };
        const auto total = [](const std::vector<int>& k) {
          int sum = 0;
          for (int x : k) sum += std::abs(x);
          return sum;
        };
        const std::vector<int> from_axis = cones_of(u);
        std::unique_ptr<ConformalScale> scale;
        std::optional<double> best_spread;
        for (const double sign : n_ == 4 ? std::vector<double>{1.0} : std::vector<double>{1.0, -1.0}) {
          Eigen::VectorXcd start = polyhedron_start(sign);
          const std::vector<int> from_start = cones_of(start);
          timer_.mark("field:cube");
          if (from_start == from_axis || total(from_start) > total(from_axis)) continue;
          if (!scale) {
            scale = conformal.get();
            best_spread = scale->spread(from_axis);
            if (!best_spread) break;
          }
          const std::optional<double> spread = scale->spread(from_start);
          timer_.mark("field:conformal-scale");
          if (!spread) break;
          log::debug(what_, ": smooth field from the x axis or the start before: conformal scale spread ", *best_spread, "; from the ",
                     n_ == 4 ? "cube" : sign > 0 ? "tetrahedron" : "other tetrahedron", ": ", total(from_start), " cones' ",
                     n_ == 4 ? "quarters, " : "halves, ", *spread);
          if (*spread < *best_spread) {
            best_spread = spread;
            u = std::move(start);
          }
        }
      }
    }
    Eigen::VectorXd x(2 * faces);
    for (int i = 0; i < faces; ++i) {
      x[2 * i] = u[i].real();
      x[2 * i + 1] = u[i].imag();
    }
    timer_.mark("field:solve");
    build_vertex_edges();
    split_merged_singularities(x);
    theta_.resize(std::size_t(faces));
    for (int i = 0; i < faces; ++i) theta_[std::size_t(i)] = std::atan2(x[2 * i + 1], x[2 * i]) / n_;
    timer_.mark("field:split");
  }

  // Period jump across `e` from f0 to f1: the k for which f0's direction, carried into f1, is f1's
  // turned by k * 2 pi / N.
  int raw_jump(std::uint32_t e) const { return int(std::lround(raw_turn(e))); }
  // The same before rounding, in units of 2 pi / N.
  double raw_turn(std::uint32_t e) const {
    const auto& edge = g_.edges[e];
    const double t0 = theta_[std::size_t(local_[std::size_t(edge.f0)])], t1 = theta_[std::size_t(local_[std::size_t(edge.f1)])];
    return (t0 + alpha_[e][1] - alpha_[e][0] - t1) / phi();
  }

  void comb() {
    const std::size_t faces = faces_.size();
    tree_.assign(g_.edges.size(), 0);
    std::vector<char> seen(faces, 0);
    std::queue<std::uint32_t> queue;
    seen[0] = 1;
    queue.push(faces_[0]);
    while (!queue.empty()) {
      const std::uint32_t f = queue.front();
      queue.pop();
      for (int i = 0; i < 3; ++i) {
        const std::int32_t e = g_.face_edges[f][std::size_t(i)];
        if (e < 0 || !g_.edges[std::size_t(e)].interior()) continue;
        const auto& edge = g_.edges[std::size_t(e)];
        const std::uint32_t other = std::uint32_t(edge.f0 == std::int32_t(f) ? edge.f1 : edge.f0);
        const std::int32_t lo = local_[other];
        if (seen[std::size_t(lo)]) continue;
        seen[std::size_t(lo)] = 1;
        tree_[std::size_t(e)] = 1;
        // Turn the newly reached face's representative so that the jump from its parent is 0.
        const int k = raw_jump(std::uint32_t(e));  // f0 -> f1
        const int side = edge.f0 == std::int32_t(f) ? 1 : -1;  // +1: the new face is f1
        theta_[std::size_t(lo)] += side * k * phi();
        // A turn of exactly half a period (directions 90 degrees apart for N = 2 across a cube's
        // edge, say) rounds to -1/2 after the shift: move the new face by a hair toward its
        // parent, so the tree edge's jump is 0 and the half turn keeps the sign rounding gave it
        // (the cones' indices, from the same rounding, stay as they were).
        const double r = raw_turn(std::uint32_t(e));
        if (std::abs(r) > 0.5 - 1e-9) theta_[std::size_t(lo)] += side * (r > 0 ? 1e-8 : -1e-8) * phi();
        queue.push(other);
      }
    }
    jump_.assign(g_.edges.size(), 0);
    for (std::uint32_t e : edges_) {
      if (!g_.edges[e].interior()) continue;
      jump_[e] = ((raw_jump(e) % n_) + n_) % n_;
      MESOTILE_ASSERT(!tree_[e] || jump_[e] == 0, "a combed tree edge keeps a period jump");
    }
  }

  // The field's index at every interior vertex, in units of 1/N: (K_v + turn) / (2 pi / N), K_v
  // the angle defect and turn the field's turn across each edge counter-clockwise around v
  // (around an edge's start in f0 the walk crosses from f1 into f0, around its end from f0 into f1).
  // Per local vertex: the angle defect K_v = 2 pi - (the angles at v) (at the boundary too).
  std::vector<double> angle_defects() const {
    std::vector<double> defect(vertices_.size(), 2.0 * kPi);
    for (std::uint32_t f : faces_) {
      const FaceFrame& fr = frames_[f];
      for (int i = 0; i < 3; ++i) {
        const glm::dvec2 p = fr.corners[std::size_t(i)], a = fr.corners[std::size_t((i + 1) % 3)] - p,
                         b = fr.corners[std::size_t((i + 2) % 3)] - p;
        defect[std::size_t(vertex_local_[g_.faces[f][std::size_t(i)]])] -= std::atan2(a.x * b.y - a.y * b.x, glm::dot(a, b));
      }
    }
    return defect;
  }

  std::vector<int> vertex_indices(const std::vector<double>& theta) const {
    const std::vector<double> defect = angle_defects();
    std::vector<double> turn(vertices_.size(), 0.0);
    for (std::uint32_t e : edges_) {
      const auto& edge = g_.edges[e];
      if (!edge.interior()) continue;
      const double t0 = theta[std::size_t(local_[std::size_t(edge.f0)])] - alpha_[e][0];
      const double t1 = theta[std::size_t(local_[std::size_t(edge.f1)])] - alpha_[e][1];
      const double d = wrap(t1 - t0, phi());  // the field's turn from f0 into f1, relative to the edge
      const std::uint32_t start = g_.faces[std::size_t(edge.f0)][std::size_t(edge.c0)];
      const std::uint32_t end = start == edge.a ? edge.b : edge.a;
      turn[std::size_t(vertex_local_[start])] -= d;
      turn[std::size_t(vertex_local_[end])] += d;
    }
    std::vector<int> k(vertices_.size(), 0);
    for (std::size_t v = 0; v < vertices_.size(); ++v)
      if (!boundary_[v]) k[v] = int(std::lround((defect[v] + turn[v]) / phi()));
    return k;
  }

  void find_cones() {
    const std::vector<int> k = vertex_indices(theta_);
    cone_quarters_.assign(vertices_.size(), 0);
    for (std::size_t v = 0; v < vertices_.size(); ++v) {
      cone_quarters_[v] = k[v] * (4 / n_);
      if (k[v] != 0) {
        Cone c;
        c.vertex = vertices_[v];
        c.position = glm::vec3(g_.positions[vertices_[v]]);
        c.index_quarters = cone_quarters_[v];
        out_.cones.push_back(c);
      }
      // Index >= 1: a cone angle of 0 or less, which no parametrization can have. Only N = 1 on a
      // surface of positive Euler characteristic must keep one (its cones are whole turns).
      if (k[v] >= n_ && n_ > 1) ++merged_left_;
    }
    if (merged_left_ > 0)
      out_.warnings.push_back(what_ + ": " + std::to_string(merged_left_) +
                              " field singularities of index 1 or more stayed merged; the tiles degenerate around them");
    if (n_ == 1 && std::any_of(k.begin(), k.end(), [](int x) { return x > 0; }))
      out_.warnings.push_back(what_ + ": symmetry 1 on this surface needs cones of index +1, around which tiles degenerate; "
                              "a tile with symmetry 2 or 4 avoids them");
  }
  std::size_t merged_left_ = 0;

  // The linear solve lets several singularities of index 1/N merge into one zero of u of order
  // N * index (u ~ z^4 around the pole of a capsule or of an up-aligned sphere). Subtracting a
  // small constant near such a vertex, u - eps, splits the zero into N * index simple zeros at
  // |u| = eps (Ray et al. 2008 describe singularities as the zeros of u; this is the unfolding of
  // z^k into z^k - eps). eps is |u| two rings out, tapered to 0 over six rings, so only the
  // neighbourhood changes. (Unit-norm Gauss-Seidel sweeps after the split, tried, merged the
  // cones again on a capsule: the discrete energy of a fan of thin triangles hides a merged one.)
  void split_merged_singularities(Eigen::VectorXd& x) {
    std::vector<double> theta(faces_.size());
    for (std::size_t i = 0; i < faces_.size(); ++i) theta[i] = std::atan2(x[Eigen::Index(2 * i + 1)], x[Eigen::Index(2 * i)]) / n_;
    const std::vector<int> k = vertex_indices(theta);
    constexpr int kRings = 6;
    for (std::size_t v = 0; v < vertices_.size(); ++v) {
      if (k[v] < n_ || n_ == 1) continue;
      // Faces by ring around v (ring 0: its fan).
      std::vector<int> ring(faces_.size(), -1);
      std::vector<std::uint32_t> frontier;
      for (std::uint32_t i = vertex_edge_start_[v]; i < vertex_edge_start_[v + 1]; ++i) {
        const auto& ed = g_.edges[vertex_edges_[i]];
        for (std::int32_t f : {ed.f0, ed.f1})
          if (f >= 0 && ring[std::size_t(local_[std::size_t(f)])] < 0) {
            ring[std::size_t(local_[std::size_t(f)])] = 0;
            frontier.push_back(std::uint32_t(f));
          }
      }
      std::vector<std::uint32_t> all = frontier;
      for (int r = 1; r <= kRings; ++r) {
        std::vector<std::uint32_t> next;
        for (std::uint32_t f : frontier)
          for (int c = 0; c < 3; ++c) {
            const std::int32_t e = g_.face_edges[f][std::size_t(c)];
            if (e < 0 || !g_.edges[std::size_t(e)].interior()) continue;
            const auto& ed = g_.edges[std::size_t(e)];
            const std::int32_t o = ed.f0 == std::int32_t(f) ? ed.f1 : ed.f0;
            if (ring[std::size_t(local_[std::size_t(o)])] < 0) {
              ring[std::size_t(local_[std::size_t(o)])] = r;
              next.push_back(std::uint32_t(o));
            }
          }
        all.insert(all.end(), next.begin(), next.end());
        frontier = std::move(next);
      }
      double eps = 0;
      int count = 0;
      for (std::uint32_t f : all)
        if (ring[std::size_t(local_[f])] == 2) {
          const std::size_t i = std::size_t(local_[f]);
          eps += std::hypot(x[Eigen::Index(2 * i)], x[Eigen::Index(2 * i + 1)]);
          ++count;
        }
      if (count == 0) continue;
      eps /= count;
      // One tangent direction at v, carried to each face by projection (the faces are near v).
      const FaceFrame& base = frames_[all.front()];
      for (std::uint32_t f : all) {
        const std::size_t i = std::size_t(local_[f]);
        const FaceFrame& fr = frames_[f];
        const glm::dvec3 d = base.e1 - fr.n * glm::dot(base.e1, fr.n);
        const double psi = std::atan2(glm::dot(d, fr.e2), glm::dot(d, fr.e1));
        const double taper = 1.0 - double(ring[i]) / (kRings + 1);
        x[Eigen::Index(2 * i)] -= taper * eps * std::cos(n_ * psi);
        x[Eigen::Index(2 * i + 1)] -= taper * eps * std::sin(n_ * psi);
      }
    }
  }

  // Edges of each local vertex, for the cut graph.
  std::vector<std::uint32_t> vertex_edge_start_, vertex_edges_;
  void build_vertex_edges() {
    vertex_edge_start_.assign(vertices_.size() + 1, 0);
    for (std::uint32_t e : edges_) {
      ++vertex_edge_start_[std::size_t(vertex_local_[g_.edges[e].a]) + 1];
      ++vertex_edge_start_[std::size_t(vertex_local_[g_.edges[e].b]) + 1];
    }
    for (std::size_t v = 0; v < vertices_.size(); ++v) vertex_edge_start_[v + 1] += vertex_edge_start_[v];
    vertex_edges_.resize(vertex_edge_start_.back());
    std::vector<std::uint32_t> fill(vertex_edge_start_.begin(), vertex_edge_start_.end() - 1);
    for (std::uint32_t e : edges_) {
      vertex_edges_[fill[std::size_t(vertex_local_[g_.edges[e].a])]++] = e;
      vertex_edges_[fill[std::size_t(vertex_local_[g_.edges[e].b])]++] = e;
    }
  }

  std::vector<int> cut_degree_;
  void cut() {
    cut_.assign(g_.edges.size(), 0);
    cut_degree_.assign(vertices_.size(), 0);
    for (std::uint32_t e : edges_)
      if (g_.edges[e].interior() && !tree_[e]) {
        cut_[e] = 1;
        ++cut_degree_[std::size_t(vertex_local_[g_.edges[e].a])];
        ++cut_degree_[std::size_t(vertex_local_[g_.edges[e].b])];
      }
    // Prune branches that end at no cone. Around an interior vertex of index 0 whose other edges
    // are combed the last edge's jump is 0 too (its rotation closes), so the cut is not needed
    // there; at a boundary vertex only a jump-free edge may go.
    std::queue<std::uint32_t> leaves;
    for (std::size_t v = 0; v < vertices_.size(); ++v)
      if (cut_degree_[v] == 1) leaves.push(std::uint32_t(v));
    while (!leaves.empty()) {
      const std::uint32_t v = leaves.front();
      leaves.pop();
      if (cut_degree_[v] != 1 || cone_quarters_[v] != 0) continue;
      std::uint32_t edge = 0;
      for (std::uint32_t i = vertex_edge_start_[v]; i < vertex_edge_start_[v + 1]; ++i)
        if (cut_[vertex_edges_[i]]) edge = vertex_edges_[i];
      if (boundary_[v] && jump_[edge] != 0) continue;
      cut_[edge] = 0;
      const auto& ed = g_.edges[edge];
      const std::uint32_t other = std::uint32_t(vertex_local_[ed.a] == std::int32_t(v) ? vertex_local_[ed.b] : vertex_local_[ed.a]);
      --cut_degree_[v];
      if (--cut_degree_[other] == 1) leaves.push(other);
    }
  }

  // The cut's paths between nodes (cones, branch points, ends, boundary vertices), each with one
  // transition, oriented: its left side holds the half-edge that runs along the path.
  void trace_segments() {
    segment_of_.assign(g_.edges.size(), -1);
    segment_forward_.assign(g_.edges.size(), 0);
    auto is_node = [&](std::size_t v) { return cut_degree_[v] != 2 || cone_quarters_[v] != 0 || boundary_[v]; };
    auto other_end = [&](std::uint32_t e, std::uint32_t v) {
      const auto& ed = g_.edges[e];
      return std::uint32_t(vertex_local_[ed.a] == std::int32_t(v) ? vertex_local_[ed.b] : vertex_local_[ed.a]);
    };
    auto trace = [&](std::uint32_t start, std::uint32_t first) {
      const int s = int(segments_.size());
      segments_.push_back({});
      bool have_rotation = false;
      std::uint32_t v = start, e = first;
      while (true) {
        const auto& ed = g_.edges[e];
        segment_of_[e] = s;
        const bool forward = vertex_local_[ed.a] == std::int32_t(v);  // the path runs a -> b
        segment_forward_[e] = forward;
        // f0 holds the half-edge from its corner c0's vertex; the left face runs the path's way.
        const std::uint32_t from = vertices_[v];
        const bool f0_left = g_.faces[std::size_t(ed.f0)][std::size_t(ed.c0)] == from;
        const int jump_left_to_right = f0_left ? jump_[e] : (n_ - jump_[e]) % n_;
        const int q = quarters(jump_left_to_right);
        if (!have_rotation) {
          segments_[std::size_t(s)].q = q;
          have_rotation = true;
        } else {
          MESOTILE_ASSERT(segments_[std::size_t(s)].q == q, "a cut path changes its rotation between two of its edges");
        }
        v = other_end(e, v);
        if (is_node(v) || v == start) break;
        std::uint32_t next = e;
        for (std::uint32_t i = vertex_edge_start_[v]; i < vertex_edge_start_[v + 1]; ++i)
          if (cut_[vertex_edges_[i]] && vertex_edges_[i] != e) next = vertex_edges_[i];
        if (next == e || segment_of_[next] >= 0) break;
        e = next;
      }
    };
    for (std::size_t v = 0; v < vertices_.size(); ++v) {
      if (cut_degree_[v] == 0 || !is_node(v)) continue;
      for (std::uint32_t i = vertex_edge_start_[v]; i < vertex_edge_start_[v + 1]; ++i) {
        const std::uint32_t e = vertex_edges_[i];
        if (cut_[e] && segment_of_[e] < 0) trace(std::uint32_t(v), e);
      }
    }
    // Loops with no node on them.
    for (std::uint32_t e : edges_)
      if (cut_[e] && segment_of_[e] < 0) trace(std::uint32_t(vertex_local_[g_.edges[e].a]), e);
  }

  int corner_index(std::uint32_t f, std::uint32_t welded) const {
    for (int i = 0; i < 3; ++i)
      if (g_.faces[f][std::size_t(i)] == welded) return 3 * local_[f] + i;
    MESOTILE_ASSERT(false, "vertex not in face");
    return -1;
  }

  // Left and right face of a cut edge along its segment.
  std::pair<std::uint32_t, std::uint32_t> sides(std::uint32_t e) const {
    const auto& ed = g_.edges[e];
    const std::uint32_t from = segment_forward_[e] ? ed.a : ed.b;
    const bool f0_left = g_.faces[std::size_t(ed.f0)][std::size_t(ed.c0)] == from;
    return f0_left ? std::pair{std::uint32_t(ed.f0), std::uint32_t(ed.f1)} : std::pair{std::uint32_t(ed.f1), std::uint32_t(ed.f0)};
  }

  void build_wedges() {
    const std::size_t corners = 3 * faces_.size();
    std::vector<std::int32_t> parent(corners);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](std::int32_t x) {
      while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
      return x;
    };
    for (std::uint32_t e : edges_) {
      const auto& ed = g_.edges[e];
      if (!ed.interior() || cut_[e]) continue;
      for (std::uint32_t w : {ed.a, ed.b}) {
        const std::int32_t x = find(corner_index(std::uint32_t(ed.f0), w)), y = find(corner_index(std::uint32_t(ed.f1), w));
        if (x != y) parent[std::size_t(std::max(x, y))] = std::min(x, y);
      }
    }
    corner_wedge_.assign(corners, -1);
    std::vector<std::int32_t> wedge_of_root(corners, -1);
    for (std::size_t c = 0; c < corners; ++c) {
      const std::int32_t r = find(std::int32_t(c));
      if (wedge_of_root[std::size_t(r)] < 0) {
        wedge_of_root[std::size_t(r)] = std::int32_t(wedge_vertex_.size());
        wedge_vertex_.push_back(std::uint32_t(vertex_local_[g_.faces[faces_[c / 3]][c % 3]]));
      }
      corner_wedge_[c] = wedge_of_root[std::size_t(r)];
    }
    wedges_.assign(wedge_vertex_.size(), {});
  }

  // The position factor with what the rounding needs of it: the translations' place in its
  // ordering (from `first` on: the trailing block T) and W = L_TT^-1 (P E_m)_T, one column per
  // translation, so that H = (A^-1)_mm = W^T W and A^-1 E_m c = P^T L^-T [0; W c].
  struct Translations {
    const PositionCholesky& factor;
    int root_cols = 0, first = 0;  // columns before the translations; T's first position
    std::vector<int> position;     // per column, its position in the factor's ordering
    Eigen::MatrixXd l_tt, w;

    Translations(const PositionCholesky& f, int roots, int cols) : factor(f), root_cols(roots), position(f.positions()) {
      first = factor.trailing_start(root_cols);
      MESOTILE_ASSERT(first == root_cols, "the translations are not the last block of the position factor");
      l_tt = factor.trailing_block(first);
      w = Eigen::MatrixXd::Zero(cols - first, cols - root_cols);
      for (int j = root_cols; j < cols; ++j) w(position[std::size_t(j)] - first, j - root_cols) = 1.0;
      l_tt.triangularView<Eigen::Lower>().solveInPlace(w);
    }
    Eigen::Index cols() const { return Eigen::Index(position.size()); }
    // Z = A^-1 E_m is kept (separate_cones) while it fits kKeptEntries doubles; past that, each
    // Z_F c costs a backward half-solve.
    bool keep_z() const {
      constexpr double kKeptEntries = 16e6;  // 128 MB
      return double(cols()) * double(w.cols()) <= kKeptEntries;
    }
    // A^-1 E_m c for the columns of c (one entry per translation): a backward half-solve, with
    // this thread's workspace `common` when given (else the factor's own).
    Eigen::MatrixXd columns(const Eigen::MatrixXd& c, cholmod_common* common = nullptr) const {
      Eigen::MatrixXd y = Eigen::MatrixXd::Zero(cols(), c.cols());
      y.bottomRows(w.rows()) = w * c;
      return common ? factor.backward(y, *common) : factor.backward(y);
    }
    // (A^-1 b)'s rows of the translations (one per translation, in column order) for the
    // columns of b: a forward half-solve and the trailing block's backward step.
    Eigen::MatrixXd translation_rows(const Eigen::MatrixXd& b) const {
      const Eigen::MatrixXd on_t = l_tt.triangularView<Eigen::Lower>().transpose().solve(factor.forward(b).bottomRows(w.rows()));
      Eigen::MatrixXd out(w.cols(), b.cols());
      for (Eigen::Index j = 0; j < w.cols(); ++j) out.row(j) = on_t.row(position[std::size_t(root_cols + j)] - first);
      return out;
    }
    // Z itself, in blocks of columns (the blocked half-solve runs at matrix-matrix speed), the
    // blocks on every core, each with a CHOLMOD workspace of its own. Each block is solved as it
    // would be alone, so Z is the same bit for bit whichever thread takes it (Spot at 94k: 102
    // columns in 4 blocks, 0.49 s on one core, docs/TILING.md "Time").
    Eigen::MatrixXd all_columns() const {
      const Eigen::Index m = w.cols();
      Eigen::MatrixXd z(cols(), m);
      constexpr Eigen::Index kColumnBlock = 32;
      const std::size_t blocks = std::size_t((m + kColumnBlock - 1) / kColumnBlock);
      std::vector<CholmodWorkspace> workspaces(blocks);
      for_each_index(blocks, blocks > 1, [&](std::size_t b) {
        const Eigen::Index k0 = Eigen::Index(b) * kColumnBlock, nb = std::min(kColumnBlock, m - k0);
        z.middleCols(k0, nb) = columns(Eigen::MatrixXd::Identity(m, m).middleCols(k0, nb), &workspaces[b].common());
      });
      return z;
    }
    // The minimiser of the system with right-hand side `rhs` whose translations `fixed` hold the
    // values they have in `values`: A z = rhs + E_F lambda with H_FF lambda = v - (A^-1 rhs)_F,
    // as one forward half-solve, the small dense step on T, one backward half-solve.
    Eigen::VectorXd constrained_solve(const Eigen::VectorXd& rhs, const std::vector<int>& fixed, const Eigen::VectorXd& values,
                                      const Eigen::LLT<Eigen::MatrixXd>& h_ff) const {
      Eigen::VectorXd y = factor.forward(rhs);
      if (!fixed.empty()) {
        const Eigen::VectorXd x_t = l_tt.triangularView<Eigen::Lower>().transpose().solve(y.tail(w.rows()));  // (A^-1 rhs) on T
        Eigen::VectorXd r(Eigen::Index(fixed.size()));
        for (std::size_t i = 0; i < fixed.size(); ++i) r[Eigen::Index(i)] = values[fixed[i]] - x_t[position[std::size_t(fixed[i])] - first];
        const Eigen::VectorXd lambda = h_ff.solve(r);
        for (std::size_t i = 0; i < fixed.size(); ++i) y.tail(w.rows()) += lambda[Eigen::Index(i)] * w.col(fixed[i] - root_cols);
      }
      Eigen::VectorXd out = factor.backward(y);
      for (int j : fixed) out[j] = values[j];  // exactly whole
      return out;
    }
  };

  // Cones near each other, for separate_cones: per cone, a breadth-first tree of the faces whose
  // centroid lies within kConeReach tiles of it (3D), each face with the quarter turn that takes its
  // coordinates into the chart of the cone's first face (the turns are the wedges', fixed before
  // the rounding, so the tree depends on the mesh and the cut alone), and the other cones the tree
  // reaches. Two cones whose coordinates, developed along the tree into one chart, fall on one
  // lattice point are what the one-ring test of rounding_quality misses on a fine mesh: Spot
  // Loop-subdivided to 94k triangles at 0.1 m tiles, the greedy rounding put cones 14547 and
  // 37921 (0.18 tiles apart), 24000 and 43871 (0.30) and 9577 and 34894 (0.23) on one point,
  // 10 to 15 faces apart: no triangle of theirs has two cones, no free vertex sees both, and the
  // triangles between them collapse to the point (determinants of 1e-5 the post-process cannot
  // lift).
  // kConeReach: Spot at 23k has cones 7026 and 11193 on one point 0.354 tiles apart, which cost 1
  // fold; with a reach of 0.5 tiles separating them cost 7 (the post-process left 9 of 50 folds).
  // kMaxTreeFaces bounds a tree where the tile is large against the triangles (none of the bench's
  // meshes or the table's models comes near it).
  static constexpr double kConeReach = 1.0 / 3.0;  // tiles
  static constexpr std::size_t kMaxTreeFaces = 1u << 15;  // Spot at 94k, 0.1 m: about 350 a tree
  struct ConeTree {
    std::uint32_t cone = 0;  // local vertex
    int corner = 0;          // the cone's corner (3 * face + k) in faces[0]
    struct Step {
      std::uint32_t face;    // local face
      std::int32_t parent;   // index into faces, -1 for the first
      int from, to;          // the shared vertex's corner in the parent face and in this one
      int q;                 // quarter turns from this face's chart into faces[0]'s
    };
    std::vector<Step> faces;
    struct Reached {
      std::uint32_t cone;  // local vertex
      std::uint32_t step;  // index into faces
      int corner;          // its corner in that face
    };
    std::vector<Reached> cones;  // other cones with a larger local index, within kConeReach
  };
  std::vector<ConeTree> cone_trees() const {
    std::vector<ConeTree> out;
    const double reach = kConeReach * options_.tile_size;
    std::vector<std::vector<std::uint32_t>> vertex_faces(vertices_.size());
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k)
        vertex_faces[std::size_t(vertex_local_[g_.faces[faces_[i]][std::size_t(k)]])].push_back(std::uint32_t(i));
    std::vector<std::int32_t> step_of(faces_.size(), -1);
    for (std::size_t c = 0; c < vertices_.size(); ++c) {
      if (cone_quarters_[c] == 0 || vertex_faces[c].empty()) continue;
      ConeTree t;
      t.cone = std::uint32_t(c);
      const glm::dvec3 at = g_.positions[vertices_[c]];
      const std::uint32_t f0 = vertex_faces[c][0];
      t.corner = corner_index(faces_[f0], vertices_[c]);
      t.faces.push_back({f0, -1, 0, 0, 0});
      step_of[f0] = 0;
      // Cones at most two edges from this one are rounding_quality's one-ring test's (a triangle
      // with both, or a free vertex that sees both): left to it, so that where it sees them the
      // separation runs as it did (Fox at 10 units, whose cones are a triangle apart, went from
      // p95 2.62 to 2.99 when its pairs were counted here too).
      std::vector<char> seen(vertices_.size(), 0);
      for (std::uint32_t f : vertex_faces[c])
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t u = std::uint32_t(vertex_local_[g_.faces[faces_[f]][std::size_t(k)]]);
          for (std::uint32_t f2 : vertex_faces[u])
            for (int k2 = 0; k2 < 3; ++k2) seen[std::size_t(vertex_local_[g_.faces[faces_[f2]][std::size_t(k2)]])] = 1;
        }
      for (std::size_t h = 0; h < t.faces.size(); ++h) {
        const std::uint32_t i = t.faces[h].face;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t v = std::uint32_t(vertex_local_[g_.faces[faces_[i]][std::size_t(k)]]);
          if (v > c && cone_quarters_[v] != 0 && !seen[v] && glm::length(g_.positions[vertices_[v]] - at) <= reach) {
            seen[v] = 1;
            t.cones.push_back({v, std::uint32_t(h), int(3 * i) + k});
          }
          const std::int32_t e = g_.face_edges[faces_[i]][std::size_t(k)];
          if (e < 0 || !g_.edges[std::size_t(e)].interior()) continue;
          const auto& ed = g_.edges[std::size_t(e)];
          const std::uint32_t other = std::uint32_t(ed.f0) == faces_[i] ? std::uint32_t(ed.f1) : std::uint32_t(ed.f0);
          const std::int32_t j = local_[other];
          if (j < 0 || step_of[std::size_t(j)] >= 0 || t.faces.size() >= kMaxTreeFaces) continue;
          glm::dvec3 centroid(0);
          for (int m = 0; m < 3; ++m) centroid += g_.positions[g_.faces[other][std::size_t(m)]];
          if (glm::length(centroid / 3.0 - at) > reach) continue;
          const int from = corner_index(faces_[i], ed.a), to = corner_index(other, ed.a);
          const int turn = wedges_[std::size_t(corner_wedge_[std::size_t(from)])].q - wedges_[std::size_t(corner_wedge_[std::size_t(to)])].q;
          step_of[std::size_t(j)] = std::int32_t(t.faces.size());
          t.faces.push_back({std::uint32_t(j), std::int32_t(h), from, to, ((t.faces[h].q + turn) % 4 + 4) % 4});
        }
      }
      for (const auto& st : t.faces) step_of[st.face] = -1;
      if (!t.cones.empty()) out.push_back(std::move(t));
    }
    return out;
  }
  // The offset of a reached cone from the tree's cone, both in the chart of the tree's first face:
  // linear in the corner values `value(corner)` (the turns are fixed), so the same walk gives the
  // offset of the coordinates or its derivative by a fixed translation.
  template <class Value>
  static Eigen::Vector2d cone_offset(const ConeTree& t, const ConeTree::Reached& r, const Value& value) {
    Eigen::Vector2d out = quarter_turn(t.faces[r.step].q) * value(r.corner) - value(t.corner);
    // x in face j's chart is R(q_j) x + o_j in the first face's; o_j - o_parent = R(q_parent) t_parent(a) - R(q_j) t_j(a).
    for (std::int32_t s = std::int32_t(r.step); t.faces[std::size_t(s)].parent >= 0; s = t.faces[std::size_t(s)].parent) {
      const ConeTree::Step& st = t.faces[std::size_t(s)];
      out += quarter_turn(t.faces[std::size_t(st.parent)].q) * value(st.from) - quarter_turn(st.q) * value(st.to);
    }
    return out;
  }

  // What the rounding left, for separate_cones: triangles no move of the free vertices can unfold
  // (as injective.cpp finds them: two cones on one point of a triangle, or a free vertex with two
  // cones on one point of its one-ring's chart), folded triangles (a triangle of no area in tile
  // space counts), and the anisotropy p95 by area (as measure.cpp counts it), of the coordinates
  // p z, d p z their gradients (local_step's rows).
  struct RoundingQuality {
    std::size_t coincident = 0, stuck = 0, folds = 0;  // coincident: pairs of cone_trees on one point
    double anisotropy_95 = 0, within_20 = 0;
    bool better_than(const RoundingQuality& o) const {
      if (coincident != o.coincident) return coincident < o.coincident;
      return stuck != o.stuck ? stuck < o.stuck : folds < o.folds;
    }
  };
  // A coincident pair: (index into cone_trees, index into its cones).
  using ConePair = std::pair<std::uint32_t, std::uint32_t>;
  RoundingQuality rounding_quality(const SparseMatrix& p, const SparseMatrix& d, const Eigen::VectorXd& z,
                                   std::vector<std::uint32_t>* bad, const std::vector<ConeTree>& trees,
                                   std::vector<ConePair>* pairs, const RoundingQuality* must_beat = nullptr) const {
    const Eigen::VectorXd wv = p * z;
    RoundingQuality q;
    {
      auto value = [&](int c) {
        const int w = corner_wedge_[std::size_t(c)];
        return Eigen::Vector2d(wv[2 * w], wv[2 * w + 1]);
      };
      for (std::size_t t = 0; t < trees.size(); ++t)
        for (std::size_t r = 0; r < trees[t].cones.size(); ++r)
          if (cone_offset(trees[t], trees[t].cones[r], value).norm() < 1e-6) {
            ++q.coincident;
            if (pairs) pairs->emplace_back(std::uint32_t(t), std::uint32_t(r));
          }
    }
    auto corner_at = [&](std::size_t i, int k) {
      const int w = corner_wedge_[3 * i + std::size_t(k)];
      return glm::dvec2(wv[2 * w], wv[2 * w + 1]);
    };
    auto vertex_of = [&](std::size_t i, int k) { return std::uint32_t(vertex_local_[g_.faces[faces_[i]][std::size_t(k)]]); };
    // Per free vertex, each cone of its one-ring relative to it in the vertex's root chart (wedge
    // w is R(q_w) root + whole tiles): two different cones at one point pin the vertex.
    struct Seen {
      std::uint32_t vertex, cone;
      glm::dvec2 at;
    };
    std::vector<Seen> seen;
    std::vector<char> stuck(faces_.size(), 0);
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = vertex_of(i, k);
        const int k1 = (k + 1) % 3;
        const std::uint32_t v1 = vertex_of(i, k1);
        if (cone_quarters_[v] != 0 && cone_quarters_[v1] != 0 && glm::length(corner_at(i, k) - corner_at(i, k1)) < 1e-9) stuck[i] = 1;
        if (cone_quarters_[v] != 0) continue;
        const int q = wedges_[std::size_t(corner_wedge_[3 * i + std::size_t(k)])].q;
        for (int o = 1; o < 3; ++o) {
          const std::uint32_t n = vertex_of(i, (k + o) % 3);
          if (cone_quarters_[n] == 0) continue;
          const glm::dvec2 r = corner_at(i, (k + o) % 3) - corner_at(i, k);
          const Mat2 back = quarter_turn(-q);
          seen.push_back({v, n, glm::dvec2(back(0, 0) * r.x + back(0, 1) * r.y, back(1, 0) * r.x + back(1, 1) * r.y)});
        }
      }
    std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.vertex < b.vertex; });
    std::vector<char> pinned(vertices_.size(), 0);
    for (std::size_t a = 0; a < seen.size();) {
      std::size_t b = a;
      while (b < seen.size() && seen[b].vertex == seen[a].vertex) ++b;
      for (std::size_t x = a; x < b; ++x)
        for (std::size_t y = x + 1; y < b; ++y)
          if (seen[x].cone != seen[y].cone && glm::length(seen[x].at - seen[y].at) < 1e-9) pinned[seen[x].vertex] = 1;
      a = b;
    }
    const double density = 1.0 / options_.tile_size;
    std::vector<std::uint32_t> stuck_faces, folded_faces;
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      const FaceFrame& fr = frames_[faces_[i]];
      glm::dvec2 t[3];
      for (int k = 0; k < 3; ++k) {
        const int w = corner_wedge_[3 * i + std::size_t(k)];
        t[k] = glm::dvec2(wv[2 * w], wv[2 * w + 1]);
      }
      const glm::dvec2 a = t[1] - t[0], b = t[2] - t[0];
      const bool folded = !(a.x * b.y - a.y * b.x > 1e-9 * 2.0 * fr.area * density * density);
      for (int k = 0; k < 3; ++k) stuck[i] |= pinned[vertex_of(i, k)];
      q.folds += folded;
      q.stuck += stuck[i];
      if (stuck[i]) stuck_faces.push_back(std::uint32_t(i));
      if (folded) folded_faces.push_back(std::uint32_t(i));
    }
    // A try that is not better than `must_beat` is never taken, whatever its anisotropy: the
    // singular values and the percentile (most of this function's time) are left out for it.
    if (must_beat && !q.better_than(*must_beat)) {
      q.anisotropy_95 = std::numeric_limits<double>::infinity();
      return q;
    }
    const Eigen::VectorXd j = d * wv;
    std::vector<std::pair<double, double>> samples;  // (anisotropy, area)
    samples.reserve(faces_.size());
    double total = 0;
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      const FaceFrame& fr = frames_[faces_[i]];
      const double weight = std::sqrt(fr.area);
      const Eigen::Index r = Eigen::Index(4 * i);
      const double ja = j[r] / weight, jb = j[r + 1] / weight, jc = j[r + 2] / weight, jd = j[r + 3] / weight;
      const double tr = ja * ja + jb * jb + jc * jc + jd * jd, det = ja * jd - jb * jc;
      const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det * det));
      const double s1 = std::sqrt(std::max(0.0, 0.5 * tr + disc)), s2 = std::sqrt(std::max(0.0, 0.5 * tr - disc));
      samples.emplace_back(s2 > 1e-12 * std::max(s1, 1e-300) ? s1 / s2 : 1e9, fr.area);
      if (s2 > 1e-12 * std::max(s1, 1e-300) && std::abs(1.0 / std::sqrt(s1 * s2) - options_.tile_size) <= 0.2 * options_.tile_size)
        q.within_20 += fr.area;
      total += fr.area;
    }
    q.within_20 /= std::max(total, 1e-300);
    // The area's 95th percentile: the samples sorted only above a split whose smaller samples
    // hold less than 95% of the area (the 85th count percentile, lowered by a fifth while they
    // hold more). A whole sort took a third of this function (a call per try of separate_cones).
    std::size_t below = samples.size() * 17 / 20;
    std::nth_element(samples.begin(), samples.begin() + std::ptrdiff_t(below), samples.end());
    double acc = 0;
    for (std::size_t i = 0; i < below; ++i) acc += samples[i].second;
    while (below > 0 && acc >= 0.95 * total) {
      const std::size_t lower = below * 4 / 5;
      std::nth_element(samples.begin(), samples.begin() + std::ptrdiff_t(lower), samples.begin() + std::ptrdiff_t(below));
      acc = 0;
      for (std::size_t i = 0; i < lower; ++i) acc += samples[i].second;
      below = lower;
    }
    std::sort(samples.begin() + std::ptrdiff_t(below), samples.end());
    for (std::size_t i = below; i < samples.size(); ++i) {
      acc += samples[i].second;
      q.anisotropy_95 = samples[i].first;
      if (acc >= 0.95 * total) break;
    }
    // The faces whose corners the next try should move: the stuck ones while there are any.
    if (bad) *bad = q.stuck > 0 ? std::move(stuck_faces) : std::move(folded_faces);
    return q;
  }

  // Neighbouring cones kept on distinct lattice points. A cone's position is a function of the
  // m's alone (its rotation fixes it), so the greedy rounding can put two cones a ring or two
  // apart on one lattice point, and the triangles between them fold or lose their area in a way
  // no move of the free vertices undoes (injective.cpp can only report them). MIQ (Bommes,
  // Zimmer, Kobbelt 2009, section 4.2) rounds each variable to its nearest integer and relies on
  // the re-solve to absorb the change; it has no test of the result. Ours: where the rounded
  // coordinates have stuck triangles (rounding_quality; else folded ones), the fixed m's are
  // ranked by the sensitivity of those triangles' corners to them (the rows of P Z_F H_FF^-1, from
  // the kept columns Z = A^-1 E_m, or one solve with the corners' rows where Z is not kept), and
  // the first kCandidates are tried at their second-nearest integer (the other side of the value
  // they were rounded from). With the same fixed set and the same targets the re-solve is linear
  // in the fixed values, z + delta Z_F H_FF^-1 e_i, exactly what constrained_solve would return,
  // so a try costs a column combination and one pass over the faces, no factorization. Of the
  // tries with fewer stuck (else folded) triangles the one of least anisotropy p95 is kept, if
  // that p95 is at most kTolerance above the rounding's and its area within 20% at most
  // kScaleTolerance below; at most kRounds rounds, each m moved once. Pairs of cones on one point
  // further apart than a one-ring (cone_trees) come first: they are counted before the stuck
  // triangles, and while there are any the m's are ranked by how far a whole tile of each moves
  // those pairs apart (the pairs' offsets are linear in the coordinates, so their derivatives are
  // the same rows of P Z_F H_FF^-1); where no such try is kept, the ranking falls back to the bad
  // faces. Where nothing folds and no cones meet, only the cone trees are built (1-11 ms on the
  // bench's meshes) and nothing is tried. parametrize() then judges the
  // result after the post-process (docs/TILING.md).
  bool separate_cones(const SparseMatrix& p, const SparseMatrix& d, Eigen::VectorXd& z, const Translations& tr,
                      const std::vector<int>& fixed_m, const std::vector<double>& rounded_from,
                      const Eigen::LLT<Eigen::MatrixXd>& h_ff) const {
    std::vector<std::uint32_t> bad;
    const auto trees_start = std::chrono::steady_clock::now();
    const std::vector<ConeTree> trees = cone_trees();
    std::size_t tree_faces = 0, tree_cones = 0;
    for (const ConeTree& t : trees) {
      tree_faces += t.faces.size();
      tree_cones += t.cones.size();
    }
    log::debug(what_, ": cone trees: ", trees.size(), " trees, ", tree_faces, " faces, ", tree_cones, " cone pairs within reach, ",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - trees_start).count(), " s");
    std::vector<ConePair> pairs;
    bool pairs_failed = false;  // no try moved a pair apart: ranked by the bad faces from then on
    RoundingQuality now = rounding_quality(p, d, z, &bad, trees, &pairs);
    if (now.folds == 0 && now.stuck == 0 && now.coincident == 0) return false;
    for (const auto& [t, r] : pairs) {
      const std::uint32_t a = trees[t].cone, b = trees[t].cones[r].cone;
      log::debug(what_, ": cones ", vertices_[a], " and ", vertices_[b], " rounded onto one lattice point, ",
                 glm::length(g_.positions[vertices_[a]] - g_.positions[vertices_[b]]) / options_.tile_size, " tiles apart, ",
                 "reached by the first one's tree at its face ", trees[t].cones[r].step, " (breadth-first order)");
    }
    const int root_cols = tr.root_cols;
    const bool keep_z = tr.keep_z();
    const Eigen::MatrixXd z_m = keep_z ? tr.all_columns() : Eigen::MatrixXd();
    timer_.mark("pos:separate-cones:z");
    // Measured on every model of docs/TILING.md's table: a 2% allowance raised Spot's p95 from
    // 1.477 to 1.494, 1% kept it at 1.477; without the scale allowance Spot lost 0.01 of its area
    // within 20% of the tile size.
    constexpr double kTolerance = 0.01, kScaleTolerance = 0.005;
    constexpr int kRounds = 8, kCandidates = 8;
    const RoundingQuality start = now;
    const double limit = start.anisotropy_95 * (1.0 + kTolerance);
    const Eigen::Index cols = z.size(), nf = Eigen::Index(fixed_m.size());
    // Z_F c: the kept columns, or one solve.
    auto z_columns = [&](const Eigen::VectorXd& c) -> Eigen::VectorXd {
      if (keep_z) {
        Eigen::VectorXd out = Eigen::VectorXd::Zero(cols);
        for (Eigen::Index k = 0; k < nf; ++k) out += c[k] * z_m.col(fixed_m[std::size_t(k)] - root_cols);
        return out;
      }
      Eigen::VectorXd e = Eigen::VectorXd::Zero(tr.w.cols());
      for (Eigen::Index k = 0; k < nf; ++k) e[fixed_m[std::size_t(k)] - root_cols] = c[k];
      return tr.columns(e);
    };
    const Eigen::SparseMatrix<double, Eigen::RowMajor> p_rows(p);
    std::vector<char> changed(fixed_m.size(), 0);
    // Each fixed value's direction Z_F H_FF^-1 e_i, kept once made where Z is (the fixed set and
    // H_FF do not change here, and the rounds try many of the same translations again: on Spot at
    // 94k, 48 tries of 21 translations); not where Z is too large to keep.
    std::vector<Eigen::VectorXd> direction(keep_z ? fixed_m.size() : 0);
    std::size_t trials = 0;
    for (int round = 0; round < kRounds && (now.folds > 0 || now.stuck > 0 || now.coincident > 0); ++round) {
      // With cones on one point, the faces whose corners their offset is made of (each pair's
      // tree path), ranked by how far a translation moves the pair apart; else the bad faces.
      std::vector<std::int32_t> row_of;  // per local face, its place in `folded`, or -1
      const bool by_pairs = !pairs.empty() && !pairs_failed;
      std::vector<std::uint32_t> folded = bad;
      if (by_pairs) {
        folded.clear();
        row_of.assign(faces_.size(), -1);
        for (const auto& [t, r] : pairs)
          for (std::int32_t st = std::int32_t(trees[t].cones[r].step); st >= 0; st = trees[t].faces[std::size_t(st)].parent) {
            const std::uint32_t f = trees[t].faces[std::size_t(st)].face;
            if (row_of[f] < 0) {
              row_of[f] = std::int32_t(folded.size());
              folded.push_back(f);
            }
          }
      }
      // The ranked triangles' corner rows of P Z_F H_FF^-1: d(corner)/d(fixed value). Without
      // the kept columns each four triangles cost a solve, so at most kRankedFaces of them
      // there (with them, ranking every one measured better: Spot at 94k, 13 folds left with the
      // first 32, 2 with all).
      constexpr std::size_t kRankedFaces = 32;
      if (!keep_z && !by_pairs && folded.size() > kRankedFaces) folded.resize(kRankedFaces);
      const Eigen::Index nr = Eigen::Index(6 * folded.size());
      Eigen::MatrixXd rows(nr, nf);  // P_W Z_F
      if (keep_z) {
        rows.setZero();
        for (std::size_t f = 0; f < folded.size(); ++f)
          for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 2; ++c) {
              const int row = 2 * corner_wedge_[3 * std::size_t(folded[f]) + std::size_t(k)] + c;
              for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(p_rows, row); it; ++it)
                for (Eigen::Index i = 0; i < nf; ++i)
                  rows(Eigen::Index(6 * f) + 2 * k + c, i) += it.value() * z_m(it.col(), fixed_m[std::size_t(i)] - root_cols);
            }
      } else {
        // A^-1 P_W^T, whose fixed rows are (P_W Z_F)^T, four triangles (24 columns) per forward
        // half-solve (only the translations' rows are needed: Translations::translation_rows).
        constexpr std::size_t kBlock = 4;
        for (std::size_t f0 = 0; f0 < folded.size(); f0 += kBlock) {
          const std::size_t nb = std::min(kBlock, folded.size() - f0);
          Eigen::MatrixXd pt = Eigen::MatrixXd::Zero(cols, Eigen::Index(6 * nb));
          for (std::size_t f = 0; f < nb; ++f)
            for (int k = 0; k < 3; ++k)
              for (int c = 0; c < 2; ++c) {
                const int row = 2 * corner_wedge_[3 * std::size_t(folded[f0 + f]) + std::size_t(k)] + c;
                for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(p_rows, row); it; ++it)
                  pt(it.col(), Eigen::Index(6 * f) + 2 * k + c) = it.value();
              }
          const Eigen::MatrixXd x = tr.translation_rows(pt);
          for (Eigen::Index i = 0; i < nf; ++i)
            rows.block(Eigen::Index(6 * f0), i, Eigen::Index(6 * nb), 1) = x.row(fixed_m[std::size_t(i)] - root_cols).transpose();
        }
      }
      const Eigen::MatrixXd sens = h_ff.solve(rows.transpose()).transpose();  // H_FF symmetric
      std::vector<std::pair<double, int>> rank;
      for (Eigen::Index i = 0; i < nf; ++i) {
        if (changed[std::size_t(i)]) continue;
        double s = 0;
        if (by_pairs) {
          auto value = [&](int c) {
            const Eigen::Index r = Eigen::Index(6 * row_of[std::size_t(c / 3)] + 2 * (c % 3));
            return Eigen::Vector2d(sens(r, i), sens(r + 1, i));
          };
          // How far a whole tile of this translation moves each pair apart (a move of less than a
          // quarter of a tile leaves the pair too close to count).
          for (const auto& [t, r] : pairs) {
            const double apart = cone_offset(trees[t], trees[t].cones[r], value).norm();
            if (apart > 0.25) s += std::min(apart, 1.0);
          }
          if (s > 1e-9) rank.emplace_back(-s, int(i));
          continue;
        }
        for (std::size_t f = 0; f < folded.size(); ++f)
          for (int k = 1; k < 3; ++k)
            s += std::hypot(sens(Eigen::Index(6 * f) + 2 * k, i) - sens(Eigen::Index(6 * f), i),
                            sens(Eigen::Index(6 * f) + 2 * k + 1, i) - sens(Eigen::Index(6 * f) + 1, i));
        if (s > 1e-9) rank.emplace_back(-s, int(i));
      }
      std::sort(rank.begin(), rank.end());
      if (rank.size() > std::size_t(kCandidates)) rank.resize(std::size_t(kCandidates));
      // The tries are independent: made and judged on every core where Z is kept (pure Eigen;
      // the half-solves share CHOLMOD's workspace and stay on this thread), then taken in rank
      // order, so the choice is the sequential one.
      std::vector<Eigen::VectorXd> tries(rank.size());
      std::vector<RoundingQuality> judged(rank.size());
      for_each_index(rank.size(), keep_z, [&](std::size_t t) {
        const int i = rank[t].second, col = fixed_m[std::size_t(i)];
        const double from = rounded_from[std::size_t(col)], r = std::round(from);
        const double alt = from >= r ? r + 1 : r - 1;  // the second-nearest integer
        Eigen::VectorXd e = Eigen::VectorXd::Zero(nf);
        e[i] = 1.0;
        if (keep_z) {  // each t has its own i: no two threads write one entry
          if (direction[std::size_t(i)].size() == 0) direction[std::size_t(i)] = z_columns(h_ff.solve(e));
          tries[t] = z + (alt - z[col]) * direction[std::size_t(i)];
        } else {
          tries[t] = z + (alt - z[col]) * z_columns(h_ff.solve(e));
        }
        for (int j : fixed_m) tries[t][j] = z[j];
        tries[t][col] = alt;
        judged[t] = rounding_quality(p, d, tries[t], nullptr, trees, nullptr, &now);
      });
      trials += rank.size();
      RoundingQuality best = now;
      int best_i = -1;
      Eigen::VectorXd best_z;
      for (std::size_t t = 0; t < rank.size(); ++t) {
        const RoundingQuality& q = judged[t];
        // Of the tries that leave fewer stuck (or, with none stuck, fewer folded) triangles, the
        // one of least anisotropy: taking the largest drop instead raised Spot's p95 to 1.499.
        const bool take = q.better_than(now) && (best_i < 0 || q.anisotropy_95 < best.anisotropy_95);
        if (take && q.anisotropy_95 <= limit && q.within_20 >= start.within_20 - kScaleTolerance) {
          best = q;
          best_i = rank[t].second;
          best_z = std::move(tries[t]);
        }
      }
      if (best_i < 0 && by_pairs) {
        pairs_failed = true;
        --round;
        continue;
      }
      if (best_i < 0) break;
      log::debug(what_, ": translation ", fixed_m[std::size_t(best_i)], " rounded to its second-nearest integer ",
                 best_z[fixed_m[std::size_t(best_i)]], " (from ", rounded_from[std::size_t(fixed_m[std::size_t(best_i)])],
                 "): cones on one point ", now.coincident, " -> ", best.coincident, ", stuck ", now.stuck, " -> ", best.stuck,
                 ", folded ", now.folds, " -> ", best.folds, ", anisotropy p95 ", now.anisotropy_95, " -> ", best.anisotropy_95);
      changed[std::size_t(best_i)] = 1;
      z = std::move(best_z);
      bad.clear();
      pairs.clear();
      now = rounding_quality(p, d, z, &bad, trees, &pairs);
    }
    log::debug(what_, ": rounding left ", start.coincident, " pairs of cones on one point, ", start.stuck, " stuck and ", start.folds,
               " folded triangles, ", now.coincident, ", ", now.stuck, " and ", now.folds,
               " after separating cones (", trials,
               " trials), anisotropy p95 ", start.anisotropy_95, " -> ", now.anisotropy_95);
    return std::find(changed.begin(), changed.end(), 1) != changed.end();
  }

  // The smooth scale of the Poisson energy's target (ours; docs/TILING.md, "The smooth scale"). With
  // the map t fixed, the per-face scale psi of the target psi_f R_f / tile_size minimises
  //   sum_f A_f [ 2 (psi_f - p_f)^2 + mu (psi_f - 1)^2 ] + (l tile_size)^2 sum_e w_e (psi_f - psi_g)^2,
  // p_f = <J_f, R_f> / (2 / tile_size) the scale of the similarity closest to the face's Jacobian
  // J_f with its rotation R_f (what the fit term sum_f A_f |J_f - psi_f R_f / tile_size|^2 leaves of
  // psi, divided by tile_size^-2), w_e = 3 |e|^2 / (A_f + A_g) (edge_weight: the face graph's
  // Laplacian, a Dirichlet energy of psi), so that psi follows what the map can integrate, pulled
  // toward the tile size by mu and smooth over about l tiles. Normal equations
  //   (diag(A (2 + mu)) + (l tile_size)^2 L) psi = A (2 p + mu),
  // whose matrix depends on the mesh alone. It is solved by conjugate gradients (Jacobi
  // preconditioned, to 1e-3 of the right-hand side: psi is clamped to a band 14% wide) from the
  // previous local step's psi: a Cholesky factor of it cost 0.27 s on the bench's 100k torus, as
  // much as the position factor; CG takes 61-436 iterations in all for the eight solves at 100k
  // triangles (the uv sphere's pole fans the most), and gave the factor's table within 0.002 of
  // p95 on every row but Fox (2.994 -> 2.621) and Spot (1.456 -> 1.442).
  // Then psi is divided by its area-weighted geometric mean (the scale redistributes tiles, it
  // does not shrink the map: without it psi drifts down, since a least-squares fit of a
  // non-integrable target is smaller than its target) and clamped to [kLow, kHigh].
  class ScaleSmoother {
   public:
    // Chosen by measurement over the 15 models of docs/TILING.md's table (symmetry 4, smooth,
    // 2026-12-21d): mu 0.25 to 8, l 0.5 to 2 tiles, bands from [0.85, 1.18] to [1.0, 1.15]. A
    // smaller mu or a symmetric band lowers the anisotropy further but takes the uv sphere's
    // area within 20% of the tile size below 0.95 (its widths sit near the bound's wide end); the
    // band is one-sided because the fit already leaves tiles 1-5% wider than the tile size (the
    // area's median width), so tiles may become up to 11% narrower and at most 2% wider. Every
    // neighbour of this point with mu 4-4.5, l 1-1.25, low 0.97-0.98, high 1.08-1.18 kept the
    // same models within the bounds with psi solved exactly; with the CG below, 9 of 10
    // neighbours (mu 4-5, l 0.75-1.25, low 0.97-0.98, high 1.08-1.18) did, and mu 4 with l 1 and
    // low 0.98 left the geosphere at 1.313 (no scale lost, no fold in any of them).
    static constexpr double kMu = 4.5, kLength = 1.0, kLow = 0.98, kHigh = 1.12;

    explicit ScaleSmoother(const ComponentSolver& c) {
      const int nf = int(c.faces_.size());
      std::vector<Triplet> t;
      const double l2 = (kLength * c.options_.tile_size) * (kLength * c.options_.tile_size);
      area_.resize(std::size_t(nf));
      for (int i = 0; i < nf; ++i) {
        area_[std::size_t(i)] = c.frames_[c.faces_[std::size_t(i)]].area;
        t.emplace_back(i, i, area_[std::size_t(i)] * (2.0 + kMu));
      }
      for (std::uint32_t e : c.edges_) {
        const auto& ed = c.g_.edges[e];
        if (!ed.interior()) continue;
        const int a = c.local_[std::size_t(ed.f0)], b = c.local_[std::size_t(ed.f1)];
        const double w = l2 * c.edge_weight(e);
        t.emplace_back(a, a, w);
        t.emplace_back(b, b, w);
        t.emplace_back(a, b, -w);
        t.emplace_back(b, a, -w);
      }
      matrix_.resize(nf, nf);
      matrix_.setFromTriplets(t.begin(), t.end());
      solver_.compute(matrix_);
      solver_.setTolerance(kTolerance);
      solver_.setMaxIterations(kMaxIterations);
      guess_ = Eigen::VectorXd::Ones(nf);
      ok_ = solver_.info() == Eigen::Success;
    }

    // CG iterations so far, summed over the solves (logged at debug level).
    long iterations() const { return iterations_; }

    // psi from the per-face projected scales p_f (1 everywhere where the set-up failed).
    std::vector<double> solve(const std::vector<double>& projected) {
      const std::size_t nf = projected.size();
      std::vector<double> out(nf, 1.0);
      if (!ok_) return out;
      Eigen::VectorXd rhs(static_cast<Eigen::Index>(nf));
      for (std::size_t i = 0; i < nf; ++i) rhs[Eigen::Index(i)] = area_[i] * (2.0 * projected[i] + kMu);
      Eigen::VectorXd x = solver_.solveWithGuess(rhs, guess_);
      guess_ = x;
      iterations_ += long(solver_.iterations());
      double log_sum = 0, area = 0;
      for (std::size_t i = 0; i < nf; ++i)
        if (x[Eigen::Index(i)] > 0) {
          log_sum += area_[i] * std::log(x[Eigen::Index(i)]);
          area += area_[i];
        }
      if (area > 0 && std::isfinite(log_sum)) x /= std::exp(log_sum / area);
      for (std::size_t i = 0; i < nf; ++i) out[i] = std::isfinite(x[Eigen::Index(i)]) ? std::clamp(x[Eigen::Index(i)], kLow, kHigh) : 1.0;
      return out;
    }

   private:
    static constexpr double kTolerance = 1e-3;
    static constexpr int kMaxIterations = 200;
    std::vector<double> area_;
    SparseMatrix matrix_;
    Eigen::VectorXd guess_;
    long iterations_ = 0;
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> solver_;
    bool ok_ = false;
  };

  // The unknowns: a root position per vertex (its first wedge), two per segment translation.
  void solve_positions() {
    const std::size_t nv = vertices_.size(), ns = segments_.size(), nw = wedges_.size();
    // Relations per vertex: wedge(right) = R(q) wedge(left) + m_s.
    struct Relation {
      std::int32_t left, right;
      int segment;
    };
    std::vector<std::vector<Relation>> relations(nv);
    for (std::uint32_t e : edges_) {
      if (!cut_[e]) continue;
      const auto [left, right] = sides(e);
      const auto& ed = g_.edges[e];
      for (std::uint32_t w : {ed.a, ed.b})
        relations[std::size_t(vertex_local_[w])].push_back(
            {corner_wedge_[std::size_t(corner_index(left, w))], corner_wedge_[std::size_t(corner_index(right, w))], segment_of_[e]});
    }
    std::vector<std::vector<std::int32_t>> vertex_wedges(nv);
    for (std::size_t w = 0; w < nw; ++w) vertex_wedges[wedge_vertex_[w]].push_back(std::int32_t(w));

    // Per vertex: express its wedges from a root; a closed cycle gives a constraint. A vertex
    // has one root per group of wedges the cut's relations connect: one, except where two fans of
    // an open surface meet at one vertex (a pinch), whose groups are independent.
    std::vector<int> group(nw, -1);               // the root group of each wedge
    std::vector<char> root_fixed;                 // per group: a cone whose rotation fixes it
    std::vector<BlockMap> root_expression;        // for fixed roots: sum over segments of C_s m_s
    std::vector<BlockMap> constraints;            // sum_s M_s m_s = 0 (two rows each)
    for (std::size_t v = 0; v < nv; ++v) {
      auto& ws = vertex_wedges[v];
      std::vector<char> used(relations[v].size(), 0);
      for (const std::int32_t start : ws) {
        if (wedges_[std::size_t(start)].set) continue;
        const int g = int(root_fixed.size());
        wedges_[std::size_t(start)].set = true;
        group[std::size_t(start)] = g;
        root_fixed.push_back(0);
        root_expression.emplace_back();
        bool progress = true;
        while (progress) {
          progress = false;
          for (std::size_t r = 0; r < relations[v].size(); ++r) {
            if (used[r]) continue;
            const Relation& rel = relations[v][r];
            WedgeExpression& l = wedges_[std::size_t(rel.left)];
            WedgeExpression& rt = wedges_[std::size_t(rel.right)];
            const int q = segments_[std::size_t(rel.segment)].q;
            if (l.set && !rt.set) {
              rt.set = true;
              group[std::size_t(rel.right)] = group[std::size_t(rel.left)];
              rt.q = (l.q + q) % 4;
              for (const auto& t : l.terms) rt.terms.push_back({t.segment, (t.q + q) % 4, t.sign});
              rt.terms.push_back({rel.segment, 0, +1});
            } else if (rt.set && !l.set) {
              l.set = true;
              group[std::size_t(rel.left)] = group[std::size_t(rel.right)];
              l.q = ((rt.q - q) % 4 + 4) % 4;
              for (const auto& t : rt.terms) l.terms.push_back({t.segment, ((t.q - q) % 4 + 4) % 4, t.sign});
              l.terms.push_back({rel.segment, (4 - q) % 4, -1});
            } else if (!l.set) {
              continue;
            } else {
              // Closure: right - R(q) left - m_s = 0.
              Mat2 root = quarter_turn(rt.q) - quarter_turn(l.q + q);
              BlockMap m;
              auto add = [&](int s, const Mat2& b) {
                auto it = m.find(s);
                if (it == m.end()) m.emplace(s, b);
                else it->second += b;
              };
              for (const auto& t : rt.terms) add(t.segment, t.sign * quarter_turn(t.q));
              for (const auto& t : l.terms) add(t.segment, -t.sign * quarter_turn(t.q + q));
              add(rel.segment, -Mat2::Identity());
              const std::size_t rg = std::size_t(group[std::size_t(rel.left)]);
              if (root_fixed[rg]) {
                // The root is already a function of the m's: substitute it.
                for (const auto& [s, c] : root_expression[rg]) add(s, root * c);
                root.setZero();
              }
              if (root.norm() > 1e-9) {
                const Mat2 inverse = root.inverse();
                root_fixed[rg] = 1;
                for (const auto& [s, b] : m) root_expression[rg][s] = -inverse * b;
              } else {
                BlockMap nonzero;
                for (const auto& [s, b] : m)
                  if (b.norm() > 1e-9) nonzero.emplace(s, b);
                if (!nonzero.empty()) constraints.push_back(std::move(nonzero));
              }
            }
            used[r] = 1;
            progress = true;
          }
        }
      }
    }
    const std::size_t ng = root_fixed.size();
    timer_.mark("pos:expressions");

    // The translation gauge: one vertex sits at t = 0. Where every vertex is a cone (a cube), that
    // is a constraint on the m's: t_root = sum C_s m_s = 0 (doubled, so that the halves of
    // (I - R)^-1 become whole numbers and the pivots stay +-1).
    std::size_t gauge = ng;
    for (std::size_t r = 0; r < ng && gauge == ng; ++r)
      if (!root_fixed[r]) gauge = r;
    if (gauge == ng && ng > 0) {
      BlockMap pin;
      for (const auto& [s, b] : root_expression[0])
        if (b.norm() > 1e-9) pin.emplace(s, 2.0 * b);
      if (!pin.empty()) constraints.push_back(std::move(pin));
    }

    // The m's: eliminate the constraints (reduced row echelon form, pivoting on +-1 so that whole
    // m's stay whole) and keep the rest free.
    const int nm_raw = int(2 * ns);
    Eigen::MatrixXd c(2 * constraints.size(), nm_raw);
    c.setZero();
    for (std::size_t i = 0; i < constraints.size(); ++i)
      for (const auto& [s, b] : constraints[i]) c.block(2 * Eigen::Index(i), 2 * s, 2, 2) = b;
    std::vector<int> pivot_of_column(std::size_t(nm_raw), -1);
    int rank = 0;
    for (int row = 0; row < c.rows() && rank < c.rows(); ++row) {
      int best = -1;
      double best_score = 0;
      for (int col = 0; col < nm_raw; ++col) {
        if (pivot_of_column[std::size_t(col)] >= 0) continue;
        const double a = std::abs(c(row, col));
        if (a < 1e-9) continue;
        const double score = std::abs(a - 1.0) < 1e-9 ? 1e9 : a;
        if (score > best_score) {
          best_score = score;
          best = col;
        }
      }
      if (best < 0) continue;  // a redundant row
      c.row(row) /= c(row, best);
      for (int other = 0; other < c.rows(); ++other)
        if (other != row && std::abs(c(other, best)) > 1e-12) c.row(other) -= c(other, best) * c.row(row);
      pivot_of_column[std::size_t(best)] = row;
      ++rank;
    }

    timer_.mark("pos:eliminate");
    // Columns of the solve: free roots (one gauge root fixed at 0), then free m's.
    std::vector<int> root_col(ng, -1);
    int cols = 0;
    for (std::size_t r = 0; r < ng; ++r) {
      if (root_fixed[r] || r == gauge) continue;
      root_col[r] = cols;
      cols += 2;
    }
    const int root_cols = cols;
    std::vector<int> m_col(std::size_t(nm_raw), -1);
    for (int j = 0; j < nm_raw; ++j)
      if (pivot_of_column[std::size_t(j)] < 0) m_col[std::size_t(j)] = cols++;
    std::vector<Form> m_form(static_cast<std::size_t>(nm_raw), Form{});
    for (int j = 0; j < nm_raw; ++j) {
      if (m_col[std::size_t(j)] >= 0) {
        m_form[std::size_t(j)] = {{m_col[std::size_t(j)], 1.0}};
      } else {
        const int row = pivot_of_column[std::size_t(j)];
        for (int k = 0; k < nm_raw; ++k)
          if (k != j && m_col[std::size_t(k)] >= 0 && std::abs(c(row, k)) > 1e-12)
            m_form[std::size_t(j)].emplace_back(m_col[std::size_t(k)], -c(row, k));
      }
    }
    auto root_form = [&](std::size_t v, int k) {
      Form f;
      if (root_fixed[v]) {
        for (const auto& [s, b] : root_expression[v])
          for (int l = 0; l < 2; ++l) add_scaled(f, m_form[std::size_t(2 * s + l)], b(k, l));
      } else if (root_col[v] >= 0) {
        f.emplace_back(root_col[v] + k, 1.0);
      }
      return f;
    };

    // Wedge coordinates as forms over the columns.
    std::vector<Triplet> pt;
    for (std::size_t w = 0; w < nw; ++w) {
      const WedgeExpression& ex = wedges_[w];
      const std::size_t v = std::size_t(group[w]);  // the wedge's root group
      const Mat2 r = quarter_turn(ex.q);
      const Form root[2] = {root_form(v, 0), root_form(v, 1)};
      for (int k = 0; k < 2; ++k) {
        Form f;
        for (int l = 0; l < 2; ++l) add_scaled(f, root[l], r(k, l));
        for (const auto& t : ex.terms) {
          const Mat2 b = t.sign * quarter_turn(t.q);
          for (int l = 0; l < 2; ++l) add_scaled(f, m_form[std::size_t(2 * t.segment + l)], b(k, l));
        }
        compact(f);
        for (const auto& [col, val] : f) pt.emplace_back(int(2 * w) + k, col, val);
      }
    }
    SparseMatrix p(Eigen::Index(2 * nw), cols);
    p.setFromTriplets(pt.begin(), pt.end());
    timer_.mark("pos:forms");

    // The gradient of each coordinate on each face, weighted by sqrt(area), against its target.
    const double density = 1.0 / options_.tile_size;  // tiles per metre
    std::vector<Triplet> dt;
    Eigen::VectorXd target(Eigen::Index(4 * faces_.size()));
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      const FaceFrame& fr = frames_[faces_[i]];
      const double twice_area = 2.0 * fr.area, weight = std::sqrt(fr.area);
      const double th = theta_[i];
      const glm::dvec2 x_axis(std::cos(th), std::sin(th)), y_axis(-std::sin(th), std::cos(th));
      for (int corner = 0; corner < 3; ++corner) {
        const glm::dvec2 edge = fr.corners[std::size_t((corner + 2) % 3)] - fr.corners[std::size_t((corner + 1) % 3)];
        const glm::dvec2 grad = glm::dvec2(-edge.y, edge.x) / twice_area;
        const int w = corner_wedge_[3 * i + std::size_t(corner)];
        for (int k = 0; k < 2; ++k)
          for (int j = 0; j < 2; ++j) dt.emplace_back(int(4 * i) + 2 * k + j, 2 * w + k, weight * grad[j]);
      }
      target[Eigen::Index(4 * i + 0)] = weight * density * x_axis.x;
      target[Eigen::Index(4 * i + 1)] = weight * density * x_axis.y;
      target[Eigen::Index(4 * i + 2)] = weight * density * y_axis.x;
      target[Eigen::Index(4 * i + 3)] = weight * density * y_axis.y;
    }
    SparseMatrix d(Eigen::Index(4 * faces_.size()), Eigen::Index(2 * nw));
    d.setFromTriplets(dt.begin(), dt.end());
    const SparseMatrix gm = d * p;

    // The normal equations, factored once: every solve below (the relaxation rounds and the
    // rounding batches, whose fixed translations are eliminated exactly) reuses this factor.
    const SparseMatrix gm_t = gm.transpose();
    SparseMatrix normal = gm_t * gm;
    // A whisper of regularisation for columns the energy does not see (an m no face uses).
    for (int j = 0; j < cols; ++j) normal.coeffRef(j, j) += 1e-10;
    timer_.mark("pos:assemble");
    PositionCholesky solver;
    // CAMD (AMD with the translations constrained last: PositionCholesky), one method alone.
    // CHOLMOD's default also tries METIS where AMD fills much (the torus, Spot), which was worth
    // it with five factorizations but not with one: measured 2026-12-21 (process CPU time,
    // interleaved, loaded machine) 0.87x on the 100k torus, 0.95x on the 400k torus, 0.89x on
    // Spot at 375k, unchanged on the sphere, the knot and Spot at 94k (where the default stops
    // at AMD or METIS saves as much as it costs). METIS's factor is half as costly at 400k, so
    // past a few million triangles the default would win again.
    solver.analyze_with_last(normal, root_cols);
    timer_.mark("pos:analyze");
    {
      const FactorizationThreads threads(alone_);
      solver.factorize(normal);
    }
    if (solver.info() != Eigen::Success)
      throw Error(ErrorId::MeshInvalid, what_, "the tile coordinates' system could not be factored");
    timer_.mark("pos:factor");
    log::debug(what_, ": position system ", cols, " columns (", root_cols, " root, ", cols - root_cols, " translation), ",
               normal.nonZeros(), " nonzeros, factor ", solver.cholmod().lnz, " nonzeros, ", solver.cholmod().fl, " flops");
    // Local step of a local/global iteration (Liu et al., "A Local/Global Approach to Mesh
    // Parameterization", SGP 2008): each face's target Jacobian becomes the rotation closest to its
    // current one (blended half-way with the field's where the field was aligned to something)
    // times 1 / tile_size. The field's target alone is not integrable wherever the field turns,
    // and fitting it leaves shear; letting the frame turn trades that shear for a small turn of
    // the tiles. Letting each face's scale vary freely too (measured with a band of +-8% and
    // +-15%) lowers the anisotropy further but moves more area out of the 20% scale bound; a
    // smooth scale pulled toward the tile size (ScaleSmoother) keeps that bound where it was met
    // and lowers the anisotropy on most models (docs/TILING.md, "The smooth scale").
    const double turn_share = options_.align == Alignment::Smooth ? 1.0 : 0.5;
    // The smooth scale (ScaleSmoother) is updated in the relaxation's local steps; the rounding's
    // local steps keep its last value (updating it there too measured no better and moved folds).
    ScaleSmoother smoother(*this);
    timer_.mark("pos:scale-setup");
    std::vector<double> psi(faces_.size(), 1.0);  // per face, in units of the tile size's density
    bool update_scale = true;
    auto local_step = [&](const Eigen::VectorXd& z_now) {
      const Eigen::VectorXd j = d * (p * z_now);
      Eigen::VectorXd next(target.size());
      std::vector<double> angles(faces_.size()), projected(update_scale ? faces_.size() : 0);
      for (std::size_t i = 0; i < faces_.size(); ++i) {
        const double weight = std::sqrt(frames_[faces_[i]].area);
        const Eigen::Index r = Eigen::Index(4 * i);
        // Rows: grad t_x = (a, b), grad t_y = (c, d) in the face's frame.
        const double a = j[r] / weight, b = j[r + 1] / weight, c = j[r + 2] / weight, dd = j[r + 3] / weight;
        const double closest = std::atan2(c - b, a + dd);
        const double field = -theta_[i];
        const double angle = field + turn_share * wrap(closest - field, 2.0 * kPi);
        angles[i] = angle;
        // <J, R> / |R|^2 with R = density * rotation(angle), in units of the density.
        if (update_scale) projected[i] = (std::cos(angle) * (a + dd) + std::sin(angle) * (c - b)) / (2.0 * density);
      }
      if (update_scale) psi = smoother.solve(projected);
      for (std::size_t i = 0; i < faces_.size(); ++i) {
        const double weight = std::sqrt(frames_[faces_[i]].area);
        const Eigen::Index r = Eigen::Index(4 * i);
        const double scale = density * psi[i];
        const double co = std::cos(angles[i]) * scale, si = std::sin(angles[i]) * scale;
        next[r] = weight * co;
        next[r + 1] = weight * -si;
        next[r + 2] = weight * si;
        next[r + 3] = weight * co;
      }
      return next;
    };
    constexpr int kIterations = 8;
    Eigen::VectorXd z = solver.solve(gm_t * target);
    Eigen::VectorXd goal = target;
    for (int it = 0; it < kIterations; ++it) {
      goal = local_step(z);
      z = solver.solve(gm_t * goal);
    }
    update_scale = false;
    log::debug(what_, ": smooth scale, ", smoother.iterations(), " CG iterations");
    timer_.mark("pos:relax");
    // Whole tiles for every translation, rounded progressively as in Bommes et al. 2009 (section
    // 4.2, greedy rounding, here in four batches): the m's nearest to whole numbers first, then
    // the rest solved again (with two local steps) so that they absorb what the rounding moved.
    // Rounding all at once folded 18 of Spot's 5856 triangles at 0.1 m tiles, in batches 8.
    const int m_cols = cols - root_cols;
    std::vector<int> open_m(static_cast<std::size_t>(m_cols));
    std::iota(open_m.begin(), open_m.end(), root_cols);
    std::vector<int> fixed_m;
    // Rounded m's are held exactly, with the one factor of the unconstrained system: the
    // minimiser with z_F = v solves A z = b + E_F lambda (E_F: the fixed columns of the
    // identity), so z = z0 + Z_F lambda with z0 = A^-1 b, Z = A^-1 E_m (every translation
    // column) and H_FF lambda = v - z0_F, H = E_m^T Z = (A^-1)_mm: a dense system of the m's
    // alone, a few per cut path (10 to 102 on the bench's meshes, the same at every
    // resolution). This replaced a numeric factorization per batch (the stiff springs on the
    // diagonal of the first version: four refactorizations, a third of the 100k torus's time).
    // With the translations last in the factor's ordering, H comes from L's trailing block and a
    // constrained solve costs one solve (Translations), so Z itself is formed only where
    // separate_cones needs it (a multi-column solve for it took 0.9 of Spot's 4 CPU seconds).
    const Translations translations(solver, root_cols, cols);
    const Eigen::MatrixXd h = translations.w.transpose() * translations.w;  // (A^-1)_mm
    log::debug(what_, ": the translations' trailing block ", translations.w.rows(), " of ", cols, " columns");
    timer_.mark("pos:round-columns");
    auto constrained_solve = [&](const Eigen::VectorXd& rhs, const Eigen::LLT<Eigen::MatrixXd>& h_ff) {
      return translations.constrained_solve(rhs, fixed_m, z, h_ff);
    };
    constexpr int kBatches = 4;
    std::vector<double> rounded_from(std::size_t(cols), 0.0);  // each m's value when it was rounded
    Eigen::LLT<Eigen::MatrixXd> h_ff_factor;
    for (int batch = 0; batch < kBatches && !open_m.empty(); ++batch) {
      std::sort(open_m.begin(), open_m.end(), [&](int x, int y) {
        const double fx = std::abs(z[x] - std::round(z[x])), fy = std::abs(z[y] - std::round(z[y]));
        return fx != fy ? fx < fy : x < y;
      });
      const std::size_t take = batch + 1 == kBatches ? open_m.size() : (open_m.size() + std::size_t(kBatches - batch) - 1) / std::size_t(kBatches - batch);
      for (std::size_t i = 0; i < take; ++i) {
        rounded_from[std::size_t(open_m[i])] = z[open_m[i]];
        z[open_m[i]] = std::round(z[open_m[i]]);
        fixed_m.push_back(open_m[i]);
      }
      open_m.erase(open_m.begin(), open_m.begin() + std::ptrdiff_t(take));
      Eigen::MatrixXd h_ff(Eigen::Index(fixed_m.size()), Eigen::Index(fixed_m.size()));
      for (std::size_t a = 0; a < fixed_m.size(); ++a)
        for (std::size_t b = 0; b < fixed_m.size(); ++b)
          h_ff(Eigen::Index(a), Eigen::Index(b)) = 0.5 * (h(fixed_m[a] - root_cols, fixed_m[b] - root_cols) + h(fixed_m[b] - root_cols, fixed_m[a] - root_cols));
      h_ff_factor.compute(h_ff);
      if (h_ff_factor.info() != Eigen::Success)
        throw Error(ErrorId::MeshInvalid, what_, "the rounded translations' system could not be factored");
      timer_.mark("pos:round-other");
      for (int it = 0; it < 3; ++it) {
        z = constrained_solve(gm_t * goal, h_ff_factor);
        if (it < 2) goal = local_step(z);
      }
      timer_.mark("pos:round-solve");
    }
    // The rounding as the greedy batches left it, kept for parametrize()'s comparison after the
    // injective post-process (separate_cones judges the coordinates before it).
    const Eigen::VectorXd greedy_values = p * z;
    if (!fixed_m.empty() && separate_cones(p, d, z, translations, fixed_m, rounded_from, h_ff_factor))
      separated_ = true;
    timer_.mark("pos:separate-cones");
    const Eigen::VectorXd wedge_values = p * z;
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int corner = 0; corner < 3; ++corner) {
        const int w = corner_wedge_[3 * i + std::size_t(corner)];
        out_.corner_tiles[3 * std::size_t(faces_[i]) + std::size_t(corner)] =
            glm::vec2(float(wedge_values[2 * w]), float(wedge_values[2 * w + 1]));
        greedy_tiles_[3 * std::size_t(faces_[i]) + std::size_t(corner)] = glm::vec2(float(greedy_values[2 * w]), float(greedy_values[2 * w + 1]));
      }
    timer_.mark("pos:write");
  }
};


// Targets exp(i N psi) and confidences per face for the aligned fields.
void alignment_targets(const geometry::TriangleMesh& mesh, const SurfaceGraph& g, const std::vector<FaceFrame>& frames,
                       const TilingOptions& options, std::vector<std::complex<double>>& targets,
                       std::vector<double>& confidence) {
  const std::size_t faces = g.faces.size();
  targets.assign(faces, 0.0);
  confidence.assign(faces, 0.0);
  const double n = options.symmetry;
  if (options.align == Alignment::Up) {
    const glm::dvec3 up = glm::normalize(glm::dvec3(options.up));
    for (std::size_t f = 0; f < faces; ++f) {
      if (g.degenerate[f]) continue;
      const FaceFrame& fr = frames[f];
      // Tile x horizontal (courses level), tile y toward up: x = up x n.
      const glm::dvec3 x = glm::cross(up, fr.n);
      const double psi = std::atan2(glm::dot(x, fr.e2), glm::dot(x, fr.e1));
      targets[f] = std::polar(1.0, n * psi);
      confidence[f] = glm::dot(x, x);  // 0 on floors and ceilings, 1 on walls
    }
    return;
  }
  // Principal curvature directions (Rusinkiewicz's tensors, from the welded positions alone).
  geometry::CurvatureOptions co;
  co.normals = geometry::CurvatureOptions::Normals::Geometric;
  const std::vector<glm::mat3> tensors = geometry::estimate_curvature_tensors(mesh, g.topology, co);
  std::vector<double> magnitude(faces, 0.0);
  std::vector<double> two_phi(faces, 0.0);
  for (std::size_t f = 0; f < faces; ++f) {
    if (g.degenerate[f]) continue;
    const glm::dmat3 s = (glm::dmat3(tensors[mesh.indices[3 * f]]) + glm::dmat3(tensors[mesh.indices[3 * f + 1]]) +
                          glm::dmat3(tensors[mesh.indices[3 * f + 2]])) / 3.0;
    const FaceFrame& fr = frames[f];
    const double a = glm::dot(fr.e1, s * fr.e1), b = glm::dot(fr.e1, s * fr.e2), c = glm::dot(fr.e2, s * fr.e2);
    two_phi[f] = std::atan2(2.0 * b, a - c);  // the direction of the larger principal curvature, doubled
    magnitude[f] = std::sqrt((a - c) * (a - c) + 4.0 * b * b);  // |k1 - k2|
  }
  // Confidence relative to the mean anisotropy |k1 - k2|: flat and umbilic regions (where the
  // directions are noise) follow their neighbours instead.
  double reference = 0;
  std::size_t counted = 0;
  for (std::size_t f = 0; f < faces; ++f)
    if (!g.degenerate[f]) {
      reference += magnitude[f];
      ++counted;
    }
  reference /= double(std::max<std::size_t>(counted, 1));
  if (!(reference > 0)) return;  // umbilic everywhere (a sphere): no direction to follow
  for (std::size_t f = 0; f < faces; ++f) {
    if (g.degenerate[f]) continue;
    targets[f] = std::polar(1.0, n * 0.5 * two_phi[f]);
    const double r = magnitude[f] / reference;
    confidence[f] = std::min(1.0, r * r);
  }
}

}  // namespace

TileParametrization parametrize(const geometry::TriangleMesh& mesh, const TilingOptions& options, const std::string& what) {
  const auto start = std::chrono::steady_clock::now();
  pin_blas_threads();
  struct Running {  // FactorizationThreads: how many parametrize() calls the process runs now
    Running() { ++parametrizations_running; }
    ~Running() { --parametrizations_running; }
  } running;
  if (options.symmetry != 1 && options.symmetry != 2 && options.symmetry != 4)
    throw Error(ErrorId::InvalidValue, what, "tiling symmetry " + std::to_string(options.symmetry) + " is not supported", "1, 2 or 4");
  if (!(options.tile_size > 0) || !std::isfinite(options.tile_size))
    throw Error(ErrorId::InvalidValue, what, "tile size " + std::to_string(options.tile_size) + " m", "a positive tile size in metres");
  if (mesh.triangle_count() == 0) throw Error(ErrorId::MeshInvalid, what, "has no triangles to tile", "a triangle mesh");
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.vertex_count())
      throw Error(ErrorId::MeshInvalid, what, "index " + std::to_string(i) + " is past the vertex count", "indices below the vertex count");
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (!std::isfinite(mesh.positions[v].x) || !std::isfinite(mesh.positions[v].y) || !std::isfinite(mesh.positions[v].z))
      throw Error(ErrorId::MeshInvalid, what, "vertex " + std::to_string(v) + " has a non-finite position", "finite positions");

  PhaseTimer timer;
  const SurfaceGraph g = detail::build_surface_graph(mesh, options.cuts_hard_edges());
  timer.mark("graph");
  if (g.non_manifold_edges > 0) {
    const auto& e = g.edges[std::size_t(g.first_non_manifold)];
    throw Error(ErrorId::MeshInvalid, what,
                std::to_string(g.non_manifold_edges) + " non-manifold edges, the first between welded vertices " +
                    std::to_string(e.a) + " " + at(g.positions[e.a]) + " and " + std::to_string(e.b) + " " +
                    at(g.positions[e.b]) + ", which has three or more triangles",
                "a manifold surface (every edge in at most two triangles) for tiling.mode = \"auto\"; "
                "or tiling.mode = \"uv\" to use the model's own UVs");
  }
  if (g.inconsistent_edges > 0) {
    const auto& e = g.edges[std::size_t(g.first_inconsistent)];
    throw Error(ErrorId::MeshInvalid, what,
                std::to_string(g.inconsistent_edges) + " edges whose two triangles run the same way, the first between " +
                    at(g.positions[e.a]) + " and " + at(g.positions[e.b]),
                "consistently wound triangles (counter-clockwise seen from outside)");
  }

  TileParametrization result;
  result.options = options;
  result.corner_tiles.assign(mesh.indices.size(), glm::vec2(0.0f));
  const std::size_t degenerate = std::size_t(std::count(g.degenerate.begin(), g.degenerate.end(), 1));
  if (degenerate == g.faces.size()) throw Error(ErrorId::MeshInvalid, what, "every triangle is degenerate", "triangles with area");
  if (degenerate > 0)
    result.warnings.push_back(what + ": " + std::to_string(degenerate) +
                              " degenerate triangles (no area) are left out of the tiling; their corners take their neighbours' coordinates");
  if (g.topology.boundary_edges > 0)
    result.warnings.push_back(what + ": open surface (" + std::to_string(g.topology.boundary_edges) +
                              " boundary edges): the tiling is free at the boundary");

  const std::vector<FaceFrame> frames = face_frames(g);
  std::vector<std::complex<double>> targets;
  std::vector<double> confidence;
  const bool aligned = options.align != Alignment::Smooth;
  if (aligned) {
    alignment_targets(mesh, g, frames, options, targets, confidence);
    const std::size_t faces = g.faces.size() - degenerate;
    if (std::accumulate(confidence.begin(), confidence.end(), 0.0) <= 1e-3 * double(faces))
      result.warnings.push_back(what + ": nothing to align the tiling to (align = \"" + alignment_name(options.align) +
                                "\" finds no direction), so it takes the smoothest field");
  }
  timer.mark("frames+targets");

  // Edge-connected components, each solved on its own.
  std::vector<std::int32_t> component(g.faces.size(), -1);
  std::vector<std::vector<std::uint32_t>> components;
  for (std::size_t f0 = 0; f0 < g.faces.size(); ++f0) {
    if (g.degenerate[f0] || component[f0] >= 0) continue;
    const std::int32_t c = std::int32_t(components.size());
    components.emplace_back();
    std::vector<std::uint32_t> stack{std::uint32_t(f0)};
    component[f0] = c;
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      components.back().push_back(f);
      for (int i = 0; i < 3; ++i) {
        const std::int32_t e = g.face_edges[f][std::size_t(i)];
        if (e < 0 || !g.edges[std::size_t(e)].interior()) continue;
        const auto& ed = g.edges[std::size_t(e)];
        const std::int32_t other = ed.f0 == std::int32_t(f) ? ed.f1 : ed.f0;
        if (component[std::size_t(other)] < 0) {
          component[std::size_t(other)] = c;
          stack.push_back(std::uint32_t(other));
        }
      }
    }
    std::sort(components.back().begin(), components.back().end());
  }
  // Cut hard edges part the surface by choice; only the components the mesh itself has (joined
  // across the cuts again) are worth a word.
  std::vector<std::int32_t> joined(components.size());
  for (std::size_t c = 0; c < joined.size(); ++c) joined[c] = std::int32_t(c);
  const auto root = [&](std::int32_t c) {
    while (joined[std::size_t(c)] != c) c = joined[std::size_t(c)] = joined[std::size_t(joined[std::size_t(c)])];
    return c;
  };
  std::size_t mesh_components = components.size();
  for (const auto& e : g.edges)
    if (e.crease && e.twin >= 0 && e.f0 >= 0) {
      const std::int32_t a = root(component[std::size_t(e.f0)]), b = root(component[std::size_t(g.edges[std::size_t(e.twin)].f0)]);
      if (a != b) {
        joined[std::size_t(a)] = b;
        --mesh_components;
      }
    }
  if (mesh_components > 1)
    result.warnings.push_back(what + ": " + std::to_string(mesh_components) +
                              " separate components, each tiled on its own (the pattern does not continue from one to another)");
  auto finish = [&](TileParametrization& r) {
    detail::make_injective(g, frames, r, what);  // folds removed, transitions and cones kept (injective.h)
    // Degenerate triangles: each corner takes the coordinates a neighbouring corner of its vertex has.
    if (degenerate > 0) {
      std::vector<std::int64_t> any_corner(g.positions.size(), -1);
      for (std::size_t f = 0; f < g.faces.size(); ++f)
        if (!g.degenerate[f])
          for (int i = 0; i < 3; ++i) any_corner[g.faces[f][std::size_t(i)]] = std::int64_t(3 * f) + i;
      for (std::size_t f = 0; f < g.faces.size(); ++f)
        if (g.degenerate[f])
          for (int i = 0; i < 3; ++i) {
            const std::int64_t c = any_corner[g.faces[f][std::size_t(i)]];
            if (c >= 0) r.corner_tiles[3 * f + std::size_t(i)] = r.corner_tiles[std::size_t(c)];
          }
    }
    r.stats = detail::measure_graph(g, frames, r.corner_tiles, options, &r.defect_edges);
  };
  const auto folds = [](const TilingStats& s) { return s.flipped_faces + s.degenerate_faces; };
  std::vector<glm::dvec3> fold_points;  // centroids of the triangles the field's own cones left folded
  std::set<std::uint64_t> tried_cones;  // the merged cones of the tries of earlier rounds (hashes)
  // Every component solved, rounded and unfolded, its cones merged within `merge` tiles (0: as the
  // field has them), near the folds only or everywhere. With `merge` > 0 and nothing to merge (or
  // the same merged cones as an earlier round's try: everywhere, where near the folds already
  // took every cluster), returns nothing; `hash`: its merged cones (one component).
  const auto solve = [&](double merge, bool near_folds, std::uint64_t& hash, PhaseTimer& clock,
                         bool alone) -> std::optional<TileParametrization> {
    TileParametrization r = result;
    std::vector<glm::vec2> greedy_tiles(mesh.indices.size(), glm::vec2(0.0f));
    bool separated = false, merged = false;
    hash = 0;
    for (const auto& faces : components) {
      ComponentSolver solver(g, frames, faces, options, aligned ? &targets : nullptr, aligned ? &confidence : nullptr, r,
                             greedy_tiles, what, clock, merge, near_folds ? &fold_points : nullptr);
      solver.set_alone(alone);
      solver.run(merge > 0 && components.size() == 1, &tried_cones);
      hash = solver.cones_hash();
      separated |= solver.separated();
      merged |= solver.merged();
    }
    if (merge > 0 && !merged) return std::nullopt;
    clock.mark("free");
    // Where separate_cones changed a translation (it judges the coordinates before the post-process
    // unfolds what it can), both roundings go through the post-process, and the separated one is
    // kept only with no more flipped and no more zero-area triangles after it (on a tie, with no
    // higher anisotropy p95 and no less area within 20%). Fox at 10 units: a looser separation
    // (2% of p95) left 22 folds the post-process gave up on, 17 flipped against the greedy 6.
    if (!separated) {
      finish(r);
    } else {
      TileParametrization greedy = r;
      greedy.corner_tiles = std::move(greedy_tiles);
      // The two post-processes are independent: the greedy rounding's on a second thread.
      auto other = std::async(std::launch::async, [&] { finish(greedy); });
      finish(r);
      other.get();
      const TilingStats &a = r.stats, &b = greedy.stats;
      const bool no_worse = a.flipped_faces <= b.flipped_faces && a.degenerate_faces <= b.degenerate_faces;
      const bool keep_greedy =
          !no_worse || (folds(a) == folds(b) && (b.anisotropy_95 < a.anisotropy_95 || b.scale_within_20 > a.scale_within_20));
      log::debug(what, ": cones separated: ", folds(r.stats), " folds, anisotropy p95 ", r.stats.anisotropy_95,
                 "; greedy rounding: ", folds(greedy.stats), ", ", greedy.stats.anisotropy_95, keep_greedy ? "; greedy kept" : "; separated kept");
      if (keep_greedy) r = std::move(greedy);
    }
    return r;
  };
  std::uint64_t no_hash = 0;
  TileParametrization first = *solve(0.0, false, no_hash, timer, true);
  // Folds left: cones the field put a fraction of a tile apart, which the rounding either put on
  // one lattice point or pulled apart (docs/TILING.md, "Cones a fraction of a tile apart"). The
  // field's cones are merged within growing radii, up to options.cone_merge tiles, first only
  // the clusters near the folds, then every cluster, until nothing folds; the result with the
  // fewest folds (then the least anisotropy p95) is kept, among those that stretch at most as the
  // post-process may (anisotropy p95 at most 12% above the field's own cones', injective.h) and
  // keep the scale on all but 5% more of the area. Spot with the bricks' settings: cancelling four
  // pairs removed its one fold but took p95 2.47 -> 2.79 and the courses on its face off the
  // level, so the merge is not kept (since the 12% rule the post-process removes that fold).
  const TilingStats unmerged = first.stats;
  const std::size_t field_cones = first.cones.size();
  Try kept{0.0, true};
  if (folds(first.stats) > 0) {
    std::vector<std::uint32_t> folded;
    detail::measure_graph(g, frames, first.corner_tiles, options, nullptr, &folded);
    for (std::uint32_t f : folded)
      fold_points.push_back((g.positions[g.faces[f][0]] + g.positions[g.faces[f][1]] + g.positions[g.faces[f][2]]) / 3.0);
    std::vector<Try> tries;
    for (bool near_folds : {true, false}) {
      for (double r : kConeMergeRadii)
        if (r < options.cone_merge - 1e-9) tries.push_back({r, near_folds});
      if (options.cone_merge > 0) tries.push_back({options.cone_merge, near_folds});
    }
    // Two tries at a time, one on each core, judged in order; both tries of a round are judged
    // (the second costs nothing more once it ran), so where the first ends the folds the second
    // is still kept if it folds no more with less anisotropy.
    std::size_t next = 0;
    while (folds(first.stats) > 0) {
      std::vector<Try> round;
      for (; next < tries.size() && round.size() < 2; ++next) round.push_back(tries[next]);
      if (round.empty()) break;
      std::optional<TileParametrization> tried[2];
      std::uint64_t hash[2] = {0, 0};
      PhaseTimer other_timer;
      std::future<void> other;
      if (round.size() > 1)
        other = std::async(std::launch::async,
                           [&] { tried[1] = solve(round[1].merge, round[1].near_folds, hash[1], other_timer, false); });
      tried[0] = solve(round[0].merge, round[0].near_folds, hash[0], timer, round.size() == 1);
      if (other.valid()) other.get();
      for (std::size_t j = 0; j < round.size(); ++j)
        if (tried[j]) tried_cones.insert(hash[j]);
      for (std::size_t j = 0; j < round.size(); ++j) {
        if (!tried[j]) continue;
        const TilingStats& t = tried[j]->stats;
        const bool within = t.anisotropy_95 <= detail::kWorstAnisotropyGrowth * unmerged.anisotropy_95 &&
                            t.scale_within_20 >= unmerged.scale_within_20 - 0.05;
        const bool better = within && (folds(t) < folds(first.stats) ||
                                       (folds(t) == folds(first.stats) && t.anisotropy_95 < first.stats.anisotropy_95));
        log::debug(what, ": cones merged within ", round[j].merge, " tiles", round[j].near_folds ? " near the folds: " : ": ",
                   tried[j]->cones.size(), " cones, ", folds(t), " folds, anisotropy p95 ", t.anisotropy_95, "; before: ",
                   first.cones.size(), ", ", folds(first.stats), ", ", first.stats.anisotropy_95,
                   better ? "; merged kept" : within ? "" : "; stretches too much");
        if (better) {
          first = std::move(*tried[j]);
          kept = round[j];
        }
      }
    }
    if (kept.merge > 0)
      log::info(what, ": the coordinates folded (", folds(unmerged), " triangles) where the field put cones a fraction of a tile apart; ",
                "its cones merged within ", kept.merge, " tiles", kept.near_folds ? " near the folds" : "", ": ", field_cones, " -> ",
                first.cones.size(), " cones, ", folds(first.stats), " triangles folded (docs/TILING.md)");
  }
  first.stats.field_cones = field_cones;
  first.stats.cones_merged_within = kept.merge;
  first.stats.cones_merged_everywhere = kept.merge > 0 && !kept.near_folds;
  result = std::move(first);
  std::sort(result.cones.begin(), result.cones.end(), [](const Cone& a, const Cone& b) { return a.vertex < b.vertex; });
  for (const auto& w : result.warnings) log::warn(w);
  timer.mark("injective+fill+measure");
  // A branch point whose constraint had no +-1 pivot can leave a translation off the lattice:
  // measured, not guessed, and said only when it happened.
  if (result.stats.defect_edges > 0) {
    result.warnings.push_back(what + ": " + std::to_string(result.stats.defect_edges) +
                              " edges where the two sides do not agree up to a lattice symmetry; the pattern jumps there");
    log::warn(result.warnings.back());
  }
  result.stats.euler_characteristic = int(g.topology.euler_characteristic);
  for (const Cone& c : result.cones) result.stats.cone_index_sum_quarters += c.index_quarters;
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log::debug(what, ": tiling phases (s):", timer.str(), " total ", result.stats.seconds);
  return result;
}

}  // namespace mesotile::tiling
