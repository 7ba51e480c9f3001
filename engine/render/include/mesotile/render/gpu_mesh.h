// A TriangleMesh in GL buffers, with attributes at the locations of shaders/common/bindings.h.
#pragma once

#include <mesotile/geometry/mesh.h>

namespace mesotile::render {

class GpuMesh {
 public:
  explicit GpuMesh(const geometry::TriangleMesh& mesh);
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
