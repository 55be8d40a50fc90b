// `ballast render`: the JSON edge of the renderer. Reads a particle state (a "ballast-state-1" snapshot or a
// result.json that carries particles, templates and walls) into the engine's plain types, and writes a PNG
// picture and/or ParaView's .vtu of the spheres.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "render/picture.hpp"
#include "render/vtu_writer.hpp"
#include "scene/json_fields.hpp"
#include "scene/state_reader.hpp"

namespace ballast::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// "x,y,z" in metres.
engine::Vec3 parse_point(const std::string& text, const std::string& what) {
  engine::Vec3 p;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &p.x(), &p.y(), &p.z(), &tail) != 3 || !p.allFinite()) {
    throw UsageError("--view: bad " + what + " '" + text + "' (expected x,y,z in metres)");
  }
  return p;
}

void parse_view(const std::string& text, render::PictureRequest& request) {
  if (const auto named = render::parse_named_view(text)) {
    request.view = *named;
    return;
  }
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    throw UsageError("--view: unknown view '" + text + "' (front, top, iso or EYE:TARGET as x,y,z:x,y,z)");
  }
  request.eye = parse_point(text.substr(0, colon), "eye");
  request.target = parse_point(text.substr(colon + 1), "target");
  if ((*request.eye - *request.target).norm() <= 0.0)
    throw UsageError("--view: eye and target are the same point");
}

void parse_size(const std::string& text, render::PictureRequest& request) {
  const auto size = render::parse_picture_size(text);
  if (!size) throw UsageError("--size: bad size '" + text + "' (" + render::kPictureSizeRule + ")");
  request.width = size->first;
  request.height = size->second;
}

/// The state file as the renderer takes it; refusals name the path and the JSON pointer, and parts left out
/// are warned about on stderr.
render::ParticleState read_state(const std::string& path) {
  scene::ParticleStateFile file;
  try {
    file = scene::read_state_file(path);
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("state " + path + ": " + error.what());
  }
  for (const std::string& warning : file.warnings) std::cerr << "warning: " << warning << "\n";
  return {std::move(file.particles), std::move(file.templates), std::move(file.walls)};
}

render::Rgb parse_color(const std::string& text) {
  unsigned value = 0;
  char tail = 0;
  const std::string hex = !text.empty() && text[0] == '#' ? text.substr(1) : text;
  if (hex.size() != 6 || std::sscanf(hex.c_str(), "%6x%c", &value, &tail) != 1) {
    throw UsageError("--background: bad colour '" + text + "' (expected RRGGBB hex, e.g. ffffff)");
  }
  return {static_cast<std::uint8_t>(value >> 16), static_cast<std::uint8_t>(value >> 8),
          static_cast<std::uint8_t>(value)};
}

}  // namespace

int render_command(const std::vector<std::string>& args) {
  std::optional<std::string> state_path, png_path, vtu_path;
  render::PictureRequest request;
  bool draw_walls = true;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 == args.size()) throw UsageError(args[i] + " needs a value");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--view") {
      parse_view(value(i), request);
    } else if (a == "--size") {
      parse_size(value(i), request);
    } else if (a == "--color") {
      const std::string& name = value(i);
      const auto field = render::parse_color_field(name);
      if (!field) throw UsageError("--color: unknown field '" + name + "' (size, speed, height or clump)");
      request.color = *field;
    } else if (a == "--background") {
      request.palette.background = parse_color(value(i));
    } else if (a == "--cut") {
      const std::string& text = value(i);
      request.cut = render::parse_cut(text);
      if (!request.cut) throw UsageError("--cut: '" + text + "': " + render::kCutRule);
    } else if (a == "--ortho") {
      request.orthographic = true;
    } else if (a == "--no-scale-bar") {
      request.scale_bar = false;
    } else if (a == "--no-walls") {
      draw_walls = false;
    } else if (a == "-o" || a == "--out") {
      png_path = value(i);
    } else if (a == "--vtu") {
      vtu_path = value(i);
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "' for render");
    } else if (state_path) {
      throw UsageError("render takes one state file");
    } else {
      state_path = a;
    }
  }
  if (!state_path) throw UsageError("render needs a state file (a snapshot or a result.json)");
  if (!png_path && !vtu_path) throw UsageError("render needs -o PICTURE.png, --vtu FILE.vtu or both");

  render::ParticleState state = read_state(*state_path);
  if (!draw_walls) state.walls.clear();
  if (vtu_path) {
    const render::SphereSet spheres = render::expand_spheres(state);
    render::write_vtu_file(*vtu_path, request.cut ? render::spheres_in_cut(spheres, *request.cut) : spheres);
    std::cerr << "wrote " << *vtu_path << "\n";
  }
  if (png_path) {
    render::Renderer renderer;
    render::write_png(*png_path, render::render_picture(renderer, state, request));
    std::cerr << "wrote " << *png_path << " (" << request.width << "x" << request.height << ")\n";
  }
  return kExitOk;
}

}  // namespace ballast::cli
