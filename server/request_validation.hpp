#pragma once
/// A POST /jobs body turned into a normalised job request: JSON syntax, the envelope schema (which names an
/// unknown kind), the kind's schema, then the checks a schema cannot make. Each failure throws with the
/// JSON pointer of the offending value (see problem.hpp for the statuses).
#include <string>

#include "jobs/job_request.hpp"

namespace ballast::server {

/// The normalised request of `body`; throws HttpError (malformed JSON), scene::SceneFileError (schema) or
/// jobs::RequestError.
jobs::JobRequest validate_job_request(const std::string& body);

}  // namespace ballast::server
