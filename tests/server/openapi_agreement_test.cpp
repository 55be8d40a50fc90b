// The server and schemas/openapi.json describe the same API: the same routes, and responses of the running
// server (in process, a real tiny repose run) that validate against the document's schemas.
#include <catch2/catch.hpp>
#include <set>

#include "jobs/service.hpp"
#include "scene/json_fields.hpp"
#include "server/api_server.hpp"
#include "server/schemas.hpp"
#include "server_test_support.hpp"

using namespace ballast;
using nlohmann::json;

TEST_CASE("every route the server registers is in the OpenAPI document, and no other", "[server][openapi]") {
  const json doc = json::parse(server::schema_text("openapi.json"));
  std::set<std::pair<std::string, std::string>> documented, registered;
  for (const auto& [path, operations] : doc.at("paths").items()) {
    for (const auto& [method, operation] : operations.items()) {
      documented.insert({method, path});
      CHECK(operation.contains("operationId"));
      CHECK(operation.at("responses").size() > 0);
    }
  }
  for (const server::RouteSpec& r : server::ApiServer::routes()) registered.insert({r.method, r.path});
  CHECK(documented == registered);
  CHECK(registered.size() == 10);
}

TEST_CASE("the OpenAPI document's schemas compile, and the request schemas it names are embedded", "[server][openapi]") {
  const json doc = json::parse(server::schema_text("openapi.json"));
  for (const auto& [name, schema] : doc.at("components").at("schemas").items()) {
    INFO(name);
    CHECK_NOTHROW(test::schema_at("/components/schemas/" + name));
  }
  CHECK_NOTHROW(test::response_validator("/api/v1/jobs", "post", 201, "application/json"));
}

TEST_CASE("responses of a running server validate against the document", "[server][openapi]") {
  test::ServiceDir dir("openapi");
  jobs::Service service({dir.db(), dir.data(), 1});
  server::ApiServer api(service);
  const int port = api.bind("127.0.0.1", 0);
  REQUIRE(port > 0);
  service.start();
  std::thread http([&] { api.listen(); });
  httplib::Client client("127.0.0.1", port);

  const auto check = [&](const std::string& doc_path, const char* method, const httplib::Result& r, int status) {
    REQUIRE(r);
    INFO(method << " " << doc_path << " -> " << r->status << " " << r->body);
    REQUIRE(r->status == status);
    const std::string type = r->get_header_value("Content-Type");
    CHECK_NOTHROW(test::response_validator(doc_path, method, status, type).validate(json::parse(r->body)));
    return json::parse(r->body);
  };

  check("/api/v1/health", "get", client.Get("/api/v1/health"), 200);
  const json created = check("/api/v1/jobs", "post",
                             client.Post("/api/v1/jobs", test::job_data("tiny_repose_job.json").dump(), "application/json"), 201);
  const std::string url = created.at("url");
  REQUIRE(test::wait_for([&] {
    const auto r = client.Get(url.c_str());
    return r && json::parse(r->body).at("state") != "queued";
  }, 30));
  check("/api/v1/jobs/{id}", "get", client.Get(url.c_str()), 200);  // running, with progress
  REQUIRE(test::wait_for([&] { return json::parse(client.Get(url.c_str())->body).at("state") == "succeeded"; }, 120));
  json job = check("/api/v1/jobs/{id}", "get", client.Get(url.c_str()), 200);
  // The validation has teeth: a job without its state, or with an unknown one, is refused.
  const auto job_schema = test::response_validator("/api/v1/jobs/{id}", "get", 200, "application/json");
  job["state"] = "exploded";
  CHECK_THROWS(job_schema.validate(job));
  job.erase("state");
  CHECK_THROWS(job_schema.validate(job));
  check("/api/v1/jobs", "get", client.Get("/api/v1/jobs?state=succeeded&kind=repose&limit=5"), 200);
  const json runs = check("/api/v1/jobs/{id}/runs", "get", client.Get((url + "/runs").c_str()), 200);
  check("/api/v1/runs/{id}", "get", client.Get(runs.at("runs").at(0).at("url").get<std::string>().c_str()), 200);
  check("/api/v1/jobs/{id}/cancel", "post", client.Post((url + "/cancel").c_str()), 409);
  check("/api/v1/jobs/{id}/surface", "get", client.Get((url + "/surface").c_str()), 409);
  check("/api/v1/jobs/{id}", "get", client.Get("/api/v1/jobs/999"), 404);
  check("/api/v1/runs/{id}", "get", client.Get("/api/v1/runs/99999999999999999999"), 404);
  check("/api/v1/jobs", "get", client.Get("/api/v1/jobs?limit=0"), 400);
  check("/api/v1/jobs", "post", client.Post("/api/v1/jobs", "{\"kind\": \"repose\", \"repose\": {\"seed\": -1}}", "application/json"), 400);
  api.stop();
  http.join();
  service.stop();
}
