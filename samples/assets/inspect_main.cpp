// mesotile-inspect FILE [--json]: what a user checks before binding a material, per mesh:
// vertices, triangles, closed or not, genus, UV charts and seam edges, UV-density anisotropy,
// curvature range (min, max, median of both principal curvatures), generated tangents or not.
//
// --tiling auto [--tile-size M] [--symmetry N] [--align smooth|curvature|up] [--write OUT.glb]:
// also builds the engine's own tile coordinates for every mesh (tiling::parametrize, never the
// cache: inspect measures) and reports what docs/TILING.md asks of them: cones with their indices
// against the Euler characteristic, cut edges, rotation seams, defects and the worst transition
// error, flipped and degenerate faces, tile width and anisotropy, warnings, time. --write merges
// every mesh (world space) into one and writes it with the tile coordinates as TEXCOORD_0
// (docs/GEOMETRY.md: "Engine tile coordinates from the command line").
#include <mesotile/core/error.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <numeric>
#include <optional>

namespace {

using namespace mesotile;

using json = nlohmann::ordered_json;

// nlohmann-json escapes control characters in strings and writes NaN and infinities as null (JSON
// has neither): a measure that could not be taken is null rather than a broken file.
json range_json(const geometry::Range& r) { return {{"min", r.min}, {"max", r.max}, {"median", r.median}}; }

// A cone index (in quarter turns) as the fraction a reader expects: +1/4, -1/2, +1, 0.
std::string index_fraction(int quarters) {
  if (quarters == 0) return "0";
  const int g = std::gcd(std::abs(quarters), 4);
  const int num = quarters / g, den = 4 / g;
  std::string s = (num > 0 ? "+" : "") + std::to_string(num);
  if (den != 1) s += "/" + std::to_string(den);
  return s;
}

json vec3_json(const glm::vec3& p) { return json::array({p.x, p.y, p.z}); }

// The values of the tiling options, checked here so that a wrong one is an error naming the
// option and what it accepts, before any file is read.
struct TilingRequest {
  bool enabled = false;
  tiling::TilingOptions options;
  std::string write;  // empty: do not write
};

TilingRequest parse_tiling_request(const std::string& mode, const std::string& tile_size, const std::string& symmetry,
                                   const std::string& align, const std::string& hard_edges, const std::string& cone_merge,
                                   const std::string& refine, const std::string& write) {
  TilingRequest r;
  if (!mode.empty()) {
    const auto m = tiling::parse_tiling_mode(mode);
    if (!m) throw Error(ErrorId::CommandLine, "", "--tiling '" + mode + "'", "auto (the engine's tile coordinates) or uv (the file's UVs only, the default report)");
    r.enabled = *m == tiling::TilingMode::Auto;
  }
  // Options that only mean something for engine tile coordinates are refused without them rather
  // than silently ignored: the user would believe they had been applied.
  const char* needs_auto = !tile_size.empty()    ? "--tile-size"
                           : !symmetry.empty()   ? "--symmetry"
                           : !align.empty()      ? "--align"
                           : !hard_edges.empty() ? "--hard-edges"
                           : !cone_merge.empty() ? "--cone-merge"
                           : !refine.empty()     ? "--refine"
                           : !write.empty()      ? "--write"
                                                 : nullptr;
  if (needs_auto && !r.enabled) throw Error(ErrorId::CommandLine, "", std::string(needs_auto) + " without --tiling auto", std::string("--tiling auto ") + needs_auto + " ...");
  r.options.tile_size = 0.1;  // metres: the default for inspect (a brick course is 7.5 cm)
  if (!tile_size.empty()) {
    char* end = nullptr;
    const double v = std::strtod(tile_size.c_str(), &end);
    if (end == tile_size.c_str() || *end != '\0' || !std::isfinite(v) || v <= 0)
      throw Error(ErrorId::CommandLine, "", "--tile-size '" + tile_size + "'", "a tile width in metres > 0, for example 0.1");
    r.options.tile_size = v;
  }
  if (!symmetry.empty()) {
    if (symmetry != "1" && symmetry != "2" && symmetry != "4")
      throw Error(ErrorId::CommandLine, "", "--symmetry '" + symmetry + "'", "1, 2 or 4 (the tile's rotational symmetry)");
    r.options.symmetry = std::atoi(symmetry.c_str());
  }
  if (!align.empty()) {
    const auto a = tiling::parse_alignment(align);
    if (!a) throw Error(ErrorId::CommandLine, "", "--align '" + align + "'", "smooth, curvature or up");
    r.options.align = *a;
  }
  if (!hard_edges.empty()) {
    const auto h = tiling::parse_hard_edges(hard_edges);
    if (!h) throw Error(ErrorId::CommandLine, "", "--hard-edges '" + hard_edges + "'", "auto, cut or continue");
    r.options.hard_edges = *h;
  }
  if (!cone_merge.empty()) {
    char* end = nullptr;
    const double v = std::strtod(cone_merge.c_str(), &end);
    if (end == cone_merge.c_str() || *end != '\0' || !(v >= 0 && v <= 2))
      throw Error(ErrorId::CommandLine, "", "--cone-merge '" + cone_merge + "'", "tiles in [0, 2]: 0 never merges cones, the default 0.7");
    r.options.cone_merge = v;
  }
  r.options.refine = tiling::kRefineAuto;  // as a material's default
  if (!refine.empty() && refine != "auto") {
    if (refine != "0" && refine != "1" && refine != "2" && refine != "3")
      throw Error(ErrorId::CommandLine, "", "--refine '" + refine + "'",
                  "auto (the default: the level chosen by measuring the tiling) or 0 to 3 levels of midpoint subdivision before the tiling");
    r.options.refine = std::atoi(refine.c_str());
  }
  if (!write.empty()) {
    const std::filesystem::path p(write);
    std::string ext = p.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".glb") throw Error(ErrorId::CommandLine, "", "--write '" + write + "'", "a .glb path (binary glTF)");
    r.write = write;
  }
  return r;
}

// The outcome of one mesh's tiling: the parametrization, or the error that refused it.
struct MeshTiling {
  geometry::TriangleMesh mesh;  // what the coordinates were made for: the file's mesh at the refinement made
  std::optional<tiling::TileParametrization> result;
  std::string error;
};

json tiling_json(const MeshTiling& mt, const tiling::TilingOptions& o, bool closed) {
  json out = {{"mode", "auto"},
              {"tile_size", o.tile_size},
              {"symmetry", o.symmetry},
              {"align", tiling::alignment_name(o.align)},
              {"hard_edges", tiling::hard_edges_name(o.hard_edges)},
              {"refine", o.refine == tiling::kRefineAuto ? json("auto") : json(o.refine)}};
  if (!mt.result) {
    out["error"] = mt.error;
    return out;
  }
  const auto& t = *mt.result;
  // The level made (the one chosen with auto) and, with auto, what each level measured.
  out["refine_levels"] = t.options.refine;
  if (!t.refine_measured.empty()) {
    json levels = json::array();
    for (std::size_t l = 0; l < t.refine_measured.size(); ++l) {
      const tiling::TilingStats& m = t.refine_measured[l];
      levels.push_back({{"levels", l},
                        {"triangles", m.faces},
                        {"scale_within_20", m.scale_within_20},
                        {"anisotropy_95", m.anisotropy_95},
                        {"flipped_faces", m.flipped_faces},
                        {"degenerate_faces", m.degenerate_faces},
                        {"seconds", m.seconds}});
    }
    out["refine_measured"] = std::move(levels);
  }
  const auto& s = t.stats;
  json cones = json::array();
  for (const auto& c : t.cones)
    cones.push_back({{"vertex", c.vertex}, {"position", vec3_json(c.position)}, {"index", index_fraction(c.index_quarters)},
                     {"index_quarters", c.index_quarters}});
  json defects = json::array();
  for (std::size_t i = 0; i + 1 < t.defect_edges.size(); i += 2) defects.push_back({t.defect_edges[i], t.defect_edges[i + 1]});
  out.update(json{{"seconds", s.seconds},
                  {"faces", s.faces},
                  {"vertices", s.vertices},
                  {"edges", s.edges},
                  {"cone_count", t.cones.size()},
                  // Where the coordinates folded, the field's cones merged (TilingOptions::cone_merge).
                  {"field_cone_count", s.field_cones},
                  {"cones_merged_within", s.cones_merged_within > 0 ? json(s.cones_merged_within) : json(nullptr)},
                  {"cones_merged_everywhere", s.cones_merged_everywhere},
                  {"cones", cones},
                  {"cone_index_sum", index_fraction(s.cone_index_sum_quarters)},
                  {"cone_index_sum_quarters", s.cone_index_sum_quarters},
                  {"euler_characteristic", s.euler_characteristic},
                  // Poincare-Hopf in this form (indices add up to chi) is a statement about closed
                  // surfaces; on an open one the boundary's turning enters, so it is not checked (null).
                  // Cut hard edges open the surface the field lives on, so the same holds there.
                  {"poincare_hopf", closed && s.crease_edges == 0 ? json(s.cone_index_sum_quarters == 4 * s.euler_characteristic) : json(nullptr)},
                  {"crease_edges", s.crease_edges},
                  {"cut_edges", s.cut_edges},
                  {"rotation_seams", s.rotation_seams},
                  {"defect_edges", s.defect_edges},
                  {"defects", defects},
                  {"max_transition_error", s.max_transition_error},
                  {"flipped_faces", s.flipped_faces},
                  {"degenerate_faces", s.degenerate_faces},
                  {"tile_width_median", s.tile_width_median},
                  {"scale_within_20", s.scale_within_20},
                  {"anisotropy_95", s.anisotropy_95},
                  {"warnings", t.warnings}});
  return out;
}

void print_tiling(const MeshTiling& mt, const tiling::TilingOptions& o, bool closed) {
  std::cout << "  tiling auto (tile " << o.tile_size << " m, symmetry " << o.symmetry << ", align " << tiling::alignment_name(o.align)
            << ", hard edges " << tiling::hard_edges_name(o.hard_edges);
  const int levels = mt.result ? mt.result->options.refine : o.refine;
  if (o.refine == tiling::kRefineAuto) std::cout << ", refine auto";
  if (levels > 0) std::cout << ", refined " << levels << (levels == 1 ? " level: " : " levels: ") << (mt.result ? mt.result->stats.faces : 0) << " triangles";
  std::cout << ")";
  if (!mt.result) {
    std::cout << ": refused\n    " << mt.error << "\n";
    return;
  }
  const auto& t = *mt.result;
  const auto& s = t.stats;
  std::cout << ": " << std::fixed << std::setprecision(3) << s.seconds << " s" << std::defaultfloat << std::setprecision(6) << "\n"
            << "    cones: " << t.cones.size() << ", index sum " << index_fraction(s.cone_index_sum_quarters) << ", Euler characteristic "
            << s.euler_characteristic;
  if (closed && s.crease_edges > 0)
    std::cout << " (hard edges cut: the field's surface is open there, Poincare-Hopf not checked)";
  else if (closed)
    std::cout << (s.cone_index_sum_quarters == 4 * s.euler_characteristic ? " (Poincare-Hopf holds)" : " (Poincare-Hopf FAILS)");
  else
    std::cout << " (open surface: Poincare-Hopf not checked)";
  std::cout << "\n";
  if (s.cones_merged_within > 0)
    std::cout << "    the field's " << s.field_cones << " cones folded the coordinates; merged within " << s.cones_merged_within
              << " tiles" << (s.cones_merged_everywhere ? "" : " near the folds") << " (tiling.cone_merge, docs/TILING.md)\n";
  // Every cone on screen would drown the report on a noisy mesh; --json lists them all.
  const std::size_t shown = std::min<std::size_t>(t.cones.size(), 24);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& c = t.cones[i];
    std::cout << "      " << std::setw(5) << index_fraction(c.index_quarters) << " at vertex " << c.vertex << " (" << c.position.x << ", "
              << c.position.y << ", " << c.position.z << ")\n";
  }
  if (shown < t.cones.size()) std::cout << "      ... and " << t.cones.size() - shown << " more (--json lists them all)\n";
  std::cout << "    cut edges " << s.cut_edges << " (" << s.rotation_seams << " rotation seams), defect edges " << s.defect_edges
            << ", max transition error " << s.max_transition_error << " tiles\n";
  if (s.crease_edges > 0) std::cout << "    hard edges cut " << s.crease_edges << " (the pattern starts again there)\n";
  std::cout
            << "    flipped faces " << s.flipped_faces << ", degenerate faces " << s.degenerate_faces << "\n"
            << "    tile width median " << s.tile_width_median << " m, " << std::fixed << std::setprecision(1) << 100 * s.scale_within_20
            << std::defaultfloat << std::setprecision(6) << "% of the area within 20% of " << o.tile_size << " m; anisotropy p95 "
            << s.anisotropy_95 << "\n";
  for (std::size_t l = 0; l < t.refine_measured.size(); ++l) {
    const tiling::TilingStats& m = t.refine_measured[l];
    std::cout << (l == 0 ? "    refine auto measured: " : "                          ") << l << (l == 1 ? " level,  " : " levels, ")
              << m.faces << " triangles, " << std::fixed << std::setprecision(1) << 100 * m.scale_within_20 << "% within 20%, p95 "
              << std::setprecision(3) << m.anisotropy_95 << ", " << m.flipped_faces + m.degenerate_faces << " folded, " << m.seconds
              << " s" << std::defaultfloat << std::setprecision(6) << (int(l) == t.options.refine ? " (kept)" : "") << "\n";
  }
  for (const auto& w : t.warnings) std::cout << "    warning: " << w << "\n";
}

// Every mesh of the model, in world space, as one mesh with its tile coordinates in uvs.
geometry::TriangleMesh merged_tiled_mesh(const scene::Scene& s, const std::vector<MeshTiling>& tilings, const std::string& name) {
  geometry::TriangleMesh out;
  out.name = name;
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    // repeat 1: uvs = (t.x, -t.y), one UV unit per tile (tiling::apply); a material with
    // repeat = 1 then draws exactly the engine's tiles.
    const geometry::TriangleMesh m = tiling::apply(tilings[i].mesh, *tilings[i].result, 1.0);
    const auto base = std::uint32_t(out.positions.size());
    out.positions.insert(out.positions.end(), m.positions.begin(), m.positions.end());
    out.normals.insert(out.normals.end(), m.normals.begin(), m.normals.end());
    out.tangents.insert(out.tangents.end(), m.tangents.begin(), m.tangents.end());
    out.uvs.insert(out.uvs.end(), m.uvs.begin(), m.uvs.end());
    for (std::uint32_t v : m.indices) out.indices.push_back(base + v);
  }
  // apply() fills every attribute per vertex; should one ever come back partial, the merged
  // arrays would not line up and write_glb would write a broken file.
  MESOTILE_ASSERT(out.normals.size() == out.positions.size() && out.uvs.size() == out.positions.size() &&
                      out.tangents.size() == out.positions.size(),
                  "tiling::apply returned a mesh without per-vertex normals, uvs or tangents");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-inspect: topology, UVs and curvature of the meshes of a glTF file, and (--tiling auto) the engine's own tile coordinates"};
  std::string file, tiling_mode, tile_size, symmetry, align, hard_edges, cone_merge, refine, write;
  bool as_json = false;
  app.add_option("FILE", file, "a .gltf or .glb file")->required();
  app.add_flag("--json", as_json, "print JSON");
  app.add_option("--tiling", tiling_mode, "auto: also build and measure the engine's tile coordinates (docs/TILING.md); uv: the file's UVs only (default)");
  app.add_option("--tile-size", tile_size, "with --tiling auto: the world width of one tile, metres (default 0.1)");
  app.add_option("--symmetry", symmetry, "with --tiling auto: the tile's rotational symmetry, 1, 2 or 4 (default 4)");
  app.add_option("--align", align, "with --tiling auto: what the tile directions follow: smooth, curvature or up (default smooth)");
  app.add_option("--hard-edges", hard_edges,
                 "with --tiling auto: at the model's hard edges the pattern starts again (cut) or runs on (continue); auto (default): cut for symmetry 1 and 2");
  app.add_option("--cone-merge", cone_merge,
                 "with --tiling auto: where the coordinates fold, merge the field's cones within up to this many tiles (default 0.7; 0: never)");
  app.add_option("--refine", refine,
                 "with --tiling auto: levels of midpoint subdivision of each mesh before its tile coordinates are made: auto (the "
                 "default, chosen by measuring the tiling, as a material's tiling.refine) or 0 to 3 (for coarse models, "
                 "docs/TILING.md \"Coarse models\"; --write writes the subdivided mesh)");
  app.add_option("--write", write, "with --tiling auto: write every mesh, merged into one in world space, with the tile coordinates as TEXCOORD_0 (.glb)");
  CLI11_PARSE(app, argc, argv);
  try {
    const TilingRequest request = parse_tiling_request(tiling_mode, tile_size, symmetry, align, hard_edges, cone_merge, refine, write);
    scene::GltfOptions options;
    options.load_images = false;
    const scene::Scene s = scene::load_gltf(file, options);
    std::vector<MeshTiling> tilings(s.meshes.size());
    bool tiling_failed = false;
    json report = {{"file", file}, {"meshes", json::array()}};
    for (std::size_t i = 0; i < s.meshes.size(); ++i) {
      const auto& m = s.meshes[i];
      const auto& r = m.surface;
      const auto& t = r.topology;
      if (request.enabled) {
        // One mesh refused (non-manifold, empty) is reported and the others still measured;
        // the exit status says so, and --write writes nothing.
        try {
          tiling::RefinedTiling refined = tiling::parametrize_refined(m.mesh, request.options, file + ": " + m.element, nullptr);
          tilings[i].mesh = std::move(refined.mesh);
          tilings[i].result = std::move(refined.tiling);
        } catch (const Error& e) {
          tilings[i].error = e.what();
          tiling_failed = true;
        }
      }
      if (as_json) {
        json mesh = {{"name", m.name},
                     {"element", m.element},
                     {"vertices", m.mesh.vertex_count()},
                     {"welded_vertices", t.vertices},
                     {"triangles", m.mesh.triangle_count()},
                     {"closed", t.closed()},
                     {"manifold", t.manifold()},
                     {"genus", t.genus},
                     {"components", t.components},
                     {"boundary_edges", t.boundary_edges},
                     {"has_uvs", r.has_uvs},
                     {"uv_charts", r.uv_charts},
                     {"uv_seam_edges", r.uv_seam_edges},
                     {"anisotropy", range_json(r.anisotropy)},
                     {"tile_scale", range_json(r.tile_scale)},
                     {"k1", range_json(r.k1)},
                     {"k2", range_json(r.k2)},
                     {"tangents_generated", r.tangents_generated},
                     {"flat_normals_generated", m.flat_normals_generated}};
        if (request.enabled) {
          mesh["tiling"] = tiling_json(tilings[i], request.options, t.closed());
          mesh["tiling"]["median_edge_tiles"] = tiling::median_edge_tiles(m.mesh, request.options);
        }
        report["meshes"].push_back(std::move(mesh));
      } else {
        std::cout << m.name << " (" << m.element << ")\n"
                  << "  " << m.mesh.vertex_count() << " vertices (" << t.vertices << " welded), " << m.mesh.triangle_count()
                  << " triangles\n  " << t.summary() << "\n";
        if (r.has_uvs)
          std::cout << "  UVs: " << r.uv_charts << " charts, " << r.uv_seam_edges << " seam edges; tile scale "
                    << r.tile_scale.min << ".." << r.tile_scale.max << " m/UV (median " << r.tile_scale.median
                    << "); anisotropy median " << r.anisotropy.median << ", max " << r.anisotropy.max << " ("
                    << r.anisotropic_vertices << " vertices above 1.5)\n";
        else
          std::cout << (request.enabled ? "  no UVs (not needed with --tiling auto)\n" : "  no UVs: a VDM material cannot be bound (try --tiling auto)\n");
        std::cout << "  curvature k1 " << r.k1.min << ".." << r.k1.max << " (median " << r.k1.median << "), k2 " << r.k2.min
                  << ".." << r.k2.max << " (median " << r.k2.median << ") 1/m\n"
                  << "  tangents " << (r.tangents_generated ? "generated" : "from the file")
                  << (m.flat_normals_generated ? "; flat normals generated (file had none)" : "") << "\n";
        if (request.enabled) {
          print_tiling(tilings[i], request.options, t.closed());
          // About 1: triangles a tile wide, where --refine (tiling.refine) gives the coordinates room.
          std::cout << "    the model's median edge " << tiling::median_edge_tiles(m.mesh, request.options) << " tiles\n";
        }
      }
    }
    std::string written;
    if (!request.write.empty() && !tiling_failed) {
      if (s.meshes.empty())
        throw Error(ErrorId::CommandLine, file, "--write: the file has no triangle meshes to write", "a glTF with at least one triangle mesh");
      const std::string name = s.meshes.size() == 1 ? s.meshes[0].name : std::filesystem::path(file).stem().string();
      const geometry::TriangleMesh merged = merged_tiled_mesh(s, tilings, name);
      scene::GlbWriteOptions wo;
      wo.generator = "mesotile-inspect --tiling auto";
      // The coordinates were made for tiling: a loader keeps them (with the material's repeat)
      // instead of building its own again.
      wo.tiling_hint = tiling::TilingMode::Uv;
      scene::write_glb(request.write, merged, wo);
      written = request.write;
      if (!as_json)
        std::cout << "wrote " << written << ": " << s.meshes.size() << (s.meshes.size() == 1 ? " mesh" : " meshes merged into one")
                  << " (world space), " << merged.vertex_count() << " vertices, " << merged.triangle_count()
                  << " triangles; TEXCOORD_0 = tile coordinates (t.x, -t.y), use repeat = 1\n";
    }
    if (as_json) {
      if (!written.empty()) report["written"] = written;
      // replace: a mesh name or message that is not UTF-8 still gives valid JSON.
      std::cout << report.dump(1, ' ', false, json::error_handler_t::replace) << '\n';
    }
    if (tiling_failed) {
      std::cerr << "mesotile-inspect: the tiling of at least one mesh was refused (see its report)"
                << (request.write.empty() ? "" : "; nothing written") << "\n";
      return 1;
    }
  } catch (const Error& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
  return 0;
}
