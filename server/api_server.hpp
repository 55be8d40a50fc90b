#pragma once
/// The HTTP API of the job service under /api/v1 (schemas/openapi.json describes it): one table of routes,
/// every error answered as problem+json by problem.cpp. cpp-httplib stays inside api_server.cpp.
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

/// The server over one service.
class ApiServer {
 public:
  /// Routes every request to `service`; bodies above `max_body_bytes` get 413.
  explicit ApiServer(jobs::Service& service, std::size_t max_body_bytes = 8u << 20);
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
