// `ballast measure-heap`: a heap given as sphere positions and radii from any code (a LIGGGHTS dump, a CSV of
// x, y, z, r) measured with the repose test's own rule, so peers' heaps and scanned lab heaps compare alike.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/errors.hpp"
#include "scene/particle_dump.hpp"

namespace ballast::cli {

namespace {

constexpr const char* kUsage = R"(usage: ballast measure-heap FILE [options]

Measures a heap of spheres with the repose test's rule (engine/heap_measurement.cpp): the heap grows from
the spheres over the cylinder's disc through every sphere within one mean size of it (strays left out);
H is the highest top above the floor, L_i the heap's reach along n directions, alpha = arctan(n H / sum L_i)
(seed paper, Eq. 2), and a slope fit of the free surface. Every sphere is its own particle, its size its
diameter.
FILE is a LIGGGHTS `dump custom` text file with columns x y z radius (named by its ITEM: ATOMS header; the
last timestep counts) or a CSV with a header naming x,y,z,r (metres; more columns are ignored).
  --format csv|liggghts   default: csv for a .csv name, else liggghts if the file begins with "ITEM:"
  --directions N          measuring directions, the first along +x (default 4)
  --cylinder-radius R     m, the test cylinder's radius: the disc the heap grows from (default 0.125)
  --axis X,Y              m, where the cylinder's axis stood (default 0,0)
  --floor Z               m, the floor's height (default 0)
  --json                  print the measurement as JSON (as in a repose result.json) instead of text
Exit codes: 0 measured (also when there is no heap: the reason is printed), 2 bad input or options.
)";

struct MeasureOptions {
  std::string path;
  std::optional<scene::ParticleFileFormat> format;
  scene::HeapPlacement placement;
  engine::HeapRule rule;
  bool json = false;
};

std::string value_after(const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 == args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

engine::Vec3 parse_axis(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw UsageError("--axis: '" + text + "' must be X,Y in metres");
  return {parse_number("--axis", text.substr(0, comma)), parse_number("--axis", text.substr(comma + 1)), 0.0};
}

int parse_directions(const std::string& text) {
  const double n = parse_number("--directions", text);
  if (n < 1 || n > 360 || n != std::floor(n)) {
    throw UsageError("--directions: '" + text + "' must be a whole number from 1 to 360");
  }
  return static_cast<int>(n);
}

MeasureOptions parse_options(const std::vector<std::string>& args) {
  MeasureOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--format") {
      const std::string f = value_after(args, i);
      if (f == "csv") {
        o.format = scene::ParticleFileFormat::Csv;
      } else if (f == "liggghts") {
        o.format = scene::ParticleFileFormat::LiggghtsDump;
      } else {
        throw UsageError("--format: '" + f + "' must be csv or liggghts");
      }
    } else if (a == "--directions") {
      o.rule.directions = parse_directions(value_after(args, i));
    } else if (a == "--cylinder-radius") {
      const std::string text = value_after(args, i);
      o.placement.cylinder_radius = parse_number("--cylinder-radius", text);
      if (!(o.placement.cylinder_radius > 0.0))
        throw UsageError("--cylinder-radius: '" + text + "' must be > 0");
    } else if (a == "--axis") {
      o.placement.axis_point = parse_axis(value_after(args, i));
    } else if (a == "--floor") {
      o.placement.floor_z = parse_number("--floor", value_after(args, i));
    } else if (a == "--json") {
      o.json = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("measure-heap: unknown option '" + a + "'");
    } else if (!o.path.empty()) {
      throw UsageError("measure-heap takes one file");
    } else {
      o.path = a;
    }
  }
  if (o.path.empty()) throw UsageError("measure-heap needs a file (a LIGGGHTS dump or a CSV of x,y,z,r)");
  return o;
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json numbers_or_null(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(number_or_null(v));
  return out;
}

const char* format_name(scene::ParticleFileFormat f) {
  return f == scene::ParticleFileFormat::Csv ? "csv" : "liggghts";
}

void print_json(const MeasureOptions& o, scene::ParticleFileFormat format, const scene::SphereCloud& cloud,
                const engine::HeapMeasurement& m) {
  nlohmann::json out = {
      {"file", o.path},
      {"format", format_name(format)},
      {"spheres", cloud.centres.size()},
      {"heap", m.heap},
      {"angle_of_repose_deg", m.heap ? number_or_null(m.angle_of_repose_deg) : nullptr},
      {"slope_fit_angle_deg", m.heap ? number_or_null(m.slope_fit_angle_deg) : nullptr},
      {"direction_angles_deg", numbers_or_null(m.direction_angles_deg)},
      {"slope_fit_angles_deg", numbers_or_null(m.slope_fit_angles_deg)},
      {"apex_height", m.apex_height},
      {"base_radii", m.base_radii},
      {"heap_particles", m.heap_bodies},
      {"stray_particles", m.stray_bodies},
      {"mean_size", m.mean_size},
      {"heap_rule",
       {{"directions", o.rule.directions},
        {"gap_diameters", o.rule.gap_diameters},
        {"strip_half_width_diameters", o.rule.strip_half_width_diameters},
        {"min_height_diameters", o.rule.min_height_diameters},
        {"min_heap_fraction", o.rule.min_heap_fraction}}},
      {"cylinder_radius", o.placement.cylinder_radius},
      {"axis", {o.placement.axis_point.x(), o.placement.axis_point.y()}},
      {"floor", o.placement.floor_z},
  };
  if (cloud.timestep) out["timestep"] = *cloud.timestep;
  if (!m.heap) out["heap_reason"] = m.reason;
  std::cout << out.dump(2) << "\n";
}

std::string joined(const std::vector<double>& values, double scale, const char* format) {
  std::string text;
  char cell[32];
  for (double v : values) {
    std::snprintf(cell, sizeof cell, format, v * scale);
    if (!text.empty()) text += ' ';
    text += std::isfinite(v) ? cell : "-";
  }
  return text;
}

void print_text(const MeasureOptions& o, scene::ParticleFileFormat format, const scene::SphereCloud& cloud,
                const engine::HeapMeasurement& m) {
  std::printf("%s (%s", o.path.c_str(), format_name(format));
  if (cloud.timestep) std::printf(", timestep %lld", static_cast<long long>(*cloud.timestep));
  std::printf("): %zu spheres, mean size %.4f m\n", cloud.centres.size(), m.mean_size);
  if (m.heap) {
    std::printf("angle of repose %.2f deg (Eq. 2, n = %d), slope fit %.2f deg\n", m.angle_of_repose_deg,
                o.rule.directions, m.slope_fit_angle_deg);
  } else {
    std::printf("no heap: %s\n", m.reason.c_str());
  }
  std::printf("H %.4f m\n", m.apex_height);
  std::printf("L_i %s m\n", joined(m.base_radii, 1.0, "%.4f").c_str());
  std::printf("per direction %s deg, slope fit %s deg\n", joined(m.direction_angles_deg, 1.0, "%.2f").c_str(),
              joined(m.slope_fit_angles_deg, 1.0, "%.2f").c_str());
  std::printf("heap %zu particles, strays %zu\n", m.heap_bodies, m.stray_bodies);
}

}  // namespace

int measure_heap_command(const std::vector<std::string>& args) {
  if (std::find(args.begin(), args.end(), "--help") != args.end() ||
      std::find(args.begin(), args.end(), "-h") != args.end()) {
    std::cout << kUsage;
    return kExitOk;
  }
  const MeasureOptions o = parse_options(args);
  scene::ParticleFileFormat format = scene::ParticleFileFormat::Csv;
  scene::SphereCloud cloud;
  engine::HeapMeasurement m;
  try {
    format = o.format.value_or(scene::guess_particle_file_format(o.path));
    cloud = scene::read_sphere_file(o.path, format);
    m = scene::measure_sphere_heap(cloud, o.placement, o.rule);
  } catch (const scene::ParticleFileError& error) {
    throw SceneInputError(o.path + ": " + error.what());
  } catch (const engine::SceneError& error) {
    throw SceneInputError(o.path + ": " + error.what());
  }
  if (o.json) {
    print_json(o, format, cloud, m);
  } else {
    print_text(o, format, cloud, m);
  }
  return kExitOk;
}

}  // namespace ballast::cli
