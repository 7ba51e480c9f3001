// mesotile-inspect --tiling auto as a user runs it: bad option values are command-line errors
// naming the option (and write nothing), a mesh without UVs gets tile coordinates, the --json
// report holds what the text report says (cones against the Euler characteristic), and without
// --tiling the report is what it was.
#include "program.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/procedural.h>
#include <mesotile/scene/gltf.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>

using namespace mesotile;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return test::scratch_dir("inspect_tiling", name); }

// A closed genus-0 mesh with no UVs and no tangents (as Box.glb): only --tiling auto can tile it.
fs::path sphere_without_uvs(const fs::path& dir) {
  geometry::TriangleMesh m = geometry::make_uv_sphere(0.4f, 32, 16);
  m.uvs.clear();
  m.tangents.clear();
  m.name = "bare_sphere";
  const auto path = dir / "bare_sphere.glb";
  scene::write_glb(path, m, "inspect_tiling_test");
  return path;
}

}  // namespace

TEST(InspectTiling, BadValuesAreCommandLineErrorsNamingTheOption) {
  const auto dir = scratch("bad_values");
  const auto in = test::sh_quote((paths::asset_dir() / "meshes/torus.glb").string());
  const auto out = dir / "never.glb";
  const std::string write = " --write " + test::sh_quote(out.string());
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {Case{"--tiling auto --symmetry 3" + write, "--symmetry '3' (expected: 1, 2 or 4"},
                        Case{"--tiling auto --tile-size 0" + write, "--tile-size '0' (expected: a tile width in metres > 0"},
                        Case{"--tiling auto --tile-size -0.5" + write, "--tile-size '-0.5'"},
                        Case{"--tiling auto --tile-size 10cm" + write, "--tile-size '10cm'"},
                        Case{"--tiling auto --align sideways" + write, "--align 'sideways' (expected: smooth, curvature or up)"},
                        Case{"--tiling auto --hard-edges sharp" + write, "--hard-edges 'sharp' (expected: auto, cut or continue)"},
                        Case{"--hard-edges cut" + write, "--hard-edges without --tiling auto"},
                        Case{"--tiling auto --cone-merge 3" + write, "--cone-merge '3' (expected: tiles in [0, 2]"},
                        Case{"--cone-merge 0" + write, "--cone-merge without --tiling auto"},
                        Case{"--tiling auto --refine 4" + write, "--refine '4' (expected: auto (the default: the level chosen by measuring the tiling) or 0 to 3 levels"},
                        Case{"--tiling auto --refine one" + write, "--refine 'one'"},
                        Case{"--refine 1" + write, "--refine without --tiling auto"},
                        Case{"--tiling sometimes", "--tiling 'sometimes' (expected: auto"},
                        Case{"--tiling auto --write " + test::sh_quote((dir / "x.gltf").string()), "(expected: a .glb path"},
                        Case{"--symmetry 2" + write, "--symmetry without --tiling auto"},
                        Case{"--write " + test::sh_quote(out.string()), "--write without --tiling auto"}}) {
    SCOPED_TRACE(c.args);
    const auto r = test::inspect(in + " " + c.args);
    EXPECT_EQ(r.status, 1) << r.both();
    EXPECT_NE(r.err.find("error[command-line]: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << "refused before anything is read or printed:\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(out)) << "nothing written after a bad option";
  EXPECT_FALSE(fs::exists(dir / "x.gltf"));
}

TEST(InspectTiling, MeshWithoutUvsGetsTileCoordinatesAndTheJsonHoldsTheReport) {
  const auto dir = scratch("no_uvs");
  const auto in = sphere_without_uvs(dir);
  const auto r = test::inspect(test::sh_quote(in.string()) + " --tiling auto --json");
  ASSERT_EQ(r.status, 0) << r.both();
  const auto report = nlohmann::json::parse(r.out);
  ASSERT_EQ(report.at("meshes").size(), 1u);
  const auto& mesh = report["meshes"][0];
  // The shape before --tiling is kept: every key a script read before is still there.
  for (const char* key : {"name", "element", "vertices", "welded_vertices", "triangles", "closed", "manifold", "genus", "components",
                          "boundary_edges", "has_uvs", "uv_charts", "uv_seam_edges", "anisotropy", "tile_scale", "k1", "k2",
                          "tangents_generated", "flat_normals_generated"})
    EXPECT_TRUE(mesh.contains(key)) << key;
  EXPECT_FALSE(mesh.at("has_uvs").get<bool>());
  const auto& t = mesh.at("tiling");
  EXPECT_EQ(t.at("mode"), "auto");
  EXPECT_DOUBLE_EQ(t.at("tile_size").get<double>(), 0.1) << "inspect's default tile size";
  EXPECT_EQ(t.at("symmetry").get<int>(), 4);
  EXPECT_EQ(t.at("align"), "smooth");
  EXPECT_EQ(t.at("refine"), "auto") << "as a material's default";
  // The level made, and what each level measured: the kept one is the report's.
  const int levels = t.at("refine_levels").get<int>();
  ASSERT_GT(int(t.at("refine_measured").size()), levels);
  EXPECT_EQ(t.at("refine_measured")[std::size_t(levels)].at("triangles"), t.at("faces"));
  EXPECT_EQ(t.at("refine_measured")[std::size_t(levels)].at("anisotropy_95"), t.at("anisotropy_95"));
  EXPECT_EQ(t.at("refine_measured")[0].at("triangles"), mesh.at("triangles"));
  EXPECT_GT(t.at("median_edge_tiles").get<double>(), 0.0);
  EXPECT_EQ(t.at("faces").get<std::size_t>(), mesh.at("triangles").get<std::size_t>() << (2 * levels));
  EXPECT_EQ(t.at("cone_count").get<std::size_t>(), t.at("cones").size());
  // The sphere does not fold, so its cones are the field's own (docs/TILING.md, "Cones a fraction of a tile apart").
  EXPECT_TRUE(t.at("cones_merged_within").is_null());
  EXPECT_EQ(t.at("field_cone_count"), t.at("cone_count"));
  EXPECT_FALSE(t.at("cones_merged_everywhere").get<bool>());
  int quarters = 0;
  for (const auto& c : t.at("cones")) {
    quarters += c.at("index_quarters").get<int>();
    EXPECT_EQ(c.at("position").size(), 3u);
    const int q = c.at("index_quarters").get<int>();
    EXPECT_EQ(c.at("index").get<std::string>(), q == 1 ? "+1/4" : q == -1 ? "-1/4" : q == 2 ? "+1/2" : q == -2 ? "-1/2" : c.at("index").get<std::string>());
  }
  EXPECT_EQ(quarters, t.at("cone_index_sum_quarters").get<int>());
  EXPECT_EQ(t.at("euler_characteristic").get<int>(), 2);
  EXPECT_EQ(t.at("cone_index_sum_quarters").get<int>(), 8) << "Poincare-Hopf: the indices add up to chi = 2";
  EXPECT_TRUE(t.at("poincare_hopf").get<bool>());
  EXPECT_EQ(t.at("defect_edges").get<std::size_t>(), t.at("defects").size());
  for (const char* key : {"cut_edges", "rotation_seams", "max_transition_error", "flipped_faces", "degenerate_faces", "tile_width_median",
                          "scale_within_20", "anisotropy_95", "warnings", "seconds", "faces", "edges"})
    EXPECT_TRUE(t.contains(key)) << key;
  EXPECT_NEAR(t.at("tile_width_median").get<double>(), 0.1, 0.03);

  // The text report says the same, in words.
  const auto text = test::inspect(test::sh_quote(in.string()) + " --tiling auto --symmetry 2");
  ASSERT_EQ(text.status, 0) << text.both();
  EXPECT_NE(text.out.find("tiling auto (tile 0.1 m, symmetry 2, align smooth, hard edges auto, refine auto"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("refine auto measured: 0 levels, "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("(Poincare-Hopf holds)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("no UVs (not needed with --tiling auto)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("the model's median edge "), std::string::npos) << text.out;

  // --refine: the coordinates are made on the subdivided mesh, four times the triangles a level.
  const auto refined = test::inspect(test::sh_quote(in.string()) + " --tiling auto --refine 1 --json");
  ASSERT_EQ(refined.status, 0) << refined.both();
  const auto refined_report = nlohmann::json::parse(refined.out);
  const auto& rm = refined_report.at("meshes").at(0);
  EXPECT_EQ(rm.at("tiling").at("refine").get<int>(), 1);
  EXPECT_EQ(rm.at("tiling").at("refine_levels").get<int>(), 1);
  EXPECT_FALSE(rm.at("tiling").contains("refine_measured")) << "a level given by number is not a choice";
  // --refine auto, said: the default's report.
  const auto said = test::inspect(test::sh_quote(in.string()) + " --tiling auto --refine auto --json");
  ASSERT_EQ(said.status, 0) << said.both();
  const auto said_report = nlohmann::json::parse(said.out);
  const auto& st = said_report.at("meshes").at(0).at("tiling");
  EXPECT_EQ(st.at("refine"), "auto");
  EXPECT_EQ(st.at("refine_levels"), t.at("refine_levels"));
  EXPECT_EQ(st.at("refine_measured").size(), t.at("refine_measured").size());
  EXPECT_EQ(rm.at("tiling").at("faces").get<std::size_t>(), 4 * rm.at("triangles").get<std::size_t>());
  EXPECT_EQ(rm.at("tiling").at("defect_edges").get<std::size_t>(), 0u);
}

TEST(InspectTiling, WithoutTilingTheReportIsAsBefore) {
  const auto in = test::sh_quote((paths::asset_dir() / "meshes/torus.glb").string());
  const auto r = test::inspect(in + " --json");
  ASSERT_EQ(r.status, 0) << r.both();
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_FALSE(report["meshes"][0].contains("tiling"));
  EXPECT_FALSE(report.contains("written"));
  const auto text = test::inspect(in);
  EXPECT_EQ(text.out.find("tiling auto"), std::string::npos) << text.out;
  EXPECT_EQ(test::inspect(in + " --tiling uv").out, text.out) << "--tiling uv is the plain report";
}

TEST(InspectTiling, RefusedMeshIsReportedAndNothingIsWritten) {
  // Three triangles on one edge (a "book"): the tiling refuses non-manifold edges (mesh-invalid,
  // naming the edge); inspect reports it in the mesh's tiling object, exits 1 and writes nothing.
  const auto dir = scratch("refused");
  const auto in = dir / "book.gltf";
  std::ofstream(in) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                    << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"buffers":[{"byteLength":96,)"
                    << R"("uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAgL8AAAAAAAAAAAAAAAAAAIA/)"
                    << R"(AAAAAAEAAAACAAAAAQAAAAAAAAADAAAAAAAAAAEAAAAEAAAA"}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":60},)"
                    << R"({"buffer":0,"byteOffset":60,"byteLength":36}],"accessors":[{"bufferView":0,"componentType":5126,"count":5,)"
                    << R"("type":"VEC3","min":[0,-1,0],"max":[1,1,1]},{"bufferView":1,"componentType":5125,"count":9,"type":"SCALAR"}]})";
  const auto out = dir / "never.glb";
  const auto r = test::inspect(test::sh_quote(in.string()) + " --tiling auto --json --write " + test::sh_quote(out.string()));
  EXPECT_EQ(r.status, 1) << r.both();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_FALSE(report.contains("written"));
  const std::string error = report.at("meshes").at(0).at("tiling").at("error");
  EXPECT_NE(error.find("error[mesh-invalid]"), std::string::npos) << error;
  EXPECT_NE(error.find("non-manifold"), std::string::npos) << error;
}
