#include "scene/result_writer.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace engine = ballast::engine;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A fresh folder under the system temp folder, removed again at the end of the test.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("ballast-scene-test-" + std::to_string(::getpid()));
  TempDir() { fs::remove_all(path); }
  ~TempDir() { fs::remove_all(path); }
};

engine::RunResult sample_result() {
  engine::RunResult result;
  result.steps = 100;
  result.time_step = 1e-5;
  result.simulated_time = 1e-3;
  result.wall_time = 0.25;
  result.lost_particles.push_back({1, 5e-4, engine::Vec3(0, 0, -2)});
  engine::ParticleArrays& particles = result.final_particles;
  for (std::uint32_t id : {0u, 1u}) {
    particles.id.push_back(id);
    particles.material.push_back(0);
    particles.radius.push_back(0.01);
    particles.mass.push_back(1.0);
    particles.inertia.push_back(engine::Vec3::Constant(1.0));
    particles.orientation.push_back(Eigen::Quaterniond::Identity());
    particles.principal_frame.push_back(Eigen::Quaterniond::Identity());
    particles.clump_template.push_back(engine::kLoneSphere);
    particles.position.push_back(engine::Vec3(id, 2, 3));
    particles.velocity.push_back(engine::Vec3(4, 5, 6));
    particles.angular_velocity.push_back(engine::Vec3(7, 8, 9));
    particles.force.push_back(engine::Vec3::Zero());
    particles.torque.push_back(engine::Vec3::Zero());
    particles.active.push_back(id == 0 ? 1 : 0);  // particle 1 was lost
  }
  engine::WallLoadSeries loads;
  loads.time = {0.0, 1e-3};
  loads.force = {engine::Vec3(0, 0, 1), engine::Vec3(0, 0, 2)};
  loads.torque = {engine::Vec3::Zero(), engine::Vec3(1, 0, 0)};
  loads.displacement = {engine::Vec3::Zero(), engine::Vec3(0, 0, -1e-4)};
  result.wall_loads.push_back(loads);
  result.kinetic_energy_time = {0.0, 1e-3};
  result.kinetic_energy = {0.5, 0.25};
  result.warnings = {"time step above 0.3 Rayleigh times"};
  return result;
}

}  // namespace

TEST_CASE("write_result stores every field of the run in DIR/result.json", "[scene]") {
  TempDir temp;
  const fs::path dir = temp.path / "nested" / "out";
  ballast::scene::write_result(dir.string(), sample_result(), "abc123");

  std::ifstream in(dir / "result.json");
  const json result = json::parse(in);
  CHECK(result["engine_version"] == engine::engine_version());
  CHECK(result["scene_sha256"] == "abc123");
  CHECK(result["steps"] == 100);
  CHECK(result["time_step"] == 1e-5);
  CHECK(result["simulated_time"] == 1e-3);
  CHECK(result["wall_time"] == 0.25);
  CHECK(result["lost_particle_count"] == 1);
  CHECK(result["lost_particles"] == json::parse(R"([{"id": 1, "time": 5e-4, "position": [0, 0, -2]}])"));
  CHECK(result["particles"] == json::parse(R"([{"id": 0, "position": [0, 2, 3], "velocity": [4, 5, 6],
                                                "angular_velocity": [7, 8, 9], "radius": 0.01}])"));
  CHECK(result["wall_forces"] ==
        json::parse(R"([{"wall": 0, "time": [0, 1e-3], "force": [[0, 0, 1], [0, 0, 2]],
                                                  "torque": [[0, 0, 0], [1, 0, 0]],
                                                  "displacement": [[0, 0, 0], [0, 0, -1e-4]]}])"));
  CHECK(result["kinetic_energy"] == json::parse(R"({"time": [0, 1e-3], "value": [0.5, 0.25]})"));
  CHECK(result["warnings"] == json::array({"time step above 0.3 Rayleigh times"}));

  // Nothing but the finished file is left behind.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    CHECK(entry.path().filename() == "result.json");
  }
  CHECK(files == 1);
}

TEST_CASE("write_scene_copy stores the scene bytes unchanged", "[scene]") {
  TempDir temp;
  const std::string bytes = "{\"time\": {\"duration\": 1}}\n  ";
  ballast::scene::write_scene_copy(temp.path.string(), bytes);
  std::ifstream in(temp.path / "scene.json", std::ios::binary);
  const std::string stored((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(stored == bytes);
}

TEST_CASE("write_result reports a folder it cannot create", "[scene]") {
  TempDir temp;
  fs::create_directories(temp.path);
  std::ofstream(temp.path / "file") << "not a folder";
  CHECK_THROWS_AS(ballast::scene::write_result((temp.path / "file" / "out").string(), sample_result(), "x"),
                  std::runtime_error);
}
