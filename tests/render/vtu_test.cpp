// The .vtu file is well-formed XML (parsed by expat) with ParaView's UnstructuredGrid layout: one vertex cell
// per sphere, and every array as long as its component count times the number of points.
#include <expat.h>

#include <catch2/catch.hpp>
#include <map>
#include <sstream>

#include "render/vtu_writer.hpp"
#include "render_test_support.hpp"

namespace ballast::test {

namespace {

/// What the parse saw: the element path, attributes of the interesting elements, and each DataArray's values.
struct VtuParse {
  std::vector<std::string> stack;
  std::string root_type, version;
  long points = -1, cells = -1;
  struct Array {
    std::string parent, type;
    int components = 1;
    std::vector<std::string> values;
  };
  std::map<std::string, Array> arrays;  // by Name
  std::string current;
  std::string text;
};

void on_start(void* data, const XML_Char* name, const XML_Char** attrs) {
  auto& p = *static_cast<VtuParse*>(data);
  std::map<std::string, std::string> a;
  for (int i = 0; attrs[i]; i += 2) a[attrs[i]] = attrs[i + 1];
  const std::string element = name;
  if (element == "VTKFile") p.root_type = a["type"], p.version = a["version"];
  if (element == "Piece") p.points = std::stol(a["NumberOfPoints"]), p.cells = std::stol(a["NumberOfCells"]);
  if (element == "DataArray") {
    p.current = a["Name"];
    VtuParse::Array& array = p.arrays[p.current];
    array.parent = p.stack.empty() ? "" : p.stack.back();
    array.type = a["type"];
    if (a.count("NumberOfComponents")) array.components = std::stoi(a["NumberOfComponents"]);
    p.text.clear();
  }
  p.stack.push_back(element);
}

void on_end(void* data, const XML_Char* name) {
  auto& p = *static_cast<VtuParse*>(data);
  if (std::string(name) == "DataArray") {
    std::istringstream in(p.text);
    for (std::string word; in >> word;) p.arrays[p.current].values.push_back(word);
  }
  p.stack.pop_back();
}

void on_text(void* data, const XML_Char* s, int length) {
  static_cast<VtuParse*>(data)->text.append(s, length);
}

}  // namespace

TEST_CASE("The .vtu of a state parses and has one point and one vertex cell per sphere", "[render][vtu]") {
  render::ParticleState state = cone_of_spheres(0.06, 0.05, 0.01);
  state.particles.velocity[0] = Vec3(0.0, 0.3, 0.4);
  const render::SphereSet spheres = render::expand_spheres(state);
  const long n = static_cast<long>(spheres.count());
  REQUIRE(n > 3);
  std::ostringstream out;
  render::write_vtu(out, spheres);
  const std::string xml = out.str();

  VtuParse parse;
  XML_Parser parser = XML_ParserCreate(nullptr);
  XML_SetUserData(parser, &parse);
  XML_SetElementHandler(parser, on_start, on_end);
  XML_SetCharacterDataHandler(parser, on_text);
  const bool well_formed = XML_Parse(parser, xml.data(), static_cast<int>(xml.size()), 1) == XML_STATUS_OK;
  INFO(XML_ErrorString(XML_GetErrorCode(parser)) << " at line " << XML_GetCurrentLineNumber(parser));
  XML_ParserFree(parser);
  REQUIRE(well_formed);

  CHECK(parse.root_type == "UnstructuredGrid");
  CHECK(parse.version == "0.1");
  CHECK(parse.points == n);
  CHECK(parse.cells == n);
  const std::map<std::string, std::pair<std::string, int>> expected = {
      {"radius", {"PointData", 1}},   {"body_id", {"PointData", 1}}, {"velocity", {"PointData", 3}},
      {"speed", {"PointData", 1}},    {"size", {"PointData", 1}},    {"position", {"Points", 3}},
      {"connectivity", {"Cells", 1}}, {"offsets", {"Cells", 1}},     {"types", {"Cells", 1}}};
  for (const auto& [name, where] : expected) {
    INFO(name);
    REQUIRE(parse.arrays.count(name) == 1);
    const VtuParse::Array& array = parse.arrays[name];
    CHECK(array.parent == where.first);
    CHECK(array.components == where.second);
    CHECK(static_cast<long>(array.values.size()) == n * where.second);
  }
  // VTK_VERTEX is cell type 1; the last offset is the connectivity's length.
  for (const std::string& t : parse.arrays["types"].values) CHECK(t == "1");
  CHECK(parse.arrays["offsets"].values.back() == std::to_string(n));
  CHECK(std::stod(parse.arrays["speed"].values[0]) == Approx(0.5));
  CHECK(std::stod(parse.arrays["position"].values[2]) == Approx(spheres.centre[0].z()));
}

}  // namespace ballast::test
