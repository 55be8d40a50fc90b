#include "scene/result_writer.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "scene/state_reader.hpp"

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

TEST_CASE("a snapshot's turned mesh wall is read back where the run had it, turned about its centre",
          "[scene][state]") {
  TempDir temp;
  // One triangle, the wall turned a quarter turn about z around (1, 0, 0) and then moved by (0, 0, 0.5):
  // vertex v goes to c + d + R (v - c), so (2, 0, 0) goes to (1, 1, 0.5) (rotation about z by +90 degrees).
  engine::MeshShape mesh;
  mesh.mesh.vertices = {engine::Vec3(2, 0, 0), engine::Vec3(1, 0, 0), engine::Vec3(1, 0, 1)};
  mesh.mesh.triangles = {{0, 1, 2}};
  engine::WallSpec wall;
  wall.shape = mesh;
  engine::ParticleSnapshot snapshot;
  snapshot.label = "final";
  snapshot.particles = sample_result().final_particles;
  snapshot.wall_displacements = {engine::Vec3(0, 0, 0.5)};
  snapshot.wall_turns = {Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI, engine::Vec3::UnitZ()))};
  snapshot.wall_turn_centres = {engine::Vec3(1, 0, 0)};
  const json state = ballast::scene::state_json(snapshot, {}, {wall});
  CHECK(state["walls"][0].contains("turn"));
  fs::create_directories(temp.path);
  const fs::path file = temp.path / "final.json";
  std::ofstream(file) << state.dump();
  const ballast::scene::ParticleStateFile read = ballast::scene::read_state_file(file.string());
  REQUIRE(read.walls.size() == 1);
  const auto& vertices = std::get<engine::MeshShape>(read.walls[0].shape).mesh.vertices;
  CHECK((vertices[0] - engine::Vec3(1, 1, 0.5)).norm() < 1e-12);
  CHECK((vertices[1] - engine::Vec3(1, 0, 0.5)).norm() < 1e-12);  // the centre itself only moves
  CHECK((vertices[2] - engine::Vec3(1, 0, 1.5)).norm() < 1e-12);  // on the axis through the centre

  // A wall that does not turn is written without a turn and read back moved only.
  snapshot.wall_turns = {Eigen::Quaterniond::Identity()};
  const json still = ballast::scene::state_json(snapshot, {}, {wall});
  CHECK_FALSE(still["walls"][0].contains("turn"));
}
