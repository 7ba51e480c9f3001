// mesotile-capture: renders a scene headless (or in a window when asked) and writes the frame.
// For now the scene is the built-in one (a lit sphere on a ground plane).
#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/render/builtin_scene.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/context.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <regex>

using namespace mesotile;

namespace {

void parse_size(const std::string& text, int& width, int& height) {
  static const std::regex re(R"((\d{1,5})x(\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw Error(ErrorId::CommandLine, "", "--size '" + text + "'", "WxH, for example 1280x720");
  width = std::stoi(m[1].str());
  height = std::stoi(m[2].str());
}

bool parse_angles(const std::string& text, std::vector<float>& values, std::size_t count) {
  values.clear();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      std::size_t used = 0;
      values.push_back(std::stof(part, &used));
      if (used != part.size()) return false;
    } catch (...) {
      return false;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values.size() == count;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-capture: render a scene offscreen and write the frame"};
  std::string size = "1280x720", out, depth_out, orbit, light_angles = "45,45";
  int msaa = 1;
  app.add_option("--size", size, "image size WxH")->capture_default_str();
  app.add_option("--out", out, "colour output (.png: 8-bit sRGB, .exr: linear float)")->required();
  app.add_option("--depth", depth_out, "depth output (.exr: distance along the view, scene units)");
  app.add_option("--orbit", orbit, "camera AZ,EL,DIST (degrees, degrees, scene units) around the scene centre");
  app.add_option("--light", light_angles, "directional light AZ,EL (degrees)")->capture_default_str();
  app.add_option("--msaa", msaa, "samples per pixel (1: off)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    int width = 0, height = 0;
    parse_size(size, width, height);
    auto context = render::GLContext::create({.kind = render::ContextKind::Headless, .width = width, .height = height});
    render::BuiltinScene scene;
    scene::Camera camera = render::builtin_default_camera(scene.bounds());
    std::vector<float> values;
    if (!orbit.empty()) {
      if (!parse_angles(orbit, values, 3) || values[2] <= 0.0f)
        throw Error(ErrorId::CommandLine, "", "--orbit '" + orbit + "'", "AZ,EL,DIST with DIST > 0, for example 30,25,6");
      camera = scene::orbit_camera(scene.bounds(), values[0], values[1], values[2]);
    }
    scene::DirectionalLight light;
    if (!parse_angles(light_angles, values, 2))
      throw Error(ErrorId::CommandLine, "", "--light '" + light_angles + "'", "AZ,EL, for example 45,45");
    light.direction = scene::direction_from_angles(values[0], values[1]);

    auto frame = render::capture_offscreen({width, height, msaa}, [&] { scene.draw(camera, light, width, height); });
    render::write_color(out, frame.color);
    if (!depth_out.empty()) write_exr(depth_out, render::linear_view_depth(frame.depth, camera));
    std::printf("%s\n", out.c_str());
    return 0;
  } catch (const Error& error) {
    std::fprintf(stderr, "mesotile-capture: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mesotile-capture: %s\n", error.what());
    return 1;
  }
}
