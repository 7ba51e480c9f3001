// A TriangleMesh in GL buffers, with attributes at the locations of shaders/common/bindings.h.
#pragma once

#include <mesotile/geometry/mesh.h>

#include <span>
#include <vector>

namespace mesotile::render {

// The source mesh's UVs carried onto the mesh tiling::apply made from it (which keeps its corners
// in order and splits vertices only): per vertex of `tiled`, the UV of the source vertex it came
// from. Where the tiling refined the source first (tiling.refine: `tiled` has 4, 16 or 64 times
// its corners), the UVs are those of the source refined as the tiling refined it
// (geometry::subdivide_linear: midpoints' UVs halfway). Empty when the source has no UVs or the
// meshes are not source and copy.
std::vector<glm::vec2> carried_uvs(const geometry::TriangleMesh& source, const geometry::TriangleMesh& tiled);

class GpuMesh {
 public:
  // `model_uvs`: the model's own TEXCOORD_0 per vertex (MT_ATTRIB_MODEL_UV, textures = "model"),
  // kept beside the tile coordinates in mesh.uvs; empty: mesh.uvs (the same, in uv mode).
  explicit GpuMesh(const geometry::TriangleMesh& mesh, std::span<const glm::vec2> model_uvs = {});
  ~GpuMesh();
  GpuMesh(const GpuMesh&) = delete;
  GpuMesh& operator=(const GpuMesh&) = delete;

  void draw() const;
  const geometry::Bounds& bounds() const { return bounds_; }

 private:
  unsigned vao_ = 0, vertex_buffer_ = 0, index_buffer_ = 0;
  int index_count_ = 0;
  geometry::Bounds bounds_;
};

}  // namespace mesotile::render
