// `ballast shapes`: the built-in ballast shapes (or one STL stone) filled with spheres, as a table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/ballast_shapes.hpp"
#include "engine/triangle_mesh.hpp"

namespace ballast::cli {

namespace {

/// The value of an option given as "--name VALUE" or "--name=VALUE"; advances i past it.
std::optional<std::string> option_value(const std::vector<std::string>& args, std::size_t& i,
                                        const std::string& name) {
  if (args[i] == name) {
    if (i + 1 == args.size()) throw UsageError(name + " needs a value");
    return args[++i];
  }
  if (args[i].rfind(name + "=", 0) == 0) return args[i].substr(name.size() + 1);
  return std::nullopt;
}

void print_header() {
  std::printf("%-18s %7s %10s %10s %8s %7s %7s %7s %6s %6s %8s %8s\n", "shape", "spheres", "mesh_m3", "clump_m3",
              "error_%", "L_m", "I_m", "S_m", "I/L", "S/I", "sieve_m", "rmin/sv");
}

void print_row(const engine::FilledShape& s) {
  const engine::Vec3& d = s.principal_dimensions;
  // The smallest sphere over the sieve size: the time step of a clump run scales with it.
  double smallest = s.clump.spheres.front().radius;
  for (const engine::TemplateSphere& sphere : s.clump.spheres) smallest = std::min(smallest, sphere.radius);
  std::printf("%-18s %7zu %10.4g %10.4g %8.2f %7.4f %7.4f %7.4f %6.3f %6.3f %8.4f %8.3f\n", s.clump.name.c_str(),
              s.clump.spheres.size(), s.mesh_volume, s.clump_volume, s.volume_error_pct, d[0], d[1], d[2],
              s.elongation, s.flatness, s.sieve_size, smallest / s.sieve_size);
}

}  // namespace

int shapes_command(const std::vector<std::string>& args) {
  engine::ShapeFillSettings settings;
  std::optional<std::string> stl;
  std::optional<double> scale;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (const auto value = option_value(args, i, "--spheres")) {
      const double n = parse_number("--spheres", *value);
      if (n < 1 || n > 10000 || n != std::floor(n)) {
        throw UsageError("--spheres: '" + *value + "' must be a whole number from 1 to 10000");
      }
      settings.spheres = static_cast<int>(n);
    } else if (const auto ratio = option_value(args, i, "--min-radius-ratio")) {
      settings.min_radius_ratio = parse_number("--min-radius-ratio", *ratio);
      if (!(settings.min_radius_ratio >= 0.0 && settings.min_radius_ratio <= 1.0)) {
        throw UsageError("--min-radius-ratio: '" + *ratio + "' must be within 0..1");
      }
    } else if (const auto path = option_value(args, i, "--stl")) {
      if (path->empty()) throw UsageError("--stl needs a file");
      stl = *path;
    } else if (const auto factor = option_value(args, i, "--scale")) {
      scale = parse_number("--scale", *factor);
      if (!(*scale > 0.0)) throw UsageError("--scale: '" + *factor + "' must be > 0");
    } else {
      throw UsageError("shapes: unknown argument '" + args[i] + "'");
    }
  }
  if (scale && !stl) throw UsageError("--scale applies to an --stl file only");

  // Everything is filled before anything is printed, so a bad STL file leaves no half table behind.
  std::vector<engine::FilledShape> rows;
  if (stl) {
    // The STL's own stem names the shape, as it would name a clump template.
    const engine::TriangleMesh mesh = engine::read_stl(*stl, scale.value_or(1.0));
    rows.push_back(engine::fill_with_spheres(mesh, std::filesystem::path(*stl).stem().string(), settings));
  } else {
    for (const std::string& name : engine::builtin_shape_names()) {
      rows.push_back(engine::builtin_shape(name, settings));
    }
  }
  print_header();
  for (const engine::FilledShape& row : rows) print_row(row);
  return kExitOk;
}

}  // namespace ballast::cli
