// mesotile-bake --import: a material file from a folder of texture maps (import.h).
#include <mesotile/core/error.h>
#include <mesotile/material/import.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <iomanip>
#include <map>
#include <sstream>

namespace mesotile::material {
namespace {

template <typename... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The stem's words: split at '_', '-', '.', ' ' and lowered ("Bricks102_1K-JPG_NormalGL" ->
// bricks102 1k jpg normalgl).
std::vector<std::string> words(const std::string& stem, bool lowered = true) {
  std::vector<std::string> out;
  std::string w;
  for (char c : stem) {
    if (c == '_' || c == '-' || c == '.' || c == ' ') {
      if (!w.empty()) out.push_back(lowered ? lower(w) : w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) out.push_back(lowered ? lower(w) : w);
  return out;
}

struct Recognised {
  std::string role, scheme, why;
  std::string set;  // the words before the role's, joined: the set's name ("bricks102", "crate01")
  bool directx = false;
};

// The role a file's name gives it, and the naming scheme that says so. Each scheme's words, in
// the order the libraries write them; the last word naming a role decides (a set called
// "color_wall" still ends in its map's word).
std::optional<Recognised> recognise(const fs::path& file) {
  const std::string stem = file.stem().string();
  const std::vector<std::string> original = words(stem, false);
  const std::vector<std::string> w = words(stem);
  struct Rule {
    const char* word;
    const char* next;  // a second word that must follow ("nor" "gl"), or null
    const char* role;
    const char* scheme;
    bool directx;
  };
  static const Rule rules[] = {
      // ambientCG: one CamelCase word after the set and its resolution/format.
      {"color", nullptr, "albedo", "ambientCG", false},
      {"displacement", nullptr, "height", "ambientCG", false},
      {"normalgl", nullptr, "normal", "ambientCG", false},
      {"normaldx", nullptr, "normal", "ambientCG", true},
      {"roughness", nullptr, "roughness", "ambientCG", false},
      {"metalness", nullptr, "metallic", "ambientCG", false},
      {"ambientocclusion", nullptr, "occlusion", "ambientCG", false},
      // Poly Haven: short words, then the resolution.
      {"diff", nullptr, "albedo", "Poly Haven", false},
      {"disp", nullptr, "height", "Poly Haven", false},
      {"nor", "gl", "normal", "Poly Haven", false},
      {"nor", "dx", "normal", "Poly Haven", true},
      {"rough", nullptr, "roughness", "Poly Haven", false},
      {"metal", nullptr, "metallic", "Poly Haven", false},
      {"ao", nullptr, "occlusion", "Poly Haven", false},
      {"arm", nullptr, "orm", "Poly Haven", false},
      // Plain names.
      {"albedo", nullptr, "albedo", "plain", false},
      {"basecolor", nullptr, "albedo", "plain", false},
      {"diffuse", nullptr, "albedo", "plain", false},
      {"colour", nullptr, "albedo", "plain", false},
      {"height", nullptr, "height", "plain", false},
      {"normal", nullptr, "normal", "plain", false},
      {"metallic", nullptr, "metallic", "plain", false},
      {"occlusion", nullptr, "occlusion", "plain", false},
      {"orm", nullptr, "orm", "plain", false},
  };
  for (std::size_t i = w.size(); i-- > 0;) {
    for (const Rule& r : rules) {
      if (w[i] != r.word) continue;
      if (r.next && (i + 1 >= w.size() || w[i + 1] != r.next)) continue;
      Recognised out{r.role, r.scheme, cat("\"", r.word, r.next ? cat("_", r.next) : std::string(), "\""), "", r.directx};
      // ambientCG writes its words capitalised ("_Color"): the same word in lower case, or alone
      // ("displacement.jpg"), is a plain name.
      if (out.scheme == std::string("ambientCG") && (w.size() == 1 || !std::isupper(static_cast<unsigned char>(original[i][0]))))
        out.scheme = "plain";
      if (w.size() == 1) out.scheme = "plain";
      // The set: the words before the map's, less resolutions and formats ("Bricks102_1K-JPG").
      for (std::size_t k = 0; k < i; ++k) {
        const std::string& x = w[k];
        const bool resolution = x.size() >= 2 && x.back() == 'k' && std::all_of(x.begin(), x.end() - 1, [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
        if (resolution || x == "jpg" || x == "png" || x == "exr" || x == "tif") continue;
        out.set += (out.set.empty() ? "" : "_") + x;
      }
      return out;
    }
  }
  return std::nullopt;
}

bool is_image(const fs::path& p) {
  static const char* const exts[] = {".png", ".jpg", ".jpeg", ".exr", ".tif", ".tiff", ".tga", ".hdr", ".bmp", ".webp"};
  const std::string e = lower(p.extension().string());
  return std::any_of(std::begin(exts), std::end(exts), [&](const char* x) { return e == x; });
}

// How precisely a file stores its values: bits per channel, doubled, plus one when lossless
// (so a 16-bit PNG beats an 8-bit PNG, which beats an 8-bit JPG).
struct Depth {
  int bits = 0;
  bool lossless = false;
  bool is_float = false;
  int rank() const { return 2 * bits + (lossless ? 1 : 0); }
  std::string text() const {
    return cat(bits, "-bit", is_float ? " float" : "", lossless ? "" : ", lossy");
  }
};

Depth depth_of(const fs::path& p) {
  Depth d;
  const std::string e = lower(p.extension().string());
  d.lossless = !(e == ".jpg" || e == ".jpeg" || e == ".webp");
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) {
    (void)OIIO::geterror();
    return d;  // unreadable: ranked last; the bake says why if it is chosen anyway
  }
  const OIIO::ImageSpec& spec = in->spec();
  d.bits = int(spec.format.size()) * 8;
  d.is_float = spec.format.is_floating_point();
  if (const int stored = spec.get_int_attribute("oiio:BitsPerSample", 0); stored > 0 && !d.is_float) d.bits = stored;
  in->close();
  return d;
}

std::pair<int, int> size_of(const fs::path& p) {
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) {
    (void)OIIO::geterror();
    return {0, 0};
  }
  const std::pair<int, int> s{in->spec().width, in->spec().height};
  in->close();
  return s;
}

std::string quoted(const std::string& s) {
  std::ostringstream out;
  out << std::quoted(s);
  return out.str();
}

// A path as the material file writes it: relative to the file's folder.
std::string relative_to(const fs::path& file, const fs::path& out) {
  const fs::path base = fs::absolute(out).parent_path();
  return fs::absolute(file).lexically_normal().lexically_relative(base.lexically_normal()).generic_string();
}

}  // namespace

ImportResult import_texture_set(const fs::path& dir, const ImportOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(ErrorId::FileNotFound, dir.string(), "no such folder", "a folder of texture maps (ambientCG, Poly Haven or plain names)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());

  ImportResult result;
  // Each recognised file by set; the set: --name's, else the one with a height map (first by name).
  std::map<std::string, std::vector<std::pair<fs::path, Recognised>>> sets;
  for (const fs::path& f : files) {
    if (!is_image(f)) {
      result.unplaced.push_back(cat(f.filename().string(), ": not an image"));
      continue;
    }
    if (auto r = recognise(f)) sets[r->set].emplace_back(f, *r);
    else result.unplaced.push_back(cat(f.filename().string(), ": no map name recognised (ambientCG, Poly Haven or plain)"));
  }
  const std::string wanted = lower(options.name);
  std::string chosen;
  bool found = false;
  for (const auto& [set, members] : sets) {
    const bool has_height = std::any_of(members.begin(), members.end(), [](const auto& m) { return m.second.role == "height"; });
    if (!has_height) continue;
    if (!found || (!wanted.empty() && set == wanted)) {
      chosen = set;
      found = true;
    }
  }
  if (!found) {
    std::string seen;
    for (const fs::path& f : files) seen += (seen.empty() ? "" : ", ") + f.filename().string();
    throw Error(ErrorId::ConfigMissingKey, dir.string(), cat("no height map among ", files.size(), " files (", seen, ")"),
                "a file named *_Displacement (ambientCG), *_disp_* (Poly Haven) or height / displacement");
  }
  for (const auto& [set, members] : sets)
    if (set != chosen)
      for (const auto& [f, r] : members)
        result.unplaced.push_back(cat(f.filename().string(), ": ", r.role, " of another set (\"", set, "\"; --name ", set, " imports it)"));

  // The best file per role.
  struct Pick {
    fs::path path;
    Recognised r;
    Depth depth;
  };
  std::map<std::string, Pick> picks;
  std::map<std::string, std::vector<std::string>> losers;
  for (const auto& [f, r] : sets[chosen]) {
    Pick p{f, r, depth_of(f)};
    // Two normal maps: OpenGL (glTF's own convention) before DirectX, then by depth.
    auto better = [](const Pick& a, const Pick& b) {
      if (a.r.directx != b.r.directx) return !a.r.directx;
      return a.depth.rank() > b.depth.rank();
    };
    auto it = picks.find(r.role);
    if (it == picks.end()) {
      picks.emplace(r.role, p);
    } else if (better(p, it->second)) {
      losers[r.role].push_back(cat(it->second.path.filename().string(), " (", it->second.depth.text(), it->second.r.directx ? ", DirectX" : "", ")"));
      it->second = p;
    } else {
      losers[r.role].push_back(cat(f.filename().string(), " (", p.depth.text(), r.directx ? ", DirectX" : "", ")"));
    }
  }
  std::map<std::string, std::string> scheme_votes;
  for (const auto& [role, p] : picks) {
    std::string why = cat(p.r.scheme, " ", p.r.why, ", ", p.depth.text());
    if (const auto l = losers.find(role); l != losers.end()) {
      why += " over ";
      for (std::size_t i = 0; i < l->second.size(); ++i) why += (i ? ", " : "") + l->second[i];
      for (const auto& loser : l->second) {
        const std::size_t paren = loser.find(" (");
        result.unplaced.push_back(cat(loser.substr(0, paren), ": a second ", role, " map", loser.substr(paren), ", not the best"));
      }
    }
    result.placed.push_back({role, p.path, why});
    scheme_votes[p.r.scheme] += "x";
  }
  result.scheme = "plain";
  std::size_t best = 0;
  for (const auto& [scheme, votes] : scheme_votes)
    if (votes.size() > best) {
      best = votes.size();
      result.scheme = scheme;
    }
  // The name: --name, else the set's, else the folder's; a material name has no spaces or slashes.
  std::string name = options.name.empty() ? chosen : options.name;
  if (name.empty()) name = lower(fs::absolute(dir).lexically_normal().filename().string());
  if (name.empty()) name = "imported";
  for (char& c : name)
    if (c == ' ' || c == '/' || c == '\\') c = '_';
  result.name = name;

  const fs::path out = options.out.empty() ? fs::path(name + ".toml") : options.out;
  auto path_of = [&](const std::string& role) { return relative_to(picks.at(role).path, out); };
  auto why_of = [&](const std::string& role) {
    for (const auto& p : result.placed)
      if (p.role == role) return p.why;
    return std::string();
  };
  const auto [w, h] = size_of(picks.at("height").path);
  const bool square = w == h;

  std::ostringstream o;
  o << "# Imported by mesotile-bake --import from " << fs::absolute(dir).lexically_normal().filename().string() << " (" << result.scheme
    << " names). Lines marked \"guessed\" are the importer's guesses: check them.\n"
    << "name = " << quoted(name) << "\n\n[mesostructure]\n"
    << "height_map = " << quoted(path_of("height")) << "  # " << why_of("height") << "\n"
    << "depth = 0.05  # guessed: tile units (5% of the tile's width); the library's own scale is not in its files\n";
  result.guesses.push_back("mesostructure.depth = 0.05 tile units");
  o << "\n[textures]\n";
  if (picks.count("albedo"))
    o << "albedo = " << quoted(path_of("albedo")) << "  # " << why_of("albedo") << "\n"
      << "base_color = [1.0, 1.0, 1.0]  # the map's colour as it is\n";
  if (picks.count("normal")) {
    o << "normal_map = " << quoted(path_of("normal")) << "  # " << why_of("normal") << "\n";
    const bool dx = picks.at("normal").r.directx;
    const bool plain_name = picks.at("normal").r.scheme == "plain";
    o << "normal_convention = " << (dx ? "\"directx\"" : "\"opengl\"")
      << (plain_name ? "  # guessed: the name does not say (glTF's is opengl; green down would be directx)\n" : "\n");
    if (plain_name) result.guesses.push_back("textures.normal_convention = \"opengl\" (the name does not say)");
  }
  const bool orm = picks.count("orm") != 0;
  if (orm) o << "orm_map = " << quoted(path_of("orm")) << "  # " << why_of("orm") << "\norm_channels = \"rgb\"  # occlusion r, roughness g, metallic b\n";
  for (const char* input : {"occlusion", "roughness", "metallic"}) {
    if (!picks.count(input)) continue;
    if (orm) {
      result.unplaced.push_back(cat(picks.at(input).path.filename().string(), ": ", input, " is in the packed map already"));
      continue;
    }
    o << input << "_map = " << quoted(path_of(input)) << "  # " << why_of(input) << "\n";
  }
  const bool pbr = orm || picks.count("roughness") || picks.count("metallic");
  if (!orm && !picks.count("metallic")) o << "metallic = 0.0  # no metalness map: a dielectric\n";
  if (!orm && !picks.count("roughness")) {
    o << "roughness = 0.8  # guessed: no roughness map; most library surfaces are rough\n";
    result.guesses.push_back("textures.roughness = 0.8 (no roughness map)");
  }
  o << "\n[tiling]\nrepeat = 1.0  # uv mode: the map once per UV unit\n";
  if (options.tile_size) {
    std::ostringstream size;
    size << std::setprecision(10) << *options.tile_size;
    const std::string text = size.str();
    o << "tile_size = " << text << (text.find_first_of(".e") == std::string::npos ? ".0" : "") << "  # metres, given by --tile-size\n";
  } else {
    o << "tile_size = 1.0  # guessed: metres, the world width of one tile (--tile-size M says it)\n";
    result.guesses.push_back("tiling.tile_size = 1.0 m (no --tile-size)");
  }
  if (square) {
    o << "symmetry = 4  # guessed: a square photographed surface has no exact turn; 4 gives the mildest cones. "
         "2 and align = \"up\" for a pattern with an up (courses, boards)\nalign = \"smooth\"\n";
    result.guesses.push_back("tiling.symmetry = 4, align = \"smooth\" (a square map)");
  } else {
    o << "symmetry = 2  # guessed: a " << w << "x" << h << " tile cannot turn by 90 degrees\nalign = \"up\"  # guessed: its long side level\n";
    result.guesses.push_back(cat("tiling.symmetry = 2, align = \"up\" (a ", w, "x", h, " map)"));
  }
  o << "\n[shading]\nmodel = \"metallic-roughness\"  # glTF's model, the one texture libraries make their maps for"
    << (pbr ? "" : " (no roughness or metalness map: their values above)") << "\n";
  result.toml = o.str();
  return result;
}

ImportResult import_material_file(const fs::path& dir, const ImportOptions& options) {
  ImportOptions o = options;
  ImportResult r = import_texture_set(dir, o);
  if (o.out.empty()) o.out = r.name + ".toml";
  if (o.out != options.out) r = import_texture_set(dir, o);  // paths relative to the file actually written
  write_file_atomic(o.out, r.toml);
  return r;
}

}  // namespace mesotile::material
