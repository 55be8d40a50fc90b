#pragma once
/// A seeded random stream whose numbers are the same on every platform (the standard library's
/// distributions are not specified bit for bit), for randomised run orders and reproducible test noise.
#include <cstdint>
#include <random>

namespace ballast::stats {

/// std::mt19937_64 (its sequence is fixed by the C++ standard) with hand-written, portable distributions.
class RandomStream {
 public:
  /// A stream started from `seed`.
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1), from the top 53 bits of one draw.
  double uniform();
  /// Uniform on {0, ..., count - 1} for count >= 1, without modulo bias (rejection).
  std::uint64_t below(std::uint64_t count);
  /// Standard normal, by the Box-Muller transform (Box & Muller 1958).
  double normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace ballast::stats
