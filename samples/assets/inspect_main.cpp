// mesotile-inspect FILE [--json]: what a user checks before binding a material, per mesh:
// vertices, triangles, closed or not, genus, UV charts and seam edges, UV-density anisotropy,
// curvature range (min, max, median of both principal curvatures), generated tangents or not.
#include <mesotile/core/error.h>
#include <mesotile/scene/gltf.h>

#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace {

std::string quoted(const std::string& s) {
  std::ostringstream out;
  out << '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out << '\\';
    out << c;
  }
  out << '"';
  return out.str();
}

std::string range_json(const mesotile::geometry::Range& r) {
  std::ostringstream out;
  out << "{\"min\": " << r.min << ", \"max\": " << r.max << ", \"median\": " << r.median << '}';
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mesotile;
  CLI::App app{"mesotile-inspect: topology, UVs and curvature of the meshes of a glTF file"};
  std::string file;
  bool json = false;
  app.add_option("FILE", file, "a .gltf or .glb file")->required();
  app.add_flag("--json", json, "print JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    scene::GltfOptions options;
    options.load_images = false;
    const scene::Scene s = scene::load_gltf(file, options);
    if (json) std::cout << "{\"file\": " << quoted(file) << ", \"meshes\": [\n";
    for (std::size_t i = 0; i < s.meshes.size(); ++i) {
      const auto& m = s.meshes[i];
      const auto& r = m.surface;
      const auto& t = r.topology;
      if (json) {
        std::cout << "  {\"name\": " << quoted(m.name) << ", \"element\": " << quoted(m.element)
                  << ", \"vertices\": " << m.mesh.vertex_count() << ", \"welded_vertices\": " << t.vertices
                  << ", \"triangles\": " << m.mesh.triangle_count() << ", \"closed\": " << (t.closed() ? "true" : "false")
                  << ", \"manifold\": " << (t.manifold() ? "true" : "false") << ", \"genus\": " << t.genus
                  << ", \"components\": " << t.components << ", \"boundary_edges\": " << t.boundary_edges
                  << ", \"has_uvs\": " << (r.has_uvs ? "true" : "false") << ", \"uv_charts\": " << r.uv_charts
                  << ", \"uv_seam_edges\": " << r.uv_seam_edges << ", \"anisotropy\": " << range_json(r.anisotropy)
                  << ", \"tile_scale\": " << range_json(r.tile_scale) << ", \"k1\": " << range_json(r.k1)
                  << ", \"k2\": " << range_json(r.k2) << ", \"tangents_generated\": " << (r.tangents_generated ? "true" : "false")
                  << ", \"flat_normals_generated\": " << (m.flat_normals_generated ? "true" : "false") << '}'
                  << (i + 1 < s.meshes.size() ? "," : "") << '\n';
      } else {
        std::cout << m.name << " (" << m.element << ")\n"
                  << "  " << m.mesh.vertex_count() << " vertices (" << t.vertices << " welded), " << m.mesh.triangle_count()
                  << " triangles\n  " << t.summary() << "\n";
        if (r.has_uvs)
          std::cout << "  UVs: " << r.uv_charts << " charts, " << r.uv_seam_edges << " seam edges; tile scale "
                    << r.tile_scale.min << ".." << r.tile_scale.max << " m/UV (median " << r.tile_scale.median
                    << "); anisotropy median " << r.anisotropy.median << ", max " << r.anisotropy.max << " ("
                    << r.anisotropic_vertices << " vertices above 1.5)\n";
        else
          std::cout << "  no UVs: a VDM material cannot be bound\n";
        std::cout << "  curvature k1 " << r.k1.min << ".." << r.k1.max << " (median " << r.k1.median << "), k2 " << r.k2.min
                  << ".." << r.k2.max << " (median " << r.k2.median << ") 1/m\n"
                  << "  tangents " << (r.tangents_generated ? "generated" : "from the file")
                  << (m.flat_normals_generated ? "; flat normals generated (file had none)" : "") << "\n";
      }
    }
    if (json) std::cout << "]}\n";
  } catch (const Error& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
  return 0;
}
