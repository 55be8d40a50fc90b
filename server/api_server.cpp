#include "server/api_server.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "engine/simulation.hpp"
#include "jobs/errors.hpp"
#include "jobs/pipeline.hpp"
#include "jobs/run_table.hpp"
#include "jobs/snapshot_pictures.hpp"
#include "render/picture.hpp"
#include "server/json_views.hpp"
#include "server/problem.hpp"
#include "server/request_validation.hpp"
// Last: httplib.h defines a `_res` macro that breaks Eigen, which the headers above bring in.
#include <httplib.h>

namespace ballast::server {

using nlohmann::json;

namespace {

/// What a handler answers when all is well: a JSON body, or bytes of another media type.
struct Reply {
  Reply() = default;
  Reply(int status, json body, std::string location)
      : status(status), body(std::move(body)), location(std::move(location)) {}
  int status = 200;
  json body;
  std::string location;  ///< Location header for 201
  std::string bytes;     ///< sent instead of `body` when `media_type` is set
  std::string media_type;
  std::vector<std::pair<std::string, std::string>> headers;
};

/// What handlers reach: the service and the pictures of its runs.
struct Context {
  jobs::Service& service;
  jobs::SnapshotPictures& pictures;
};

using Handler = std::function<Reply(Context&, const httplib::Request&)>;

/// A route: the OpenAPI method and path, the regex cpp-httplib 0.11 matches (it has no path parameters),
/// and the handler.
struct Route {
  const char* method;
  const char* path;
  const char* pattern;
  Handler handler;
};

std::int64_t id_of(const httplib::Request& req, const char* what) {
  try {
    return std::stoll(req.matches[1].str());
  } catch (const std::out_of_range&) {
    throw jobs::NotFound(std::string(what) + " " + req.matches[1].str() + " does not exist");
  }
}

jobs::JobRow job_or_404(jobs::Service& s, std::int64_t id) {
  auto job = s.store().job(id);
  if (!job) throw jobs::NotFound("job " + std::to_string(id) + " does not exist");
  return *job;
}

/// The largest side of a snapshot picture served over HTTP, pixels.
constexpr int kMaxSnapshotSide = 4096;

[[noreturn]] void bad_parameter(const std::string& name, const std::string& detail) {
  throw HttpError(400, "Bad query parameter", name + ": " + detail,
                  json::array({{{"parameter", name}, {"detail", detail}}}));
}

std::int64_t whole_parameter(const httplib::Request& req, const std::string& name, std::int64_t fallback,
                             std::int64_t low, std::int64_t high) {
  if (!req.has_param(name.c_str())) return fallback;
  const std::string text = req.get_param_value(name.c_str());
  std::size_t used = 0;
  std::int64_t value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value < low || value > high)
    bad_parameter(name, "must be a whole number from " + std::to_string(low) + " to " + std::to_string(high));
  return value;
}

Reply health(Context& c, const httplib::Request&) {
  jobs::Service& s = c.service;
  const auto [queued, running] = s.store().run_counts();
  return {200,
          {{"status", "ok"},
           {"engine_version", engine::engine_version()},
           {"schema_version", s.store().schema_version()},
           {"workers", s.read_only() ? 0 : s.workers()},
           {"read_only", s.read_only()},
           {"executor", s.executor()},
           {"threads_per_run", s.threads_per_run()},
           {"queued_runs", queued},
           {"running_runs", running}},
          ""};
}

// A job is JSON: a body sent as text/plain or a form is refused before it is read as one.
void require_json_body(const httplib::Request& req) {
  const std::string type = req.get_header_value("Content-Type");
  const std::string media = type.substr(0, type.find(';'));
  if (media == "application/json") return;
  throw HttpError(415, "Unsupported media type",
                  "the body must be application/json, not '" + (type.empty() ? std::string("(none)") : type) + "'",
                  json::array({{{"pointer", ""}, {"detail", "Content-Type: application/json"}}}));
}

Reply create_job(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  require_json_body(req);
  const jobs::JobRequest request = validate_job_request(req.body);
  const std::int64_t id = s.submit(request);
  const jobs::JobRow job = job_or_404(s, id);
  return {201, job_json(job, s.store().runs_of(id), {}, false), job_path(id)};
}

Reply list_jobs(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  jobs::JobQuery q;
  if (req.has_param("state")) {
    q.state = jobs::parse_job_state(req.get_param_value("state"));
    if (!q.state) bad_parameter("state", "must be queued, running, succeeded, failed or cancelled");
  }
  if (req.has_param("kind")) {
    q.kind = jobs::parse_kind(req.get_param_value("kind"));
    if (!q.kind) bad_parameter("kind", "must be repose, verification, calibration, loop or lateral");
  }
  q.limit = whole_parameter(req, "limit", 50, 1, 500);
  q.offset = whole_parameter(req, "offset", 0, 0, std::int64_t{1} << 40);
  const auto [rows, total] = s.store().jobs(q);
  json list = json::array();
  for (const jobs::JobRow& job : rows) list.push_back(job_json(job, s.store().runs_of(job.id), s.running_runs(job.id), false));
  return {200, {{"jobs", list}, {"total", total}, {"limit", q.limit}, {"offset", q.offset}}, ""};
}

Reply get_job(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  const jobs::JobRow job = job_or_404(s, id_of(req, "job"));
  return {200, job_json(job, s.store().runs_of(job.id), s.running_runs(job.id), true), ""};
}

Reply cancel_job(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  const jobs::JobRow job = s.cancel(id_of(req, "job"));
  return {200, job_json(job, s.store().runs_of(job.id), s.running_runs(job.id), false), ""};
}

Reply job_runs(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  const jobs::JobRow job = job_or_404(s, id_of(req, "job"));
  json list = json::array();
  for (const jobs::RunRow& r : s.store().runs_of(job.id)) list.push_back(run_summary_json(r));
  return {200, {{"job_id", job.id}, {"runs", list}}, ""};
}

// The runs as CSV for R and Design-Expert (jobs/run_table.hpp); ?stage=STAGE keeps one stage.
Reply job_runs_csv(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  const jobs::JobRow job = job_or_404(s, id_of(req, "job"));
  const std::string stage = req.has_param("stage") ? req.get_param_value("stage") : "";
  static const std::set<std::string> kStages = {"design", "verification", "lateral", "single", "predictions",
                                                 "sensitivities", "effect"};
  if (!stage.empty() && !kStages.count(stage)) {
    const std::string known = "design, verification, lateral or single; a loop's predictions, sensitivities or effect";
    throw HttpError(400, "Bad query parameter", "stage: '" + stage + "' is not " + known,
                    json::array({{{"pointer", "stage"}, {"detail", known}}}));
  }
  std::vector<jobs::RunRow> runs;
  std::vector<std::string> results;
  for (const jobs::RunRow& r : s.store().runs_of(job.id)) {
    if (!stage.empty() && r.stage != stage) continue;
    runs.push_back(r);
    results.push_back(s.store().run_result(r.id));
  }
  Reply reply;
  reply.bytes = jobs::run_table_csv(job, runs, results);
  reply.media_type = "text/csv; charset=utf-8";
  reply.headers = {{"Content-Disposition", "attachment; filename=\"job-" + std::to_string(job.id) + "-runs.csv\""}};
  return reply;
}

Reply job_surface(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  const jobs::JobRow job = job_or_404(s, id_of(req, "job"));
  if (job.kind != jobs::JobKind::Calibration)
    throw jobs::Conflict("job " + std::to_string(job.id) + " is a " + jobs::kind_name(job.kind) + " job: only calibrations fit a surface");
  const auto surface = s.store().surface(job.id);
  if (!surface) {
    throw jobs::NotFound("job " + std::to_string(job.id) + " has no fitted surface yet (it is " +
                         jobs::state_name(job.state) + ", stage " + job.stage + ")");
  }
  return {200, jobs::surface_json(*surface), ""};
}

Reply get_run(Context& c, const httplib::Request& req) {
  jobs::Service& s = c.service;
  const std::int64_t id = id_of(req, "run");
  const auto run = s.store().run(id);
  if (!run) throw jobs::NotFound("run " + std::to_string(id) + " does not exist");
  return {200, run_json(*run, s.store().run_result(id), s.running_runs(run->job_id)), ""};
}

/// "filled", "lift", "final" or a label such as "t=1.5" as stored; a number is a simulated time in seconds.
jobs::SnapshotChoice snapshot_choice(const std::string& text) {
  if (text.empty()) bad_parameter("t", "must be filled, lift, final or a simulated time in seconds");
  std::size_t used = 0;
  double t = 0.0;
  try {
    t = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0) return text;  // a label; the run says which it has
  if (used != text.size() || !std::isfinite(t) || t < 0.0)
    bad_parameter("t", "'" + text + "' must be filled, lift, final or a simulated time in seconds (>= 0)");
  return t;
}

Reply run_snapshot(Context& c, const httplib::Request& req) {
  const std::int64_t id = id_of(req, "run");
  if (!c.service.store().run(id)) throw jobs::NotFound("run " + std::to_string(id) + " does not exist");
  jobs::SnapshotQuery query;
  if (req.has_param("view")) {
    const auto view = render::parse_named_view(req.get_param_value("view"));
    if (!view) bad_parameter("view", "'" + req.get_param_value("view") + "' must be front, top or iso");
    query.view = *view;
  }
  if (req.has_param("color")) {
    const auto color = render::parse_color_field(req.get_param_value("color"));
    if (!color) bad_parameter("color", "'" + req.get_param_value("color") + "' must be size, speed, height or clump");
    query.color = *color;
  }
  if (req.has_param("size")) {
    const auto size = render::parse_picture_size(req.get_param_value("size"));
    // Pictures are drawn on the server's cores, so the API allows less than the command line does.
    if (!size || size->first > kMaxSnapshotSide || size->second > kMaxSnapshotSide)
      bad_parameter("size", "'" + req.get_param_value("size") + "' must be WIDTHxHEIGHT, 16.." +
                                std::to_string(kMaxSnapshotSide) + " pixels each, e.g. 800x600");
    if (size->first < 16 || size->second < 16)
      bad_parameter("size", "'" + req.get_param_value("size") + "' is too small: at least 16x16 pixels");
    query.width = size->first;
    query.height = size->second;
  }
  if (req.has_param("t")) query.snapshot = snapshot_choice(req.get_param_value("t"));
  if (req.has_param("cut")) {
    query.cut = render::parse_cut(req.get_param_value("cut"));
    if (!query.cut) bad_parameter("cut", "'" + req.get_param_value("cut") + "': " + render::kCutRule);
  }
  jobs::SnapshotPicture picture;
  try {
    picture = c.pictures.picture(id, query);
  } catch (const render::EmptyCut& error) {
    bad_parameter("cut", error.what());
  }
  Reply reply;
  reply.bytes = picture.png;
  reply.media_type = "image/png";
  std::ostringstream said;
  said << picture.label << " t=" << picture.time;
  reply.headers = {{"X-Ballast-Snapshot", said.str()},
                   {"X-Ballast-Cache", picture.cached ? "hit" : "miss"},
                   // A finished run's snapshots never change.
                   {"Cache-Control", "public, max-age=86400"}};
  return reply;
}

const std::vector<Route>& route_table() {
  static const std::vector<Route> table = {
      {"get", "/api/v1/health", R"(/api/v1/health)", health},
      {"post", "/api/v1/jobs", R"(/api/v1/jobs)", create_job},
      {"get", "/api/v1/jobs", R"(/api/v1/jobs)", list_jobs},
      {"get", "/api/v1/jobs/{id}", R"(/api/v1/jobs/(\d+))", get_job},
      {"post", "/api/v1/jobs/{id}/cancel", R"(/api/v1/jobs/(\d+)/cancel)", cancel_job},
      {"get", "/api/v1/jobs/{id}/runs", R"(/api/v1/jobs/(\d+)/runs)", job_runs},
      {"get", "/api/v1/jobs/{id}/runs.csv", R"(/api/v1/jobs/(\d+)/runs\.csv)", job_runs_csv},
      {"get", "/api/v1/jobs/{id}/surface", R"(/api/v1/jobs/(\d+)/surface)", job_surface},
      {"get", "/api/v1/runs/{id}", R"(/api/v1/runs/(\d+))", get_run},
      {"get", "/api/v1/runs/{id}/snapshot.png", R"(/api/v1/runs/(\d+)/snapshot\.png)", run_snapshot},
  };
  return table;
}

void send_problem(httplib::Response& res, const Problem& p) {
  res.status = p.status;
  res.set_content(p.to_json().dump(2), kProblemMediaType);
}

}  // namespace

struct ApiServer::Impl {
  jobs::SnapshotPictures pictures;
  Context context;
  httplib::Server http;
  Impl(jobs::Service& s, const std::string& data_dir) : pictures(data_dir), context{s, pictures} {}
};

namespace {

/// Serves `web_dir` at / with cpp-httplib's file handler. Debian's cpp-httplib 0.11 gzips every response
/// whose media type is exactly "application/javascript" (or text/*) on every request, which takes seconds
/// for plotly's 4.6 MB; a charset parameter makes the type compare unequal, so scripts go out as they are.
void mount_web_folder(httplib::Server& http, const std::string& web_dir) {
  if (!std::filesystem::is_directory(web_dir))
    throw std::runtime_error("web folder '" + web_dir + "' is not a folder");
  http.set_file_extension_and_mimetype_mapping("js", "application/javascript; charset=utf-8");
  http.set_file_extension_and_mimetype_mapping("mjs", "application/javascript; charset=utf-8");
  http.set_file_extension_and_mimetype_mapping("html", "text/html; charset=utf-8");
  http.set_file_extension_and_mimetype_mapping("css", "text/css; charset=utf-8");
  if (!http.set_mount_point("/", web_dir)) throw std::runtime_error("cannot serve web folder '" + web_dir + "'");
  http.set_file_request_handler([](const httplib::Request&, httplib::Response& res) {
    // The page changes with the server; a short cache keeps reloads cheap without hiding an upgrade.
    res.set_header("Cache-Control", "public, max-age=300");
  });
}

}  // namespace

namespace {

// Sends a handler's reply, or the problem its exception names.
void answer(const Route& route, Context& context, const httplib::Request& req, httplib::Response& res) {
  try {
    const Reply reply = route.handler(context, req);
    res.status = reply.status;
    if (!reply.location.empty()) res.set_header("Location", reply.location);
    for (const auto& [name, value] : reply.headers) res.set_header(name.c_str(), value);
    if (!reply.media_type.empty()) {
      res.set_content(reply.bytes, reply.media_type.c_str());
    } else {
      res.set_content(reply.body.dump(2), "application/json");
    }
  } catch (const jobs::QueueFull& e) {
    res.set_header("Retry-After", std::to_string(e.retry_after_seconds()));
    send_problem(res, problem_from_current_exception());
  } catch (...) {
    send_problem(res, problem_from_current_exception());
  }
}

// The methods the API allows on a path ("GET, POST"), empty for a path it does not know.
std::string allowed_methods(const std::string& path) {
  std::string allow;
  for (const Route& route : route_table()) {
    if (!std::regex_match(path, std::regex(route.pattern))) continue;
    std::string method = route.method;
    for (char& ch : method) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (allow.find(method) == std::string::npos) allow += (allow.empty() ? "" : ", ") + method;
  }
  return allow;
}

// A POST that sends neither Content-Length nor chunked encoding (curl -X POST without -d, the way a user
// cancels) has an empty body; cpp-httplib 0.11 would answer 400 before routing, so such requests are
// answered here with the body empty.
bool answer_bodyless_post(Context& context, const httplib::Request& req, httplib::Response& res) {
  if (req.method != "POST" || req.has_header("Content-Length") || req.has_header("Transfer-Encoding")) return false;
  for (const Route& route : route_table()) {
    if (std::string(route.method) != "post") continue;
    httplib::Request matched = req;
    if (!std::regex_match(req.path, matched.matches, std::regex(route.pattern))) continue;
    answer(route, context, matched, res);
    return true;
  }
  return false;
}

}  // namespace

bool bearer_matches(const std::string& authorization, const std::string& token) {
  static const std::string scheme = "Bearer ";
  if (token.empty() || authorization.size() != scheme.size() + token.size()) return false;
  unsigned char difference = 0;
  for (std::size_t k = 0; k < scheme.size(); ++k) difference |= static_cast<unsigned char>(authorization[k] ^ scheme[k]);
  for (std::size_t k = 0; k < token.size(); ++k) {
    difference |= static_cast<unsigned char>(authorization[scheme.size() + k] ^ token[k]);
  }
  return difference == 0;
}

namespace {

// A request the token guards but that does not carry it: answered 401 here, before any handler reads it.
bool refuse_without_token(const ApiOptions& options, const httplib::Request& req, httplib::Response& res) {
  if (options.token.empty()) return false;
  const bool api = req.path.rfind("/api/", 0) == 0;
  const bool guarded = req.method == "POST" || (options.token_for_reads && api);
  if (!guarded || bearer_matches(req.get_header_value("Authorization"), options.token)) return false;
  res.set_header("WWW-Authenticate", "Bearer realm=\"ballast\"");
  send_problem(res, {401, "Unauthorized",
                     req.has_header("Authorization") ? "the token is not the server's"
                                                     : "this server needs 'Authorization: Bearer TOKEN' for " +
                                                           std::string(req.method == "POST" ? "writes" : "reads"),
                     json::array()});
  return true;
}

}  // namespace

ApiServer::ApiServer(jobs::Service& service, ApiOptions options)
    : impl_(std::make_unique<Impl>(service, options.data_dir)) {
  httplib::Server& http = impl_->http;
  const std::size_t max_body_bytes = options.max_body_bytes;
  http.set_payload_max_length(max_body_bytes);
  if (!options.web_dir.empty()) mount_web_folder(http, options.web_dir);
  for (const Route& route : route_table()) {
    auto handler = [this, &route](const httplib::Request& req, httplib::Response& res) {
      answer(route, impl_->context, req, res);
    };
    if (std::string(route.method) == "get") {
      http.Get(route.pattern, handler);
    } else {
      http.Post(route.pattern, handler);
    }
  }
  http.set_pre_routing_handler([this, options](const httplib::Request& req, httplib::Response& res) {
    const bool handled = refuse_without_token(options, req, res) || answer_bodyless_post(impl_->context, req, res);
    return handled ? httplib::Server::HandlerResponse::Handled : httplib::Server::HandlerResponse::Unhandled;
  });
  // Statuses the router makes by itself (no route, a method the path does not allow, body too large) get a
  // problem document too; responses a handler already filled are left as they are.
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [max_body_bytes](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        if (res.status == 404) {
          const std::string allow = allowed_methods(req.path);
          if (!allow.empty()) {
            res.status = 405;
            res.set_header("Allow", allow);
          }
        }
        send_problem(res, problem_for_status(res.status, req.path, max_body_bytes));
        return httplib::Server::HandlerResponse::Handled;
      }));
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (...) {
      send_problem(res, problem_from_current_exception());
    }
  });
}

ApiServer::~ApiServer() { stop(); }

int ApiServer::bind(const std::string& host, int port) {
  if (port == 0) return impl_->http.bind_to_any_port(host);
  return impl_->http.bind_to_port(host, port) ? port : -1;
}

bool ApiServer::listen() { return impl_->http.listen_after_bind(); }

void ApiServer::stop() { impl_->http.stop(); }

std::vector<RouteSpec> ApiServer::routes() {
  std::vector<RouteSpec> out;
  for (const Route& r : route_table()) out.push_back({r.method, r.path});
  return out;
}

}  // namespace ballast::server
