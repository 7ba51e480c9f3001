// glTF 2.0 scenes: loading (.gltf with external or data-URI buffers, .glb) and writing (.glb).
//
// What is read: the node hierarchy (TRS and matrix), every mesh primitive (triangles; strips and
// fans converted; points and lines skipped with a warning), every index and attribute component
// type the spec allows (normalized integers included, KHR_mesh_quantization), sparse accessors,
// materials (name, base colour, normal texture with scale, metallic-roughness and occlusion
// textures, KHR_texture_transform, and the VDM
// binding `extras: {"mesotile_material": "bricks"}`), the tiling hint `extras:
// {"mesotile_tiling": "uv"}` of a mesh (else of the asset: every mesh), cameras and
// KHR_lights_punctual lights.
// Missing normals become flat normals (as the spec asks); missing tangents are generated; each
// mesh then goes through geometry::prepare_surface (welded topology, curvature, tile scale).
//
// Errors (mesotile::Error, file = the glTF path, message starting with the element):
//   FileNotFound     the file does not exist
//   GltfParse        not JSON / not a glb (truncated, bad header), or a buffer that cannot be read
//                    (missing .bin, bad data URI): tinygltf's message, naming the buffer; also an
//                    accessor index out of range, which tinygltf checks while parsing
//   GltfInvalid      an element that breaks the spec: an accessor
//                    reading past its buffer view or buffer, an index past the vertex count, a
//                    primitive without POSITION... e.g. "meshes[2].primitives[0].indices: ..."; an
//                    extras.mesotile_tiling that is not "auto" or "uv" ("meshes[0].extras.mesotile_tiling: ...")
//   GltfUnsupported  an extension in extensionsRequired that mesotile does not implement
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/geometry/surface.h>
#include <mesotile/scene/camera.h>
#include <mesotile/tiling/tiling.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mesotile::scene {

// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv.
struct TextureTransform {
  glm::vec2 offset{0.0f};
  float rotation = 0.0f;  // radians, as KHR_texture_transform defines it
  glm::vec2 scale{1.0f};
  glm::mat3 matrix() const;
};

struct TextureRef {
  int image = -1;       // index into Scene::images; -1 = none
  int tex_coord = 0;    // TEXCOORD_n (after KHR_texture_transform's texCoord override)
  bool has_transform = false;
  TextureTransform transform;
  bool present() const { return image >= 0; }
};

struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};
  TextureRef base_color_texture;
  TextureRef normal_texture;
  float normal_scale = 1.0f;
  float metallic = 1.0f, roughness = 1.0f;
  TextureRef metallic_roughness_texture;  // glTF: roughness in G, metallic in B
  TextureRef occlusion_texture;           // glTF: occlusion in R
  float occlusion_strength = 1.0f;
  bool double_sided = false;
  std::string mesotile_material;  // extras.mesotile_material: the VDM material bound by name
};

struct Image {
  std::string name, uri;
  int width = 0, height = 0, components = 0, bits = 8;
  std::vector<std::uint8_t> pixels;  // decoded, row-major from the top, `components` channels
};

struct MeshInstance {
  std::string name;       // mesh name (or "meshes[i]"), with "#p" for primitive p > 0
  std::string element;    // "meshes[2].primitives[0]"
  int mesh_index = -1, primitive_index = -1, node_index = -1;
  int material = -1;      // index into Scene::materials; -1 = default material
  glm::mat4 world{1.0f};  // node transform; already applied to `mesh` when world_space
  geometry::TriangleMesh mesh;
  geometry::SurfaceReport surface;  // filled when prepare_surfaces
  bool flat_normals_generated = false;
  bool file_tangents = false;
  bool skinned = false;   // node has a skin: the bind pose is used, node transform ignored
  // The model's own word on its UVs: extras.mesotile_tiling of the mesh, else of the asset.
  // "uv": they were laid out for tiling (the generated rounded box); "auto": make tile
  // coordinates (the other generated meshes); none: an atlas as far as anyone knows. The third
  // voice in the precedence of scene_file.h (after the scene and the material).
  std::optional<tiling::TilingMode> tiling_hint;
};

struct SceneCamera {
  std::string name;
  Camera camera;           // eye, target (1 m along the view), up, fov, near, far
  bool perspective = true;
  float aspect_ratio = 0;  // 0 = unspecified
  glm::vec2 magnification{0.0f};  // orthographic xmag, ymag
};

struct Light {
  enum class Type { Directional, Point, Spot };
  std::string name;
  Type type = Type::Directional;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  float range = 0.0f;  // 0 = infinite
  glm::vec3 position{0.0f};
  glm::vec3 direction{0, 0, 1};  // unit, from the surface toward the light (DirectionalLight's convention)
  float inner_cone = 0.0f, outer_cone = 0.785398f;
};

struct Scene {
  std::filesystem::path source;
  std::vector<MeshInstance> meshes;
  std::vector<Material> materials;
  std::vector<Image> images;
  std::vector<SceneCamera> cameras;
  std::vector<Light> lights;
  geometry::Bounds bounds() const;  // of the meshes, in world space
};

struct GltfOptions {
  bool world_space = true;        // bake node transforms into the meshes
  bool prepare_surfaces = true;   // tangents, welded topology, curvature, tile scale per mesh
  bool load_images = true;        // decode images (tinygltf's stb); off keeps only their names
  int subdivision_level = 0;      // > 0: Loop-subdivide every mesh before use (OpenSubdiv)
  geometry::SurfaceOptions surface;
};

Scene load_gltf(const std::filesystem::path& path, const GltfOptions& options = {});

struct GlbWriteOptions {
  std::string generator = "mesotile";  // asset.generator
  // Written as the mesh's extras.mesotile_tiling (what load_gltf reads into
  // MeshInstance::tiling_hint); none: no extras, the loader's default (auto) applies.
  std::optional<tiling::TilingMode> tiling_hint;
};

// Writes one mesh as a binary glTF (.glb) atomically: POSITION (with min/max), NORMAL, TANGENT,
// TEXCOORD_0 where present, uint32 indices, one node, one scene; `generator` goes into asset.
void write_glb(const std::filesystem::path& path, const geometry::TriangleMesh& mesh, const GlbWriteOptions& options);
void write_glb(const std::filesystem::path& path, const geometry::TriangleMesh& mesh,
               const std::string& generator = "mesotile");

}  // namespace mesotile::scene
