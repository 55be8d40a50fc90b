#include "server/request_validation.hpp"

#include <memory>

#include "jobs/errors.hpp"
#include "scene/json_fields.hpp"
#include "server/problem.hpp"
#include "server/schemas.hpp"

namespace ballast::server {

using nlohmann::json;

namespace {

// Compiled once: valijson's parse of the schemas costs more than validating a request against them.
const scene::SchemaValidator& validator(const std::string& name) {
  static const auto compile = [](const std::string& file) {
    return std::make_unique<scene::SchemaValidator>(schema_text(file), schema_documents());
  };
  static const std::unique_ptr<scene::SchemaValidator> envelope = compile("job_request.schema.json");
  static const std::unique_ptr<scene::SchemaValidator> repose = compile("repose_job.schema.json");
  static const std::unique_ptr<scene::SchemaValidator> verification = compile("verification_job.schema.json");
  static const std::unique_ptr<scene::SchemaValidator> calibration = compile("calibration_job.schema.json");
  if (name == "repose") return *repose;
  if (name == "verification") return *verification;
  if (name == "calibration") return *calibration;
  return *envelope;
}

}  // namespace

jobs::JobRequest validate_job_request(const std::string& body) {
  json doc;
  try {
    doc = json::parse(body);
  } catch (const json::parse_error& error) {
    throw HttpError(400, "Malformed JSON", std::string("the body is not valid JSON: ") + error.what(),
                    json::array({{{"pointer", ""}, {"detail", "not valid JSON at byte " + std::to_string(error.byte)}}}));
  }
  // The schema's enum says only "Failed to match against any enum values"; name the kinds instead.
  if (doc.is_object() && doc.contains("kind") && doc["kind"].is_string() &&
      !jobs::parse_kind(doc["kind"].get<std::string>())) {
    throw jobs::RequestError("/kind", "unknown job kind '" + doc["kind"].get<std::string>() +
                                          "' (known: repose, verification, calibration)");
  }
  validator("").validate(doc);
  validator(doc.at("kind").get<std::string>()).validate(doc);
  return jobs::normalise_request(doc);
}

}  // namespace ballast::server
