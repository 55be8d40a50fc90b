#pragma once
/// RFC 9457 problem details, and the one place where errors become HTTP statuses.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace ballast::server {

/// An error the HTTP layer raises itself (malformed JSON, a bad query parameter, an unknown route).
class HttpError : public std::runtime_error {
 public:
  /// `errors` is the problem's "errors" array ({"pointer" or "parameter", "detail"} objects).
  HttpError(int status, std::string title, const std::string& detail, nlohmann::json errors = nlohmann::json::array())
      : std::runtime_error(detail), status(status), title(std::move(title)), errors(std::move(errors)) {}
  int status;
  std::string title;
  nlohmann::json errors;
};

/// A problem document: {"type", "title", "status", "detail", "errors"}.
struct Problem {
  int status = 500;
  std::string title, detail;
  nlohmann::json errors = nlohmann::json::array();
  /// The document, its "type" a URI naming the kind of problem; its text is valid UTF-8 whatever the
  /// messages quoted.
  nlohmann::json to_json() const;
};

/// The problem for the exception being handled (call inside a catch block): HttpError as it says;
/// request and schema errors 400 with their JSON pointer; unknown ids 404; a state conflict 409; the store
/// 503; anything else 500.
Problem problem_from_current_exception();

/// The problem for a status the router itself produced (404 no route, 413 body over `max_body_bytes`, ...).
Problem problem_for_status(int status, const std::string& path, std::size_t max_body_bytes);

/// `text` with every byte that is not part of valid UTF-8 replaced by U+FFFD, so that it can be sent as
/// JSON (nlohmann's dump throws on invalid UTF-8). Messages may quote bytes of a malformed body or a file.
std::string valid_utf8(const std::string& text);

/// The media type of problem documents.
inline constexpr const char* kProblemMediaType = "application/problem+json";

}  // namespace ballast::server
