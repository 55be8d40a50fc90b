#include "scene/lateral_result_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>

#include "scene/repose_result_writer.hpp"
#include "scene/result_writer.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

std::string cell_description(const engine::BedSpec& bed) {
  const std::string n = std::to_string(bed.sleepers);
  if (bed.ends == engine::CellEnds::Periodic) {
    if (bed.sleepers == 1) {
      return "one sleeper in a cell periodic along the track: every sleeper of an endless track moves together "
             "(a track-panel test), and the forces are per sleeper";
    }
    return n + " sleepers in a cell periodic along the track, the ballast continuous through its ends: the middle "
               "one is pushed while its neighbours are held along the push and free to settle, so one sleeper in "
               "every " + n + " of an endless track is pushed";
  }
  if (bed.sleepers == 1) {
    return "one sleeper between frictionless end planes, which mirror it: every sleeper of the track moves "
           "together (a track-panel test), and the forces are per sleeper";
  }
  return n + " sleepers between frictionless end planes, which mirror the cell: the middle one is pushed while its "
             "neighbours are held along the push and free to settle, as one sleeper in every " + n +
         " of an endless track would be";
}

// The mean of one field over the plateau's samples.
template <class Field>
double plateau_mean(const engine::LateralResult& r, Field field) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const engine::LateralSample& s : r.curve) {
    if (s.displacement < r.plateau_from) continue;
    sum += field(s);
    ++n;
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

json share_json(const engine::LateralResult& r) {
  const double base = plateau_mean(r, [](const auto& s) { return s.base; });
  const double cribs = plateau_mean(r, [](const auto& s) { return s.cribs; });
  const double shoulder = plateau_mean(r, [](const auto& s) { return s.shoulder; });
  const double top = plateau_mean(r, [](const auto& s) { return s.top; });
  const double total = base + cribs + shoulder + top;
  auto fraction = [&](double part) { return total != 0.0 ? json(part / total) : json(); };
  return {{"what", "the lateral force over the plateau, split by the sleeper's faces that carry it: base (underside), "
                   "cribs (the sides along the track), shoulder (the ends), top"},
          {"base", base},
          {"cribs", cribs},
          {"shoulder", shoulder},
          {"top", top},
          {"base_fraction", fraction(base)},
          {"cribs_fraction", fraction(cribs)},
          {"shoulder_fraction", fraction(shoulder)},
          {"top_fraction", fraction(top)}};
}

json curve_json(const engine::LateralResult& r) {
  json c = {{"time", json::array()},   {"displacement", json::array()}, {"lateral_force", json::array()},
            {"vertical_force", json::array()}, {"uplift", json::array()}, {"rotation", json::array()},
            {"base", json::array()},   {"cribs", json::array()},  {"shoulder", json::array()},
            {"top", json::array()},    {"neighbours", json::array()}, {"applied_load", json::array()}};
  for (const engine::LateralSample& s : r.curve) {
    c["time"].push_back(s.time);
    c["displacement"].push_back(s.displacement);
    c["lateral_force"].push_back(s.lateral_force);
    c["vertical_force"].push_back(s.vertical_force);
    c["uplift"].push_back(s.uplift);
    c["rotation"].push_back(vec3_json(s.rotation));
    c["base"].push_back(s.base);
    c["cribs"].push_back(s.cribs);
    c["shoulder"].push_back(s.shoulder);
    c["top"].push_back(s.top);
    c["neighbours"].push_back(s.neighbours);
    c["applied_load"].push_back(s.applied_load);
  }
  c["units"] = {{"time", "s"}, {"displacement", "m"}, {"forces", "N"}, {"uplift", "m"}, {"rotation", "rad (rotation vector)"}};
  return c;
}

json readings_json(const engine::LateralResult& r) {
  json out = json::array();
  for (const engine::LateralReading& reading : r.readings) {
    out.push_back({{"displacement", reading.displacement},
                   {"force", reading.force},
                   {"slope", reading.slope},
                   {"window", {reading.window_low, reading.window_high}},
                   {"samples", reading.samples}});
  }
  return out;
}

json acceptance_json(const engine::LateralResult& r, const LateralConfig& config) {
  json out = {{"resistance_at_2mm", config.acceptance_at_2mm}, {"source", config.acceptance_source}, {"met", nullptr}};
  for (const engine::LateralReading& reading : r.readings) {
    if (reading.displacement == 0.002) out["met"] = reading.force >= config.acceptance_at_2mm;
  }
  return out;
}

// The lowest and highest corner of a mesh's box, m.
std::pair<engine::Vec3, engine::Vec3> mesh_extent(const engine::TriangleMesh& mesh) {
  engine::Vec3 low = engine::Vec3::Constant(1e300), high = engine::Vec3::Constant(-1e300);
  for (const engine::Vec3& v : mesh.vertices) {
    low = low.cwiseMin(v);
    high = high.cwiseMax(v);
  }
  return {low, high};
}

// The prism's dimensions, or for an STL sleeper its own extent (in its frame: x along it, y across, z up)
// and volume, which the prism's fields do not describe.
json sleeper_json(const LateralConfig& config) {
  const engine::SleeperSpec& s = config.test.sleeper;
  if (!s.mesh) {
    return {{"shape", config.sleeper}, {"length", s.length}, {"base_width", s.base_width},
            {"top_width", s.top_width}, {"height", s.height}, {"mass", s.mass}};
  }
  const auto [low, high] = mesh_extent(*s.mesh);
  return {{"shape", config.sleeper},
          {"length", high.x() - low.x()},
          {"width", high.y() - low.y()},
          {"height", high.z() - low.z()},
          {"volume", engine::mesh_mass_properties(*s.mesh, s.mass).volume},
          {"triangles", s.mesh->triangles.size()},
          {"mass", s.mass}};
}

// The slab through the middle sleeper, its footprint wide across the track: what `ballast render --cut`
// and the snapshot API's cut draw as the bed's section (AXIS:POSITION:THICKNESS).
std::string section_cut(const LateralConfig& config) {
  const engine::LateralTest& t = config.test;
  double width = std::max(t.sleeper.base_width, t.sleeper.top_width);
  if (t.sleeper.mesh) {
    const auto [low, high] = mesh_extent(*t.sleeper.mesh);
    width = high.y() - low.y();
  }
  std::ostringstream out;
  out << "y:" << engine::bed_geometry(t).sleeper_y.at(static_cast<std::size_t>(t.bed.sleepers / 2)) << ":" << width;
  return out.str();
}

json bed_json(const engine::LateralResult& r, const LateralConfig& config) {
  const engine::LateralTest& t = config.test;
  const engine::BedDensity& d = r.density;
  return {
      {"section_cut", section_cut(config)},
      {"cell", cell_description(t.bed)},
      {"ends", engine::cell_ends_name(t.bed.ends)},
      {"sleepers", t.bed.sleepers},
      {"sleeper_spacing", t.bed.sleeper_spacing},
      {"depth_under_sleeper", t.bed.depth_under_sleeper},
      {"shoulder_width", t.bed.shoulder_width},
      {"shoulder_height", t.bed.shoulder_height},
      {"side_slope", t.bed.side_slope},
      {"sleeper_base_height", r.sleeper_base_height},
      {"sleeper_loads", r.sleeper_load},
      {"sleeper_weight", t.sleeper.mass * 9.81},
      {"particle_count", r.sphere_count},
      {"clump_count", r.body_count},
      {"ballast_mass", r.ballast_mass},
      {"struck_off", r.struck_off},
      {"bulk_density",
       {{"surface_layer", d.surface_layer},
        {"whole_bed", d.whole_bed},
        {"target_surface_layer", config.target_bulk_density},
        {"surface_layer_porosity", 1.0 - d.surface_layer / config.stone_density},
        {"whole_bed_porosity", 1.0 - d.whole_bed / config.stone_density},
        {"porosity_definition", "1 - bulk density / the stones' density (stone_mass.stone_density)"},
        {"surface_layer_definition",
         "ballast (by the clumps' centres) between the sleepers' base and top and between their ends, the whole "
         "cell long, over that box's volume less the sleepers'"},
        {"surface_layer_mass", d.surface_layer_mass},
        {"surface_layer_volume", d.surface_layer_volume},
        {"whole_bed_mass", d.whole_bed_mass},
        {"whole_bed_volume", d.whole_bed_volume}}},
      {"stone_mass",
       {{"stone_density", config.stone_density},
        {"clump_density", t.materials.at(engine::kLateralBallast).density},
        {"volume_ratio", config.stone_volume_ratio},
        {"what", "each clump carries its stone's mass: the ballast's density is raised by the stone's volume over "
                 "its clump's"}}},
      {"compaction",
       {{"fill_static_friction", t.fill_static_friction},
        {"what", "rained in at this ballast-ballast friction, the calibrated one restored before the bed settled"}}},
      {"base_fill", fill_json(r.base_fill)},
      {"crib_fill", fill_json(r.crib_fill)},
  };
}

}  // namespace

json lateral_result_to_json(const engine::LateralResult& r, const LateralConfig& config, const std::string& config_sha256) {
  const engine::LateralTest& t = config.test;
  json out = {
      {"test", "lateral"},
      {"resistance", readings_json(r)},
      {"plateau", r.plateau},
      {"plateau_from", r.plateau_from},
      {"plateau_definition", "the mean lateral force over the last " + std::to_string(t.push.plateau_fraction) +
                                 " of the push"},
      {"acceptance", acceptance_json(r, config)},
      {"share", share_json(r)},
      {"curve", curve_json(r)},
      {"push",
       {{"control", t.push.control == engine::PushControl::Force ? "force" : "displacement"},
        {"load_rate", t.push.load_rate},
        {"load_steps", t.push.load_steps},
        {"step_hold", t.push.step_hold},
        {"speed", t.push.speed},
        {"distance", t.push.distance},
        {"sample_interval", t.push.sample_interval},
        {"reading_window", t.push.reading_window},
        {"start_time", r.push_start_time},
        {"bed_kinetic_energy_at_start", r.final_settle_kinetic_energy}}},
      {"bed", bed_json(r, config)},
      {"sleeper", sleeper_json(config)},
      {"parameters", parameters_json(t.interactions.at(0))},
      {"youngs_modulus", t.materials.at(engine::kLateralBallast).youngs_modulus},
      {"materials", materials_json(t.materials)},
      {"interactions", interactions_json(t.interactions, t.materials)},
      {"shape", config.shape},
      {"grading", {{"source", t.grading.source}, {"sieve_sizes", r.crib_fill.sieve_sizes}}},
      {"seed", t.seed},
      {"time_step", r.time_step},
      {"steps", r.steps},
      {"sphere_steps", r.sphere_steps},
      {"simulated_time", r.simulated_time},
      {"wall_time", r.wall_time},
      {"phases",
       {{"preparation_wall_time", r.fill_wall_time},
        {"settle_wall_time", r.settle_wall_time},
        {"push_wall_time", r.push_wall_time}}},
      {"checkpoint_resumes", r.checkpoint_resumes},
      {"threads", t.threads},
      {"engine_version", engine::engine_version()},
      {"config_sha256", config_sha256},
      {"warnings", r.warnings},
  };
  json snapshots = json::array();
  for (const engine::ParticleSnapshot& snapshot : r.snapshots) {
    snapshots.push_back({{"label", snapshot.label}, {"time", snapshot.time}, {"file", snapshot_file(snapshot)}});
  }
  out["snapshots"] = std::move(snapshots);
  return out;
}

std::string lateral_curve_csv(const engine::LateralResult& r) {
  std::string csv =
      "time_s,displacement_m,lateral_force_N,vertical_force_N,uplift_m,rotation_x_rad,rotation_y_rad,rotation_z_rad,"
      "base_N,cribs_N,shoulder_N,top_N,neighbours_N,applied_load_N\n";
  char cell[32];
  for (const engine::LateralSample& s : r.curve) {
    const double values[] = {s.time, s.displacement, s.lateral_force, s.vertical_force, s.uplift,
                             s.rotation.x(), s.rotation.y(), s.rotation.z(), s.base, s.cribs, s.shoulder, s.top,
                             s.neighbours, s.applied_load};
    for (std::size_t k = 0; k < std::size(values); ++k) {
      std::snprintf(cell, sizeof cell, "%.17g", values[k]);
      csv.append(cell);
      csv.push_back(k + 1 < std::size(values) ? ',' : '\n');
    }
  }
  return csv;
}

void write_lateral_result(const std::string& dir, const engine::LateralResult& result, const LateralConfig& config,
                          const std::string& config_bytes, const std::string& config_sha256, const json& measured) {
  // result.json goes last: once it exists, the folder is complete.
  write_file_atomically(dir, "config.json", config_bytes);
  write_snapshots(dir, result.snapshots, config.test.templates, engine::lateral_scene(config.test).walls);
  write_file_atomically(dir, "curve.csv", lateral_curve_csv(result));
  json out = lateral_result_to_json(result, config, config_sha256);
  if (!measured.is_null()) out["measured"] = measured;
  write_json_file(dir, "result.json", out);
}

}  // namespace ballast::scene
