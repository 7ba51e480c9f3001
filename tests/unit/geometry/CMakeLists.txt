mesotile_add_test(mesotile-unit-geometry LABEL unit
  SOURCES topology_test.cpp curvature_test.cpp tangents_test.cpp subdivision_test.cpp
  DEPS mesotile::geometry)
