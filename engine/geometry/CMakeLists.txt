# OpenMesh and OpenSubdiv stay private: no public header includes them (PLATFORM.md compile costs).
mesotile_add_module(geometry
  SOURCES src/mesh.cpp src/procedural.cpp src/topology.cpp src/tangents.cpp src/curvature.cpp
          src/surface.cpp src/subdivision.cpp
  PUBLIC_DEPS mesotile::core glm::glm
  PRIVATE_DEPS OpenMeshCore OpenSubdiv::osdCPU)
