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
#include "engine/errors.hpp"
#include "engine/triangle_mesh.hpp"
#include "render/picture.hpp"
#include "render/vtu_writer.hpp"

namespace ballast::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// Refusal of the state file at `pointer`; the message reads "state PATH: /pointer: reason".
struct StateReader {
  std::string path;

  [[noreturn]] void fail(const std::string& pointer, const std::string& reason) const {
    throw SceneInputError("state " + path + ": " + pointer + ": " + reason);
  }
  double number(const json& v, const std::string& pointer) const {
    if (!v.is_number()) fail(pointer, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(pointer, "expected a finite number");
    return x;
  }
  double positive(const json& v, const std::string& pointer) const {
    const double x = number(v, pointer);
    if (!(x > 0.0)) fail(pointer, "expected a number > 0");
    return x;
  }
  engine::Vec3 vec3(const json& v, const std::string& pointer) const {
    if (!v.is_array() || v.size() != 3) fail(pointer, "expected [x, y, z]");
    return {number(v[0], pointer + "/0"), number(v[1], pointer + "/1"), number(v[2], pointer + "/2")};
  }
  const json& field(const json& object, const std::string& name, const std::string& pointer) const {
    const auto it = object.find(name);
    if (it == object.end()) fail(pointer + "/" + name, "missing");
    return *it;
  }
};

std::vector<engine::ClumpTemplate> read_templates(const StateReader& r, const json& doc) {
  std::vector<engine::ClumpTemplate> templates;
  const auto it = doc.find("templates");
  if (it == doc.end() || it->is_null()) return templates;
  if (!it->is_object()) r.fail("/templates", "expected an object of templates by name");
  for (const auto& [name, item] : it->items()) {
    const std::string pointer = "/templates/" + name;
    const json& spheres = r.field(item, "spheres", pointer);
    if (!spheres.is_array() || spheres.empty()) r.fail(pointer + "/spheres", "expected a non-empty array");
    engine::ClumpTemplate t{name, {}};
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const std::string p = pointer + "/spheres/" + std::to_string(i);
      t.spheres.push_back({r.vec3(r.field(spheres[i], "centre", p), p + "/centre"),
                           r.positive(r.field(spheres[i], "radius", p), p + "/radius")});
    }
    templates.push_back(std::move(t));
  }
  return templates;
}

engine::ParticleArrays read_particles(const StateReader& r, const json& doc,
                                      const std::vector<engine::ClumpTemplate>& templates) {
  const auto it = doc.find("particles");
  if (it == doc.end()) r.fail("/particles", "missing: a state without particles cannot be drawn");
  if (!it->is_array() || it->empty()) r.fail("/particles", "expected a non-empty array of particles");
  engine::ParticleArrays p;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& item = (*it)[i];
    const std::string pointer = "/particles/" + std::to_string(i);
    if (!item.is_object()) r.fail(pointer, "expected an object");
    p.id.push_back(item.contains("id") ? static_cast<std::uint32_t>(r.number(item["id"], pointer + "/id"))
                                       : static_cast<std::uint32_t>(i));
    p.position.push_back(r.vec3(r.field(item, "position", pointer), pointer + "/position"));
    p.velocity.push_back(item.contains("velocity") ? r.vec3(item["velocity"], pointer + "/velocity")
                                                   : engine::Vec3::Zero());
    p.angular_velocity.push_back(item.contains("angular_velocity")
                                     ? r.vec3(item["angular_velocity"], pointer + "/angular_velocity")
                                     : engine::Vec3::Zero());
    p.principal_frame.push_back(Eigen::Quaterniond::Identity());
    p.active.push_back(1);
    if (item.contains("template")) {
      const json& name = item["template"];
      if (!name.is_string()) r.fail(pointer + "/template", "expected a template name");
      const auto found =
          std::find_if(templates.begin(), templates.end(),
                       [&](const engine::ClumpTemplate& t) { return t.name == name.get<std::string>(); });
      if (found == templates.end()) {
        r.fail(pointer + "/template", "template '" + name.get<std::string>() + "' is not in /templates");
      }
      p.clump_template.push_back(static_cast<std::int32_t>(found - templates.begin()));
      p.scale.push_back(item.contains("scale") ? r.positive(item["scale"], pointer + "/scale") : 1.0);
      p.radius.push_back(0.0);
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      if (item.contains("orientation")) {
        const json& o = item["orientation"];
        if (!o.is_array() || o.size() != 4) r.fail(pointer + "/orientation", "expected [w, x, y, z]");
        const std::string op = pointer + "/orientation/";
        q = Eigen::Quaterniond(r.number(o[0], op + "0"), r.number(o[1], op + "1"), r.number(o[2], op + "2"),
                               r.number(o[3], op + "3"));
        if (!(q.norm() > 0.0)) r.fail(pointer + "/orientation", "expected a non-zero quaternion");
        q.normalize();
      }
      // The file gives the template frame's orientation; with an identity principal frame the engine's
      // template_orientation() returns it unchanged.
      p.orientation.push_back(q);
    } else {
      p.clump_template.push_back(engine::kLoneSphere);
      p.scale.push_back(1.0);
      p.radius.push_back(r.positive(r.field(item, "radius", pointer), pointer + "/radius"));
      p.orientation.push_back(Eigen::Quaterniond::Identity());
    }
  }
  return p;
}

std::vector<engine::WallSpec> read_walls(const StateReader& r, const json& doc) {
  std::vector<engine::WallSpec> walls;
  const auto it = doc.find("walls");
  if (it == doc.end() || it->is_null()) return walls;
  if (!it->is_array()) r.fail("/walls", "expected an array");
  for (std::size_t i = 0; i < it->size(); ++i) {
    const json& item = (*it)[i];
    const std::string pointer = "/walls/" + std::to_string(i);
    const json& type = r.field(item, "type", pointer);
    engine::WallSpec wall;
    if (type == "plane") {
      const engine::Vec3 n = r.vec3(r.field(item, "normal", pointer), pointer + "/normal");
      if (!(n.norm() > 0.0)) r.fail(pointer + "/normal", "expected a non-zero vector");
      wall.shape =
          engine::PlaneShape{r.vec3(r.field(item, "point", pointer), pointer + "/point"), n.normalized()};
    } else if (type == "cylinder") {
      const engine::Vec3 axis = r.vec3(r.field(item, "axis", pointer), pointer + "/axis");
      if (!(axis.norm() > 0.0)) r.fail(pointer + "/axis", "expected a non-zero vector");
      wall.shape =
          engine::CylinderShape{r.vec3(r.field(item, "base", pointer), pointer + "/base"), axis.normalized(),
                                r.positive(r.field(item, "radius", pointer), pointer + "/radius"),
                                r.positive(r.field(item, "height", pointer), pointer + "/height")};
    } else if (type == "mesh") {
      const json& stl = r.field(item, "stl", pointer);
      if (!stl.is_string()) r.fail(pointer + "/stl", "expected a path");
      fs::path file = stl.get<std::string>();
      if (file.is_relative() && !fs::exists(file)) file = fs::path(r.path).parent_path() / file;
      engine::MeshShape mesh;
      try {
        mesh.mesh = engine::read_stl(file.string());
      } catch (const engine::SceneError& error) {
        // A picture without a sleeper is still worth having; say so rather than refuse the state.
        std::cerr << "warning: " << pointer << ": mesh wall left out: " << error.what() << "\n";
        continue;
      }
      mesh.source = file.string();
      if (item.contains("displacement")) {
        const engine::Vec3 d = r.vec3(item["displacement"], pointer + "/displacement");
        for (engine::Vec3& v : mesh.mesh.vertices) v += d;
      }
      wall.shape = std::move(mesh);
    } else {
      r.fail(pointer + "/type", "expected \"plane\", \"cylinder\" or \"mesh\"");
    }
    walls.push_back(std::move(wall));
  }
  return walls;
}

/// Reads a ballast-state-1 file or a result.json with particles (and templates and walls when it has clumps
/// and walls). Throws SceneInputError naming the path and the JSON pointer.
render::ParticleState read_state_file(const std::string& path) {
  const StateReader r{path};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneInputError("state " + path + ": cannot open the file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& error) {
    throw SceneInputError("state " + path + ": not JSON: " + error.what());
  }
  if (!doc.is_object()) r.fail("", "expected an object");
  if (const auto f = doc.find("format"); f != doc.end() && *f != "ballast-state-1") {
    r.fail("/format", "expected \"ballast-state-1\", got " + f->dump());
  }
  render::ParticleState state;
  state.templates = read_templates(r, doc);
  state.particles = read_particles(r, doc, state.templates);
  state.walls = read_walls(r, doc);
  return state;
}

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
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192) {
    throw UsageError("--size: bad size '" + text +
                     "' (expected WIDTHxHEIGHT, 1..8192 pixels each, e.g. 1024x768)");
  }
  request.width = w;
  request.height = h;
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

  render::ParticleState state = read_state_file(*state_path);
  if (!draw_walls) state.walls.clear();
  if (vtu_path) {
    render::write_vtu_file(*vtu_path, render::expand_spheres(state));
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
