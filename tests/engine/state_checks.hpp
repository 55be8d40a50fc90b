#pragma once
// What the engine tests use to compare and move whole simulation states: bit-for-bit equality of bodies, a
// state saved to and loaded from memory, and a fresh scratch file for checkpoints.
#include <filesystem>
#include <sstream>
#include <string>

#include "engine/particles.hpp"
#include "engine/simulation.hpp"

namespace ballast::test {

/// Bit-for-bit equality of the bodies' state (== on doubles: equal values, which for finite doubles are
/// equal bits but for +-0).
inline bool same_bodies(const engine::ParticleArrays& a, const engine::ParticleArrays& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.position[i] != b.position[i] || a.velocity[i] != b.velocity[i] ||
        a.angular_velocity[i] != b.angular_velocity[i] ||
        a.orientation[i].coeffs() != b.orientation[i].coeffs() || a.active[i] != b.active[i])
      return false;
  }
  return true;
}

inline std::string saved(const engine::Simulation& sim) {
  std::ostringstream out;
  sim.save_state(out);
  return out.str();
}

inline void load(engine::Simulation& sim, const std::string& bytes) {
  std::istringstream in(bytes);
  sim.load_state(in, bytes.size());
}

/// A path in the engine tests' scratch folder with no file (nor a refused checkpoint) at it yet.
inline std::filesystem::path scratch_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "ballast-engine-tests";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::filesystem::remove(file);
  std::filesystem::remove(file.string() + ".refused");
  return file;
}

}  // namespace ballast::test
