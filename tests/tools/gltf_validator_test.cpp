// The Khronos glTF-Validator over every glTF file the engine writes: the generated meshes as
// mesotile-assets writes them (and as committed in assets/meshes/), and what
// `mesotile-inspect --tiling auto --write` writes for every generated mesh, for a model of
// several meshes (merged into one), for Box.glb (no UVs) and Spot (when ../shared/assets exists).
//
// Policy (scripts/gltf-validate.js --fail-on warning): any error or warning fails. Infos and hints
// are printed, not failed; the engine's files have two infos, both because a mesotile .glb carries
// no glTF material (the VDM material is bound by the engine, by name): UNUSED_MESH_TANGENT
// (tangents without a normal texture) and UNUSED_OBJECT on TEXCOORD_0 (no texture reads it).
// Both attributes are the point of the file, so neither is a defect.
//
// Each written tiling is also loaded back: TEXCOORD_0 = (t.x, -t.y) must measure as the tiling
// inspect reported (same cut edges, rotation seams, defects and flips), so the file holds the
// seamless coordinates and not some other UVs.
#include "program.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/scene/gltf.h>
#include <mesotile/tiling/tiling.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <tuple>

using namespace mesotile;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return test::scratch_dir("gltf_validator", name); }

std::vector<fs::path> glb_files(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".glb") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Validates `files`, fails the test on any error or warning, and checks that the validator
// really reported on every file (a report cut short must not pass).
void expect_valid(const std::vector<fs::path>& files) {
  ASSERT_FALSE(files.empty());
  const auto r = test::validate_gltf(files);
  std::cout << r.out;  // the validator's report, infos included, in the test log
  ASSERT_NE(r.status, 2) << "the glTF-Validator did not run (install it: scripts/deps.sh)\n" << r.both();
  EXPECT_EQ(r.status, 0) << "glTF-Validator errors or warnings:\n" << r.both();
  const std::regex clean(": 0 errors, 0 warnings, ");
  const auto lines = std::distance(std::sregex_iterator(r.out.begin(), r.out.end(), clean), std::sregex_iterator());
  EXPECT_EQ(std::size_t(lines), files.size()) << r.out;
}

// The tiling inspect reported for mesh `i` of its --json output.
const nlohmann::json& tiling_of(const nlohmann::json& report, std::size_t i) { return report.at("meshes").at(i).at("tiling"); }

// `mesotile-inspect IN --tiling auto ARGS --json --write OUT`: runs it, parses its report, checks
// it wrote OUT, and returns the report.
nlohmann::json inspect_write(const fs::path& in, const fs::path& out, const std::string& args = "") {
  const auto r = test::inspect(test::sh_quote(in.string()) + " --tiling auto " + args + " --json --write " + test::sh_quote(out.string()));
  EXPECT_EQ(r.status, 0) << r.both();
  EXPECT_TRUE(fs::exists(out)) << r.both();
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "mesotile-inspect --json is not JSON: " << e.what() << "\n" << r.out;
    return {};
  }
  EXPECT_EQ(report.value("written", ""), out.string());
  return report;
}

// Loads a written file back and measures its TEXCOORD_0 as tile coordinates (t = (u, -v)).
void expect_written_tiling_matches(const fs::path& out, const nlohmann::json& report, const tiling::TilingOptions& options) {
  scene::GltfOptions go;
  go.surface.warn = false;
  const scene::Scene s = scene::load_gltf(out, go);
  ASSERT_EQ(s.meshes.size(), 1u) << "one mesh per written file";
  const auto& m = s.meshes[0];
  ASSERT_TRUE(m.surface.has_uvs);
  ASSERT_TRUE(m.tiling_hint.has_value());
  EXPECT_EQ(*m.tiling_hint, tiling::TilingMode::Uv) << "written coordinates are for tiling: loaders keep them";
  std::size_t triangles = 0;
  // The model's triangles, four times over for every level of --refine (written subdivided).
  for (const auto& mesh : report.at("meshes"))
    triangles += mesh.at("triangles").get<std::size_t>() << (2 * mesh.at("tiling").value("refine_levels", 0));
  EXPECT_EQ(m.mesh.triangle_count(), triangles);
  if (report.at("meshes").size() != 1) return;  // measure() compares with one mesh's report
  std::vector<glm::vec2> corners(m.mesh.indices.size());
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const glm::vec2 uv = m.mesh.uvs[m.mesh.indices[c]];
    corners[c] = glm::vec2(uv.x, -uv.y);
  }
  const tiling::TilingStats measured = tiling::measure(m.mesh, corners, options);
  const auto& t = tiling_of(report, 0);
  EXPECT_EQ(measured.defect_edges, t.at("defect_edges").get<std::size_t>());
  EXPECT_EQ(measured.cut_edges, t.at("cut_edges").get<std::size_t>());
  EXPECT_EQ(measured.rotation_seams, t.at("rotation_seams").get<std::size_t>());
  EXPECT_EQ(measured.flipped_faces, t.at("flipped_faces").get<std::size_t>());
  EXPECT_NEAR(measured.tile_width_median, t.at("tile_width_median").get<double>(), 1e-4 * options.tile_size);
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = std::uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) | (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

// A .gltf of two meshes on two nodes (the second moved 3 m along x), positions and indices only,
// in one data-URI buffer: the input a --write of several meshes merges.
void write_two_mesh_gltf(const fs::path& path) {
  const geometry::TriangleMesh meshes[2] = {geometry::make_uv_sphere(0.5f, 24, 12), geometry::make_torus(0.6f, 0.2f, 32, 12, 1, 1)};
  std::vector<std::uint8_t> bin;
  std::ostringstream views, accessors, json_meshes;
  int view = 0;
  auto add = [&](const void* data, std::size_t bytes, int target) {
    views << (view ? "," : "") << "{\"buffer\":0,\"byteOffset\":" << bin.size() << ",\"byteLength\":" << bytes << ",\"target\":" << target << "}";
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    return view++;
  };
  for (int i = 0; i < 2; ++i) {
    const auto& m = meshes[i];
    const auto b = m.bounds();
    const int pv = add(m.positions.data(), m.positions.size() * 12, 34962);
    const int iv = add(m.indices.data(), m.indices.size() * 4, 34963);
    accessors << (i ? "," : "") << "{\"bufferView\":" << pv << ",\"componentType\":5126,\"count\":" << m.positions.size()
              << ",\"type\":\"VEC3\",\"min\":[" << b.min.x << "," << b.min.y << "," << b.min.z << "],\"max\":[" << b.max.x << ","
              << b.max.y << "," << b.max.z << "]},{\"bufferView\":" << iv << ",\"componentType\":5125,\"count\":" << m.indices.size()
              << ",\"type\":\"SCALAR\"}";
    json_meshes << (i ? "," : "") << "{\"name\":\"part" << i << "\",\"primitives\":[{\"attributes\":{\"POSITION\":" << 2 * i
                << "},\"indices\":" << 2 * i + 1 << "}]}";
  }
  std::ofstream(path) << "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],"
                      << "\"nodes\":[{\"mesh\":0},{\"mesh\":1,\"translation\":[3,0,0]}],\"meshes\":[" << json_meshes.str()
                      << "],\"buffers\":[{\"byteLength\":" << bin.size() << ",\"uri\":\"data:application/octet-stream;base64,"
                      << base64(bin) << "\"}],\"bufferViews\":[" << views.str() << "],\"accessors\":[" << accessors.str() << "]}";
}

tiling::TilingOptions inspect_defaults() {
  tiling::TilingOptions o;
  o.tile_size = 0.1;  // mesotile-inspect's default
  return o;
}

}  // namespace

TEST(GltfValidator, IsInstalledAndFailsAKnownBadFile) {
  // Without this the other cases could pass on a validator that never looks at anything.
  const auto r = test::validate_gltf({fs::path(MESOTILE_TEST_SOURCE_DIR) / "fixtures/gltf/index_past_vertex_count.gltf"});
  ASSERT_NE(r.status, 2) << "the glTF-Validator did not run (install it: scripts/deps.sh)\n" << r.both();
  EXPECT_EQ(r.status, 1) << r.both();
  EXPECT_NE(r.out.find("ACCESSOR_INDEX_OOB"), std::string::npos) << r.out;
}

TEST(GltfValidator, GeneratedMeshesAsMesotileAssetsWritesThemAndAsCommitted) {
  const auto dir = scratch("assets");
  const auto r = test::run_program(test::sh_quote(MESOTILE_ASSETS) + " --out " + test::sh_quote(dir.string()));
  ASSERT_EQ(r.status, 0) << r.both();
  const auto written = glb_files(dir);
  EXPECT_EQ(written.size(), geometry::procedural_assets().size());
  expect_valid(written);
  expect_valid(glb_files(paths::asset_dir() / "meshes"));
}

TEST(GltfValidator, InspectTilingWriteOfEveryGeneratedMesh) {
  const auto dir = scratch("inspect_generated");
  std::vector<fs::path> outs;
  for (const auto& in : glb_files(paths::asset_dir() / "meshes")) {
    SCOPED_TRACE(in.string());
    const auto out = dir / in.filename();
    const auto report = inspect_write(in, out);
    if (report.is_null()) continue;
    expect_written_tiling_matches(out, report, inspect_defaults());
    outs.push_back(out);
  }
  expect_valid(outs);
}

TEST(GltfValidator, InspectTilingWriteWithOtherOptions) {
  // Symmetry 2 and 1 and the other alignments take other paths through the field and the
  // transitions; the file must be as valid.
  const auto dir = scratch("inspect_options");
  const auto knot = paths::asset_dir() / "meshes/torus_knot.glb";
  std::vector<fs::path> outs;
  int i = 0;
  for (const auto& [args, symmetry, align] : {std::tuple{"--symmetry 2 --align curvature --tile-size 0.075", 2, tiling::Alignment::Curvature},
                                              std::tuple{"--symmetry 1 --align up --tile-size 0.25", 1, tiling::Alignment::Up},
                                              std::tuple{"--refine 1 --tile-size 0.2", 4, tiling::Alignment::Smooth}}) {
    SCOPED_TRACE(args);
    const auto out = dir / ("knot" + std::to_string(i++) + ".glb");
    const auto report = inspect_write(knot, out, args);
    if (report.is_null()) continue;
    tiling::TilingOptions o;
    o.symmetry = symmetry;
    o.align = align;
    o.tile_size = tiling_of(report, 0).at("tile_size").get<double>();
    EXPECT_EQ(tiling_of(report, 0).at("symmetry").get<int>(), symmetry);
    expect_written_tiling_matches(out, report, o);
    outs.push_back(out);
  }
  expect_valid(outs);
}

TEST(GltfValidator, InspectTilingWriteMergesSeveralMeshesIntoOne) {
  const auto dir = scratch("inspect_merged");
  const auto in = dir / "two_meshes.gltf";
  write_two_mesh_gltf(in);
  const auto out = dir / "merged.glb";
  const auto report = inspect_write(in, out);
  ASSERT_FALSE(report.is_null());
  ASSERT_EQ(report.at("meshes").size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(tiling_of(report, i).at("defect_edges").get<int>(), 0);
  expect_written_tiling_matches(out, report, inspect_defaults());
  scene::GltfOptions go;
  go.surface.warn = false;
  const auto merged = scene::load_gltf(out, go);
  EXPECT_GT(merged.meshes.at(0).mesh.bounds().max.x, 3.5f) << "the second node's translation is baked in (world space)";
  expect_valid({out});
}

TEST(GltfValidator, InspectTilingWriteOfBoxAndSpot) {
  const auto shared = paths::shared_asset_dir();
  if (!shared) GTEST_SKIP() << "../shared/assets is not there (MESOTILE_SHARED_ASSETS)";
  const auto dir = scratch("inspect_shared");
  std::vector<fs::path> outs;
  for (const char* model : {"models/Box.glb", "models/spot/spot_triangulated.gltf"}) {
    SCOPED_TRACE(model);
    const auto in = *shared / model;
    if (!fs::exists(in)) GTEST_SKIP() << in << " is not there";
    const auto out = dir / (fs::path(model).stem().string() + ".glb");
    const auto report = inspect_write(in, out);
    if (report.is_null()) continue;
    expect_written_tiling_matches(out, report, inspect_defaults());
    outs.push_back(out);
  }
  expect_valid(outs);
}
