#include "scene/particle_dump.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>

namespace ballast::scene {
namespace {

/// Reads lines and counts them, so every error can name its line.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // files written on Windows
    return true;
  }
  std::size_t number() const { return number_; }
  [[noreturn]] void fail(const std::string& reason) const {
    throw ParticleFileError("line " + std::to_string(number_) + ": " + reason);
  }

 private:
  std::istream& in_;
  std::size_t number_ = 0;
};

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string> whitespace_fields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> fields;
  for (std::string f; in >> f;) fields.push_back(f);
  return fields;
}

std::vector<std::string> comma_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(trimmed(f));
  if (!line.empty() && line.back() == ',') fields.push_back({});
  return fields;
}

double number_field(const LineReader& lines, const std::string& name, const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value)) {
    lines.fail("field '" + name + "': '" + text + "' is not a number");
  }
  return value;
}

void add_sphere(SphereCloud& cloud, const LineReader& lines, const std::string& radius_name, double x,
                double y, double z, double r) {
  if (!(r > 0.0)) lines.fail("field '" + radius_name + "': the radius must be > 0");
  cloud.centres.emplace_back(x, y, z);
  cloud.radii.push_back(r);
}

std::size_t column_of(const LineReader& lines, const std::vector<std::string>& names, const std::string& name,
                      const char* header) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string given;
    for (const std::string& n : names) {
      if (!given.empty()) given += ' ';
      given += n;
    }
    lines.fail(std::string(header) + " has no column '" + name + "' (columns: " + given + ")");
  }
  return static_cast<std::size_t>(it - names.begin());
}

bool starts_with(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }

/// The rows of one `ITEM: ATOMS` section, `count` of them, into a cloud.
SphereCloud read_atoms(LineReader& lines, const std::string& header, std::size_t count) {
  std::vector<std::string> names = whitespace_fields(header);
  names.erase(names.begin(), names.begin() + 2);  // "ITEM:" "ATOMS"
  const char* what = "ITEM: ATOMS";
  const std::size_t cx = column_of(lines, names, "x", what), cy = column_of(lines, names, "y", what),
                    cz = column_of(lines, names, "z", what), cr = column_of(lines, names, "radius", what);
  SphereCloud cloud;
  std::string line;
  for (std::size_t k = 0; k < count; ++k) {
    if (!lines.next(line)) {
      throw ParticleFileError("the last timestep is cut short: " + std::to_string(k) + " of " +
                              std::to_string(count) + " atoms after line " + std::to_string(lines.number()));
    }
    const std::vector<std::string> f = whitespace_fields(line);
    if (f.size() != names.size()) {
      lines.fail(std::to_string(f.size()) + " fields where ITEM: ATOMS names " +
                 std::to_string(names.size()));
    }
    add_sphere(cloud, lines, "radius", number_field(lines, "x", f[cx]), number_field(lines, "y", f[cy]),
               number_field(lines, "z", f[cz]), number_field(lines, "radius", f[cr]));
  }
  return cloud;
}

/// The whole number on the line after an ITEM line.
std::int64_t item_count(LineReader& lines, const char* item) {
  std::string line;
  if (!lines.next(line)) throw ParticleFileError(std::string("the file ends after ") + item);
  const std::string text = trimmed(line);
  std::int64_t value = 0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || stop != text.data() + text.size()) {
    lines.fail(std::string("'") + text + "' after " + item + " is not a whole number");
  }
  return value;
}

}  // namespace

SphereCloud read_liggghts_dump(std::istream& in) {
  LineReader lines(in);
  std::optional<SphereCloud> last;
  std::optional<std::int64_t> timestep;
  std::int64_t count = -1;
  // Lines that are not ITEM lines belong to the section before them: the box bounds, or sections (UNITS,
  // TIME) that carry nothing the heap needs. Before the first ITEM and after the atoms there are none.
  enum class Section { Start, Other, AfterAtoms } section = Section::Start;
  std::string line;
  bool any_line = false;
  while (lines.next(line)) {
    if (trimmed(line).empty()) continue;
    any_line = true;
    if (starts_with(line, "ITEM: TIMESTEP")) {
      timestep = item_count(lines, "ITEM: TIMESTEP");
      count = -1;
      section = Section::Other;
    } else if (starts_with(line, "ITEM: NUMBER OF ATOMS")) {
      count = item_count(lines, "ITEM: NUMBER OF ATOMS");
      if (count < 0) lines.fail("a negative number of atoms");
      section = Section::Other;
    } else if (starts_with(line, "ITEM: ATOMS")) {
      if (count < 0) lines.fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      last = read_atoms(lines, line, static_cast<std::size_t>(count));
      last->timestep = timestep;
      section = Section::AfterAtoms;
    } else if (starts_with(line, "ITEM:")) {
      section = Section::Other;
    } else if (section == Section::Start) {
      lines.fail("not a LIGGGHTS dump: it should begin with 'ITEM: TIMESTEP'");
    } else if (section == Section::AfterAtoms) {
      lines.fail("more atom rows than ITEM: NUMBER OF ATOMS says (" + std::to_string(count) + ")");
    }
  }
  if (!any_line) throw ParticleFileError("the file is empty");
  if (!last) throw ParticleFileError("no ITEM: ATOMS section: no timestep holds particles");
  if (last->centres.empty()) throw ParticleFileError("the last timestep holds no particles");
  return *last;
}

SphereCloud read_sphere_csv(std::istream& in) {
  LineReader lines(in);
  std::string line;
  std::vector<std::string> names;
  while (names.empty() && lines.next(line)) {
    if (!trimmed(line).empty()) names = comma_fields(line);
  }
  if (names.empty()) throw ParticleFileError("the file is empty: it needs a header x,y,z,r");
  const char* what = "the header";
  const std::size_t cx = column_of(lines, names, "x", what), cy = column_of(lines, names, "y", what),
                    cz = column_of(lines, names, "z", what), cr = column_of(lines, names, "r", what);
  SphereCloud cloud;
  while (lines.next(line)) {
    if (trimmed(line).empty()) continue;
    const std::vector<std::string> f = comma_fields(line);
    if (f.size() != names.size()) {
      lines.fail(std::to_string(f.size()) + " fields where the header names " + std::to_string(names.size()));
    }
    add_sphere(cloud, lines, "r", number_field(lines, "x", f[cx]), number_field(lines, "y", f[cy]),
               number_field(lines, "z", f[cz]), number_field(lines, "r", f[cr]));
  }
  if (cloud.centres.empty()) throw ParticleFileError("no particles after the header");
  return cloud;
}

ParticleFileFormat guess_particle_file_format(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".csv") return ParticleFileFormat::Csv;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (!trimmed(line).empty()) break;
  }
  return starts_with(trimmed(line), "ITEM:") ? ParticleFileFormat::LiggghtsDump : ParticleFileFormat::Csv;
}

SphereCloud read_sphere_file(const std::string& path, ParticleFileFormat format) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) throw ParticleFileError("is a folder, not a file");
  std::ifstream in(path);
  if (!in) throw ParticleFileError(std::string("cannot be opened (") + std::strerror(errno) + ")");
  return format == ParticleFileFormat::Csv ? read_sphere_csv(in) : read_liggghts_dump(in);
}

engine::HeapMeasurement measure_sphere_heap(const SphereCloud& spheres, const HeapPlacement& placement,
                                            const engine::HeapRule& rule) {
  engine::HeapInput in;
  in.centres = spheres.centres;
  in.radii = spheres.radii;
  in.body.resize(spheres.centres.size());
  in.body_sizes.resize(spheres.centres.size());
  for (std::size_t k = 0; k < spheres.centres.size(); ++k) {
    in.body[k] = static_cast<std::uint32_t>(k);
    in.body_sizes[k] = 2.0 * spheres.radii[k];  // a sphere's sieve size is its diameter
  }
  in.axis_point = placement.axis_point;
  in.cylinder_radius = placement.cylinder_radius;
  in.floor_z = placement.floor_z;
  return engine::measure_heap(in, rule);
}

}  // namespace ballast::scene
