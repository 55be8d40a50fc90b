#pragma once
// What the server tests share: the job-service helpers, and validators for a response of the OpenAPI
// document picked by path, method, status and media type.
#include "jobs/jobs_test_support.hpp"
#include "scene/json_fields.hpp"
#include "server/schemas.hpp"
// Last: httplib.h's `_res` macro breaks Eigen, which the headers above may bring in.
#include <httplib.h>

#include <memory>

namespace ballast::test {

/// RFC 6901 escaping of one token (the scene library's, without its leading '/').
inline std::string pointer_token(const std::string& text) { return scene::child_pointer("", text).substr(1); }

/// A validator of the schema at `pointer` inside the OpenAPI document. The document itself is the root
/// schema, with a "$ref" to the pointer, so that its own "#/components/..." references resolve in it
/// (valijson resolves them against the root, not against a referenced document).
inline scene::SchemaValidator schema_at(const std::string& pointer) {
  nlohmann::json doc = nlohmann::json::parse(server::schema_text("openapi.json"));
  doc["$ref"] = "#" + pointer;
  return scene::SchemaValidator(doc.dump(), server::schema_documents());
}

/// The validator of the response schema the document gives for (path, method, status, media type); a
/// "$ref" to components/responses is followed. Throws when the document has no such response.
inline scene::SchemaValidator response_validator(const std::string& path, const std::string& method, int status,
                                                 const std::string& content_type) {
  const nlohmann::json doc = nlohmann::json::parse(server::schema_text("openapi.json"));
  std::string pointer = "/paths/" + pointer_token(path) + "/" + method + "/responses/" + std::to_string(status);
  nlohmann::json response = doc.at(nlohmann::json::json_pointer(pointer));
  if (response.contains("$ref")) {
    pointer = response["$ref"].get<std::string>().substr(1);
    response = doc.at(nlohmann::json::json_pointer(pointer));
  }
  const std::string type = content_type.substr(0, content_type.find(';'));
  if (!response.at("content").contains(type)) throw std::runtime_error(pointer + " has no content " + type);
  pointer += "/content/" + pointer_token(type) + "/schema";
  return schema_at(pointer);
}

}  // namespace ballast::test
