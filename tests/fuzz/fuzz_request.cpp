// libFuzzer target: a POST /jobs body, validated and normalised as the service does before it queues a job
// (depth and JSON syntax, the envelope's and the kind's schemas, then the checks a schema cannot make, which
// build the repose and lateral configs). Any input must come back as a request or as one of the three
// refusals the server answers with 400 (HttpError, SceneFileError, RequestError): another exception would be
// a 500. A refusal must become a problem document that can be sent, and an accepted request's stored form
// (what a worker and a restarted service read back) must normalise to the same request.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "jobs/errors.hpp"
#include "jobs/job_request.hpp"
#include "scene/json_fields.hpp"
#include "server/problem.hpp"
#include "server/request_validation.hpp"

namespace server = ballast::server;

namespace {

/// The document the server would send for the refusal being handled (call inside a catch block).
void send_problem() {
  const server::Problem problem = server::problem_from_current_exception();
  if (problem.status != 400) {
    std::fprintf(stderr, "a bad request became status %d: %s\n", problem.status, problem.detail.c_str());
    std::abort();
  }
  (void)problem.to_json().dump(2);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  ballast::jobs::JobRequest request;
  try {
    request = server::validate_job_request(body);
  } catch (const server::HttpError&) {
    send_problem();
    return 0;
  } catch (const ballast::scene::SceneFileError&) {
    send_problem();
    return 0;
  } catch (const ballast::jobs::RequestError&) {
    send_problem();
    return 0;
  }
  // A loop that names a calibration job is stored with that job's model in its place (Service::submit),
  // which needs the store: its stored form is not this request's.
  if (request.full.contains("calibration_job")) return 0;
  const std::string stored = request.full.dump();
  try {
    if (ballast::jobs::stored_request(stored).full != request.full) {
      std::fprintf(stderr, "the stored request normalises to another request: %s\n", stored.c_str());
      std::abort();
    }
  } catch (const ballast::jobs::RequestError& error) {
    std::fprintf(stderr, "the stored request is refused (%s): %s\n", error.what(), stored.c_str());
    std::abort();
  }
  return 0;
}
