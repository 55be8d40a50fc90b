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
  static const std::unique_ptr<scene::SchemaValidator> loop = compile("loop_job.schema.json");
  static const std::unique_ptr<scene::SchemaValidator> lateral = compile("lateral_job.schema.json");
  if (name == "loop") return *loop;
  if (name == "lateral") return *lateral;
  if (name == "repose") return *repose;
  if (name == "verification") return *verification;
  if (name == "calibration") return *calibration;
  return *envelope;
}

// Deeper than any request needs (a clump template's sphere centre is 7 levels down): the schema checks and
// the finite-number scan recurse through the document, so an absurdly nested body would exhaust the stack.
constexpr int kMaxDepth = 64;

/// Refuses a body nested deeper than kMaxDepth, from its text, before anything recurses through it.
void check_depth(const std::string& body) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) {
        throw HttpError(
            400, "Request nested too deeply",
            "the body nests arrays and objects more than " + std::to_string(kMaxDepth) + " levels deep",
            json::array({{{"pointer", ""},
                          {"detail", "nested more than " + std::to_string(kMaxDepth) +
                                         " levels deep at byte " + std::to_string(i)}}}));
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace

jobs::JobRequest validate_job_request(const std::string& body) {
  check_depth(body);
  json doc;
  try {
    doc = json::parse(body);
  } catch (const json::parse_error& error) {
    throw HttpError(400, "Malformed JSON", std::string("the body is not valid JSON: ") + error.what(),
                    json::array({{{"pointer", ""}, {"detail", "not valid JSON at byte " + std::to_string(error.byte)}}}));
  } catch (const json::exception& error) {
    // The parser's other refusal: a number too large for a double (1e999) is out_of_range, not parse_error.
    throw HttpError(400, "Malformed JSON", std::string("the body cannot be read: ") + error.what(),
                    json::array({{{"pointer", ""}, {"detail", error.what()}}}));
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
