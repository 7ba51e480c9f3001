#include <mesotile/core/error.h>
#include <mesotile/render/surface_renderer.h>

#include <common/bindings.h>
#include <epoxy/gl.h>

namespace mesotile::render {
namespace {

std::unique_ptr<ShaderProgram> surface_program(const char* name, const char* fragment) {
  return std::make_unique<ShaderProgram>(
      ShaderProgramDesc{name, {{ShaderStage::Vertex, "surface/surface.vert"}, {ShaderStage::Fragment, fragment}}, {}});
}

Texture constant_texture(TextureFormat format, glm::vec4 value) {
  TextureDesc desc;
  desc.format = format;
  desc.width = desc.height = 1;
  return Texture(desc, &value.x, 4);
}

}  // namespace

const char* surface_mode_name(SurfaceMode mode) {
  switch (mode) {
    case SurfaceMode::Normal: return "normal";
    case SurfaceMode::Pom: return "pom";
  }
  return "?";
}

std::optional<SurfaceMode> parse_surface_mode(std::string_view name) {
  if (name == "normal") return SurfaceMode::Normal;
  if (name == "pom") return SurfaceMode::Pom;
  return std::nullopt;
}

SurfaceRenderer::SurfaceRenderer()
    : normal_(surface_program("surface/normal", "surface/normal.frag")),
      pom_(surface_program("surface/pom", "surface/pom.frag")),
      frame_ubo_(sizeof(FrameUniforms), MT_UBO_FRAME),
      object_ubo_(sizeof(ObjectUniforms), MT_UBO_OBJECT),
      surface_ubo_(sizeof(SurfaceUniforms), MT_UBO_SURFACE),
      white_(constant_texture(TextureFormat::RGBA8, glm::vec4(1.0f))),
      flat_normal_(constant_texture(TextureFormat::RGBA8, glm::vec4(0.5f, 0.5f, 1.0f, 1.0f))),
      top_height_(constant_texture(TextureFormat::R8, glm::vec4(1.0f))) {}

ShaderProgram& SurfaceRenderer::program(SurfaceMode mode) { return mode == SurfaceMode::Pom ? *pom_ : *normal_; }

bool SurfaceRenderer::reload_shaders() {
  const bool a = normal_->reload();
  const bool b = pom_->reload();
  return a && b;
}

void SurfaceRenderer::begin_frame(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height) {
  frame_ubo_.update(make_frame_uniforms(camera, light, width, height));
}

void SurfaceRenderer::draw(const GpuMesh& mesh, const glm::mat4& model, const SurfaceMaps& maps, const SurfaceParams& p,
                           SurfaceMode mode, DebugView debug) {
  ObjectUniforms object{};
  object.model = model;
  object.normal_matrix = glm::mat4(glm::transpose(glm::inverse(glm::mat3(model))));
  object.albedo = glm::vec4(1.0f);
  object_ubo_.update(object);
  SurfaceUniforms surface{};
  surface.geometry = {p.depth, p.repeat, p.tile_aspect, float(p.pom_steps)};
  surface.shading = {p.ambient, p.specular, p.shininess, p.metallic_roughness ? 1.0f : 0.0f};
  surface.pbr = {p.metallic, p.roughness, p.normal_scale, float(p.self_shadows)};
  surface.albedo = glm::vec4(p.albedo_factor, 1.0f);
  surface.debug = {debug == DebugView::TileCoordinates ? 1.0f : 0.0f, p.shadow_bias, 0.0f, 0.0f};
  surface_ubo_.update(surface);
  (maps.albedo ? *maps.albedo : white_).bind(MT_TEX_ALBEDO);
  (maps.normal ? *maps.normal : flat_normal_).bind(MT_TEX_NORMAL);
  (maps.height ? *maps.height : top_height_).bind(MT_TEX_HEIGHT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  program(mode).use();
  mesh.draw();
}

}  // namespace mesotile::render
