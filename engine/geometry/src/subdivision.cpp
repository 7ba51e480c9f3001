#include <mesotile/core/error.h>
#include <mesotile/geometry/subdivision.h>

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <algorithm>
#include <map>

namespace mesotile::geometry {

namespace {

using namespace OpenSubdiv;

// A primvar in the form Far's refiners and stencils want (Clear, AddWithWeight).
template <int N>
struct Primvar {
  double v[N] = {};
  void Clear(void* = nullptr) {
    for (double& x : v) x = 0.0;
  }
  template <typename W>
  void AddWithWeight(const Primvar& src, W weight) {
    for (int i = 0; i < N; ++i) v[i] += double(weight) * src.v[i];
  }
};
using Point3 = Primvar<3>;
using Point2 = Primvar<2>;
using Scalar = Primvar<1>;

Sdc::SchemeType scheme_type(SubdivisionScheme scheme) {
  return scheme == SubdivisionScheme::Loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(const PolygonMesh& mesh, SubdivisionScheme scheme) {
  const bool uvs = !mesh.uvs.empty() && mesh.face_uvs.size() == mesh.face_vertices.size();
  if (scheme == SubdivisionScheme::Loop)
    for (int n : mesh.face_sizes)
      if (n != 3) throw Error(ErrorId::MeshInvalid, "subdivision", "Loop subdivision needs triangles", "3 vertices per face");
  Far::TopologyDescriptor desc;
  desc.numVertices = int(mesh.positions.size());
  desc.numFaces = int(mesh.face_sizes.size());
  desc.numVertsPerFace = mesh.face_sizes.data();
  desc.vertIndicesPerFace = mesh.face_vertices.data();
  Far::TopologyDescriptor::FVarChannel channel;
  if (uvs) {
    channel.numValues = int(mesh.uvs.size());
    channel.valueIndices = mesh.face_uvs.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;
  }
  const std::vector<float> sharpness(mesh.crease_edges.size() / 2, Sdc::Crease::SHARPNESS_INFINITE);
  if (!sharpness.empty()) {
    desc.numCreases = int(sharpness.size());
    desc.creaseVertexIndexPairs = mesh.crease_edges.data();
    desc.creaseWeights = sharpness.data();
  }
  Sdc::Options options;
  // Open meshes keep their corners (a plane stays a rectangle); boundaries are smooth creases.
  options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  // Linear UVs everywhere: each base face keeps its UV chart exactly (tile counts stay whole).
  options.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_ALL);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(scheme_type(scheme), options)));
  if (!refiner) throw Error(ErrorId::MeshInvalid, "subdivision", "OpenSubdiv refused the mesh topology");
  return refiner;
}

glm::dvec3 to_dvec3(const Point3& p) { return {p.v[0], p.v[1], p.v[2]}; }

}  // namespace

PolygonMesh polygon_mesh_from(const TriangleMesh& mesh, const Topology& topology) {
  PolygonMesh poly;
  poly.positions = topology.welded_positions;
  const bool uvs = mesh.uvs.size() == mesh.vertex_count() && !mesh.uvs.empty();
  const bool normals = mesh.normals.size() == mesh.vertex_count();
  if (uvs) poly.uvs = mesh.uvs;
  // Per welded edge (low, high), the normals the triangles on it carry at its two ends.
  struct EdgeSide {
    glm::vec3 at_low, at_high;
  };
  std::map<std::pair<int, int>, std::vector<EdgeSide>> edge_sides;
  for (std::size_t f = 0; f + 2 < mesh.indices.size(); f += 3) {
    const std::uint32_t* w = &topology.triangles[f];
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
    poly.face_sizes.push_back(3);
    for (int j = 0; j < 3; ++j) {
      poly.face_vertices.push_back(int(w[j]));
      if (uvs) poly.face_uvs.push_back(int(mesh.indices[f + j]));
      if (!normals) continue;
      const int k = (j + 1) % 3;
      const glm::vec3 na = mesh.normals[mesh.indices[f + j]], nb = mesh.normals[mesh.indices[f + k]];
      if (w[j] < w[k])
        edge_sides[{int(w[j]), int(w[k])}].push_back({na, nb});
      else
        edge_sides[{int(w[k]), int(w[j])}].push_back({nb, na});
    }
  }
  // A hard edge: the two sides disagree on the normal at either end (by more than ~2.5 degrees).
  for (const auto& [edge, sides] : edge_sides) {
    if (sides.size() != 2) continue;
    if (glm::dot(sides[0].at_low, sides[1].at_low) < 0.999f || glm::dot(sides[0].at_high, sides[1].at_high) < 0.999f) {
      poly.crease_edges.push_back(edge.first);
      poly.crease_edges.push_back(edge.second);
    }
  }
  if (mesh.tile_scales.size() == mesh.vertex_count()) {
    std::vector<double> sum(poly.positions.size(), 0.0);
    std::vector<int> count(poly.positions.size(), 0);
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
      sum[topology.welded_index[i]] += mesh.tile_scales[i];
      ++count[topology.welded_index[i]];
    }
    poly.vertex_scalars.resize(poly.positions.size());
    for (std::size_t v = 0; v < sum.size(); ++v) poly.vertex_scalars[v] = count[v] ? float(sum[v] / count[v]) : 0.0f;
  }
  return poly;
}

TriangleMesh subdivide(const PolygonMesh& mesh, SubdivisionScheme scheme, int level) {
  MESOTILE_ASSERT(level >= 0 && level <= 8, "subdivision level out of range");
  auto refiner = make_refiner(mesh, scheme);
  Far::TopologyRefiner::UniformOptions uniform(level);
  uniform.fullTopologyInLastLevel = true;  // PrimvarRefiner::Limit needs it
  refiner->RefineUniform(uniform);
  const bool uvs = refiner->GetNumFVarChannels() > 0;

  std::vector<Point3> points(std::size_t(refiner->GetNumVerticesTotal()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) points[i].v[k] = mesh.positions[i][k];
  std::vector<Point2> uv_values(uvs ? std::size_t(refiner->GetNumFVarValuesTotal(0)) : 0);
  for (std::size_t i = 0; uvs && i < mesh.uvs.size(); ++i)
    for (int k = 0; k < 2; ++k) uv_values[i].v[k] = mesh.uvs[i][k];

  const bool scalars = mesh.vertex_scalars.size() == mesh.positions.size() && !mesh.vertex_scalars.empty();
  std::vector<Scalar> scalar_values(scalars ? std::size_t(refiner->GetNumVerticesTotal()) : 0);
  for (std::size_t i = 0; scalars && i < mesh.vertex_scalars.size(); ++i) scalar_values[i].v[0] = mesh.vertex_scalars[i];

  Far::PrimvarRefiner primvar(*refiner);
  Point3* src = points.data();
  Point2* src_uv = uv_values.data();
  Scalar* src_scalar = scalar_values.data();
  for (int l = 1; l <= level; ++l) {
    Point3* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, src, dst);
    if (scalars) {
      Scalar* dst_scalar = src_scalar + refiner->GetLevel(l - 1).GetNumVertices();
      primvar.Interpolate(l, src_scalar, dst_scalar);
      src_scalar = dst_scalar;
    }
    src = dst;
    if (uvs) {
      Point2* dst_uv = src_uv + refiner->GetLevel(l - 1).GetNumFVarValues(0);
      primvar.InterpolateFaceVarying(l, src_uv, dst_uv, 0);
      src_uv = dst_uv;
    }
  }
  const Far::TopologyLevel& last = refiner->GetLevel(level);
  std::vector<Point3> limit(std::size_t(last.GetNumVertices())), tan1(limit.size()), tan2(limit.size());
  primvar.Limit(src, limit, tan1, tan2);

  TriangleMesh out;
  std::map<std::pair<int, int>, std::uint32_t> vertex_of;
  std::vector<glm::dvec3> face_normal_sum;
  auto vertex = [&](int v, int fv) {
    const auto key = std::make_pair(v, uvs ? fv : -1);
    const auto it = vertex_of.find(key);
    if (it != vertex_of.end()) return it->second;
    const auto index = std::uint32_t(out.positions.size());
    vertex_of.emplace(key, index);
    out.positions.push_back(glm::vec3(to_dvec3(limit[std::size_t(v)])));
    const glm::dvec3 n = glm::cross(to_dvec3(tan1[std::size_t(v)]), to_dvec3(tan2[std::size_t(v)]));
    out.normals.push_back(glm::vec3(glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0)));
    if (uvs) out.uvs.push_back(glm::vec2(src_uv[fv].v[0], src_uv[fv].v[1]));
    if (scalars) out.tile_scales.push_back(float(src_scalar[v].v[0]));
    return index;
  };
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const auto fv = last.GetFaceVertices(f);
    Far::ConstIndexArray fuv;
    if (uvs) fuv = last.GetFaceFVarValues(f, 0);
    std::uint32_t c[4];
    for (int j = 0; j < fv.size() && j < 4; ++j) c[j] = vertex(fv[j], uvs ? fuv[j] : -1);
    out.indices.insert(out.indices.end(), {c[0], c[1], c[2]});
    if (fv.size() == 4) out.indices.insert(out.indices.end(), {c[0], c[2], c[3]});
  }
  // The limit tangents' cross product is outward for counter-clockwise faces; check it against
  // the refined faces anyway (and fall back to them where the limit normal degenerates).
  std::vector<glm::vec3> face_sum(out.positions.size(), glm::vec3(0));
  for (std::size_t f = 0; f + 2 < out.indices.size(); f += 3) {
    const glm::vec3 p0 = out.positions[out.indices[f]], p1 = out.positions[out.indices[f + 1]],
                    p2 = out.positions[out.indices[f + 2]];
    const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
    for (int j = 0; j < 3; ++j) face_sum[out.indices[f + j]] += n;
  }
  for (std::size_t v = 0; v < out.normals.size(); ++v) {
    if (glm::dot(out.normals[v], out.normals[v]) == 0.0f)
      out.normals[v] = glm::normalize(face_sum[v]);
    else if (glm::dot(out.normals[v], face_sum[v]) < 0.0f)
      out.normals[v] = -out.normals[v];
  }
  return out;
}

TriangleMesh subdivide(const TriangleMesh& mesh, int level) {
  const Topology topology = weld(mesh);
  TriangleMesh out = subdivide(polygon_mesh_from(mesh, topology), SubdivisionScheme::Loop, level);
  out.name = mesh.name;
  return out;
}

TriangleMesh subdivide_linear(const TriangleMesh& mesh, int level) {
  TriangleMesh out = mesh;
  out.curvatures.clear();
  out.curvature_rates.clear();
  for (int l = 0; l < level; ++l) {
    const TriangleMesh in = std::move(out);
    out = TriangleMesh{};
    out.name = in.name;
    const std::size_t n = in.vertex_count();
    const bool normals = in.normals.size() == n, tangents = in.tangents.size() == n, uvs = in.uvs.size() == n;
    const bool scales = in.tile_scales.size() == n, anisotropy = in.tile_anisotropy.size() == n;
    out.positions = in.positions;
    if (normals) out.normals = in.normals;
    if (tangents) out.tangents = in.tangents;
    if (uvs) out.uvs = in.uvs;
    if (scales) out.tile_scales = in.tile_scales;
    if (anisotropy) out.tile_anisotropy = in.tile_anisotropy;
    // One midpoint per edge of the index graph: split copies of a point (UV seams, hard edges)
    // each get their own, at the same position, as the mesh had them.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoint.emplace(std::make_pair(key.first, key.second), std::uint32_t(out.positions.size()));
      if (!inserted) return it->second;
      // From the ordered pair, so both triangles of the edge get the same bits.
      const std::uint32_t u = key.first, v = key.second;
      out.positions.push_back(0.5f * (in.positions[u] + in.positions[v]));
      if (normals) {
        const glm::vec3 sum = in.normals[u] + in.normals[v];
        out.normals.push_back(glm::dot(sum, sum) > 0.0f ? glm::normalize(sum) : in.normals[u]);
      }
      if (tangents) {
        const glm::vec3 sum = glm::vec3(in.tangents[u]) + glm::vec3(in.tangents[v]);
        out.tangents.push_back(glm::vec4(glm::dot(sum, sum) > 0.0f ? glm::normalize(sum) : glm::vec3(in.tangents[u]), in.tangents[u].w));
      }
      if (uvs) out.uvs.push_back(0.5f * (in.uvs[u] + in.uvs[v]));
      if (scales) out.tile_scales.push_back(0.5f * (in.tile_scales[u] + in.tile_scales[v]));
      if (anisotropy) out.tile_anisotropy.push_back(0.5f * (in.tile_anisotropy[u] + in.tile_anisotropy[v]));
      return it->second;
    };
    out.indices.reserve(4 * in.indices.size());
    for (std::size_t t = 0; t + 2 < in.indices.size(); t += 3) {
      const std::uint32_t a = in.indices[t], b = in.indices[t + 1], c = in.indices[t + 2];
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      out.indices.insert(out.indices.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
  }
  return out;
}

struct LimitSurface::Impl {
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Far::PatchTable> patches;
  std::unique_ptr<Far::PatchMap> map;
  std::vector<Point3> points;  // all refined vertices, then the patch table's local points
  SubdivisionScheme scheme;
  int faces = 0;
};

LimitSurface::LimitSurface(const PolygonMesh& mesh, SubdivisionScheme scheme, int isolation_level)
    : impl_(std::make_unique<Impl>()) {
  const int expected = scheme == SubdivisionScheme::Loop ? 3 : 4;
  for (int n : mesh.face_sizes)
    if (n != expected)
      throw Error(ErrorId::MeshInvalid, "limit surface", "face size does not match the scheme",
                  scheme == SubdivisionScheme::Loop ? "triangles for Loop" : "quads for Catmull-Clark");
  PolygonMesh positions_only = mesh;
  positions_only.uvs.clear();
  positions_only.face_uvs.clear();
  impl_->refiner = make_refiner(positions_only, scheme);
  impl_->scheme = scheme;
  impl_->faces = int(mesh.face_sizes.size());
  Far::PatchTableFactory::Options options(isolation_level);
  options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  impl_->refiner->RefineAdaptive(options.GetRefineAdaptiveOptions());
  impl_->patches.reset(Far::PatchTableFactory::Create(*impl_->refiner, options));
  const int refined = impl_->refiner->GetNumVerticesTotal();
  impl_->points.resize(std::size_t(refined + impl_->patches->GetNumLocalPoints()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) impl_->points[i].v[k] = mesh.positions[i][k];
  Far::PrimvarRefiner primvar(*impl_->refiner);
  Point3* src = impl_->points.data();
  for (int l = 1; l <= impl_->refiner->GetMaxLevel(); ++l) {
    Point3* dst = src + impl_->refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, src, dst);
    src = dst;
  }
  if (impl_->patches->GetNumLocalPoints() > 0)
    impl_->patches->ComputeLocalPointValues(impl_->points.data(), impl_->points.data() + refined);
  impl_->map = std::make_unique<Far::PatchMap>(*impl_->patches);
}

LimitSurface::~LimitSurface() = default;

int LimitSurface::face_count() const { return impl_->faces; }

LimitSurface::Sample LimitSurface::evaluate(int face, double u, double v) const {
  Sample s;
  const Far::PatchTable::PatchHandle* handle = impl_->map->FindPatch(face, u, v);
  MESOTILE_ASSERT(handle != nullptr, "no limit patch at this face and parameter");
  double w[20], wu[20], wv[20], wuu[20], wuv[20], wvv[20];
  impl_->patches->EvaluateBasis(*handle, u, v, w, wu, wv, wuu, wuv, wvv);
  const Far::ConstIndexArray cvs = impl_->patches->GetPatchVertices(*handle);
  for (int i = 0; i < cvs.size(); ++i) {
    const glm::dvec3 p = to_dvec3(impl_->points[std::size_t(cvs[i])]);
    s.position += w[i] * p;
    s.du += wu[i] * p;
    s.dv += wv[i] * p;
    s.duu += wuu[i] * p;
    s.duv += wuv[i] * p;
    s.dvv += wvv[i] * p;
  }
  const glm::dvec3 n = glm::cross(s.du, s.dv);
  if (glm::length(n) == 0.0) return s;
  s.normal = glm::normalize(n);
  // Second fundamental form in the orthonormal frame (e1, e2): II_param = J^T K J, where J maps
  // parameters to frame coordinates. DESIGN 2's sign (positive = convex) is minus the classical
  // II = d2P . n for an outward normal.
  const glm::dvec3 e1 = glm::normalize(s.du), e2 = glm::cross(s.normal, e1);
  const glm::dmat2 j(glm::length(s.du), 0.0, glm::dot(s.dv, e1), glm::dot(s.dv, e2));  // columns
  const glm::dmat2 second(glm::dot(s.duu, s.normal), glm::dot(s.duv, s.normal), glm::dot(s.duv, s.normal),
                          glm::dot(s.dvv, s.normal));
  const glm::dmat2 ji = glm::inverse(j);
  const glm::dmat2 k = -(glm::transpose(ji) * second * ji);
  s.curvature = k[0][0] * glm::outerProduct(e1, e1) + k[1][0] * (glm::outerProduct(e1, e2) + glm::outerProduct(e2, e1)) +
                k[1][1] * glm::outerProduct(e2, e2);
  const double mean = 0.5 * (k[0][0] + k[1][1]), half = 0.5 * (k[0][0] - k[1][1]);
  const double root = std::sqrt(half * half + k[1][0] * k[1][0]);
  s.k1 = mean + root;
  s.k2 = mean - root;
  const double angle = 0.5 * std::atan2(2.0 * k[1][0], k[0][0] - k[1][1]);
  s.direction1 = std::cos(angle) * e1 + std::sin(angle) * e2;
  return s;
}

TriangleMesh LimitSurface::tessellate(int n, std::vector<Sample>* samples) const {
  MESOTILE_ASSERT(n >= 1, "tessellation needs at least one segment per edge");
  TriangleMesh out;
  if (samples) samples->clear();
  const bool triangles = impl_->scheme == SubdivisionScheme::Loop;
  for (int f = 0; f < impl_->faces; ++f) {
    const auto base = std::uint32_t(out.positions.size());
    std::map<std::pair<int, int>, std::uint32_t> index;
    for (int jv = 0; jv <= n; ++jv)
      for (int iu = 0; iu <= n; ++iu) {
        if (triangles && iu + jv > n) continue;
        const double u = double(iu) / n, v = double(jv) / n;
        const Sample s = evaluate(f, u, v);
        index[{iu, jv}] = std::uint32_t(out.positions.size());
        out.positions.push_back(glm::vec3(s.position));
        out.normals.push_back(glm::vec3(s.normal));
        out.uvs.push_back(glm::vec2(float(u), float(v)));
        if (samples) samples->push_back(s);
      }
    (void)base;
    for (int jv = 0; jv < n; ++jv)
      for (int iu = 0; iu < n; ++iu) {
        if (triangles) {
          if (iu + jv + 1 > n) continue;
          out.indices.insert(out.indices.end(), {index[{iu, jv}], index[{iu + 1, jv}], index[{iu, jv + 1}]});
          if (iu + jv + 2 <= n)
            out.indices.insert(out.indices.end(), {index[{iu + 1, jv}], index[{iu + 1, jv + 1}], index[{iu, jv + 1}]});
        } else {
          const std::uint32_t a = index[{iu, jv}], b = index[{iu + 1, jv}], c = index[{iu, jv + 1}],
                              d = index[{iu + 1, jv + 1}];
          out.indices.insert(out.indices.end(), {a, b, d, a, d, c});
        }
      }
  }
  return out;
}

}  // namespace mesotile::geometry
