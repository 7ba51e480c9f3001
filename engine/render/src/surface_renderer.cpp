#include <mesotile/core/error.h>
#include <mesotile/render/surface_renderer.h>

#include <common/bindings.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace mesotile::render {
namespace {

std::unique_ptr<ShaderProgram> surface_program(const char* name, const char* fragment, bool caster = false,
                                               bool compressed = false, bool table_only = false) {
  std::vector<std::string> defines;
  if (caster) defines.push_back("MT_SHADOW_PASS 1");
  if (compressed) defines.push_back("MT_VDM_COMPRESSED 1");
  if (table_only) defines.push_back("MT_VDM_TABLE_ONLY 1");
  return std::make_unique<ShaderProgram>(ShaderProgramDesc{
      name, {{ShaderStage::Vertex, "surface/surface.vert"}, {ShaderStage::Fragment, fragment}}, defines});
}

// Mode reference on a GpuReferenceMesh: the refined base tessellated on screen (reference.tesc,
// reference.tese), shaded by reference.frag or, as a shadow caster, depth only.
std::unique_ptr<ShaderProgram> reference_program(bool caster) {
  std::vector<std::string> defines;
  if (caster) defines.push_back("MT_SHADOW_PASS 1");
  return std::make_unique<ShaderProgram>(ShaderProgramDesc{
      caster ? "surface/reference, tessellated (shadow caster)" : "surface/reference, tessellated",
      {{ShaderStage::Vertex, "surface/reference.vert"},
       {ShaderStage::TessControl, "surface/reference.tesc"},
       {ShaderStage::TessEvaluation, "surface/reference.tese"},
       {ShaderStage::Fragment, caster ? "surface/depth.frag" : "surface/reference.frag"}},
      defines});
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
    case SurfaceMode::Vdm: return "vdm";
    case SurfaceMode::Reference: return "reference";
    case SurfaceMode::VdmCompressed: return "vdm-compressed";
  }
  return "?";
}

const char* debug_view_name(DebugView view) {
  switch (view) {
    case DebugView::None: return "none";
    case DebugView::TileCoordinates: return "tile-coordinates";
    case DebugView::Coverage: return "coverage";
    case DebugView::Distance: return "distance";
    case DebugView::Curvature: return "curvature";
    case DebugView::Theta: return "theta";
    case DebugView::Tile: return "tile";
  }
  return "?";
}

std::optional<DebugView> parse_debug_view(std::string_view name) {
  for (auto view : {DebugView::None, DebugView::TileCoordinates, DebugView::Coverage, DebugView::Distance,
                    DebugView::Curvature, DebugView::Theta, DebugView::Tile})
    if (name == debug_view_name(view)) return view;
  return std::nullopt;
}

std::optional<SurfaceMode> parse_surface_mode(std::string_view name) {
  if (name == "normal") return SurfaceMode::Normal;
  if (name == "pom") return SurfaceMode::Pom;
  if (name == "vdm") return SurfaceMode::Vdm;
  if (name == "reference") return SurfaceMode::Reference;
  if (name == "vdm-compressed") return SurfaceMode::VdmCompressed;
  return std::nullopt;
}

SurfaceRenderer::SurfaceRenderer()
    : normal_(surface_program("surface/normal", "surface/normal.frag")),
      pom_(surface_program("surface/pom", "surface/pom.frag")),
      vdm_(surface_program("surface/vdm", "surface/vdm.frag")),
      vdm_table_only_(surface_program("surface/vdm, the table alone (refine_steps 0)", "surface/vdm.frag", false, false, true)),
      reference_(surface_program("surface/reference", "surface/reference.frag")),
      vdm_compressed_(surface_program("surface/vdm-compressed", "surface/vdm.frag", false, true)),
      depth_caster_(surface_program("surface/depth (shadow caster)", "surface/depth.frag", true)),
      pom_caster_(surface_program("surface/pom (shadow caster)", "surface/pom.frag", true)),
      vdm_caster_(surface_program("surface/vdm (shadow caster)", "surface/vdm.frag", true)),
      vdm_compressed_caster_(surface_program("surface/vdm-compressed (shadow caster)", "surface/vdm.frag", true, true)),
      reference_tessellated_(reference_program(false)),
      reference_tessellated_caster_(reference_program(true)),
      frame_ubo_(sizeof(FrameUniforms), MT_UBO_FRAME),
      object_ubo_(sizeof(ObjectUniforms), MT_UBO_OBJECT),
      surface_ubo_(sizeof(SurfaceUniforms), MT_UBO_SURFACE),
      vdm_ubo_(sizeof(VdmUniforms), MT_UBO_VDM),
      cone_ubo_(sizeof(ConeUniforms), MT_UBO_CONES),
      reference_ubo_(sizeof(ReferenceUniforms), MT_UBO_REFERENCE),
      white_(constant_texture(TextureFormat::RGBA8, glm::vec4(1.0f))),
      flat_normal_(constant_texture(TextureFormat::RGBA8, glm::vec4(0.5f, 0.5f, 1.0f, 1.0f))),
      top_height_(constant_texture(TextureFormat::R8, glm::vec4(1.0f))) {
  // The Cones block is active in every colour program (the tile view's branch reads it): an empty
  // list bound from the start means no draw ever runs with that binding point unbound.
  cone_ubo_.update(ConeUniforms{});
}

ShaderProgram& SurfaceRenderer::program(SurfaceMode mode, Pass pass, bool table_only) {
  const bool caster = pass == Pass::Shadow;
  switch (mode) {
    case SurfaceMode::Pom: return caster ? *pom_caster_ : *pom_;
    case SurfaceMode::Vdm: return caster ? *vdm_caster_ : table_only ? *vdm_table_only_ : *vdm_;
    case SurfaceMode::VdmCompressed: return caster ? *vdm_compressed_caster_ : *vdm_compressed_;
    case SurfaceMode::Reference: return caster ? *depth_caster_ : *reference_;
    default: return caster ? *depth_caster_ : *normal_;
  }
}

bool SurfaceRenderer::reload_shaders() {
  bool ok = true;  // every program is tried, even after one fails
  for (ShaderProgram* p : {normal_.get(), pom_.get(), vdm_.get(), vdm_table_only_.get(), reference_.get(), vdm_compressed_.get(),
                           depth_caster_.get(), pom_caster_.get(), vdm_caster_.get(), vdm_compressed_caster_.get(),
                           reference_tessellated_.get(), reference_tessellated_caster_.get()})
    ok = p->reload() && ok;
  return ok;
}

void SurfaceRenderer::begin_frame(const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height) {
  frame_ubo_.update(make_frame_uniforms(camera, light, width, height));
}

void SurfaceRenderer::begin_frame(const FrameUniforms& frame) { frame_ubo_.update(frame); }

void SurfaceRenderer::draw(const GpuMesh& mesh, const glm::mat4& model, const SurfaceMaps& maps, const SurfaceParams& p,
                           SurfaceMode mode, DebugView debug, Pass pass, std::span<const glm::vec3> cones) {
  draw_with([&] { mesh.draw(); }, program(mode, pass, p.refine_steps == 0), model, maps, p, mode, debug, pass, cones);
}

void SurfaceRenderer::draw(const GpuReferenceMesh& mesh, const ReferenceUniforms& camera, const glm::mat4& model,
                           const SurfaceMaps& maps, const SurfaceParams& p, DebugView debug, Pass pass,
                           std::span<const glm::vec3> cones) {
  ReferenceUniforms reference = camera;
  reference.surface = {p.depth, p.repeat, p.tile_aspect, 0.0f};
  if (pass == Pass::Shadow) reference.flags.x = 0.0f;  // every patch casts, seen by the camera or not
  reference_ubo_.update(reference);
  ShaderProgram& program = pass == Pass::Shadow ? *reference_tessellated_caster_ : *reference_tessellated_;
  const int most_pieces = int(std::ceil(reference.tessellation.z));
  draw_with([&] { mesh.draw(most_pieces); }, program, model, maps, p, SurfaceMode::Reference, debug, pass, cones);
}

void SurfaceRenderer::draw_with(const std::function<void()>& draw_call, ShaderProgram& shader, const glm::mat4& model,
                                const SurfaceMaps& maps, const SurfaceParams& p, SurfaceMode mode, DebugView debug,
                                Pass pass, std::span<const glm::vec3> cones) {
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
  surface.debug = {float(int(debug)), p.shadow_bias, float(p.refine_steps), float(p.pom_refine_steps)};
  auto channel = [](int c, const Texture* map) { return map && c >= 0 ? float(c + 1) : 0.0f; };
  surface.maps = {channel(p.occlusion_channel, maps.occlusion), channel(p.roughness_channel, maps.roughness),
                  channel(p.metallic_channel, maps.metallic), p.occlusion_strength};
  surface.model = {p.albedo_from_model ? 1.0f : 0.0f, p.normal_from_model && maps.model_normal ? 1.0f : 0.0f,
                   p.orm_from_model ? 1.0f : 0.0f, p.normal_directx ? 1.0f : 0.0f};
  surface_ubo_.update(surface);
  if (debug == DebugView::Tile && pass == Pass::Color) {
    // World positions, as the shader compares them with world-space surface points.
    ConeUniforms marks{};
    const std::size_t count = std::min<std::size_t>(cones.size(), MT_MAX_CONES);
    for (std::size_t i = 0; i < count; ++i) marks.positions[i] = model * glm::vec4(cones[i], 1.0f);
    marks.count.x = float(count);
    cone_ubo_.update(marks);
  }
  (maps.albedo ? *maps.albedo : white_).bind(MT_TEX_ALBEDO);
  (maps.normal ? *maps.normal : flat_normal_).bind(MT_TEX_NORMAL);
  (maps.height ? *maps.height : top_height_).bind(MT_TEX_HEIGHT);
  (maps.occlusion ? *maps.occlusion : white_).bind(MT_TEX_OCCLUSION);
  (maps.roughness ? *maps.roughness : white_).bind(MT_TEX_ROUGHNESS);
  (maps.metallic ? *maps.metallic : white_).bind(MT_TEX_METALLIC);
  (maps.model_normal ? *maps.model_normal : flat_normal_).bind(MT_TEX_MODEL_NORMAL);
  if (mode == SurfaceMode::Vdm) {
    MESOTILE_ASSERT(maps.vdm, "vdm mode without a baked table");
    vdm_ubo_.update(maps.vdm->uniforms(p.vdm));
    maps.vdm->bind();
  } else if (mode == SurfaceMode::VdmCompressed) {
    MESOTILE_ASSERT(maps.vdm_compressed, "vdm-compressed mode without a compressed table");
    vdm_ubo_.update(maps.vdm_compressed->uniforms(p.vdm));
    maps.vdm_compressed->bind();
  }
  // Soft silhouettes: coverage as alpha, turned into MSAA sample coverage (alpha to coverage)
  // so that edges are smooth with --msaa N and need no sorting; without MSAA it is a 0.5 cut.
  const bool soft = pass == Pass::Color && (mode == SurfaceMode::Vdm || mode == SurfaceMode::VdmCompressed) &&
                    p.vdm.silhouettes == 2;
  if (soft) glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  shader.use();
  draw_call();
  if (soft) glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
}

}  // namespace mesotile::render
