// The reference's refined base (reference_mesh.h) in GL buffers, drawn as triangle patches for
// the tessellation stages of shaders/surface/reference.vert/.tesc/.tese. Attribute locations are
// those of shaders/common/bindings.h; MT_ATTRIB_CURVATURE holds the displacement direction and
// MT_ATTRIB_REFERENCE (welded scale, welded offset, seam flag).
#pragma once

#include <mesotile/geometry/mesh.h>
#include <mesotile/render/reference_mesh.h>

#include <glm/glm.hpp>

namespace mesotile::render {

// The tessellation stages' block "Reference" (binding MT_UBO_REFERENCE), std140. The camera is
// the one whose pixels set the tessellation, also in the shadow pass (whose Frame block holds the
// light's), so the shadow map sees exactly the displaced triangles the camera sees.
struct ReferenceUniforms {
  glm::mat4 camera_view_projection;
  glm::vec4 camera_eye;     // xyz: eye (world), w: 1 if orthographic
  glm::vec4 camera_view;    // xyz: view direction (orthographic), w: pixels per metre at unit distance (perspective) or per metre (orthographic)
  glm::vec4 tessellation;   // x: edge pixels, y: edge texels, z: max tessellation, w: height-map width (texels per tile)
  glm::vec4 flags;          // x: cull patches (colour pass), y: pixels of the displacement's prefilter (0: the full-resolution map)
  glm::vec4 surface;        // x: depth (tile units), y: repeat (tiles per UV unit), z: tile aspect (height / width)
};
static_assert(sizeof(ReferenceUniforms) == 144, "ReferenceUniforms must match the std140 block Reference");

// What the tessellation stages need from the camera and the parameters (begin of frame).
ReferenceUniforms make_reference_uniforms(const glm::mat4& view_projection, const glm::mat4& projection, const glm::vec3& eye,
                                          const glm::vec4& view_direction, float viewport_height,
                                          const ReferenceParams& params, int height_map_width);

// The most domain points (tessellation evaluation invocations) of one triangle patch with
// equal_spacing whose levels are at most n (1 <= n <= 64): the outer ring at most 3 n, inner rings
// of 3 (n - 2 k) points for k = 1, 2, ... while n - 2 k >= 1, and the centre for even n (OpenGL 4.5
// core, section 11.2.2.1, triangle tessellation).
int tessellated_vertex_bound(int n);

// Patches per draw call that Mesa's draw module (the vertex pipeline of llvmpipe and softpipe)
// tessellates whole when no edge is cut into more than `most_pieces`: it drops every chunk of a
// draw whose tessellated vertices exceed 65535 (its emit stage indexes them with 16 bits), and a
// chunk holds up to 4096 input vertices, 1365 patches, so a close-up at 64 pieces an edge (3169
// points a patch) lost whole groups of patches (holes in the reference, docs/RENDERING.md).
int patches_per_draw(int most_pieces);
// Whether GL_RENDERER names a driver on Mesa's draw module (llvmpipe, softpipe); other drivers
// draw every patch in one call.
bool uses_mesa_draw_module(const char* gl_renderer);

class GpuReferenceMesh {
 public:
  explicit GpuReferenceMesh(const ReferenceMesh& reference);
  ~GpuReferenceMesh();
  GpuReferenceMesh(const GpuReferenceMesh&) = delete;
  GpuReferenceMesh& operator=(const GpuReferenceMesh&) = delete;

  // GL_PATCHES of 3 vertices, cut into at most `most_pieces` pieces an edge by the tessellation
  // control shader; on Mesa's draw module (llvmpipe, softpipe) in batches it tessellates whole
  // (patches_per_draw above).
  void draw(int most_pieces) const;
  const geometry::Bounds& bounds() const { return bounds_; }
  std::size_t triangle_count() const { return std::size_t(index_count_) / 3; }
  int level() const { return level_; }

 private:
  unsigned vao_ = 0, vertex_buffer_ = 0, index_buffer_ = 0;
  int index_count_ = 0;
  int level_ = 0;
  bool draw_module_ = false;  // Mesa's llvmpipe or softpipe (patches_per_draw)
  geometry::Bounds bounds_;
};

}  // namespace mesotile::render
