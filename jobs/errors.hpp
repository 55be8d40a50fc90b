#pragma once
/// The errors of the job service that callers tell apart: a request that cannot be used (with the JSON
/// pointer of the offending value), something that does not exist, and an action the job's state forbids.
/// The server turns each into one HTTP status in one place (server/problem.cpp).
#include <stdexcept>
#include <string>

namespace ballast::jobs {

/// A job request that is well-formed JSON but cannot be run; pointer is RFC 6901 ("" for the document).
class RequestError : public std::runtime_error {
 public:
  /// what() is "pointer: reason".
  RequestError(std::string pointer, std::string reason)
      : std::runtime_error((pointer.empty() ? "(document)" : pointer) + ": " + reason),
        pointer_(std::move(pointer)),
        reason_(std::move(reason)) {}
  /// The offending value's JSON pointer.
  const std::string& pointer() const { return pointer_; }
  /// Why it was refused.
  const std::string& reason() const { return reason_; }

 private:
  std::string pointer_, reason_;
};

/// A job or run id that the store does not hold.
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An action the current state does not allow (cancelling a finished job, the surface of a repose job).
class Conflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The queue holds as many unfinished jobs as the service takes (ServiceOptions::max_unfinished_jobs): a
/// new one must wait, not pile up without end.
class QueueFull : public std::runtime_error {
 public:
  QueueFull(const std::string& what, int retry_after_seconds)
      : std::runtime_error(what), retry_after_seconds_(retry_after_seconds) {}
  /// When to try again, for the Retry-After header.
  int retry_after_seconds() const { return retry_after_seconds_; }

 private:
  int retry_after_seconds_;
};

/// The database could not be read or written; the message has SQLite's reason.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ballast::jobs
