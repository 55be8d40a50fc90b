// End-to-end: runs the real `ballast` executable and reads what it leaves behind.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

using namespace ballast::test;

TEST_CASE("ballast run drops a sphere onto a plane and writes the result folder", "[cli]") {
  TempDir temp;
  const fs::path out_dir = temp.path / "drop";
  const Outcome outcome = run_ballast(temp, {"run", kData + "/drop.json", "--out", out_dir.string()});
  INFO("stderr: " << outcome.err);
  REQUIRE(outcome.exit_code == 0);
  CHECK(outcome.out == (out_dir / "result.json").string() + "\n");
  CHECK_THAT(outcome.err, Catch::Contains("steps"));

  const json result = json::parse(read_text(out_dir / "result.json"));
  CHECK(result["engine_version"].is_string());
  CHECK(result["scene_sha256"].get<std::string>().size() == 64);
  CHECK(result["steps"].get<std::uint64_t>() > 0);
  CHECK(result["time_step"].get<double>() > 0.0);
  CHECK(result["simulated_time"].get<double>() == Approx(0.02).epsilon(0.01));
  CHECK(result["wall_time"].get<double>() >= 0.0);
  CHECK(result["lost_particle_count"] == 0);
  CHECK(result["lost_particles"].empty());
  CHECK(result["warnings"].is_array());
  REQUIRE(result["particles"].size() == 1);
  const json& sphere = result["particles"][0];
  CHECK(sphere["id"] == 0);
  // The sphere (radius 10 mm) hit the floor at 0.5 m/s and bounced: it is above the floor, not through it.
  const double z = sphere["position"][2].get<double>();
  CHECK(z > 0.009);
  CHECK(z < 0.015);
  CHECK(sphere["velocity"][2].get<double>() > 0.0);
  REQUIRE(result["wall_forces"].size() == 1);
  CHECK(result["wall_forces"][0]["wall"] == 0);
  CHECK(result["wall_forces"][0]["time"].size() == result["wall_forces"][0]["force"].size());
  CHECK(result["kinetic_energy"]["time"].size() == result["kinetic_energy"]["value"].size());
  CHECK(result["kinetic_energy"]["value"].size() >= 2);

  // The exact input is stored beside the result.
  CHECK(read_text(out_dir / "scene.json") == read_text(kData + "/drop.json"));
}

TEST_CASE("ballast version prints the engine version", "[cli]") {
  TempDir temp;
  const Outcome outcome = run_ballast(temp, {"version"});
  CHECK(outcome.exit_code == 0);
  CHECK_THAT(outcome.out, Catch::Matches(R"(\d+\.\d+\.\d+.*\n)"));
}

TEST_CASE("a bad scene exits 2 naming the bad field and writes nothing", "[cli]") {
  TempDir temp;
  const fs::path out_dir = temp.path / "bad";
  const Outcome outcome = run_ballast(temp, {"run", kData + "/bad_radius.json", "--out", out_dir.string()});
  CHECK(outcome.exit_code == 2);
  CHECK_THAT(outcome.err,
             Catch::StartsWith("error: scene " + kData + "/bad_radius.json: /particles/0/radius: "));
  CHECK_FALSE(fs::exists(out_dir));
}

TEST_CASE("a scene the engine refuses exits 2", "[cli]") {
  TempDir temp;
  const fs::path out_dir = temp.path / "out";
  const Outcome outcome =
      run_ballast(temp, {"run", kData + "/missing_interaction.json", "--out", out_dir.string()});
  CHECK(outcome.exit_code == 2);
  CHECK_THAT(outcome.err, Catch::StartsWith("error: scene: "));
  CHECK_FALSE(fs::exists(out_dir));
}

TEST_CASE("a simulation stopped by a guard exits 3 and writes nothing", "[cli]") {
  TempDir temp;
  const fs::path out_dir = temp.path / "out";
  const Outcome outcome =
      run_ballast(temp, {"run", kData + "/initial_overlap.json", "--out", out_dir.string()});
  CHECK(outcome.exit_code == 3);
  CHECK_THAT(outcome.err, Catch::Contains("error: simulation stopped: "));
  CHECK_FALSE(fs::exists(out_dir));
}

TEST_CASE("a missing scene file exits 2", "[cli]") {
  TempDir temp;
  const Outcome outcome = run_ballast(temp, {"run", (temp.path / "missing.json").string()});
  CHECK(outcome.exit_code == 2);
  CHECK_THAT(outcome.err, Catch::Contains("missing.json"));
}

TEST_CASE("usage errors print the usage and exit 2", "[cli]") {
  TempDir temp;
  const std::vector<std::vector<std::string>> bad_command_lines = {{},
                                                                   {"frobnicate"},
                                                                   {"run"},
                                                                   {"run", "a.json", "b.json"},
                                                                   {"run", "a.json", "--out"},
                                                                   {"run", "--fast"},
                                                                   {"version", "extra"}};
  for (const auto& args : bad_command_lines) {
    INFO("ballast " << json(args).dump());
    const Outcome outcome = run_ballast(temp, args);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, Catch::Contains("usage: ballast"));
    CHECK(outcome.out.empty());
  }
}

TEST_CASE("every subcommand answers --help and -h with its usage, exit 0", "[cli]") {
  // Users look for help there; `serve --help` once answered "--help needs a value".
  TempDir temp;
  for (const char* command :
       {"run", "repose", "render", "measure-heap", "shapes", "design", "fit", "optimize", "surface",
        "desirability", "ttest", "lab", "serve", "submit", "status", "version"}) {
    for (const char* flag : {"--help", "-h"}) {
      INFO("ballast " << command << " " << flag);
      const Outcome outcome = run_ballast(temp, {command, flag});
      CHECK(outcome.exit_code == 0);
      CHECK_THAT(outcome.out, Catch::Contains(std::string("usage: ballast ") + command));
    }
  }
  const Outcome help = run_ballast(temp, {"help"});
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Catch::Contains("commands:"));
  const Outcome serve_help = run_ballast(temp, {"help", "serve"});
  CHECK(serve_help.exit_code == 0);
  CHECK_THAT(serve_help.out, Catch::Contains("--threads-per-run"));
}

TEST_CASE("ballast run drops a clump that settles on the floor and reports its orientation", "[cli][clump]") {
  // A two-sphere clump (spheres of 10 mm, centres 10 mm apart) released tilted 30 degrees, 20 mm up: after
  // 0.6 s it lies with both spheres on the floor, its centre of mass one radius up and its axis horizontal.
  TempDir temp;
  const fs::path out = temp.path / "clump";
  const Outcome o = run_ballast(temp, {"run", kData + "/clump_drop.json", "--out", out.string()});
  INFO(o.err);
  REQUIRE(o.exit_code == 0);
  const json result = json::parse(read_text(out / "result.json"));
  const json& particle = result.at("particles").at(0);
  CHECK(particle.at("position")[2].get<double>() == Approx(0.01).epsilon(0.02));
  const json& q = particle.at("orientation");
  REQUIRE(q.size() == 4);
  // The template's x axis (its line of centres) turned by q: its z component must be ~0 when lying flat.
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double axis_z = 2 * (x * z - w * y);
  CHECK(std::abs(axis_z) < 0.02);
  // The floor carries the clump's weight: 2600 kg/m^3 x union volume 27/12 pi R^3 x 9.81 m/s^2.
  const double weight = 2600 * 27.0 / 12.0 * M_PI * 1e-6 * 9.81;
  const json& floor = result.at("wall_forces").at(0).at("force");
  CHECK(-floor.back()[2].get<double>() == Approx(weight).epsilon(0.01));
}

TEST_CASE("ballast run rains a fill into a tube and reports it", "[cli][fill]") {
  // 0.3 kg of two-sphere clumps (10-16 mm sieve sizes) rained into a 100 mm tube: the result reports the
  // fill (count, mass within one particle of the target, settled below the stated threshold) and every
  // clump with its orientation.
  TempDir temp;
  const fs::path out = temp.path / "fill";
  const Outcome o = run_ballast(temp, {"run", kData + "/fill_tube.json", "--out", out.string()});
  INFO(o.err);
  REQUIRE(o.exit_code == 0);
  const json result = json::parse(read_text(out / "result.json"));
  const json& fill = result.at("fill");
  CHECK(fill.at("mass").get<double>() >= 0.3);
  CHECK(fill.at("mass").get<double>() < 0.3 + 2600 * 2 * std::pow(0.016, 3));
  CHECK(fill.at("kinetic_energy_per_mass").get<double>() <= fill.at("settle_kinetic_energy").get<double>());
  CHECK(fill.at("particles").get<std::size_t>() + fill.at("spilled").get<std::size_t>() ==
        result.at("particles").size());
  CHECK(result.at("particles").at(0).contains("orientation"));
  CHECK(fill.at("bulk_density").get<double>() > 0.3 * 2600);
  CHECK(fill.at("bulk_density").get<double>() < 0.64 * 2600);
  CHECK(result.at("lost_particle_count") == 0);
}
