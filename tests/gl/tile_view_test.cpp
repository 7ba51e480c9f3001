// The tile debug view (render::DebugView::Tile, shaders/surface/tile_view.glsl) on a plane with
// known UVs, seen from straight above, in every surface mode: the cell colours by parity, the
// ramp along tile +x, the borders at integer lines, the arrow glyph on the +x side of each cell's
// centre, and a cone marked by a red disc at its projected position only. Each pixel's tile
// coordinate comes from intersecting its ray with the (displaced, for pom and vdm) plane, so the
// checks follow the lattice rather than the screen; a second UV layout turns the lattice by 90
// degrees, and the arrow must turn with it.
#include "gl_test.h"

#include <mesotile/render/capture.h>
#include <mesotile/render/gpu_vdm_table.h>
#include <mesotile/render/scene_renderer.h>
#include <mesotile/render/surface_renderer.h>
#include <mesotile/vdm/sampling.h>
#include <mesotile/vdm/view_dependent_table.h>

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <functional>

using namespace mesotile;

namespace {

// The colours of tile_view.glsl (linear), which this test pins down.
constexpr glm::vec3 kEven{0.80f, 0.58f, 0.32f}, kOdd{0.25f, 0.42f, 0.72f};

float frac(float x) { return x - std::floor(x); }
float max3(const glm::vec3& c) { return std::max(c.r, std::max(c.g, c.b)); }

// A flat table of constant depth delta (DESIGN 3: d = delta / cos(theta), every ray hits).
vdm::ViewDependentTable flat_table(double depth, double delta) {
  vdm::ViewDependentTable t;
  t.dims = {4, 4, 32, 8, 1};
  t.depth = depth;
  t.max_polar_angle = 88.0 * M_PI / 180.0;
  t.curvature_max = 0.0;
  t.theta = vdm::polar_angle_samples(32, t.max_polar_angle);
  t.phi = vdm::azimuth_samples(8);
  t.curvature = {0.0};
  t.distance.resize(t.dims.samples());
  t.coverage.assign(t.dims.samples(), 1);
  t.theta_max.assign(t.dims.theta_max_samples(), float(M_PI / 2));
  for (int th = 0; th < 32; ++th)
    for (int p = 0; p < 8; ++p)
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) t.distance[t.index(x, y, th, p, 0)] = float(delta / std::cos(t.theta[th]));
  return t;
}

// A UV layout of the 8 m test plane: its mesh (tangents matching dP/du, glTF's B = -dP/dv) and
// the tile coordinate (repeat 1: one tile per metre) of a mesh-space point on it.
struct Layout {
  const char* name;
  geometry::TriangleMesh mesh;
  std::function<glm::vec2(glm::vec3)> tile;
};

Layout straight_layout() {  // u along +x, v along +z
  return {"straight", test::test_plane(8.0f), [](glm::vec3 p) { return glm::vec2(p.x + 4.0f, p.z + 4.0f); }};
}

Layout turned_layout() {  // the lattice turned by 90 degrees: u along +z, v along -x
  geometry::TriangleMesh mesh = test::test_plane(8.0f);
  for (auto& uv : mesh.uvs) uv = glm::vec2(uv.y, 8.0f - uv.x);
  mesh.tangents.assign(4, {0, 0, 1, 1});  // T = dP/du = +z; B = cross(+y, +z) = +x = -dP/dv
  return {"turned", mesh, [](glm::vec3 p) { return glm::vec2(p.z + 4.0f, 4.0f - p.x); }};
}

class TileViewTest : public test::GLTest {
 protected:
  static constexpr int kW = 160, kH = 120;  // from 3 m above: about 48 pixels per tile
  // The plane is drawn moved by kModel; the cone is given in mesh space and must move with it.
  const glm::mat4 kModel = glm::translate(glm::mat4(1.0f), glm::vec3(0.2f, 0.0f, -0.1f));
  const glm::vec3 kConeMesh{0.3f, 0.0f, 0.4f};  // world (0.5, 0, 0.3)
  static constexpr float kDelta = 0.05f;        // tile units (= metres) below the top, pom and vdm

  scene::Camera camera() const {
    scene::Camera c;
    c.eye = {0.03f, 3.0f, 0.02f};  // off the lattice's symmetry so no line falls on a pixel centre by design
    c.target = {0.03f, 0.0f, 0.02f};
    c.up = {0.0f, 0.0f, -1.0f};    // screen right = +x, screen up = -z
    c.near_plane = 0.5f;
    c.far_plane = 10.0f;
    return c;
  }

  Image render(render::SurfaceMode mode, const Layout& layout, std::span<const glm::vec3> cones) {
    render::SurfaceRenderer renderer;
    render::GpuMesh plane(layout.mesh);
    Image half(4, 4, 1, 0.5f);  // pom: H = 0.5 with depth 0.1 is delta = 0.05 everywhere
    const auto height = render::Texture::from_image(half, render::TextureFormat::R32F, false);
    const render::GpuViewDependentTable table(flat_table(0.1, kDelta));
    render::SurfaceParams params;
    params.depth = 0.1f;
    params.repeat = 1.0f;
    params.pom_steps = 16;
    render::SurfaceMaps maps{nullptr, nullptr, height.get(), &table};
    return render::capture_offscreen({kW, kH, 1, true}, [&] {
             glClearColor(0, 0, 0, 0);
             glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
             renderer.begin_frame(camera(), light_, kW, kH);
             renderer.draw(plane, kModel, maps, params, mode, render::DebugView::Tile,
                           render::SurfaceRenderer::Pass::Color, cones);
           })
        .color;
  }

  // Where pixel (px, py) sees the plane: the world point, the mesh-space point, the tile coordinate.
  struct Seen {
    glm::vec3 world;
    glm::vec2 tile;
  };
  Seen seen(render::SurfaceMode mode, const Layout& layout, int px, int py) const {
    const bool displaced = mode == render::SurfaceMode::Pom || mode == render::SurfaceMode::Vdm;
    const float plane_y = displaced ? -kDelta : 0.0f;
    const scene::Camera c = camera();
    const glm::vec3 dir = test::pixel_ray(c, px, py, kW, kH);
    const glm::vec3 world = c.eye + dir * ((plane_y - c.eye.y) / dir.y);
    const glm::vec3 mesh = glm::vec3(glm::inverse(kModel) * glm::vec4(world, 1.0f));
    return {world, layout.tile(mesh)};
  }

  scene::DirectionalLight light_;  // DESIGN 10 default, from 45, 45: n.l = sin 45 on the plane
};

const render::SurfaceMode kModes[] = {render::SurfaceMode::Normal, render::SurfaceMode::Pom, render::SurfaceMode::Vdm,
                                      render::SurfaceMode::Reference};

}  // namespace

TEST_F(TileViewTest, ConesBlockMatchesItsCppMirror) {
  render::SurfaceRenderer renderer;
  for (auto mode : {render::SurfaceMode::Normal, render::SurfaceMode::Pom, render::SurfaceMode::Vdm,
                    render::SurfaceMode::Reference, render::SurfaceMode::VdmCompressed}) {
    const GLuint program = renderer.program(mode).id();
    const GLuint index = glGetUniformBlockIndex(program, "Cones");
    ASSERT_NE(index, GL_INVALID_INDEX) << render::surface_mode_name(mode);
    GLint size = 0, binding = -1;
    glGetActiveUniformBlockiv(program, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
    glGetActiveUniformBlockiv(program, index, GL_UNIFORM_BLOCK_BINDING, &binding);
    EXPECT_EQ(size, GLint(sizeof(render::ConeUniforms))) << render::surface_mode_name(mode);
    EXPECT_EQ(binding, MT_UBO_CONES) << render::surface_mode_name(mode);
  }
}

TEST_F(TileViewTest, ModeNamesSelectTheViewInEverySurfaceMode) {
  const auto tile = render::parse_render_mode("tile");
  ASSERT_TRUE(tile);
  EXPECT_EQ(tile->surface, render::SurfaceMode::Vdm);
  EXPECT_EQ(tile->debug, render::DebugView::Tile);
  EXPECT_EQ(tile->name(), "tile");
  const auto pom = render::parse_render_mode("tile-pom-16");
  ASSERT_TRUE(pom);
  EXPECT_EQ(pom->surface, render::SurfaceMode::Pom);
  EXPECT_EQ(pom->pom_steps, 16);
  EXPECT_EQ(pom->debug, render::DebugView::Tile);
  EXPECT_EQ(pom->name(), "tile-pom-16");
  for (const char* name : {"tile-normal", "tile-reference", "tile-vdm-compressed"}) {
    const auto mode = render::parse_render_mode(name);
    ASSERT_TRUE(mode) << name;
    EXPECT_EQ(mode->debug, render::DebugView::Tile) << name;
    EXPECT_EQ(mode->name(), name);
  }
  const auto raw = render::parse_render_mode("tile-coordinates");  // the raw view stays
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->debug, render::DebugView::TileCoordinates);
  EXPECT_FALSE(render::parse_render_mode("tile-tile"));
  EXPECT_FALSE(render::parse_render_mode("tile-curvature"));
  EXPECT_FALSE(render::parse_render_mode("tile-"));
}

TEST_F(TileViewTest, CellsBordersArrowAndConeOnAPlane) {
  const glm::vec3 cone_world = glm::vec3(kModel * glm::vec4(kConeMesh, 1.0f));
  const float shade = 0.4f + 0.6f * std::max(glm::dot(glm::vec3(0, 1, 0), glm::normalize(light_.direction)), 0.0f);
  for (const Layout& layout : {straight_layout(), turned_layout()})
    for (auto mode : kModes) {
      SCOPED_TRACE(std::string(render::surface_mode_name(mode)) + ", " + layout.name + " layout");
      const std::vector<glm::vec3> cones{kConeMesh};
      const Image image = render(mode, layout, cones);
      auto color = [&](int px, int py) { return glm::vec3(image.at(px, py, 0), image.at(px, py, 1), image.at(px, py, 2)); };

      int cells = 0, ramps = 0, borders = 0, glyph = 0, red = 0, ring = 0;
      float glyph_x_sum = 0.0f, glyph_x_min = 1.0f, glyph_x_max = -1.0f, glyph_y_max = 0.0f;
      for (int py = 2; py < kH - 2; ++py)
        for (int px = 2; px < kW - 2; ++px) {
          ASSERT_EQ(image.at(px, py, 3), 1.0f) << "pixel " << px << "," << py << " not covered";
          const Seen s = seen(mode, layout, px, py);
          const glm::vec3 c = color(px, py);
          // Distance to the cone in the plane (the displaced plane lies kDelta below it).
          const float to_cone = glm::length(glm::vec2(s.world.x - cone_world.x, s.world.z - cone_world.z));
          const bool is_red = c.r > 0.5f && c.g < 0.2f * c.r && c.b < 0.2f * c.r;
          if (to_cone < 0.2f) {  // inside the disc of 0.25 tiles
            EXPECT_TRUE(is_red) << "pixel " << px << "," << py << " by the cone: " << c.r << " " << c.g << " " << c.b;
            ++red;
            continue;
          }
          if (to_cone > 0.265f && to_cone < 0.29f) {  // the dark ring around it (0.25 to 0.32 tiles)
            EXPECT_LT(max3(c), 0.03f) << "pixel " << px << "," << py << " on the cone's ring";
            ++ring;
            continue;
          }
          EXPECT_FALSE(is_red && to_cone > 0.4f) << "pixel " << px << "," << py << " red away from the cone";
          if (to_cone < 0.4f) continue;

          const glm::vec2 f(frac(s.tile.x), frac(s.tile.y));
          const bool odd = (int(std::floor(s.tile.x)) + int(std::floor(s.tile.y))) % 2 != 0;
          const float ramp = 0.55f + 0.45f * f.x;
          const glm::vec3 cell = (odd ? kOdd : kEven) * ramp * shade;
          // Cell colour by parity, and the ramp along tile +x, away from the glyph and borders.
          if (f.x > 0.25f && f.x < 0.75f && f.y > 0.75f && f.y < 0.9f) {
            EXPECT_NEAR(c.r, cell.r, 0.01f) << "pixel " << px << "," << py << (odd ? " odd" : " even") << " cell";
            EXPECT_NEAR(c.g, cell.g, 0.01f) << "pixel " << px << "," << py;
            EXPECT_NEAR(c.b, cell.b, 0.01f) << "pixel " << px << "," << py;
            EXPECT_TRUE(odd ? c.b > c.r : c.r > c.b) << "pixel " << px << "," << py << ": parity colours swapped";
            ++cells;
          }
          // The ramp: the same cell brighter a third of a tile further along +x.
          if (f.x > 0.25f && f.x < 0.35f && f.y > 0.75f && f.y < 0.9f) {
            int brighter = 0, seen_pixels = 0;
            for (int qy = py - 20; qy <= py + 20; ++qy)
              for (int qx = px - 20; qx <= px + 20; ++qx) {
                if (qx < 0 || qy < 0 || qx >= kW || qy >= kH) continue;
                const Seen t = seen(mode, layout, qx, qy);
                if (std::floor(t.tile.x) != std::floor(s.tile.x) || std::floor(t.tile.y) != std::floor(s.tile.y)) continue;
                const float tx = frac(t.tile.x), ty = frac(t.tile.y);
                if (tx < 0.6f || tx > 0.7f || ty < 0.75f || ty > 0.9f) continue;
                ++seen_pixels;
                brighter += max3(color(qx, qy)) > max3(c) * 1.08f;  // the ramp gives at least 1.159
              }
            if (seen_pixels > 0) {
              EXPECT_EQ(brighter, seen_pixels) << "pixel " << px << "," << py << ": no ramp toward +x";
              ++ramps;
            }
          }
          // Borders: within 0.2 pixel of an integer line (48 pixels per tile), the line colour.
          const float to_line = std::min(std::abs(f.x - std::round(f.x)), std::abs(f.y - std::round(f.y)));
          if (to_line < 0.2f / 48.0f) {
            EXPECT_LT(max3(c), 0.03f) << "pixel " << px << "," << py << " on a border line";
            EXPECT_LT(max3(c), 0.1f * max3(cell)) << "pixel " << px << "," << py;
            ++borders;
          }
          // The glyph: clearly dark pixels inside a cell, away from its borders.
          if (f.x > 0.08f && f.x < 0.92f && f.y > 0.08f && f.y < 0.92f && max3(c) < 0.5f * max3(cell)) {
            const glm::vec2 q = f - 0.5f;  // tile units from the cell's centre
            glyph_x_sum += q.x;
            glyph_x_min = std::min(glyph_x_min, q.x);
            glyph_x_max = std::max(glyph_x_max, q.x);
            glyph_y_max = std::max(glyph_y_max, std::abs(q.y));
            ++glyph;
          }
        }
      EXPECT_GT(red, 100);  // a disc of 0.2 m radius at ~48 px/m: ~300 pixels
      EXPECT_GT(ring, 30);
      EXPECT_GT(cells, 300);
      EXPECT_GT(ramps, 5);
      EXPECT_GT(borders, 20);
      ASSERT_GT(glyph, 500);  // ~117 pixels per glyph, several cells in view
      // The glyph lies on the +x side of each centre (from -0.11 to the tip at 0.38, plus a pixel
      // of anti-aliasing either side) and is long along x, short along y: it points along +x.
      EXPECT_GT(glyph_x_min, -0.11f - 1.5f / 48.0f);
      EXPECT_LT(glyph_x_max, 0.38f + 1.5f / 48.0f);
      EXPECT_GT(glyph_x_max, 0.3f);  // the head's tip is there
      EXPECT_GT(glyph_x_sum / glyph, 0.07f);  // the centroid of the glyph drawn is ~0.12
      EXPECT_LT(glyph_y_max, 0.16f + 1.5f / 48.0f);
    }
}

TEST_F(TileViewTest, NoConesNoDiscs) {
  const Image image = render(render::SurfaceMode::Normal, straight_layout(), {});
  for (int py = 0; py < kH; ++py)
    for (int px = 0; px < kW; ++px) {
      const float r = image.at(px, py, 0), g = image.at(px, py, 1), b = image.at(px, py, 2);
      ASSERT_FALSE(r > 0.5f && g < 0.2f * r && b < 0.2f * r) << "red pixel " << px << "," << py << " without cones";
    }
}
