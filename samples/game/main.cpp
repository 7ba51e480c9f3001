// mesotile-game: walk through a scene of VDM-mapped objects, orbit one, move the light, switch
// modes, edit materials live, hot-reload material files and shaders, take screenshots. Also runs
// unattended (--frames N [--path tour|turntable] [--screenshot FILE]) in a window or headless, for
// tests and for scripts/run.sh. docs/GAME.md describes it all.
//
//   mesotile-game [SCENE.toml | MODEL.gltf/.glb [--material NAME]] [--size WxH] [--mode M]
#include "cameras.h"
#include "game_state.h"
#include "panel.h"
#include <mesotile/render/window_presenter.h>
#include "window.h"
#include "world.h"

#include <mesotile/core/error.h>
#include <mesotile/core/log.h>
#include <mesotile/image/fidelity.h>
#include <mesotile/render/capture.h>
#include <mesotile/render/context.h>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <regex>
#include <thread>

using namespace mesotile;
using namespace mesotile::game;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void parse_size(const std::string& option, const std::string& text, int& width, int& height) {
  static const std::regex re(R"((\d{1,5})x(\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, re) || std::stoi(m[1].str()) == 0 || std::stoi(m[2].str()) == 0)
    throw Error(ErrorId::CommandLine, "", option + " '" + text + "'", "WxH, for example 1280x720");
  width = std::stoi(m[1].str());
  height = std::stoi(m[2].str());
}

fs::path resolve_material(const std::string& reference) {
  if (auto file = scene::resolve_material_reference(reference, fs::current_path() / "command-line"))
    return *file;
  throw Error(ErrorId::FileNotFound, "", "--material '" + reference + "': no such material",
              "a name in materials/ (bricks, weave, rivets, pebbles) or a .toml file");
}

bool is_gltf(const fs::path& p) { return p.extension() == ".gltf" || p.extension() == ".glb"; }

// Starting views for a freshly loaded scene: walk from its camera when there is ground under it,
// else orbit the whole scene.
void reset_views(GameState& state, World& world, const SceneQuery& query, const scene::Camera& start) {
  const auto& bounds = world.renderer().bounds();
  state.orbit = OrbitCamera::around(bounds);
  state.picked_object = -1;
  state.walk = WalkCamera::looking(start);
  const bool ground = query.cast(start.eye, glm::vec3(0, -1, 0), 3.0f).has_value();
  state.camera_kind = ground ? CameraKind::Walk : CameraKind::Orbit;
  if (ground) state.walk.settle(query);
  const glm::vec3 l = world.scene().description.light.direction;
  state.light_azimuth = glm::degrees(std::atan2(l.x, l.z));
  state.light_elevation = glm::degrees(std::asin(std::clamp(l.y, -1.0f, 1.0f)));
}

scene::Camera interactive_camera(const GameState& state, const geometry::Bounds& bounds) {
  return state.camera_kind == CameraKind::Walk ? state.walk.camera(bounds) : state.orbit.camera(bounds);
}

void orbit_object(GameState& state, const SceneQuery& query, std::size_t object) {
  const geometry::Bounds& b = query.object_bounds(object);
  state.picked_object = int(object);
  state.orbit.target = b.center();
  state.orbit.distance = std::max(0.5f, 1.4f * b.radius() / std::sin(glm::radians(22.5f)));
  state.camera_kind = CameraKind::Orbit;
}

// The ray through a window pixel (top-left origin) for a camera.
std::pair<glm::vec3, glm::vec3> pixel_ray(const scene::Camera& camera, glm::vec2 pixel, glm::vec2 size) {
  const glm::mat4 inverse = glm::inverse(camera.projection(size.x / size.y) * camera.view());
  const float x = 2.0f * pixel.x / size.x - 1.0f, y = 1.0f - 2.0f * pixel.y / size.y;
  glm::vec4 a = inverse * glm::vec4(x, y, -1.0f, 1.0f), b = inverse * glm::vec4(x, y, 1.0f, 1.0f);
  const glm::vec3 pa = glm::vec3(a) / a.w, pb = glm::vec3(b) / b.w;
  return {pa, glm::normalize(pb - pa)};
}

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d-%H%M%S", std::localtime(&now));
  return text;
}

void write_screenshot(World& world, const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  render::write_color(path, world.read_frame());
  log::info("game: screenshot ", path.string());
}

// The comparison sheet: reference | vdm | pom | normal, side by side, from one camera.
void write_sheet(World& world, const scene::Camera& camera, const scene::DirectionalLight& light, int width, int height,
                 int msaa, const fs::path& path) {
  std::vector<Image> panels;
  for (const char* name : {"reference", "vdm", "pom", "normal"}) {
    const auto start = Clock::now();
    world.render(camera, light, *render::parse_render_mode(name), width, height, msaa);
    panels.push_back(render::png_values(world.read_frame()));
    log::info("game: sheet panel ", name, " in ", int(seconds_since(start) * 1000.0), " ms");
  }
  write_png8(path, contact_sheet(panels, 4, 1.0f));
  log::info("game: comparison sheet (reference | vdm | pom | normal) ", path.string());
}

struct Options {
  std::string scene, material = "bricks", size = "1280x720", mode = "vdm", camera, sheet_camera, path = "none";
  std::string screenshot, window_shot, every_frame_dir, sheet, sheet_size = "640x360", screenshot_dir = "screenshots";
  std::string reload_shots_list;
  std::vector<std::string> reload_shots;
  int frames = 0, msaa = 1;
  float render_scale = 0.0f;  // 0: 1 unattended, 0.5 interactive
  double timeout = 300.0;
  bool headless = false, gl_debug = false, no_shadows = false, mode_given = false;
  std::size_t reference_triangles = 1'000'000;
};

// Player input for one frame of `dt` seconds.
void handle_input(Window& window, GameState& state, World& world, const SceneQuery& query, float dt, glm::vec2& last_cursor,
                  glm::vec2& press_cursor, bool& left_was_down) {
  for (int key : window.take_key_presses()) {
    if (key == GLFW_KEY_F12) state.screenshot_requested = true;
    if (key == GLFW_KEY_F1) state.show_panel = !state.show_panel;
    if (key == GLFW_KEY_ESCAPE) state.quit = true;
    if (window.ui_wants_keyboard()) continue;
    if (key == GLFW_KEY_TAB) state.camera_kind = state.camera_kind == CameraKind::Walk ? CameraKind::Orbit : CameraKind::Walk;
    if (key == GLFW_KEY_F5) world.renderer().surfaces().reload_shaders();
    static const char* const keyed_modes[] = {"vdm", "pom", "normal", "reference", "tile"};
    if (key >= GLFW_KEY_1 && key <= GLFW_KEY_5) {
      state.mode_name = keyed_modes[key - GLFW_KEY_1];
      state.mode = *render::parse_render_mode(state.mode_name);
    }
  }
  for (const auto& dropped : window.take_dropped_paths()) state.load_request = dropped;

  const glm::vec2 cursor = window.cursor();
  const glm::vec2 delta = cursor - last_cursor;
  last_cursor = cursor;
  const bool ui_mouse = window.ui_wants_mouse();
  const bool right = window.mouse_down(GLFW_MOUSE_BUTTON_RIGHT) && !ui_mouse;
  const bool left = window.mouse_down(GLFW_MOUSE_BUTTON_LEFT) && !ui_mouse;
  window.capture_cursor(right && state.camera_kind == CameraKind::Walk);
  const float scroll = ui_mouse ? 0.0f : window.take_scroll();

  if (!window.ui_wants_keyboard()) {
    const float speed = (window.key_down(GLFW_KEY_LEFT_SHIFT) ? 6.0f : 2.5f) * dt;
    const float forward = float(window.key_down(GLFW_KEY_W)) - float(window.key_down(GLFW_KEY_S));
    const float strafe = float(window.key_down(GLFW_KEY_D)) - float(window.key_down(GLFW_KEY_A));
    if (state.camera_kind == CameraKind::Walk) {
      state.walk.walk(forward * speed, strafe * speed, query);
    } else {
      state.orbit.distance *= std::pow(0.5f, forward * dt);
      state.orbit.azimuth += strafe * 60.0f * dt;
    }
    state.light_azimuth += 60.0f * dt * (float(window.key_down(GLFW_KEY_RIGHT)) - float(window.key_down(GLFW_KEY_LEFT)));
    state.light_elevation = std::clamp(
        state.light_elevation + 40.0f * dt * (float(window.key_down(GLFW_KEY_UP)) - float(window.key_down(GLFW_KEY_DOWN))), 1.0f, 90.0f);
    state.light_azimuth = std::remainder(state.light_azimuth, 360.0f);
  }
  if (state.camera_kind == CameraKind::Walk) {
    if (right) state.walk.look(-0.15f * delta.x, -0.15f * delta.y);
  } else {
    if (left || right) {
      state.orbit.azimuth -= 0.3f * delta.x;
      state.orbit.elevation = std::clamp(state.orbit.elevation + 0.3f * delta.y, -85.0f, 85.0f);
    }
    state.orbit.distance = std::max(0.2f, state.orbit.distance * std::pow(0.9f, scroll));
  }
  // A click (press and release without dragging) on an object orbits it.
  if (left && !left_was_down) press_cursor = cursor;
  if (!left && left_was_down && glm::length(cursor - press_cursor) < 4.0f) {
    const auto camera = interactive_camera(state, world.renderer().bounds());
    const auto [origin, direction] = pixel_ray(camera, cursor, window.window_size());
    if (auto hit = query.cast(origin, direction)) {
      orbit_object(state, query, hit->object);
      log::info("game: orbiting ", world.renderer().object(hit->object).name);
    }
  }
  left_was_down = left;
}

int run(const Options& o) {
  int width = 0, height = 0, sheet_width = 0, sheet_height = 0;
  parse_size("--size", o.size, width, height);
  parse_size("--sheet-size", o.sheet_size, sheet_width, sheet_height);
  const auto path = parse_camera_path(o.path);
  if (!path) throw Error(ErrorId::CommandLine, "", "--path '" + o.path + "'", "none, tour or turntable");
  GameState state;
  if (auto m = render::parse_render_mode(o.mode)) state.mode = *m;
  else throw Error(ErrorId::CommandLine, "", "--mode '" + o.mode + "'", render::render_mode_names());
  state.mode_name = o.mode;
  state.msaa = o.msaa;
  state.shadows = !o.no_shadows;
  const bool unattended = o.frames > 0;
  state.render_scale = o.render_scale > 0.0f ? o.render_scale : (unattended ? 1.0f : 0.5f);
  const bool headless = o.headless;
  if (!headless && render::headless_by_default())
    throw Error(ErrorId::GLContext, "", "no DISPLAY for the game's window",
                "a display, xvfb-run -a mesotile-game ..., or --headless with --frames N");
  if (headless && !unattended)
    throw Error(ErrorId::CommandLine, "", "--headless without --frames", "--frames N (and --screenshot FILE, --sheet FILE ...)");

  // The panel's log: every message also goes to stderr. Worker threads log too (the tiling
  // cache, the bake), while the panel reads state.log on the GL thread: messages wait in
  // `incoming` (the sink runs under log's own lock, this mutex guards the hand-over) and the
  // frame loop moves them into state.log.
  std::mutex incoming_mutex;
  std::vector<GameState::LogLine> incoming;
  log::set_sink([&incoming, &incoming_mutex](log::Level level, std::string_view message) {
    std::fprintf(stderr, "mesotile-game: %s: %.*s\n", log::level_name(level), int(message.size()), message.data());
    const std::lock_guard lock(incoming_mutex);
    incoming.push_back({int(level), std::string(message)});
  });
  auto take_log = [&] {
    const std::lock_guard lock(incoming_mutex);
    for (auto& line : incoming) state.log.push_back(std::move(line));
    incoming.clear();
    while (state.log.size() > 200) state.log.pop_front();
  };

  auto context = render::GLContext::create({.kind = headless ? render::ContextKind::Headless : render::ContextKind::Window,
                                            .width = width,
                                            .height = height,
                                            .title = "mesotile-game",
                                            .debug = o.gl_debug,
                                            .vsync = false});
  const std::string gl_renderer = context->renderer();
  log::info("game: ", gl_renderer, ", ", context->version());

  World world;
  const fs::path scene_path = o.scene.empty() ? default_scene() : fs::path(o.scene);
  std::optional<fs::path> material;
  if (is_gltf(scene_path)) material = resolve_material(o.material);
  state.gltf_material = resolve_material(o.material).string();
  const auto load_start = Clock::now();
  world.load(scene_path, material);
  log::info("game: scene ready in ", int(seconds_since(load_start) * 1000.0), " ms");
  render::ReferenceParams reference;
  reference.max_triangles = o.reference_triangles;
  world.renderer().set_reference_params(reference);
  // The scene's own default mode (its `mode` key) unless --mode says otherwise.
  if (!o.mode_given)
    if (auto m = render::parse_render_mode(world.scene().description.mode)) {
      state.mode = *m;
      state.mode_name = world.scene().description.mode;
    }
  auto query = std::make_unique<SceneQuery>(world.renderer());
  scene::Camera start = world.scene().camera(o.camera);
  reset_views(state, world, *query, start);

  std::unique_ptr<Window> window;
  std::unique_ptr<render::WindowPresenter> presenter;
  if (!headless) {
    window = std::make_unique<Window>(*context);
    presenter = std::make_unique<render::WindowPresenter>();
  }
  FileStamps present_shader;
  if (presenter) present_shader.watch(presenter->program().source_files());

  // Unattended: frames along the path, then the screenshot, then one screenshot per hot reload.
  std::size_t next_reload_shot = 0;
  int reload_events_seen = 0;
  std::vector<double> render_ms;
  int frame = 0;
  auto last_frame = Clock::now(), last_poll = Clock::now(), run_start = Clock::now();
  glm::vec2 last_cursor = window ? window->cursor() : glm::vec2(0), press_cursor(0);
  bool left_was_down = false;
  int status = 0;

  while (true) {
    take_log();
    const float dt = float(std::min(seconds_since(last_frame), 0.1));
    last_frame = Clock::now();
    if (window) {
      context->poll_events();
      if (context->should_close()) break;
      handle_input(*window, state, world, *query, dt, last_cursor, press_cursor, left_was_down);
      if (state.quit) break;
    }
    if (!state.load_request.empty()) {
      const fs::path request = std::exchange(state.load_request, {});
      const bool ok = world.load(request, is_gltf(request) ? std::optional<fs::path>(state.gltf_material) : std::nullopt);
      if (ok) {
        world.renderer().set_reference_params(reference);
        query = std::make_unique<SceneQuery>(world.renderer());
        start = world.scene().camera();
        reset_views(state, world, *query, start);
      }
    }
    // Hot reload: every frame when unattended (deterministic for tests), else 4 times a second.
    if (unattended || seconds_since(last_poll) > 0.25) {
      world.poll();
      if (presenter && present_shader.changed() && !presenter->program().reload())
        log::error("shader reload: ", presenter->program().last_error(), " (keeping the last good program)");
      last_poll = Clock::now();
    }

    const bool path_frames = unattended && frame < o.frames;
    const bool waiting_for_reload = unattended && !path_frames && next_reload_shot < o.reload_shots.size();
    const bool reload_ready = waiting_for_reload && world.reload_events() > reload_events_seen && !world.busy();
    if (waiting_for_reload && !reload_ready) {
      if (seconds_since(run_start) > o.timeout) {
        log::error("game: timed out after ", o.timeout, " s waiting for a hot reload for ", o.reload_shots[next_reload_shot]);
        status = 2;
        break;
      }
      if (headless) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
    }

    scene::Camera camera = interactive_camera(state, world.renderer().bounds());
    if (unattended) {
      // The tour ends where it arrives (t = 1 on the last frame); the turntable's last frame is
      // one step short of the first, so that the frames loop.
      const int steps = *path == CameraPath::Turntable ? o.frames : o.frames - 1;
      const float t = steps > 0 ? std::min(1.0f, float(std::min(frame, o.frames - 1)) / float(steps)) : 1.0f;
      camera = camera_on_path(*path, t, start, world.renderer().bounds());
    }
    int fb_width = width, fb_height = height;
    if (window) context->framebuffer_size(fb_width, fb_height);
    const int rw = std::max(1, int(float(fb_width) * state.render_scale)), rh = std::max(1, int(float(fb_height) * state.render_scale));
    const auto render_start = Clock::now();
    world.renderer().set_shadows(state.shadows);
    world.render(camera, state.light(), state.mode, rw, rh, state.msaa);
    state.frame_camera = camera;
    state.frame_width = rw;
    state.frame_height = rh;
    if (unattended) {
      render::finish_gl();
      if (path_frames) render_ms.push_back(seconds_since(render_start) * 1000.0);
    }

    if (path_frames) {
      if (!o.every_frame_dir.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame-%03d.png", frame);
        render::write_color(fs::path(o.every_frame_dir) / name, world.read_frame());
      }
      ++frame;
      if (frame == o.frames) {
        if (!o.screenshot.empty()) write_screenshot(world, o.screenshot);
        reload_events_seen = world.reload_events();
      }
    } else if (reload_ready) {
      write_screenshot(world, o.reload_shots[next_reload_shot++]);
      reload_events_seen = world.reload_events();
    }
    if (state.screenshot_requested) {
      state.screenshot_requested = false;
      write_screenshot(world, fs::path(o.screenshot_dir) / ("mesotile-" + timestamp() + ".png"));
    }

    if (window) {
      presenter->present(*world.framebuffer(), fb_width, fb_height);
      window->begin_ui();
      if (state.show_panel) draw_panel(state, world, gl_renderer);
      window->end_ui();
      if (unattended && frame == o.frames && !o.window_shot.empty() && next_reload_shot == o.reload_shots.size()) {
        write_png8(o.window_shot, render::read_window(fb_width, fb_height));
        log::info("game: window (frame and panel) ", o.window_shot);
      }
      context->swap_buffers();
      state.add_frame_time(float(seconds_since(render_start) * 1000.0));
    }
    if (unattended && frame == o.frames && next_reload_shot == o.reload_shots.size()) break;
  }

  if (unattended && status == 0) {
    world.renderer().set_shadows(state.shadows);
    if (!o.sheet.empty()) write_sheet(world, o.sheet_camera.empty() ? start : world.scene().camera(o.sheet_camera), state.light(), sheet_width, sheet_height, state.msaa, o.sheet);
    if (!render_ms.empty()) {
      std::vector<double> sorted = render_ms;
      std::sort(sorted.begin(), sorted.end());
      const double median = sorted[sorted.size() / 2];
      std::printf("mesotile-game: %zu frames at %dx%d (%s, %s): median %.1f ms a frame (%.1f fps), %s\n", render_ms.size(),
                  int(float(width) * state.render_scale), int(float(height) * state.render_scale), state.mode.name().c_str(),
                  o.path.c_str(), median, 1000.0 / median, gl_renderer.c_str());
    }
  }
  log::set_sink({});
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mesotile-game: walk through a scene of VDM-mapped objects (docs/GAME.md)"};
  Options o;
  app.add_option("scene", o.scene, "a scene file (.toml) or a glTF file (.gltf/.glb); default: assets/scenes/gallery.toml");
  app.add_option("--material", o.material, "material bound to every primitive of a glTF (a name in materials/ or a .toml file)")
      ->capture_default_str();
  app.add_option("--size", o.size, "window (or headless frame) size WxH")->capture_default_str();
  app.add_option("--mode", o.mode, std::string("render mode: ") + render::render_mode_names())->capture_default_str();
  app.add_option("--camera", o.camera, "start from this camera of the scene");
  app.add_option("--render-scale", o.render_scale, "offscreen resolution relative to the window (default 0.5 in a window, 1 unattended)");
  app.add_option("--msaa", o.msaa, "samples per pixel")->capture_default_str();
  app.add_option("--frames", o.frames, "run unattended: render N frames along --path, then write --screenshot and exit");
  app.add_option("--path", o.path, "scripted camera for --frames: none, tour (walk 3 m ahead), turntable")->capture_default_str();
  app.add_option("--screenshot", o.screenshot, "PNG written after the last frame (8-bit sRGB, as mesotile-capture)");
  app.add_option("--window-shot", o.window_shot, "with a window: after the last frame, the window as shown (frame and panel)");
  app.add_option("--reload-shots", o.reload_shots_list, "FILE,FILE...: after --screenshot, wait for each hot reload and write the next");
  app.add_option("--every-frame", o.every_frame_dir, "write every frame into this folder as frame-NNN.png");
  app.add_option("--sheet", o.sheet, "after the frames, write the comparison sheet reference | vdm | pom | normal");
  app.add_option("--sheet-camera", o.sheet_camera, "the scene camera of the sheet (default: --camera)");
  app.add_option("--sheet-size", o.sheet_size, "size of each panel of the sheet")->capture_default_str();
  app.add_option("--screenshot-dir", o.screenshot_dir, "where F12 writes screenshots")->capture_default_str();
  app.add_option("--timeout", o.timeout, "unattended: give up (exit 2) after this many seconds")->capture_default_str();
  app.add_option("--reference-triangles", o.reference_triangles, "most triangles of one object's reference mesh")
      ->capture_default_str();
  app.add_flag("--headless", o.headless, "no window (EGL, no X server); needs --frames");
  app.add_flag("--no-shadows", o.no_shadows, "no shadow map (objects do not shadow each other; self-shadows stay)");
  app.add_flag("--gl-debug", o.gl_debug, "KHR_debug messages to the log");
  CLI11_PARSE(app, argc, argv);
  o.mode_given = app.count("--mode") > 0;
  for (std::size_t start = 0; start < o.reload_shots_list.size();) {
    const std::size_t comma = std::min(o.reload_shots_list.find(',', start), o.reload_shots_list.size());
    if (comma > start) o.reload_shots.push_back(o.reload_shots_list.substr(start, comma - start));
    start = comma + 1;
  }
  try {
    if (!o.every_frame_dir.empty()) fs::create_directories(o.every_frame_dir);
    return run(o);
  } catch (const std::exception& error) {
    log::set_sink({});
    std::fprintf(stderr, "mesotile-game: %s\n", error.what());
    return 1;
  }
}
