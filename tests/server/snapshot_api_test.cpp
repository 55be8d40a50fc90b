// GET /api/v1/runs/{id}/snapshot.png on a real (tiny) repose run, and the web page's static mount: the
// picture is a PNG of the asked size drawn from the asked snapshot, cached, and every bad query is a 400 that
// names its parameter.
#include <catch2/catch.hpp>
#include <fstream>
#include <thread>

#include "render/image.hpp"
#include "server/api_server.hpp"
#include "server/server_test_support.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

/// PNG bytes from a response, decoded through a file (the renderer reads PNG files only).
render::Image decode_png(const std::string& bytes, const std::filesystem::path& scratch) {
  std::ofstream(scratch, std::ios::binary) << bytes;
  return render::read_png(scratch.string());
}

/// The server over a fresh service, listening on a free loopback port until destroyed.
struct RunningServer {
  test::ServiceDir dir;
  jobs::Service service;
  server::ApiServer api;
  int port = 0;
  std::thread http;
  RunningServer(const std::string& name, const std::string& web_dir)
      : dir(name), service({dir.db(), dir.data(), 1}), api(service, {8u << 20, dir.data(), web_dir, {}, false}) {
    port = api.bind("127.0.0.1", 0);
    service.start();
    http = std::thread([this] { api.listen(); });
  }
  ~RunningServer() {
    api.stop();
    http.join();
    service.stop();
  }
};

json problem_of(const httplib::Result& r) {
  REQUIRE(r);
  CHECK(r->get_header_value("Content-Type") == "application/problem+json");
  return json::parse(r->body);
}

}  // namespace

TEST_CASE("a finished run's snapshots are served as PNG pictures, cached, with bad queries refused",
          "[server][snapshot]") {
  RunningServer s("snapshot", "");
  REQUIRE(s.port > 0);
  httplib::Client client("127.0.0.1", s.port);
  const auto created = client.Post("/api/v1/jobs", test::job_data("tiny_repose_job.json").dump(), "application/json");
  REQUIRE(created);
  REQUIRE(created->status == 201);
  const std::string url = json::parse(created->body).at("url");
  REQUIRE(test::wait_for([&] { return json::parse(client.Get(url.c_str())->body).at("state") == "succeeded"; }, 180));
  const json run = json::parse(client.Get((url + "/runs").c_str())->body).at("runs").at(0);
  const std::string picture_url = run.at("url").get<std::string>() + "/snapshot.png";
  const std::filesystem::path scratch = s.dir.path / "picture.png";

  // The final heap at the asked size; the run's result.json lists the snapshot the header names.
  const auto front = client.Get((picture_url + "?view=front&t=final&size=320x240").c_str());
  REQUIRE(front);
  INFO(front->body.substr(0, 300));
  REQUIRE(front->status == 200);
  CHECK(front->get_header_value("Content-Type") == "image/png");
  CHECK(front->get_header_value("X-Ballast-Cache") == "miss");
  const std::string said = front->get_header_value("X-Ballast-Snapshot");
  CHECK(said.rfind("final t=", 0) == 0);
  const render::Image image = decode_png(front->body, scratch);
  CHECK(image.width == 320);
  CHECK(image.height == 240);
  // Not blank: a white background with the heap drawn on it.
  int drawn = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) drawn += !(image.at(x, y) == render::Rgb{255, 255, 255});
  CHECK(drawn > image.width * image.height / 50);

  // The same picture again comes from the cache, byte for byte.
  const auto again = client.Get((picture_url + "?view=front&t=final&size=320x240").c_str());
  REQUIRE(again);
  CHECK(again->get_header_value("X-Ballast-Cache") == "hit");
  CHECK(again->body == front->body);
  const int run_id = run.at("id");
  CHECK(std::filesystem::exists(std::filesystem::path(s.dir.data()) / "runs" / std::to_string(run_id) / "pictures"));

  // Another view of the same heap is another picture; a time picks the nearest stored snapshot, which for
  // t = 0 is the filled cylinder (the earliest one stored).
  const auto top = client.Get((picture_url + "?view=top&size=320x240").c_str());
  REQUIRE(top);
  REQUIRE(top->status == 200);
  CHECK(top->body != front->body);
  const auto earliest = client.Get((picture_url + "?t=0&size=64x48").c_str());
  REQUIRE(earliest);
  REQUIRE(earliest->status == 200);
  CHECK(earliest->get_header_value("X-Ballast-Snapshot").rfind("filled t=", 0) == 0);
  const auto lift = client.Get((picture_url + "?t=lift&size=64x48").c_str());
  REQUIRE(lift);
  CHECK(lift->status == 200);
  CHECK(lift->get_header_value("X-Ballast-Snapshot").rfind("lift t=", 0) == 0);
  CHECK(decode_png(lift->body, scratch).width == 64);

  // A section of the heap: the slab |y| <= 0.02 m alone, another picture than the whole heap, cached apart.
  const auto section = client.Get((picture_url + "?view=front&t=final&size=320x240&cut=y:0:0.04").c_str());
  REQUIRE(section);
  CHECK(section->status == 200);
  CHECK(section->get_header_value("X-Ballast-Cache") == "miss");
  CHECK(section->body != front->body);
  CHECK(decode_png(section->body, scratch).width == 320);
  const auto empty_cut = client.Get((picture_url + "?cut=y:50:0.01").c_str());
  REQUIRE(empty_cut);
  CHECK_THAT(problem_of(empty_cut).at("detail").get<std::string>(),
             Catch::Contains("no particle's centre lies in the cut") && Catch::Contains("span"));

  // Every bad query names its parameter; the server stays up.
  for (const auto& [query, parameter] : std::vector<std::pair<std::string, std::string>>{
           {"view=side", "view"}, {"size=10x10", "size"}, {"size=800", "size"}, {"size=9000x9000", "size"},
           {"t=-1", "t"}, {"t=3s", "t"}, {"color=mauve", "color"}, {"cut=w:0:1", "cut"}, {"cut=y:0:0", "cut"},
           {"cut=y:50:0.01", "cut"}}) {
    const auto r = client.Get((picture_url + "?" + query).c_str());
    INFO(query);
    REQUIRE(r);
    CHECK(r->status == 400);
    const json p = problem_of(r);
    CHECK(p.at("errors").at(0).at("parameter") == parameter);
  }
  const auto unknown_label = client.Get((picture_url + "?t=midnight").c_str());
  REQUIRE(unknown_label);
  CHECK(unknown_label->status == 404);
  CHECK_THAT(problem_of(unknown_label).at("detail").get<std::string>(), Catch::Contains("final"));
  const auto unknown_run = client.Get("/api/v1/runs/999999/snapshot.png");
  REQUIRE(unknown_run);
  CHECK(unknown_run->status == 404);
  CHECK(json::parse(client.Get("/api/v1/health")->body).at("status") == "ok");
}

TEST_CASE("the web folder is served at / beside the API, scripts uncompressed", "[server][web]") {
  test::ServiceDir web("web-folder");
  const std::filesystem::path site = web.path / "site";
  std::filesystem::create_directories(site);
  std::ofstream(site / "index.html") << "<!doctype html><title>ballast</title>";
  // A script of a few megabytes, like plotly: cpp-httplib 0.11 would gzip it on every request.
  std::ofstream(site / "big.js") << std::string(3u << 20, 'x');
  std::ofstream(web.path / "secret.txt") << "not for the web";
  RunningServer s("web-server", site.string());
  REQUIRE(s.port > 0);
  httplib::Client client("127.0.0.1", s.port);
  const httplib::Headers gzip_welcome = {{"Accept-Encoding", "gzip, deflate, br"}};

  const auto page = client.Get("/", gzip_welcome);
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->get_header_value("Content-Type").rfind("text/html", 0) == 0);
  CHECK(page->body.find("<title>ballast</title>") != std::string::npos);

  const auto script = client.Get("/big.js", gzip_welcome);
  REQUIRE(script);
  CHECK(script->status == 200);
  CHECK(script->get_header_value("Content-Type").rfind("application/javascript", 0) == 0);
  CHECK_FALSE(script->has_header("Content-Encoding"));
  CHECK(script->body.size() == (3u << 20));

  // The API is still the API, and a path out of the folder is not served.
  CHECK(json::parse(client.Get("/api/v1/health")->body).at("status") == "ok");
  for (const char* path : {"/../secret.txt", "/%2e%2e/secret.txt", "/..%2fsecret.txt"}) {
    const auto escape = client.Get(path);
    INFO(path);
    REQUIRE(escape);
    CHECK(escape->status >= 400);
    CHECK(escape->body.find("not for the web") == std::string::npos);
  }
}
