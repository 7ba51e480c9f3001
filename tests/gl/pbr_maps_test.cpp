// Texture maps for the PBR inputs (docs/MATERIALS.md), drawn: every mode (vdm, pom, normal,
// reference) reads them at the point it shades, which for vdm and pom is the displaced hit.
// Shown by equalities between two materials that must draw the same image, and by inequalities
// that show the map mattered. Lit from below, a surface shows its ambient term alone
// (albedo x ambient x occlusion), which makes the equalities exact up to 8-bit steps.
#include "gl_test.h"

#include <mesotile/core/paths.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/image/image.h>
#include <mesotile/material/material.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/gpu_mesh.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/tiling/tiling.h>

#include <cmath>
#include <fstream>

using namespace mesotile;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "pbr_maps" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// 32x32 maps of one tile: a height of round bumps (relief, so that vdm and pom hits move), and a
// pattern P of binary stripes (exact in 8-bit and in sRGB: 0 and 1 are their own encodings).
void write_maps(const fs::path& dir) {
  constexpr int n = 32;
  Image h(n, n, 1), stripes(n, n, 3), arm(n, n, 3), grey(n, n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      h.at(i, j, 0) = float(0.5 + 0.5 * std::sin(6.2831853 * i / n) * std::sin(6.2831853 * j / n));
      const float s = ((i / 4) % 2) ? 1.0f : 0.0f;
      for (int c = 0; c < 3; ++c) stripes.at(i, j, c) = s;
      // The stripes in one channel of a packed map, the others 0.5: only the right channel shows them.
      arm.at(i, j, 0) = 0.5f;
      arm.at(i, j, 1) = s;
      arm.at(i, j, 2) = 0.5f;
      for (int c = 0; c < 3; ++c) grey.at(i, j, c) = 0.5f;
    }
  write_png8(dir / "h.png", h);
  write_png8(dir / "stripes.png", stripes);
  write_png8(dir / "arm.png", arm);
}

const char* const kCommon =
    "[mesostructure]\nheight_map = \"h.png\"\ndepth = 0.15\n"
    "[bake]\ntexels = 16\npolar_angles = 4\nazimuths = 8\ncurvatures = 1\n"
    "[shading]\nambient = 0.8\n";  // `shading` lines of make_material() follow

std::unique_ptr<render::GpuMaterial> make_material(const fs::path& dir, const std::string& name, const std::string& textures,
                                              const std::string& shading = {}) {
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << kCommon << shading << "[textures]\n" << textures;  // shading: lines of [shading]
  return render::GpuMaterial::load(material::load_material(file), dir / "atlas");
}

geometry::TriangleMesh plane() {
  geometry::TriangleMesh mesh = test::test_plane(2.0f);
  geometry::prepare_surface(mesh, "plane");
  return mesh;
}

// One renderer for every draw (building the programs is the slow part), its plane rebound.
render::SceneRenderer& renderer() {
  static render::SceneRenderer* r = [] {
    auto* made = new render::SceneRenderer();  // lives as long as the test's GL context
    made->set_shadows(false);
    made->add({"plane", plane(), nullptr, glm::mat4(1.0f)});
    return made;
  }();
  return *r;
}

Image draw(const render::GpuMaterial& m, const char* mode, const scene::DirectionalLight& light) {
  render::SceneRenderer& r = renderer();
  r.set_material(0, &m);
  scene::Camera camera;
  camera.eye = {0.35f, 1.1f, 1.3f};  // oblique: the vdm and pom hits lie well away from the fragment's point
  camera.target = {0.0f, 0.0f, 0.0f};
  camera.near_plane = 0.05f;
  camera.far_plane = 10.0f;
  return render::capture_offscreen({96, 72, 1}, [&] { r.render(camera, light, 96, 72, *render::parse_render_mode(mode)); }).color;
}

struct Difference {
  double mean = 0, max = 0;
  int pixels = 0;
};
// Over pixels both images cover (alpha > 0.99), RGB.
Difference difference(const Image& a, const Image& b) {
  Difference d;
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (a.at(x, y, 3) < 0.99f || b.at(x, y, 3) < 0.99f) continue;
      for (int c = 0; c < 3; ++c) {
        const double e = std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c)));
        sum += e;
        d.max = std::max(d.max, e);
      }
      ++d.pixels;
    }
  d.mean = d.pixels ? sum / (3.0 * d.pixels) : 0.0;
  return d;
}

scene::DirectionalLight from_below() {
  scene::DirectionalLight light;
  light.direction = {0.0f, -1.0f, 0.0f};  // toward the light: below every point, so ambient alone
  return light;
}

}  // namespace

using PbrMapsTest = test::GLTest;

TEST_F(PbrMapsTest, OcclusionIsReadWhereTheAlbedoIsInEveryMode) {
  // ambient x occlusion(P) against ambient x albedo(P): the same image only if the occlusion map is
  // read at the point the albedo is, the displaced hit in vdm and pom. The occlusion read at the
  // fragment's own (undisplaced) point instead differs along every stripe edge.
  const fs::path dir = scratch("occlusion");
  write_maps(dir);
  const auto occluded = make_material(dir, "occluded", "base_color = [1.0, 1.0, 1.0]\nocclusion_map = \"stripes.png\"\n");
  const auto painted = make_material(dir, "painted", "base_color = [1.0, 1.0, 1.0]\nalbedo = \"stripes.png\"\n");
  const Image flat_occluded = draw(*occluded, "normal", from_below());
  for (const char* mode : {"vdm", "pom", "normal", "reference"}) {
    SCOPED_TRACE(mode);
    const Image a = draw(*occluded, mode, from_below());
    const Image b = draw(*painted, mode, from_below());
    const Difference d = difference(a, b);
    std::printf("%s: occlusion map against albedo map: mean %.5f max %.4f over %d pixels\n", mode, d.mean, d.max, d.pixels);
    ASSERT_GT(d.pixels, 2000);
    // Tolerance: 0/1 texels are exact in both formats, but the two mip chains are built apart
    // (the sRGB one in decoded values, the linear one as stored), which minified pixels show:
    // measured mean 0.0015, max 0.0068 in every mode, the undisplaced normal mode too, against
    // 0.13 for a lookup at the wrong point.
    EXPECT_LT(d.mean, 3e-3);
    EXPECT_LT(d.max, 0.02);
    if (std::string(mode) == "vdm" || std::string(mode) == "pom") {
      const Difference moved = difference(a, flat_occluded);
      std::printf("%s: against the undisplaced point's occlusion: mean %.4f\n", mode, moved.mean);
      EXPECT_GT(moved.mean, 0.02) << "the hit must move the lookup (else the equality proves nothing)";
    }
  }
}

TEST_F(PbrMapsTest, PackedMapReadsTheChannelItIsTold) {
  // arm.png holds the stripes in G, 0.5 in R and B. As occlusion through orm_channels "g--" it
  // must draw what the stripes map does; through "r--" a uniform half.
  const fs::path dir = scratch("orm");
  write_maps(dir);
  const auto from_g = make_material(dir, "from_g", "base_color = [1.0, 1.0, 1.0]\norm_map = \"arm.png\"\norm_channels = \"g--\"\n");
  const auto from_r = make_material(dir, "from_r", "base_color = [1.0, 1.0, 1.0]\norm_map = \"arm.png\"\norm_channels = \"r--\"\n");
  const auto stripes = make_material(dir, "stripes", "base_color = [1.0, 1.0, 1.0]\nocclusion_map = \"stripes.png\"\n");
  const auto half = make_material(dir, "half", "base_color = [0.5, 0.5, 0.5]\n");
  for (const char* mode : {"vdm", "pom"}) {
    SCOPED_TRACE(mode);
    EXPECT_LT(difference(draw(*from_g, mode, from_below()), draw(*stripes, mode, from_below())).mean, 1e-3);
    // 0.5 in 8 bits is 128/255: 0.2% off a half.
    EXPECT_LT(difference(draw(*from_r, mode, from_below()), draw(*half, mode, from_below())).max, 0.8 * 0.004);
  }
}

TEST_F(PbrMapsTest, RoughnessAndMetallicMapsEqualTheirScalarsAndChangeTheHighlight) {
  // A uniform map of v with factor 1 draws what the scalar v does (the metallic-roughness model);
  // a different map value draws something else.
  const fs::path dir = scratch("scalars");
  write_maps(dir);
  Image value(4, 4, 3, 0.0f);
  for (float& p : value.pixels) p = 51.0f / 255.0f;  // 0.2, exactly representable in 8 bits
  write_png8(dir / "v.png", value);
  const std::string mr = "model = \"metallic-roughness\"\n";
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(30.0f, 50.0f);
  const auto by_map = make_material(dir, "by_map", "roughness_map = \"v.png\"\nmetallic_map = \"v.png\"\n", mr);
  const auto by_scalar = make_material(dir, "by_scalar", "roughness = 0.2\nmetallic = 0.2\n", mr);
  const auto other = make_material(dir, "other", "roughness = 0.9\nmetallic = 0.2\n", mr);
  for (const char* mode : {"vdm", "normal"}) {
    SCOPED_TRACE(mode);
    const Image a = draw(*by_map, mode, light);
    const Image b = draw(*by_scalar, mode, light);
    const Image c = draw(*other, mode, light);
    const Difference same = difference(a, b), changed = difference(a, c);
    std::printf("%s: map against scalar: mean %.6f max %.5f; against roughness 0.9: mean %.4f\n", mode, same.mean, same.max,
                changed.mean);
    EXPECT_LT(same.max, 1e-3);
    EXPECT_GT(changed.mean, 0.01);
  }
}

TEST_F(PbrMapsTest, DirectXNormalMapIsTheOpenGlOneWithGreenFlipped) {
  const fs::path dir = scratch("directx");
  write_maps(dir);
  constexpr int n = 32;
  Image gl(n, n, 3), dx(n, n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // A tilt varying across the tile; 8-bit exact flips: g' = 255 - g.
      const int g = 60 + (j * 4) % 140, r = 90 + (i * 3) % 80;
      gl.at(i, j, 0) = dx.at(i, j, 0) = float(r) / 255.0f;
      gl.at(i, j, 1) = float(g) / 255.0f;
      dx.at(i, j, 1) = float(255 - g) / 255.0f;
      gl.at(i, j, 2) = dx.at(i, j, 2) = 200.0f / 255.0f;
    }
  write_png8(dir / "n_gl.png", gl);
  write_png8(dir / "n_dx.png", dx);
  scene::DirectionalLight light;
  light.direction = scene::direction_from_angles(70.0f, 40.0f);
  const auto opengl = make_material(dir, "opengl", "normal_map = \"n_gl.png\"\n");
  const auto directx = make_material(dir, "directx", "normal_map = \"n_dx.png\"\nnormal_convention = \"directx\"\n");
  const auto wrong = make_material(dir, "wrong", "normal_map = \"n_dx.png\"\n");  // DirectX read as OpenGL
  for (const char* mode : {"vdm", "normal", "pom"}) {
    SCOPED_TRACE(mode);
    const Image a = draw(*opengl, mode, light);
    const Difference same = difference(a, draw(*directx, mode, light)), flipped = difference(a, draw(*wrong, mode, light));
    std::printf("%s: directx against opengl: mean %.6f max %.5f; misread: mean %.4f\n", mode, same.mean, same.max, flipped.mean);
    // 255 - g is exact, and (255 - g) / 255 * 2 - 1 = -(g / 255 * 2 - 1) up to float rounding, but
    // the mip levels round their 8-bit averages apart (g and 255 - g round halves the same way),
    // which the 64 shininess highlight magnifies on a few minified pixels: measured mean 0.0002,
    // max 0.023, against a mean of 0.16 when the map is misread.
    EXPECT_LT(same.mean, 1e-3);
    EXPECT_LT(same.max, 0.05);
    EXPECT_GT(flipped.mean, 0.005);
  }
}

TEST(ModelUvs, EveryCornerOfTheTiledStreamKeepsItsModelUv) {
  // textures = "model" reads the model's own UVs beside the engine's tile coordinates: through
  // tiling::apply's vertex splits, each corner of the new stream keeps its source vertex's UV.
  geometry::TriangleMesh source = test::test_plane(2.0f);
  geometry::prepare_surface(source, "plane");
  tiling::TileParametrization t;
  for (std::size_t c = 0; c < source.indices.size(); ++c) t.corner_tiles.push_back(glm::vec2(float(c) + 0.25f, 0.5f * float(c % 3) + 0.25f));
  const geometry::TriangleMesh tiled = tiling::apply(source, t, 1.0);
  ASSERT_GT(tiled.vertex_count(), source.vertex_count()) << "the case needs split vertices";
  const std::vector<glm::vec2> uvs = render::carried_uvs(source, tiled);
  ASSERT_EQ(uvs.size(), tiled.vertex_count());
  for (std::size_t c = 0; c < source.indices.size(); ++c) {
    EXPECT_EQ(uvs[tiled.indices[c]], source.uvs[source.indices[c]]) << "corner " << c;
    EXPECT_NE(tiled.uvs[tiled.indices[c]], source.uvs[source.indices[c]]) << "the stream's own uvs are the tile coordinates";
  }
  EXPECT_TRUE(render::carried_uvs(geometry::TriangleMesh{}, tiled).empty()) << "a source without UVs gives none";

  // Through tiling.refine: the tiled mesh has four times the corners; each keeps the UV of the
  // refined source's corner (a midpoint's halfway between its edge's ends).
  tiling::TilingOptions o;
  o.refine = 1;
  const geometry::TriangleMesh fine = tiling::tiling_mesh(source, o);
  tiling::TileParametrization ft;
  for (std::size_t c = 0; c < fine.indices.size(); ++c) ft.corner_tiles.push_back(glm::vec2(float(c) + 0.25f, 0.25f));
  const geometry::TriangleMesh fine_tiled = tiling::apply(fine, ft, 1.0);
  const std::vector<glm::vec2> fine_uvs = render::carried_uvs(source, fine_tiled);
  ASSERT_EQ(fine_uvs.size(), fine_tiled.vertex_count());
  for (std::size_t c = 0; c < fine.indices.size(); ++c) EXPECT_EQ(fine_uvs[fine_tiled.indices[c]], fine.uvs[fine.indices[c]]) << "corner " << c;
  bool halfway = false;  // some corner is a midpoint, not a source vertex
  for (std::size_t c = 0; c < fine.indices.size(); ++c)
    if (fine.indices[c] >= source.vertex_count()) {
      halfway = true;
      break;
    }
  EXPECT_TRUE(halfway);
  geometry::TriangleMesh odd = fine_tiled;
  odd.indices.resize(odd.indices.size() - 3);
  EXPECT_TRUE(render::carried_uvs(source, odd).empty()) << "not a refinement of the source: none";
}
