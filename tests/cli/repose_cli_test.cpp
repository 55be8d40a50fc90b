// End-to-end: `ballast repose` on the scaled test, from CONFIG.json to the result folder.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "cli_test_support.hpp"

using namespace ballast::test;

TEST_CASE("ballast repose runs a scaled test and writes the measured heap", "[cli][repose]") {
  TempDir temp("repose");
  const fs::path out_dir = temp.path / "heap";
  const Outcome outcome = run_ballast(temp, {"repose", kData + "/repose_small.json", "--out", out_dir.string()});
  INFO("stderr: " << outcome.err);
  REQUIRE(outcome.exit_code == 0);
  CHECK(outcome.out == (out_dir / "result.json").string() + "\n");
  // Progress names the phases.
  for (const char* phase : {"fill: t = ", "lift: t = ", "settle: t = "}) CHECK_THAT(outcome.err, Catch::Contains(phase));
  CHECK_THAT(outcome.err, Catch::Contains("particles moving"));

  const json r = json::parse(read_text(out_dir / "result.json"));
  REQUIRE(r["heap"] == true);
  const double h = r["apex_height"].get<double>();
  double radius_sum = 0.0;
  for (const json& l : r["base_radii"]) radius_sum += l.get<double>();
  // Eq. (2) from the stored H and L_i.
  CHECK(r["angle_of_repose_deg"].get<double>() == Approx(std::atan(4.0 * h / radius_sum) * 180.0 / M_PI));
  CHECK(r["direction_angles_deg"].size() == 4);
  CHECK(r["particle_count"].get<int>() == r["clump_count"].get<int>());  // spheres: one per body
  CHECK(r["particles"].size() == r["particle_count"].get<std::size_t>());
  CHECK(r["particles"][0].contains("radius"));
  CHECK(r["youngs_modulus"] == 5.45e8);
  CHECK(r["parameters"]["restitution"] == 0.72);
  CHECK(r["parameters"]["static_friction"] == 0.56);
  CHECK(r["parameters"]["rolling_friction"] == 0.27);
  CHECK(r["grading"]["target_passing_pct"] == json::array({0.0, 100.0}));
  CHECK(r["config_sha256"].get<std::string>().size() == 64);
  CHECK(r["engine_version"].is_string());
  CHECK(r["mass"].get<double>() > 0.0);
  CHECK(r["simulated_time"].get<double>() > 1.0);
  CHECK(r["wall_time"].get<double>() > 0.0);
  CHECK(read_text(out_dir / "config.json") == read_text(kData + "/repose_small.json"));

  // Snapshots for pictures: the filled cylinder, mid-lift and the final heap, each a renderable state.
  REQUIRE(r["snapshots"].size() == 3);
  const char* labels[] = {"filled", "lift", "final"};
  double previous = 0.0;
  for (int k = 0; k < 3; ++k) {
    const json& entry = r["snapshots"][k];
    CHECK(entry["label"] == labels[k]);
    CHECK(entry["time"].get<double>() > previous);
    previous = entry["time"].get<double>();
    const json state = json::parse(read_text(out_dir / entry["file"].get<std::string>()));
    CHECK(state["format"] == "ballast-state-1");
    CHECK(state["particles"].size() == r["particle_count"].get<std::size_t>());
    REQUIRE(state["walls"].size() == 2);
    CHECK(state["walls"][1]["type"] == "cylinder");
  }
  // The cylinder stands on the floor when filled and is lifted clear of the heap at the end.
  const json filled = json::parse(read_text(out_dir / "snapshots/filled.json"));
  CHECK(filled["walls"][1]["base"][2] == 0.0);
  CHECK(r["walls"][1]["base"][2].get<double>() > r["apex_height"].get<double>() - 0.03);
}

TEST_CASE("ballast repose refuses a bad config naming the field, and writes nothing", "[cli][repose]") {
  TempDir temp("repose-bad");
  const fs::path config = temp.path / "bad.json", out_dir = temp.path / "out";
  {
    std::ofstream(config) << R"({"cylinder": {"diameter": 0.25, "lift_sped": 0.01}})";
  }
  const Outcome outcome = run_ballast(temp, {"repose", config.string(), "--out", out_dir.string()});
  CHECK(outcome.exit_code == 2);
  CHECK_THAT(outcome.err, Catch::Contains("/cylinder") && Catch::Contains("lift_sped"));
  CHECK_FALSE(fs::exists(out_dir));
}

TEST_CASE("ballast lateral pushes a small bed's sleeper and writes the curve", "[cli][lateral]") {
  TempDir temp("lateral");
  const fs::path out_dir = temp.path / "push";
  const Outcome outcome = run_ballast(temp, {"lateral", kData + "/lateral_small.json", "--out", out_dir.string()});
  INFO("stderr: " << outcome.err);
  REQUIRE(outcome.exit_code == 0);
  CHECK(outcome.out == (out_dir / "result.json").string() + "\n");
  for (const char* phase : {"fill: t = ", "lower: t = ", "crib: t = ", "settle: t = ", "push: t = "})
    CHECK_THAT(outcome.err, Catch::Contains(phase));
  const json r = json::parse(read_text(out_dir / "result.json"));
  CHECK(r["test"] == "lateral");
  REQUIRE(r["resistance"].size() == 3);
  CHECK(r["resistance"][1]["displacement"] == 0.002);
  CHECK(r["resistance"][1]["force"].get<double>() > 0.0);
  CHECK(r["plateau"].get<double>() > 0.0);
  // The faces' shares add up to the plateau's force.
  const json& share = r["share"];
  const double parts = share["base"].get<double>() + share["cribs"].get<double>() + share["shoulder"].get<double>() +
                       share["top"].get<double>();
  CHECK(parts == Approx(r["plateau"].get<double>()).epsilon(1e-9));
  CHECK(r["acceptance"]["met"] == false);  // 10 kN is a full-size sleeper's, not a 0.3 m one's
  CHECK(r["bed"]["sleepers"] == 1);
  CHECK_THAT(r["bed"]["cell"].get<std::string>(), Catch::Contains("track-panel"));
  CHECK(r["bed"]["bulk_density"]["whole_bed"].get<double>() > 1000.0);
  CHECK(r["curve"]["displacement"].size() == r["curve"]["lateral_force"].size());
  CHECK(r["config_sha256"].get<std::string>().size() == 64);
  CHECK(r["engine_version"].is_string());
  CHECK(r["parameters"].contains("rolling_lever"));  // the conventions it ran under
  // curve.csv: a header and one row per sample.
  const std::string csv = read_text(out_dir / "curve.csv");
  CHECK(csv.rfind("time_s,displacement_m,lateral_force_N", 0) == 0);
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == r["curve"]["time"].size() + 1);
  // The bed's snapshot carries the sleeper's triangles, so it renders without an STL file.
  const json bed = json::parse(read_text(out_dir / "snapshots/bed.json"));
  CHECK(bed["walls"][5]["type"] == "mesh");
  CHECK(bed["walls"][5]["triangles"].size() == 12);
  // The sleeper, free to tilt, has turned in the push: the final snapshot draws it turned.
  const json final_state = json::parse(read_text(out_dir / "snapshots/final.json"));
  CHECK(final_state["walls"][5].contains("turn"));
  CHECK(final_state["walls"][5].contains("turn_centre"));
  // The section through the (one) sleeper, its footprint wide, renders through --cut.
  const std::string cut = r["bed"]["section_cut"];
  CHECK_THAT(cut, Catch::StartsWith("y:0:"));
  const fs::path section = temp.path / "section.png";
  const Outcome drawn = run_ballast(temp, {"render", (out_dir / "snapshots/final.json").string(), "--cut", cut, "--size",
                                           "160x120", "-o", section.string()});
  INFO("render stderr: " << drawn.err);
  CHECK(drawn.exit_code == 0);
  CHECK(fs::file_size(section) > 0);
  const Outcome empty = run_ballast(temp, {"render", (out_dir / "snapshots/final.json").string(), "--cut", "y:50:0.1",
                                           "-o", (temp.path / "none.png").string()});
  CHECK(empty.exit_code != 0);
  CHECK_THAT(empty.err, Catch::Contains("no particle's centre lies in the cut y:50:0.1"));
  const Outcome bad = run_ballast(temp, {"render", (out_dir / "snapshots/final.json").string(), "--cut", "w:0:1",
                                         "-o", (temp.path / "none.png").string()});
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--cut"));
}

TEST_CASE("ballast lateral refuses a bed whose sleepers leave no crib, naming the field", "[cli][lateral]") {
  TempDir temp("lateral-bad");
  const fs::path config = temp.path / "bad.json";
  std::ofstream(config) << R"({"bed": {"sleeper_spacing": 0.2}})";
  const Outcome outcome = run_ballast(temp, {"lateral", config.string(), "--out", (temp.path / "out").string()});
  CHECK(outcome.exit_code == 2);
  CHECK_THAT(outcome.err, Catch::Contains("/bed/sleeper_spacing"));
  CHECK_FALSE(fs::exists(temp.path / "out" / "result.json"));
}
