// The tiling cache: one file per (mesh, options), named by a content hash, written atomically.
// Layout (little-endian): magic "MTTILING", u32 version, u64 key, u64 counts (corners, cones,
// defect entries, warnings), the arrays, TilingStats, the warnings (u64 length + bytes each), and
// a u64 checksum of everything before it. Anything that does not add up is rebuilt.
#include <mesotile/core/error.h>
#include <mesotile/core/file.h>
#include <mesotile/core/hash.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/tiling/tiling.h>

#include <cstring>
#include <cstdio>
#include <type_traits>

namespace mesotile::tiling {
namespace {

// Bump when the algorithm or the layout changes: every cached tiling is rebuilt. 2: the
// algorithm of 2026-12-15's end (gauge pin, batch rounding, CHOLMOD, per-group roots); version-1
// files written by earlier builds of that day hold other coordinates. 3: hard edges cut
// (TilingOptions::hard_edges, TilingStats::crease_edges). 4: rounded translations eliminated
// exactly instead of held by springs (coordinates differ in the last digits). 5: folds removed
// after the solve (injective.h). 6: neighbouring cones kept on distinct lattice points (a
// rounded translation moved to its second-nearest integer where the greedy rounding stuck them).
// 7: the post-process keeps the clusters of unfolded vertices that stay within its anisotropy
// bound when the whole untangled result does not. 8: the position factor ordered with the
// translations last (CAMD) and the fixed translations solved through its trailing block
// (coordinates differ by at most one float ulp: 6 of Spot's 2.2M at 375k, none at 100k). 9: the
// Poisson target's smooth per-face scale in the relaxation (parametrization.cpp, ScaleSmoother). 10:
// the rounding keeps apart cones that meet on one lattice point further than a one-ring apart
// (separate_cones' cone trees). 11: where the coordinates fold, the field's cones within a
// fraction of a tile are merged (TilingOptions::cone_merge). 12: the smoothest field's inverse
// iteration ends with three rounds renormalised face by face (parametrization.cpp). 13: the
// post-process and the cone merge allow 12% more anisotropy p95 for fewer folds (10% before),
// and both tries of a cone-merge round are judged. 14: the smooth quarter-turn field also starts
// from the world's cube and keeps it where it has no more cones and needs less conformal scale.
// 15: the smooth half-turn field likewise from the regular tetrahedron's parallel line field.
constexpr std::uint32_t kTilingVersion = 15;
constexpr char kMagic[8] = {'M', 'T', 'T', 'I', 'L', 'I', 'N', 'G'};
static_assert(std::is_trivially_copyable_v<TilingStats> && std::is_trivially_copyable_v<Cone>);

std::uint64_t cache_key(const geometry::TriangleMesh& mesh, const TilingOptions& o) {
  Hasher h;
  h.u64(kTilingVersion);
  h.u64(mesh.positions.size()).bytes(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
  h.u64(mesh.indices.size()).bytes(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
  h.f64(o.tile_size).u64(std::uint64_t(o.symmetry)).u64(std::uint64_t(o.align));
  h.f64(o.up.x).f64(o.up.y).f64(o.up.z).f64(o.cone_smoothing).f64(o.cone_merge).u64(std::uint64_t(o.refine));
  // Hard edges are found from the normals (only read when they are cut).
  h.u64(std::uint64_t(o.cuts_hard_edges()));
  if (o.cuts_hard_edges()) h.u64(mesh.normals.size()).bytes(mesh.normals.data(), mesh.normals.size() * sizeof(glm::vec3));
  return h.digest();
}

class Writer {
 public:
  template <typename T> void put(const T& v) { raw(&v, sizeof v); }
  // A std::string buffer: GCC 12 misreads small vector<uint8_t> inserts of fixed-size values as
  // overflows (-Wstringop-overflow, -Warray-bounds), which -Werror would turn into a failed build.
  void raw(const void* p, std::size_t n) {
    if (n > 0) bytes.append(static_cast<const char*>(p), n);  // an empty array's data() may be null
  }
  std::string bytes;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& b) : bytes_(b) {}
  template <typename T> bool get(T& v) { return raw(&v, sizeof v); }
  bool raw(void* p, std::size_t n) {
    if (n == 0) return true;  // an empty array's data() may be null: no memcpy from or to it
    if (n > bytes_.size() - pos_) return false;
    std::memcpy(p, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  std::size_t position() const { return pos_; }
  std::size_t left() const { return bytes_.size() - pos_; }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
};

std::string serialise(const TileParametrization& t, std::uint64_t key) {
  Writer w;
  w.raw(kMagic, sizeof kMagic);
  w.put(kTilingVersion);
  w.put(key);
  w.put(std::uint64_t(t.corner_tiles.size()));
  w.put(std::uint64_t(t.cones.size()));
  w.put(std::uint64_t(t.defect_edges.size()));
  w.put(std::uint64_t(t.warnings.size()));
  w.raw(t.corner_tiles.data(), t.corner_tiles.size() * sizeof(glm::vec2));
  w.raw(t.cones.data(), t.cones.size() * sizeof(Cone));
  w.raw(t.defect_edges.data(), t.defect_edges.size() * sizeof(std::uint32_t));
  w.put(t.stats);
  for (const auto& s : t.warnings) {
    w.put(std::uint64_t(s.size()));
    w.raw(s.data(), s.size());
  }
  w.put(Hasher().bytes(w.bytes.data(), w.bytes.size()).digest());
  return w.bytes;
}

// Empty when the file is not a complete, current tiling for `key`.
std::optional<TileParametrization> deserialise(const std::vector<std::uint8_t>& bytes, std::uint64_t key,
                                               const TilingOptions& options) {
  if (bytes.size() < sizeof kMagic + 8) return std::nullopt;
  std::uint64_t stored_sum = 0;
  std::memcpy(&stored_sum, bytes.data() + bytes.size() - 8, 8);
  if (Hasher().bytes(bytes.data(), bytes.size() - 8).digest() != stored_sum) return std::nullopt;
  Reader r(bytes);
  char magic[8];
  std::uint32_t version = 0;
  std::uint64_t file_key = 0, corners = 0, cones = 0, defects = 0, warnings = 0;
  if (!r.raw(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) return std::nullopt;
  if (!r.get(version) || version != kTilingVersion || !r.get(file_key) || file_key != key) return std::nullopt;
  if (!r.get(corners) || !r.get(cones) || !r.get(defects) || !r.get(warnings)) return std::nullopt;
  const std::size_t left = r.left();
  if (corners > left / sizeof(glm::vec2) || cones > left / sizeof(Cone) || defects > left / 4 || warnings > left / 8)
    return std::nullopt;
  TileParametrization t;
  t.options = options;
  t.corner_tiles.resize(corners);
  t.cones.resize(cones);
  t.defect_edges.resize(defects);
  if (!r.raw(t.corner_tiles.data(), corners * sizeof(glm::vec2)) || !r.raw(t.cones.data(), cones * sizeof(Cone)) ||
      !r.raw(t.defect_edges.data(), defects * 4) || !r.get(t.stats))
    return std::nullopt;
  for (std::uint64_t i = 0; i < warnings; ++i) {
    std::uint64_t n = 0;
    if (!r.get(n) || n > r.left()) return std::nullopt;
    std::string s(n, '\0');
    r.raw(s.data(), n);
    t.warnings.push_back(std::move(s));
  }
  if (r.left() != 8) return std::nullopt;
  return t;
}

}  // namespace

TileParametrization parametrize_cached(const geometry::TriangleMesh& mesh, const TilingOptions& options,
                                       const std::string& what, const fs::path& cache_dir_in) {
  const fs::path cache_dir = cache_dir_in.empty() ? paths::atlas_dir() : cache_dir_in;
  const std::uint64_t key = cache_key(mesh, options);
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.tiling", static_cast<unsigned long long>(key));
  const fs::path file = cache_dir / name;
  std::error_code ec;
  if (fs::exists(file, ec)) {
    try {
      if (auto cached = deserialise(read_binary_file(file), key, options)) {
        if (cached->corner_tiles.size() == mesh.indices.size()) {
          for (const auto& w : cached->warnings) log::warn(w);
          return std::move(*cached);
        }
      }
      log::warn(file.string(), ": a stale or damaged tiling cache file; rebuilding it");
    } catch (const Error& e) {
      log::warn(e.what(), "; rebuilding the tiling");
    }
  }
  TileParametrization t = parametrize(mesh, options, what);
  try {
    write_file_atomic(file, serialise(t, key));
  } catch (const Error& e) {
    log::warn(e.what(), "; the tiling is not cached");  // a read-only cache folder costs time, not the result
  }
  return t;
}

}  // namespace mesotile::tiling
