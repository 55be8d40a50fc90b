#pragma once
/// The HTTP API of the job service under /api/v1 (schemas/openapi.json describes it): one table of routes,
/// every error answered as problem+json by problem.cpp; and the web page's static files at /.
/// cpp-httplib stays inside api_server.cpp.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "jobs/service.hpp"

namespace ballast::server {

/// A route as the OpenAPI document names it: method ("get", "post") and path template.
struct RouteSpec {
  std::string method;  ///< lower case, as OpenAPI keys operations
  std::string path;    ///< "/api/v1/jobs/{id}"
};

/// What the server serves besides the service's API.
struct ApiOptions {
  std::size_t max_body_bytes = 8u << 20;  ///< larger request bodies get 413
  std::string data_dir = "ballast-data";  ///< the service's data folder (run folders and their snapshots)
  std::string web_dir;                    ///< static files served at / (the web page); empty: none
  /// With a token, every write (POST) must carry "Authorization: Bearer TOKEN" or gets 401; empty: none.
  std::string token;
  /// With a token, the API's reads need it too (the web page's files stay open so it can ask for it).
  bool token_for_reads = false;
};

/// Whether "Authorization: Bearer ..." names `token`, compared in time that does not depend on where the
/// two differ (so the answer's timing does not leak the token a byte at a time).
bool bearer_matches(const std::string& authorization, const std::string& token);

/// The server over one service.
class ApiServer {
 public:
  /// Routes every request to `service`. Throws std::runtime_error when `web_dir` is given but is not a folder.
  explicit ApiServer(jobs::Service& service, ApiOptions options = {});
  ~ApiServer();
  ApiServer(const ApiServer&) = delete;
  ApiServer& operator=(const ApiServer&) = delete;
  /// Binds to host:port (port 0: any free port); returns the port, or -1 when it cannot bind.
  int bind(const std::string& host, int port);
  /// Serves until stop(); returns false if the socket failed.
  bool listen();
  /// Stops listen() from another thread (not a signal handler).
  void stop();
  /// Every route the server registers, in registration order.
  static std::vector<RouteSpec> routes();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ballast::server
