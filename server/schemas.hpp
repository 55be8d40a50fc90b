#pragma once
/// The JSON Schemas the server checks requests against and the OpenAPI document, embedded at build time
/// from schemas/ so that the server needs no file beside it.
#include <map>
#include <string>

namespace ballast::server {

/// Every embedded document by its file name ("job_request.schema.json", "openapi.json", and the repose,
/// scene and lab schemas they refer to), for resolving "$ref"s.
const std::map<std::string, std::string>& schema_documents();

/// The text of one embedded document; throws std::out_of_range for an unknown name.
const std::string& schema_text(const std::string& name);

}  // namespace ballast::server
