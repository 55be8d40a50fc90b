#pragma once
/// The JSON Schemas of the files `ballast` reads (schemas/*.schema.json), embedded at build time so the
/// program needs no file beside its input.
#include <string>

namespace ballast::scene {

/// The text of schemas/scene.schema.json as it was when the library was built.
const std::string& scene_schema_text();
/// The text of schemas/repose.schema.json (the repose test's CONFIG.json) as it was when the library was built.
const std::string& repose_schema_text();

/// The text of schemas/measured_data.schema.json (`ballast loop`'s measured data sets).
const std::string& measured_data_schema_text();

/// The text of schemas/lateral.schema.json (the lateral resistance test's CONFIG.json).
const std::string& lateral_schema_text();

}  // namespace ballast::scene
