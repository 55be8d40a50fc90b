#pragma once
/// The lateral test's bed as both of its halves use it (lateral_bed.cpp builds the scene, lateral_run.cpp
/// runs the protocol): the sleeper's own mesh and its extent. Internal to the engine.
#include "engine/lateral_test.hpp"
#include "engine/triangle_mesh.hpp"

namespace ballast::engine {

/// The sleeper's mesh in its own frame: the STL's, or the prism of its dimensions.
TriangleMesh own_sleeper_mesh(const SleeperSpec& s);

/// A mesh's axis-aligned extent.
struct Extent {
  Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300);
};
Extent extent_of(const TriangleMesh& mesh);

/// The sleeper's volume, m^3.
double sleeper_volume(const SleeperSpec& s);

}  // namespace ballast::engine
