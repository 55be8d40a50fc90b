#pragma once
#include <stdexcept>
#include <string>

namespace ballast::engine {
/// Raised when a scene cannot be set up (bad geometry, missing interaction, unreadable mesh).
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// Raised when a running simulation must stop (NaN, excessive overlap, too many particles lost).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// Raised by a step when the run's stop flag was set (a cancelled job): not a failure of the run.
class RunCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace ballast::engine
