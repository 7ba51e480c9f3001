#include <mesotile/core/error.h>
#include <mesotile/material/material.h>

#include <toml++/toml.h>

#include <functional>
#include <set>
#include <sstream>

namespace mesotile::material {
namespace {

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;  // not string operator+: g++ 12 reports a false -Wrestrict on chains of it
  (out << ... << args);
  return out.str();
}

int line_of(const toml::node& n) { return int(n.source().begin.line); }

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

class Reader {
 public:
  Reader(const toml::table& root, const fs::path& file, Material& m) : root_(root), file_(file.string()), m_(m) {}

  // The node of `section.key` (section empty: top level), or null; records that the key is known.
  const toml::node* node(const std::string& section, const std::string& key) {
    const std::string full = section.empty() ? key : cat(section, '.', key);
    known_.insert(full);
    const toml::table* table = &root_;
    if (!section.empty()) {
      known_.insert(section);
      const toml::node* s = root_.get(section);
      if (!s) return nullptr;
      if (!s->is_table()) throw Error(ErrorId::ConfigType, file_, line_of(*s), cat(section, " is ", type_name(*s)), cat("a table [", section, "]"));
      table = s->as_table();
    }
    const toml::node* n = table->get(key);
    if (n) m_.lines[full] = line_of(*n);
    return n;
  }

  [[noreturn]] void type_error(const std::string& section, const std::string& key, const toml::node& n, const std::string& expected) {
    throw Error(ErrorId::ConfigType, file_, line_of(n), cat(full(section, key), " is ", type_name(n)), expected);
  }
  [[noreturn]] void range_error(const std::string& section, const std::string& key, const toml::node& n,
                                const std::string& value, const std::string& allowed) {
    throw Error(ErrorId::ConfigRange, file_, line_of(n), cat(full(section, key), " = ", value, " is out of range"), allowed);
  }

  double number(const std::string& section, const std::string& key, double fallback, double lo, double hi, bool lo_open = false) {
    const toml::node* n = node(section, key);
    if (!n) return fallback;
    if (!n->is_number()) type_error(section, key, *n, "a number");
    const double v = n->is_integer() ? double(*n->value<std::int64_t>()) : *n->value<double>();
    if (!(lo_open ? v > lo : v >= lo) || !(v <= hi))
      range_error(section, key, *n, number_text(v), cat(lo_open ? "(" : "[", number_text(lo), ", ", number_text(hi), "]"));
    return v;
  }
  int integer(const std::string& section, const std::string& key, int fallback, int lo, int hi) {
    const toml::node* n = node(section, key);
    if (!n) return fallback;
    if (!n->is_integer()) type_error(section, key, *n, "an integer");
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi) range_error(section, key, *n, std::to_string(v), cat("an integer in [", lo, ", ", hi, "]"));
    return int(v);
  }
  bool boolean(const std::string& section, const std::string& key, bool fallback) {
    const toml::node* n = node(section, key);
    if (!n) return fallback;
    if (!n->is_boolean()) type_error(section, key, *n, "true or false");
    return *n->value<bool>();
  }
  std::optional<std::string> string(const std::string& section, const std::string& key) {
    const toml::node* n = node(section, key);
    if (!n) return std::nullopt;
    if (!n->is_string()) type_error(section, key, *n, "a string");
    return *n->value<std::string>();
  }
  // One of `choices` (for errors, listed in order).
  std::string choice(const std::string& section, const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) {
    const auto v = string(section, key);
    if (!v) return fallback;
    for (const auto& c : choices)
      if (*v == c) return c;
    std::ostringstream allowed;
    allowed << "one of";
    for (const auto& c : choices) allowed << " \"" << c << '"';
    range_error(section, key, *node(section, key), cat('"', *v, '"'), allowed.str());
  }
  // A path relative to the material file's folder; the file must exist.
  std::optional<fs::path> file(const std::string& section, const std::string& key, std::string& as_written) {
    const auto v = string(section, key);
    if (!v) return std::nullopt;
    as_written = *v;
    const fs::path resolved = (fs::path(file_).parent_path() / *v).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec))
      throw Error(ErrorId::FileNotFound, file_, m_.line_of(full(section, key)),
                  cat(full(section, key), " names \"", *v, "\", which does not exist (looked for ", resolved.string(), ")"),
                  "a path relative to the material file");
    return resolved;
  }
  [[noreturn]] void missing(const std::string& section, const std::string& key, const std::string& what) {
    const toml::node* s = root_.get(section);
    throw Error(ErrorId::ConfigMissingKey, file_, s ? line_of(*s) : 1, cat(full(section, key), " is required: ", what),
                cat("[", section, "] with ", key, " = ..."));
  }

  // Every key that no reader asked for is an error (a typo must not be silently ignored).
  void reject_unknown() {
    std::function<void(const toml::table&, const std::string&)> check = [&](const toml::table& table, const std::string& prefix) {
      for (auto&& [k, v] : table) {
        const std::string full_key = prefix.empty() ? std::string(k.str()) : cat(prefix, '.', k.str());
        if (!known_.count(full_key)) {
          std::ostringstream expected;
          expected << "one of";
          for (const auto& known : known_)
            if (prefix.empty() ? known.find('.') == std::string::npos : known.rfind(prefix + ".", 0) == 0) expected << ' ' << known;
          throw Error(ErrorId::ConfigUnknownKey, file_, int(k.source().begin.line), cat("unknown key ", full_key), expected.str());
        }
        if (prefix.empty() && v.is_table()) check(*v.as_table(), full_key);
      }
    };
    check(root_, "");
  }

 private:
  static std::string full(const std::string& section, const std::string& key) {
    return section.empty() ? key : cat(section, '.', key);
  }
  const toml::table& root_;
  std::string file_;
  Material& m_;
  std::set<std::string> known_;
};

}  // namespace

const char* shading_model_name(ShadingModel model) {
  return model == ShadingModel::BlinnPhong ? "blinn-phong" : "metallic-roughness";
}

const char* channel_name(vdm::HeightChannel c) {
  switch (c) {
    case vdm::HeightChannel::Luminance: return "luminance";
    case vdm::HeightChannel::R: return "r";
    case vdm::HeightChannel::G: return "g";
    case vdm::HeightChannel::B: return "b";
    case vdm::HeightChannel::A: return "a";
  }
  return "luminance";
}

Material parse_material(std::string_view text, const fs::path& path) {
  toml::table root;
  try {
    root = toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    throw Error(ErrorId::ParseError, path.string(), int(e.source().begin.line), std::string(e.description()), "a TOML file");
  }
  Material m;
  m.file = path;
  Reader r(root, path, m);
  m.name = r.string("", "name").value_or(path.stem().string());
  if (m.name.empty() || m.name.find_first_of("/\\ \n") != std::string::npos)
    r.range_error("", "name", *r.node("", "name"), cat('"', m.name, '"'), "a non-empty name without spaces or slashes");

  // [mesostructure]
  auto& ms = m.mesostructure;
  const auto height = r.file("mesostructure", "height_map", ms.height_map_as_written);
  if (!height) r.missing("mesostructure", "height_map", "the height field image to bake");
  ms.height_map = *height;
  const std::string channel = r.choice("mesostructure", "channel", "luminance", {"luminance", "r", "g", "b", "a"});
  ms.height.channel = channel == "r"   ? vdm::HeightChannel::R
                      : channel == "g" ? vdm::HeightChannel::G
                      : channel == "b" ? vdm::HeightChannel::B
                      : channel == "a" ? vdm::HeightChannel::A
                                       : vdm::HeightChannel::Luminance;
  ms.height.invert = r.boolean("mesostructure", "invert", false);
  ms.depth = r.number("mesostructure", "depth", 0.05, 0.0, 0.5, true);

  // [textures]
  auto& tx = m.textures;
  tx.albedo = r.file("textures", "albedo", tx.albedo_as_written);
  tx.normal_map = r.file("textures", "normal_map", tx.normal_map_as_written);
  if (const toml::node* n = r.node("textures", "base_color")) {
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) r.type_error("textures", "base_color", *n, "an array of 3 numbers [r, g, b]");
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::node& e = *a->get(i);
      if (!e.is_number()) r.type_error("textures", "base_color", e, "an array of 3 numbers [r, g, b]");
      const double v = e.is_integer() ? double(*e.value<std::int64_t>()) : *e.value<double>();
      if (!(v >= 0.0 && v <= 1.0)) r.range_error("textures", "base_color", e, number_text(v), "components in [0, 1]");
      tx.base_color[i] = v;
    }
  }
  tx.roughness = r.number("textures", "roughness", 0.6, 0.0, 1.0);
  tx.metallic = r.number("textures", "metallic", 0.0, 0.0, 1.0);

  m.tiling.repeat = r.number("tiling", "repeat", 4.0, 0.0, 10000.0, true);

  // [bake]
  vdm::BakeParameters& b = m.bake.parameters;
  b.depth = ms.depth;
  b.texels = r.integer("bake", "texels", 64, 4, 2048);
  b.polar_angles = r.integer("bake", "polar_angles", 8, 2, 64);
  b.azimuths = r.integer("bake", "azimuths", 16, 4, 256);
  b.curvatures = r.integer("bake", "curvatures", 5, 1, 65);
  b.curvature_max = r.number("bake", "curvature_max", 0.5, 0.0, 100.0);
  if (b.curvature_max * ms.depth >= 1.0) {
    const toml::node* n = r.node("bake", "curvature_max");
    throw Error(ErrorId::ConfigRange, path.string(), n ? m.line_of("bake.curvature_max") : m.line_of("mesostructure.depth"),
                cat("bake.curvature_max = ", b.curvature_max, " with depth ", ms.depth, " puts the circle centre above the mesostructure"),
                cat("curvature_max * depth < 1, i.e. curvature_max < ", number_text(1.0 / ms.depth)));
  }
  b.max_polar_angle_deg = r.number("bake", "max_polar_angle", 88.0, 45.0, 89.5);
  b.march_step = r.number("bake", "march_step", 0.5, 0.05, 2.0);
  const int columns = b.polar_angles * b.curvatures;
  b.compression_rank = r.integer("bake", "rank", std::min(16, columns), 0, 4096);
  if (b.compression_rank > columns)
    r.range_error("bake", "rank", *r.node("bake", "rank"), std::to_string(b.compression_rank),
                  cat("[0, polar_angles * curvatures] = [0, ", columns, "] (0: no compression)"));
  m.bake.memory_budget_mb = std::uint64_t(r.integer("bake", "memory_budget_mb", 2048, 16, 1 << 20));

  // [shading]
  m.shading.model = r.choice("shading", "model", "blinn-phong", {"blinn-phong", "metallic-roughness"}) == "blinn-phong"
                        ? ShadingModel::BlinnPhong
                        : ShadingModel::MetallicRoughness;
  m.shading.ambient = r.number("shading", "ambient", 0.15, 0.0, 1.0);
  m.shading.specular = r.number("shading", "specular", 0.5, 0.0, 1.0);
  m.shading.shininess = r.number("shading", "shininess", 64.0, 1.0, 4096.0);

  // [features]
  auto& f = m.features;
  f.silhouettes = r.boolean("features", "silhouettes", true);
  f.soft_silhouettes = r.boolean("features", "soft_silhouettes", true);
  f.shadows = r.boolean("features", "shadows", true);
  f.soft_shadows = r.boolean("features", "soft_shadows", true);
  f.interpolation = r.boolean("features", "interpolation", true);
  f.lod_fade_distance = r.number("features", "lod_fade_distance", 30.0, 0.0, 1e6);
  f.shadow_bias = r.number("features", "shadow_bias", 0.002, 0.0, 0.5);

  r.reject_unknown();
  return m;
}

Material load_material(const fs::path& path) {
  return parse_material(read_text_file(path), path);
}

}  // namespace mesotile::material
