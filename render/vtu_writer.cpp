#include "render/vtu_writer.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace ballast::render {

namespace {

/// One DataArray element; `write_values` prints the values, separated by spaces.
template <typename Write>
void data_array(std::ostream& out, const char* type, const char* name, int components, Write write_values) {
  out << "        <DataArray type=\"" << type << "\"";
  if (name) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"ascii\">\n";
  write_values();
  out << "\n        </DataArray>\n";
}

}  // namespace

void write_vtu(std::ostream& out, const SphereSet& s) {
  const std::size_t n = s.count();
  out.precision(9);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
      << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  auto each = [&](auto print) {
    for (std::size_t i = 0; i < n; ++i) {
      out << (i % 8 ? " " : (i ? "\n" : ""));
      print(i);
    }
  };
  data_array(out, "Float64", "radius", 1, [&] { each([&](std::size_t i) { out << s.radius[i]; }); });
  data_array(out, "UInt32", "body_id", 1, [&] { each([&](std::size_t i) { out << s.body_id[i]; }); });
  data_array(out, "Float64", "velocity", 3, [&] {
    each([&](std::size_t i) {
      out << s.velocity[i].x() << ' ' << s.velocity[i].y() << ' ' << s.velocity[i].z();
    });
  });
  data_array(out, "Float64", "speed", 1, [&] { each([&](std::size_t i) { out << s.velocity[i].norm(); }); });
  data_array(out, "Float64", "size", 1, [&] { each([&](std::size_t i) { out << s.size[i]; }); });
  out << "      </PointData>\n      <Points>\n";
  data_array(out, "Float64", "position", 3, [&] {
    each([&](std::size_t i) { out << s.centre[i].x() << ' ' << s.centre[i].y() << ' ' << s.centre[i].z(); });
  });
  out << "      </Points>\n      <Cells>\n";
  // VTK_VERTEX (type 1): cell i is point i; offsets are where each cell's connectivity ends.
  data_array(out, "Int64", "connectivity", 1, [&] { each([&](std::size_t i) { out << i; }); });
  data_array(out, "Int64", "offsets", 1, [&] { each([&](std::size_t i) { out << i + 1; }); });
  data_array(out, "UInt8", "types", 1, [&] { each([&](std::size_t) { out << 1; }); });
  out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

void write_vtu_file(const std::string& path, const SphereSet& spheres) {
  const std::filesystem::path target(path);
  const std::filesystem::path aside = target.string() + ".partial";
  {
    std::ofstream out(aside, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + path);
    write_vtu(out, spheres);
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + path);
  }
  std::error_code error;
  std::filesystem::rename(aside, target, error);
  if (error) {
    std::filesystem::remove(aside);
    throw std::runtime_error("cannot write " + path + ": " + error.message());
  }
}

}  // namespace ballast::render
