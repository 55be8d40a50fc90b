#pragma once
/// Measured data sets (schemas/measured_data.schema.json): laboratory tests grouped by the conditions they
/// declare, each condition a full repose or lateral config, each test's observations in SI units.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/lateral_test.hpp"

namespace ballast::scene {

/// One observed heap.
struct MeasuredHeap {
  int label = 0;                ///< the laboratory's test number
  std::size_t entry = 0;        ///< its index in the file's `tests`
  double height_m = 0.0;        ///< H
  std::vector<double> radii_m;  ///< L_1 .. L_n
};

/// One lateral resistance round (kind `lateral`): a sleeper pushed along its length, in SI units.
struct MeasuredRound {
  int label = 0;          ///< the round's number as the laboratory labels it
  std::size_t entry = 0;  ///< its index in the file's `tests`
  std::string condition;  ///< the round's `condition`, or ""
  /// The round's conditions as a whole lateral config patch: `declared` with its `conditions` merged over it.
  nlohmann::json config;
  std::vector<double> displacement_m;  ///< rising
  std::vector<double> force_n;         ///< per sleeper
  std::string notes;
};

/// Tests that declare the same conditions: replicates of one condition.
struct MeasuredCondition {
  std::string
      name;  ///< the tests' `condition`, or what sets the condition apart ("cylinder/lift_speed = 0.1")
  std::string kind;  ///< "repose" (its tests are heaps) or "lateral" (rounds)
  /// The condition as a whole repose or lateral config: `declared` with the tests' `conditions` merged over
  /// it. The contact parameters are the model's, so a caller merges this over its model's config.
  nlohmann::json config;
  std::vector<MeasuredHeap> heaps;
  std::vector<MeasuredRound> rounds;
  /// A lateral condition's push as its config sets it: where its curves are read.
  engine::PushSpec push;

  std::size_t test_count() const { return heaps.size() + rounds.size(); }
};

/// A measured data set, parsed and checked.
struct MeasuredDataSet {
  std::string source;
  std::string kind;                           ///< of every test: "repose" or "lateral"
  std::string units;                          ///< as the file gives its lengths ("cm"); the tests hold metres
  std::string force_units;                    ///< as the file gives its forces (lateral); the rounds hold N
  std::vector<MeasuredCondition> conditions;  ///< in the order of their first test
  std::vector<std::string> warnings;  ///< a single test in a condition, a printed L_bar that disagrees
  nlohmann::json synthetic;           ///< ballast synth's record, or null; not for the loop to read
};

/// The lateral rounds of a measured data set.
struct MeasuredRounds {
  std::string source;
  std::string units, force_units;  ///< as the file gives them; the rounds hold metres and newtons
  std::vector<MeasuredRound> rounds;
};

/// Validates `doc` against the schema, groups its tests by their merged conditions and checks each
/// condition's config as a repose or lateral config (STL paths relative to `base_dir`) and against its
/// tests (a heap's number of directions; a round's rising displacements and as many forces). Every test is
/// of one kind. Throws SceneFileError at the offending value: "/tests/3/conditions/cylinder/lift_speed: must
/// be > 0".
MeasuredDataSet parse_measured_data(const nlohmann::json& doc, const std::string& base_dir);

/// The kind of every test of a data set, as parse_measured_data reads it: its first test's ("repose" unless
/// it says "lateral").
std::string measured_data_kind(const nlohmann::json& doc);

/// Reads and parses a file; STL paths are relative to its folder. Throws SceneFileError.
MeasuredDataSet read_measured_data(const std::string& path);

/// The lateral rounds of a data set: validated against the schema, each round's displacements rising, its
/// forces as many, `force_units` given, and each round's conditions a valid lateral config (STL paths
/// relative to `base_dir`). Repose tests in the file are refused (the loop reads those). Throws
/// SceneFileError at the offending value.
MeasuredRounds parse_measured_rounds(const nlohmann::json& doc, const std::string& base_dir);
MeasuredRounds read_measured_rounds(const std::string& path);

/// The numeric fields of a repose config as JSON pointers ("/cylinder/lift_speed") with their values, for
/// finding what varies from one condition to the next.
std::vector<std::pair<std::string, double>> numeric_fields(const nlohmann::json& config);

}  // namespace ballast::scene
