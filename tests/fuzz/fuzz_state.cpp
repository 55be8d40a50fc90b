// libFuzzer target: a damaged simulation state (a checkpoint's body: Simulation::save_state's bytes) read
// into a small scene that has every kind of state (lone spheres, a clump, a fixed sphere, a plane, a mesh
// wall that is a rigid body that turns), then, when it loads, stepped a few times: a damaged file must be
// refused with a SceneError, never read out of bounds, allocate without bound or leave a state that crashes
// a step. The input damages a state this very binary saved (a file of another build is refused at its
// engine version, before anything deeper is read): byte 0 picks one of three states (after 0, 200 and 3200
// steps), bytes 1-4 a length to cut it to (0: none), and each further 5 bytes XOR one byte (4-byte offset,
// little-endian, modulo the length; 1-byte mask).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"

namespace engine = ballast::engine;
using engine::Vec3;

namespace {

engine::Scene state_scene() {
  engine::Scene s;
  s.materials = {{"ballast", 2600.0, 5.45e8, 0.24}};
  engine::Interaction i;
  i.restitution = 0.5;
  i.static_friction = 0.5;
  i.rolling_friction = 0.1;
  s.interactions = {i};
  s.templates = {{"pair", {{Vec3(-0.005, 0.0, 0.0), 0.008}, {Vec3(0.005, 0.0, 0.0), 0.008}}}};
  for (int k = 0; k < 6; ++k) {
    engine::ParticleSpec p;
    p.radius = 0.01;
    p.position = Vec3(0.025 * (k % 3), 0.025 * (k / 3), 0.0105 + 0.002 * k);
    p.fixed = k == 0;
    s.particles.push_back(p);
  }
  engine::ParticleSpec clump;
  clump.clump_template = 0;
  clump.position = Vec3(0.02, 0.01, 0.05);
  s.particles.push_back(clump);
  engine::WallSpec floor;
  floor.shape = engine::PlaneShape{Vec3::Zero(), Vec3::UnitZ()};
  s.walls.push_back(floor);
  engine::TriangleMesh lid;
  lid.vertices = {{-0.05, -0.05, 0.08}, {0.1, -0.05, 0.08}, {-0.05, 0.1, 0.08}, {0.1, 0.1, 0.08},
                  {0.025, 0.025, 0.1}};  // a closed pyramid, so that it can turn
  lid.triangles = {{0, 2, 1}, {1, 2, 3}, {0, 1, 4}, {1, 3, 4}, {3, 2, 4}, {2, 0, 4}};
  engine::WallSpec top;
  top.shape = engine::MeshShape{lid, "lid"};
  top.body = engine::WallBody{0.2, {false, false, true}, Vec3::Zero(), true, Vec3(0.0, 0.1, 0.0)};
  s.walls.push_back(top);
  s.domain.min = Vec3::Constant(-1.0);
  s.domain.max = Vec3::Constant(1.0);
  return s;
}

// The states to damage, saved once by this binary.
const std::vector<std::string>& saved_states() {
  static const std::vector<std::string> states = [] {
    std::vector<std::string> out;
    engine::Simulation sim(state_scene());
    for (const int steps : {0, 200, 3000}) {
      sim.advance_steps(static_cast<std::uint64_t>(steps));
      std::ostringstream bytes;
      sim.save_state(bytes);
      out.push_back(bytes.str());
    }
    return out;
  }();
  return states;
}

std::uint32_t little_endian(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const engine::Scene scene = state_scene();
  if (size < 5) return 0;
  std::string state = saved_states()[data[0] % 3];
  if (const std::uint32_t cut = little_endian(data + 1); cut != 0) state.resize(cut % state.size());
  for (std::size_t k = 5; k + 5 <= size && !state.empty(); k += 5) {
    state[little_endian(data + k) % state.size()] ^= static_cast<char>(data[k + 4]);
  }
  engine::Simulation sim(scene);
  std::istringstream in(state);
  try {
    sim.load_state(in, state.size());
  } catch (const engine::SceneError&) {
    return 0;
  }
  try {
    sim.advance_steps(5);
  } catch (const engine::SimulationError&) {
  } catch (const engine::SceneError&) {
  }
  return 0;
}
