// mesotile-capture: renders a scene offscreen (headless EGL) and writes the frame: colour (PNG,
// 8-bit sRGB, or EXR), depth (EXR, distance along the view axis) and the coverage mask (PNG, 255
// where an object covers the pixel after silhouette discards). Deterministic. DESIGN section 10
// gives the camera and light conventions.
//
//   mesotile-capture --scene FILE [--mode M] [--orbit AZ,EL,DIST | --camera NAME] ...
//   mesotile-capture --gltf FILE --material FILE [--mode M] [--orbit AZ,EL,DIST | --camera NAME] ...
//   mesotile-capture --out FILE      (the built-in scene: a lit sphere on a ground plane)
#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/core/paths.h>
#include <mesotile/render/builtin_scene.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/context.h>
#include <mesotile/render/scene_loader.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <regex>
#include <sstream>

using namespace mesotile;

namespace {

void parse_size(const std::string& text, int& width, int& height) {
  static const std::regex re(R"((\d{1,5})x(\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, re) || std::stoi(m[1].str()) == 0 || std::stoi(m[2].str()) == 0)
    throw Error(ErrorId::CommandLine, "", "--size '" + text + "'", "WxH, for example 1280x720");
  width = std::stoi(m[1].str());
  height = std::stoi(m[2].str());
}

std::vector<float> parse_numbers(const std::string& option, const std::string& text, std::size_t count,
                                 const char* expected) {
  std::vector<float> values;
  std::size_t start = 0;
  bool ok = true;
  while (ok) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      std::size_t used = 0;
      values.push_back(std::stof(part, &used));
      ok = used == part.size();
    } catch (...) {
      ok = false;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!ok || values.size() != count) throw Error(ErrorId::CommandLine, "", option + " '" + text + "'", expected);
  return values;
}

Image coverage_mask(const Image& color) {
  Image mask(color.width, color.height, 1);
  for (int y = 0; y < color.height; ++y)
    for (int x = 0; x < color.width; ++x) mask.at(x, y, 0) = color.at(x, y, 3) > 0.5f ? 1.0f : 0.0f;
  return mask;
}

// A frame with nothing in it says why it may be empty (a glTF file's own camera inside the model,
// as the shared geosphere's is, or looking away from it), instead of leaving a blank image to guess at.
void warn_if_empty(const Image& color, const scene::Camera& camera, const geometry::Bounds& bounds) {
  for (int y = 0; y < color.height; ++y)
    for (int x = 0; x < color.width; ++x)
      if (color.at(x, y, 3) > 0.5f) return;
  std::ostringstream why;
  why.precision(3);
  const auto point = [&why](const glm::vec3& p) { why << "(" << p.x << ", " << p.y << ", " << p.z << ")"; };
  why << "no surface in the frame: the camera at ";
  point(camera.eye);
  why << " looks at ";
  point(camera.target);
  if (!bounds.empty()) {
    why << "; the scene's bounding sphere has its centre at ";
    point(bounds.center());
    why << " and radius " << bounds.radius();
    if (glm::length(camera.eye - bounds.center()) < bounds.radius()) why << ", so the camera is inside it";
  }
  why << " (--orbit AZ,EL,DIST looks at the scene's centre from DIST)";
  log::warn(why.str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-capture: render a scene offscreen and write the frame"};
  std::string size = "1280x720", out, depth_out, mask_out, orbit, light_angles, gltf, material_file, scene_file,
              mode_name, camera_name;
  int msaa = 1;
  app.add_option("--scene", scene_file, "a scene file (assets/scenes/*.toml)");
  app.add_option("--gltf", gltf, "a glTF file (.gltf or .glb); every primitive gets --material");
  app.add_option("--material", material_file, "a material file (materials/*.toml) bound to every primitive of --gltf");
  std::string tiling_mode;
  app.add_option("--tiling", tiling_mode,
                 "tile coordinates of --gltf: auto (engine-made, the default unless the model or material says uv) "
                 "or uv (the model's TEXCOORD_0 times the material's repeat)")
      ->check(CLI::IsMember({"auto", "uv"}));
  std::optional<double> tile_size;
  app.add_option("--tile-size", tile_size, "auto tiling of --gltf: the world width of one tile in metres, over the material's")
      ->check(CLI::PositiveNumber);
  app.add_option("--mode", mode_name, std::string("render mode (default: the scene's, else vdm): ") + render::render_mode_names());
  app.add_option("--camera", camera_name, "a camera of the scene or glTF file, by name");
  app.add_option("--orbit", orbit, "camera AZ,EL,DIST (degrees, degrees, scene units) around the scene centre");
  app.add_option("--light", light_angles, "directional light arriving from AZ,EL (degrees); default: the scene's, else 45,45");
  app.add_option("--size", size, "image size WxH")->capture_default_str();
  app.add_option("--msaa", msaa, "samples per pixel (1: off)")->capture_default_str();
  app.add_option("--out", out, "colour output (.png: 8-bit sRGB, .exr: linear float)")->required();
  app.add_option("--depth", depth_out, "depth output (.exr: distance along the view axis, scene units; 0: background)");
  app.add_option("--mask", mask_out, "coverage mask output (.png: 255 where an object covers the pixel)");
  CLI11_PARSE(app, argc, argv);

  try {
    int width = 0, height = 0;
    parse_size(size, width, height);
    if (!scene_file.empty() && !gltf.empty())
      throw Error(ErrorId::CommandLine, "", "--scene together with --gltf", "either --scene FILE or --gltf FILE --material FILE");
    if (gltf.empty() != material_file.empty())
      throw Error(ErrorId::CommandLine, "", gltf.empty() ? "--material without --gltf" : "--gltf without --material",
                  "both --gltf FILE and --material FILE, or neither");
    if (!orbit.empty() && !camera_name.empty())
      throw Error(ErrorId::CommandLine, "", "--orbit together with --camera", "one of them");
    if (!mode_name.empty() && !render::parse_render_mode(mode_name))
      throw Error(ErrorId::CommandLine, "", "--mode '" + mode_name + "'", render::render_mode_names());
    std::optional<scene::DirectionalLight> light_override;
    if (!light_angles.empty()) {
      const auto v = parse_numbers("--light", light_angles, 2, "AZ,EL, for example 45,45");
      light_override = scene::DirectionalLight{};
      light_override->direction = scene::direction_from_angles(v[0], v[1]);
    }

    auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .width = width, .height = height});
    render::CapturedFrame frame;
    scene::Camera camera;
    geometry::Bounds bounds;
    auto orbit_or = [&](const geometry::Bounds& b, const scene::Camera& fallback) {
      bounds = b;
      if (orbit.empty()) return fallback;
      const auto v = parse_numbers("--orbit", orbit, 3, "AZ,EL,DIST with DIST > 0, for example 30,25,6");
      if (v[2] <= 0.0f) throw Error(ErrorId::CommandLine, "", "--orbit '" + orbit + "'", "DIST > 0");
      return scene::orbit_camera(b, v[0], v[1], v[2]);
    };

    if (scene_file.empty() && gltf.empty()) {
      if (!camera_name.empty()) throw Error(ErrorId::CommandLine, "", "--camera without a scene", "--scene or --gltf");
      render::BuiltinScene builtin;
      camera = orbit_or(builtin.bounds(), render::builtin_default_camera(builtin.bounds()));
      const scene::DirectionalLight light = light_override.value_or(scene::DirectionalLight{});
      frame = render::capture_offscreen({width, height, msaa}, [&] { builtin.draw(camera, light, width, height); });
    } else {
      render::LoadedScene loaded = scene_file.empty()
                                       ? render::load_scene(gltf, fs::path(material_file), {}, tiling::parse_tiling_mode(tiling_mode), tile_size)
                                       : render::load_scene(scene_file);
      camera = orbit_or(loaded.renderer->bounds(), loaded.camera(camera_name));
      const scene::DirectionalLight light = light_override.value_or(loaded.description.light);
      const auto mode = render::parse_render_mode(mode_name.empty() ? loaded.description.mode : mode_name);
      frame = render::capture_offscreen({width, height, msaa},
                                        [&] { loaded.renderer->render(camera, light, width, height, *mode); });
      // A model whose tiles come out a few pixels wide shows no relief: say why (scene_renderer.h).
      for (std::size_t i = 0; i < loaded.renderer->object_count(); ++i)
        if (auto why = render::minified_relief_warning(loaded.renderer->object(i), camera, width, height)) log::warn(*why);
    }
    warn_if_empty(frame.color, camera, bounds);
    render::write_color(out, frame.color);
    if (!depth_out.empty()) write_exr(depth_out, render::linear_view_depth(frame.depth, camera));
    if (!mask_out.empty()) write_png8(mask_out, coverage_mask(frame.color));
    std::printf("%s\n", out.c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mesotile-capture: %s\n", error.what());
    return 1;
  }
}
