#include <mesotile/core/error.h>
#include <mesotile/image/image.h>
#include <mesotile/vdm/atlas_file.h>
#include <mesotile/core/hash.h>

#include <common/atlas_layout.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

namespace mesotile::vdm {
namespace {

constexpr std::string_view kMagic = "MESOTILE-VDM-ATLAS\n";
constexpr std::string_view kEndHeader = "end_header\n";
constexpr double kHalfPi = std::numbers::pi / 2.0;

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string list(const std::vector<double>& values) {
  std::ostringstream out;
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << exact(values[i]);
  return out.str();
}

int wrap(int i, int n) { return ((i % n) + n) % n; }

template <typename T>
void append(std::vector<std::uint8_t>& out, T value) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

// Writes per slice `count` images of n_phi x rows patches (rows = n_theta or 1) in the layout of
// shaders/common/atlas_layout.h; value(slice, row, phi, x, y) gives a texel.
template <typename T, typename F>
void append_atlas(std::vector<std::uint8_t>& out, const TableDimensions& d, int count, int rows, F value) {
  for (int s = 0; s < count; ++s)
    for (int r = 0; r < rows; ++r)
      for (int j = -MT_ATLAS_GUTTER; j < d.ny + MT_ATLAS_GUTTER; ++j)
        for (int p = 0; p < d.n_phi; ++p)
          for (int i = -MT_ATLAS_GUTTER; i < d.nx + MT_ATLAS_GUTTER; ++i)
            append<T>(out, value(s, r, p, wrap(i, d.nx), wrap(j, d.ny)));
}

std::size_t atlas_values(const TableDimensions& d, int count, int rows) {
  return std::size_t(count) * MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi) * MT_ATLAS_SLICE_HEIGHT(d.ny, rows);
}

// The inverse of append_atlas: reads the interior texels, ignoring the gutters.
template <typename T, typename F>
void read_atlas(const std::uint8_t* data, const TableDimensions& d, int count, int rows, F store) {
  const std::size_t width = std::size_t(MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi));
  const std::size_t height = std::size_t(MT_ATLAS_SLICE_HEIGHT(d.ny, rows));
  for (int s = 0; s < count; ++s)
    for (int r = 0; r < rows; ++r)
      for (int p = 0; p < d.n_phi; ++p)
        for (int y = 0; y < d.ny; ++y)
          for (int x = 0; x < d.nx; ++x) {
            const std::size_t col = std::size_t(MT_ATLAS_COLUMN(x, p, d.nx));
            const std::size_t row = std::size_t(MT_ATLAS_ROW(y, r, d.ny));
            T v;
            std::memcpy(&v, data + ((std::size_t(s) * height + row) * width + col) * sizeof(T), sizeof(T));
            store(s, r, p, x, y, v);
          }
}

[[noreturn]] void corrupt(const fs::path& path, const std::string& what) {
  throw Error(ErrorId::AtlasCorrupt, path.string(), what, "a complete atlas file written by mesotile-bake (it is rebaked)");
}

struct Header {
  std::string text;  // everything up to and including end_header
  std::map<std::string, std::string> values;
  struct Section { std::string name, type; std::size_t offset = 0, size = 0; };
  std::vector<Section> sections;
};

// Parses and checks the header; `bytes` may be only the file's beginning.
Header parse_header(const fs::path& path, std::string_view bytes) {
  if (bytes.substr(0, kMagic.size()) != kMagic) corrupt(path, "not a mesotile atlas file (bad magic)");
  const std::size_t end = bytes.find(kEndHeader);
  if (end == std::string_view::npos) corrupt(path, "truncated header");
  Header h;
  h.text = std::string(bytes.substr(0, end + kEndHeader.size()));
  std::istringstream in(h.text.substr(kMagic.size()));
  std::string line;
  std::size_t header_checksum_pos = std::string::npos, pos = kMagic.size();
  while (std::getline(in, line)) {
    if (line.rfind("header_checksum = ", 0) == 0) header_checksum_pos = pos;
    pos += line.size() + 1;
    if (line == "end_header") break;
    if (line.rfind("section ", 0) == 0) {
      std::istringstream s(line.substr(8));
      Header::Section sec;
      if (!(s >> sec.name >> sec.type >> sec.offset >> sec.size)) corrupt(path, "malformed section line");
      h.sections.push_back(sec);
      continue;
    }
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos) corrupt(path, "malformed header line");
    h.values[line.substr(0, eq)] = line.substr(eq + 3);
  }
  // The format version decides how the rest is read, so it is checked before anything else.
  const auto version = h.values.find("format_version");
  if (version == h.values.end()) corrupt(path, "no format_version in the header");
  if (version->second != std::to_string(MT_ATLAS_FORMAT_VERSION)) {
    std::ostringstream msg;
    msg << "atlas format version " << version->second << ", this build reads version " << MT_ATLAS_FORMAT_VERSION;
    throw Error(ErrorId::AtlasVersion, path.string(), msg.str(), "a file baked by this version (it is rebaked)");
  }
  if (header_checksum_pos == std::string::npos) corrupt(path, "no header checksum");
  const std::uint64_t sum = Hasher().bytes(h.text.data(), header_checksum_pos).digest();
  if (h.values["header_checksum"] != hex(sum)) corrupt(path, "header checksum mismatch");
  return h;
}

std::uint64_t parse_u64(const fs::path& path, const Header& h, const std::string& key, int base = 10) {
  const auto it = h.values.find(key);
  if (it == h.values.end()) corrupt(path, "missing header key " + key);
  char* end = nullptr;
  const unsigned long long v = std::strtoull(it->second.c_str(), &end, base);
  if (end == it->second.c_str() || *end) corrupt(path, "bad value for " + key);
  return v;
}
double parse_f64(const fs::path& path, const Header& h, const std::string& key) {
  const auto it = h.values.find(key);
  if (it == h.values.end()) corrupt(path, "missing header key " + key);
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end) corrupt(path, "bad value for " + key);
  return v;
}
std::vector<double> parse_list(const fs::path& path, const Header& h, const std::string& key, std::size_t count) {
  const auto it = h.values.find(key);
  if (it == h.values.end()) corrupt(path, "missing header key " + key);
  std::vector<double> out;
  const char* p = it->second.c_str();
  while (*p) {
    char* end = nullptr;
    out.push_back(std::strtod(p, &end));
    if (end == p) corrupt(path, "bad list " + key);
    p = *end == ',' ? end + 1 : end;
  }
  if (out.size() != count) corrupt(path, "wrong length of " + key);
  return out;
}

}  // namespace

std::uint64_t bake_cache_key(const HeightField& field, const BakeParameters& p) {
  Hasher h;
  h.text("mesotile-vdm-bake").u64(std::uint64_t(kBakerVersion)).u64(std::uint64_t(MT_ATLAS_FORMAT_VERSION));
  h.u64(content_hash(field));
  h.u64(std::uint64_t(p.texels)).u64(std::uint64_t(p.polar_angles)).u64(std::uint64_t(p.azimuths));
  h.u64(std::uint64_t(p.curvatures)).u64(std::uint64_t(p.compression_rank));
  h.f64(p.curvature_max).f64(p.max_polar_angle_deg).f64(p.depth).f64(p.march_step);
  return h.digest();
}

void write_atlas_file(const fs::path& path, const std::string& name, std::uint64_t cache_key,
                      const ViewDependentTable& t, const CompressedTable* compressed) {
  const TableDimensions& d = t.dims;
  MESOTILE_ASSERT(t.distance.size() == d.samples() && t.coverage.size() == d.samples(), "table size");
  float max_d = 0.0f;
  for (float v : t.distance) max_d = std::max(max_d, v);
  const double scale = max_d > 0.0f ? double(max_d) : 1.0;
  auto quantize = [](double v, double range) {
    return std::uint16_t(std::lround(std::clamp(v / range, 0.0, 1.0) * 65535.0));
  };

  std::vector<std::uint8_t> data;
  data.reserve(atlas_values(d, d.n_c, d.n_theta) * 3 + atlas_values(d, d.n_c, 1) * 2);
  std::vector<Header::Section> sections;
  auto section = [&](const std::string& nm, const std::string& type, auto&& fill) {
    const std::size_t start = data.size();
    fill();
    sections.push_back({nm, type, start, data.size() - start});
  };
  section("distance", "u16", [&] {
    append_atlas<std::uint16_t>(data, d, d.n_c, d.n_theta, [&](int c, int th, int p, int x, int y) {
      return quantize(t.distance[t.index(x, y, th, p, c)], scale);
    });
  });
  section("coverage", "u8", [&] {
    append_atlas<std::uint8_t>(data, d, d.n_c, d.n_theta, [&](int c, int th, int p, int x, int y) {
      return std::uint8_t(t.coverage[t.index(x, y, th, p, c)] ? 255 : 0);
    });
  });
  section("theta_max", "u16", [&] {
    append_atlas<std::uint16_t>(data, d, d.n_c, 1, [&](int c, int, int p, int x, int y) {
      return quantize(t.theta_max[t.theta_max_index(x, y, p, c)], kHalfPi);
    });
  });
  const int rank = compressed ? compressed->rank : 0;
  if (rank > 0) {
    section("svd_weights", "f32", [&] {
      append_atlas<float>(data, d, rank, 1, [&](int k, int, int p, int x, int y) {
        return compressed->weights[std::size_t(k) * compressed->rows + t.row(x, y, p)];
      });
    });
    section("svd_components", "f32", [&] {
      for (float v : compressed->components) append<float>(data, v);
    });
  }

  std::ostringstream h;
  h << kMagic << "format_version = " << MT_ATLAS_FORMAT_VERSION << "\n"
    << "baker_version = " << kBakerVersion << "\n"
    << "name = " << name << "\n"
    << "cache_key = " << hex(cache_key) << "\n"
    << "nx = " << d.nx << "\nny = " << d.ny << "\nn_theta = " << d.n_theta << "\nn_phi = " << d.n_phi
    << "\nn_c = " << d.n_c << "\ngutter = " << MT_ATLAS_GUTTER << "\n"
    << "layout = per curvature slice: n_phi x n_theta patches of (nx + 2 gutter) x (ny + 2 gutter), row-major, "
       "little-endian (shaders/common/atlas_layout.h)\n"
    << "aspect = " << exact(t.aspect) << "\ndepth = " << exact(t.depth) << "\n"
    << "max_polar_angle = " << exact(t.max_polar_angle) << "\ncurvature_max = " << exact(t.curvature_max) << "\n"
    << "theta_spacing = " << MT_THETA_SPACING_QUADRATIC_GRAZING << "\ncurvature_spacing = " << MT_CURVATURE_SPACING_QUADRATIC << "\n"
    << "theta = " << list(t.theta) << "\nphi = " << list(t.phi) << "\ncurvature = " << list(t.curvature) << "\n"
    << "distance_scale = " << exact(scale) << "\n"
    << "distance_encoding = u16 d / distance_scale * 65535; coverage u8 255 hit; theta_max u16 theta / (pi/2) * 65535\n"
    << "rank = " << rank << "\n";
  if (rank > 0) h << "singular_values = " << list(compressed->singular_values) << "\n";
  for (const auto& s : sections) h << "section " << s.name << " " << s.type << " " << s.offset << " " << s.size << "\n";
  h << "data_size = " << data.size() << "\n"
    << "data_checksum = " << hex(Hasher().bytes(data.data(), data.size()).digest()) << "\n";
  std::string header = h.str();
  const std::uint64_t header_sum = Hasher().bytes(header.data(), header.size()).digest();
  std::ostringstream tail;
  tail << "header_checksum = " << hex(header_sum) << "\n" << kEndHeader;
  header += tail.str();

  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), data.begin(), data.end());
  write_file_atomic(path, bytes);
}

std::optional<std::uint64_t> peek_atlas_cache_key(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string head(1 << 16, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  try {
    const Header h = parse_header(path, head);
    return parse_u64(path, h, "cache_key", 16);
  } catch (const Error&) {
    return std::nullopt;
  }
}

AtlasFile read_atlas_file(const fs::path& path) {
  const std::vector<std::uint8_t> bytes = read_binary_file(path);
  const std::string_view view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const Header h = parse_header(path, view.substr(0, std::min<std::size_t>(view.size(), 1 << 16)));
  const std::size_t data_start = h.text.size();
  const std::uint64_t data_size = parse_u64(path, h, "data_size");
  if (bytes.size() - data_start != data_size) {
    std::ostringstream msg;
    msg << "truncated or padded: " << bytes.size() - data_start << " data bytes, the header says " << data_size;
    corrupt(path, msg.str());
  }
  const std::uint8_t* data = bytes.data() + data_start;
  const auto checksum = h.values.find("data_checksum");
  if (checksum == h.values.end()) corrupt(path, "no data checksum");
  if (checksum->second != hex(Hasher().bytes(data, data_size).digest())) corrupt(path, "data checksum mismatch");

  AtlasFile out;
  out.name = h.values.count("name") ? h.values.at("name") : "";
  out.cache_key = parse_u64(path, h, "cache_key", 16);
  out.baker_version = int(parse_u64(path, h, "baker_version"));
  ViewDependentTable& t = out.table;
  TableDimensions& d = t.dims;
  // Dimensions are bounded before they are multiplied, and the table they describe must fit in
  // the data the file has, before anything is allocated from them (docs/ERRORS.md, "Limits").
  auto dimension = [&](const char* key, std::uint64_t max) {
    const std::uint64_t v = parse_u64(path, h, key);
    if (v == 0 || v > max) {
      std::ostringstream msg;
      msg << "bad dimension " << key << " = " << v << " (1.." << max << ")";
      corrupt(path, msg.str());
    }
    return int(v);
  };
  d.nx = dimension("nx", 65536);
  d.ny = dimension("ny", 65536);
  d.n_theta = dimension("n_theta", 4096);
  d.n_phi = dimension("n_phi", 4096);
  d.n_c = dimension("n_c", 4096);
  if (parse_u64(path, h, "gutter") != MT_ATLAS_GUTTER) corrupt(path, "unexpected gutter");
  const long double distance_bytes = 2.0L * (long double)(d.n_c) * MT_ATLAS_SLICE_WIDTH((long double)(d.nx), (long double)(d.n_phi)) *
                                     MT_ATLAS_SLICE_HEIGHT((long double)(d.ny), (long double)(d.n_theta));
  if (distance_bytes > (long double)(data_size)) corrupt(path, "the dimensions need more data than the file has");
  auto finite = [&](const char* key, double v) {
    if (!std::isfinite(v)) corrupt(path, std::string("non-finite ") + key);
    return v;
  };
  t.aspect = finite("aspect", parse_f64(path, h, "aspect"));
  t.depth = finite("depth", parse_f64(path, h, "depth"));
  t.max_polar_angle = finite("max_polar_angle", parse_f64(path, h, "max_polar_angle"));
  t.curvature_max = finite("curvature_max", parse_f64(path, h, "curvature_max"));
  t.theta = parse_list(path, h, "theta", std::size_t(d.n_theta));
  t.phi = parse_list(path, h, "phi", std::size_t(d.n_phi));
  t.curvature = parse_list(path, h, "curvature", std::size_t(d.n_c));
  for (const auto* samples : {&t.theta, &t.phi, &t.curvature})
    for (double v : *samples) finite("sample position", v);
  out.distance_scale = finite("distance_scale", parse_f64(path, h, "distance_scale"));
  const std::uint64_t rank_value = parse_u64(path, h, "rank");
  if (rank_value > d.columns()) corrupt(path, "bad rank");
  const int rank = int(rank_value);

  std::map<std::string, Header::Section> sections;
  for (const auto& s : h.sections) {
    if (s.offset > data_size || s.size > data_size - s.offset) corrupt(path, "section outside the data: " + s.name);
    sections[s.name] = s;
  }
  auto need = [&](const std::string& name, std::size_t size) -> const std::uint8_t* {
    const auto it = sections.find(name);
    if (it == sections.end()) corrupt(path, "missing section " + name);
    if (it->second.size != size) corrupt(path, "wrong size of section " + name);
    return data + it->second.offset;
  };
  const std::uint8_t* dist = need("distance", atlas_values(d, d.n_c, d.n_theta) * 2);
  const std::uint8_t* cov = need("coverage", atlas_values(d, d.n_c, d.n_theta));
  const std::uint8_t* thm = need("theta_max", atlas_values(d, d.n_c, 1) * 2);
  t.distance.assign(d.samples(), 0.0f);
  t.coverage.assign(d.samples(), 0);
  t.theta_max.assign(d.theta_max_samples(), 0.0f);
  const double scale = out.distance_scale;
  read_atlas<std::uint16_t>(dist, d, d.n_c, d.n_theta, [&](int c, int th, int p, int x, int y, std::uint16_t v) {
    t.distance[t.index(x, y, th, p, c)] = float(double(v) / 65535.0 * scale);
  });
  read_atlas<std::uint8_t>(cov, d, d.n_c, d.n_theta, [&](int c, int th, int p, int x, int y, std::uint8_t v) {
    t.coverage[t.index(x, y, th, p, c)] = v ? 1 : 0;
  });
  read_atlas<std::uint16_t>(thm, d, d.n_c, 1, [&](int c, int, int p, int x, int y, std::uint16_t v) {
    t.theta_max[t.theta_max_index(x, y, p, c)] = float(double(v) / 65535.0 * kHalfPi);
  });
  if (rank > 0) {
    CompressedTable ct;
    ct.rank = rank;
    ct.rows = d.rows();
    ct.columns = d.columns();
    ct.singular_values = parse_list(path, h, "singular_values", d.columns());
    ct.weights.assign(std::size_t(rank) * ct.rows, 0.0f);
    const std::uint8_t* w = need("svd_weights", atlas_values(d, rank, 1) * 4);
    read_atlas<float>(w, d, rank, 1, [&](int k, int, int p, int x, int y, float v) {
      ct.weights[std::size_t(k) * ct.rows + t.row(x, y, p)] = v;
    });
    const std::uint8_t* e = need("svd_components", std::size_t(rank) * ct.columns * 4);
    ct.components.resize(std::size_t(rank) * ct.columns);
    std::memcpy(ct.components.data(), e, ct.components.size() * 4);
    out.compressed = std::move(ct);
  }
  return out;
}

void write_atlas_preview(const fs::path& path, const ViewDependentTable& t, int c_index) {
  const TableDimensions& d = t.dims;
  MESOTILE_ASSERT(c_index >= 0 && c_index < d.n_c, "preview slice");
  Image image(MT_ATLAS_SLICE_WIDTH(d.nx, d.n_phi), MT_ATLAS_SLICE_HEIGHT(d.ny, d.n_theta), 3);
  for (int th = 0; th < d.n_theta; ++th) {
    // Normalised per polar angle: d grows like 1/cos(theta), one scale would hide the top rows.
    float max_d = 0.0f;
    for (int p = 0; p < d.n_phi; ++p)
      for (int y = 0; y < d.ny; ++y)
        for (int x = 0; x < d.nx; ++x) max_d = std::max(max_d, t.distance[t.index(x, y, th, p, c_index)]);
    if (max_d <= 0.0f) max_d = 1.0f;
    for (int p = 0; p < d.n_phi; ++p)
      for (int j = -MT_ATLAS_GUTTER; j < d.ny + MT_ATLAS_GUTTER; ++j)
        for (int i = -MT_ATLAS_GUTTER; i < d.nx + MT_ATLAS_GUTTER; ++i) {
          const std::size_t k = t.index(wrap(i, d.nx), wrap(j, d.ny), th, p, c_index);
          const int col = MT_ATLAS_COLUMN(i, p, d.nx), row = MT_ATLAS_ROW(j, th, d.ny);
          // sqrt: distances grow like 1/cos(theta); this keeps the near-normal patches readable.
          image.at(col, row, 0) = t.distance[k] / max_d;
          image.at(col, row, 1) = t.coverage[k] ? 0.0f : 1.0f;
          image.at(col, row, 2) = 0.0f;
        }
  }
  write_png8(path, image);
}

}  // namespace mesotile::vdm
