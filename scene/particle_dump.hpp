#pragma once
/// Sphere positions and radii written by another code (a LIGGGHTS `dump custom` text file, or a CSV of
/// x, y, z, r), and their heap measured with the repose test's own rule, so that heaps from any code, or
/// scanned from the lab, are measured alike.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/heap_measurement.hpp"
#include "engine/vec.hpp"

namespace ballast::scene {

/// A particle file that could not be read; what() is "line N: reason" (or the reason alone for the file).
class ParticleFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The formats of particle files.
enum class ParticleFileFormat : std::uint8_t {
  Csv,  ///< a header naming x, y, z and r (any order, more columns allowed), then one sphere a row, m
  LiggghtsDump,  ///< LIGGGHTS / LAMMPS `dump custom` text with columns x y z radius; the last timestep counts
};

/// Spheres as another code left them.
struct SphereCloud {
  std::vector<engine::Vec3> centres;     ///< m
  std::vector<double> radii;             ///< m
  std::optional<std::int64_t> timestep;  ///< the dump's timestep (LIGGGHTS dumps only)
};

/// Reads a LIGGGHTS `dump custom` text stream: the columns are taken from its `ITEM: ATOMS ...` header, and
/// of several timesteps the last whole one is returned. Throws ParticleFileError naming the line and field.
SphereCloud read_liggghts_dump(std::istream& in);

/// Reads a CSV stream with a header naming x, y, z and r (metres). Throws ParticleFileError.
SphereCloud read_sphere_csv(std::istream& in);

/// The format a file's name and first line suggest: ".csv" is CSV, a first line "ITEM: ..." a dump.
ParticleFileFormat guess_particle_file_format(const std::string& path);

/// Reads a particle file of the given format. Throws ParticleFileError (a missing file included).
SphereCloud read_sphere_file(const std::string& path, ParticleFileFormat format);

/// Where the test cylinder stood: its axis and radius, and the floor.
struct HeapPlacement {
  engine::Vec3 axis_point = engine::Vec3::Zero();  ///< m, any point of the vertical axis
  double cylinder_radius = 0.125;                  ///< m
  double floor_z = 0.0;                            ///< m
};

/// The heap of lone spheres measured with the repose test's rule (engine::measure_heap): every sphere its
/// own body and its size its diameter, as run_repose_test sizes sphere bodies.
engine::HeapMeasurement measure_sphere_heap(const SphereCloud& spheres, const HeapPlacement& placement,
                                            const engine::HeapRule& rule = {});

}  // namespace ballast::scene
