#include "server/problem.hpp"

#include <exception>

#include "jobs/errors.hpp"
#include "scene/json_fields.hpp"

namespace ballast::server {

using nlohmann::json;

namespace {

const char* slug(int status) {
  switch (status) {
    case 400: return "bad-request";
    case 404: return "not-found";
    case 405: return "method-not-allowed";
    case 409: return "conflict";
    case 413: return "payload-too-large";
    case 415: return "unsupported-media-type";
    case 429: return "too-many-requests";
    case 503: return "unavailable";
    default: return status < 500 ? "client-error" : "server-error";
  }
}

Problem pointed(int status, const std::string& title, const std::string& pointer, const std::string& reason) {
  Problem p{status, title, (pointer.empty() ? "(document)" : pointer) + ": " + reason, json::array()};
  p.errors.push_back({{"pointer", pointer}, {"detail", reason}});
  return p;
}

}  // namespace

std::string valid_utf8(const std::string& text) {
  return json::parse(json(text).dump(-1, ' ', false, json::error_handler_t::replace)).get<std::string>();
}

json Problem::to_json() const {
  const json doc = {{"type", std::string("https://ballast.invalid/problems/") + slug(status)},
                    {"title", title},
                    {"status", status},
                    {"detail", detail},
                    {"errors", errors}};
  // A parse error quotes the bytes it stopped at, which may be the invalid UTF-8 it refused.
  return json::parse(doc.dump(-1, ' ', false, json::error_handler_t::replace));
}

Problem problem_from_current_exception() {
  try {
    throw;
  } catch (const HttpError& e) {
    return {e.status, e.title, e.what(), e.errors};
  } catch (const scene::SceneFileError& e) {
    return pointed(400, "The request does not match its schema", e.pointer(), e.reason());
  } catch (const jobs::RequestError& e) {
    return pointed(400, "The request cannot be run", e.pointer(), e.reason());
  } catch (const jobs::NotFound& e) {
    return {404, "Not found", e.what(), json::array()};
  } catch (const jobs::Conflict& e) {
    return {409, "Conflict with the job's state", e.what(), json::array()};
  } catch (const jobs::QueueFull& e) {
    return {429, "Too many unfinished jobs", e.what(), json::array()};
  } catch (const jobs::StoreError& e) {
    return {503, "The database is unavailable", e.what(), json::array()};
  } catch (const std::exception& e) {
    return {500, "Internal error", e.what(), json::array()};
  } catch (...) {
    return {500, "Internal error", "unknown exception", json::array()};
  }
}

Problem problem_for_status(int status, const std::string& path, std::size_t max_body_bytes) {
  switch (status) {
    case 404: return {404, "Not found", "no route " + path, json::array()};
    case 413:
      return {413, "Request body too large",
              "the body is too large: the server takes at most " + std::to_string(max_body_bytes) + " bytes",
              json::array()};
    case 405: return {405, "Method not allowed", "the method is not allowed on " + path, json::array()};
    default: return {status, "HTTP error", "status " + std::to_string(status) + " on " + path, json::array()};
  }
}

}  // namespace ballast::server
