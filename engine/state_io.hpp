#pragma once
/// Binary reading and writing of a run's state for checkpoints: the exact bits of every double, so that a
/// run resumed from a checkpoint steps on exactly as the uninterrupted run. One description per structure
/// (`state_fields(io, value)`) serves both directions: `io(field)` writes with a StateWriter and reads with
/// a StateReader. The byte order is the machine's; a checkpoint is for resuming on the machine (or the
/// kind of machine) that wrote it, and its header names the format so that another one is refused.
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/errors.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

class StateWriter {
 public:
  explicit StateWriter(std::ostream& out) : out_(out) {}

  template <class T>
  void operator()(const T& value) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      out_.write(reinterpret_cast<const char*>(&value), sizeof(T));
    } else if constexpr (std::is_same_v<T, Vec3>) {
      for (int k = 0; k < 3; ++k) (*this)(value[k]);
    } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
      for (int k = 0; k < 4; ++k) (*this)(value.coeffs()[k]);
    } else if constexpr (std::is_same_v<T, std::string>) {
      (*this)(static_cast<std::uint64_t>(value.size()));
      out_.write(value.data(), static_cast<std::streamsize>(value.size()));
    } else if constexpr (std::is_same_v<T, std::mt19937_64>) {
      std::ostringstream text;
      text << value;
      (*this)(text.str());
    } else {
      state_fields(*this, const_cast<T&>(value));  // state_fields only reads through a writer
    }
  }

  template <class T>
  void operator()(const std::vector<T>& values) {
    (*this)(static_cast<std::uint64_t>(values.size()));
    if constexpr (std::is_arithmetic_v<T>) {
      out_.write(reinterpret_cast<const char*>(values.data()),
                 static_cast<std::streamsize>(values.size() * sizeof(T)));
    } else {
      for (const T& v : values) (*this)(v);
    }
  }

  bool good() const { return out_.good(); }

 private:
  std::ostream& out_;
};

class StateReader {
 public:
  /// `bytes` is the size of what the stream holds, a bound on every count read so that a damaged file
  /// is refused rather than allocated.
  StateReader(std::istream& in, std::uint64_t bytes) : in_(in), bytes_(bytes) {}

  template <class T>
  void operator()(T& value) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      raw(&value, sizeof(T));
    } else if constexpr (std::is_same_v<T, Vec3>) {
      for (int k = 0; k < 3; ++k) (*this)(value[k]);
    } else if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
      for (int k = 0; k < 4; ++k) (*this)(value.coeffs()[k]);
    } else if constexpr (std::is_same_v<T, std::string>) {
      value.resize(count(1));
      raw(value.data(), value.size());
    } else if constexpr (std::is_same_v<T, std::mt19937_64>) {
      std::string text;
      (*this)(text);
      std::istringstream in(text);
      in >> value;
      if (!in) throw SceneError("checkpoint: a random generator's state does not read");
    } else {
      state_fields(*this, value);
    }
  }

  template <class T>
  void operator()(std::vector<T>& values) {
    values.resize(count(std::is_arithmetic_v<T> ? sizeof(T) : 1));
    if constexpr (std::is_arithmetic_v<T>) {
      raw(values.data(), values.size() * sizeof(T));
    } else {
      for (T& v : values) (*this)(v);
    }
  }

  /// Reads a value and throws SceneError with `what` unless it equals `expected`.
  template <class T>
  void expect(const T& expected, const std::string& what) {
    T found{};
    (*this)(found);
    if (!(found == expected)) throw SceneError("checkpoint: " + what + " differs from this run's");
  }

 private:
  // A count of items of at least `item_bytes` each, refused when the stream could not hold them.
  std::size_t count(std::size_t item_bytes) {
    std::uint64_t n = 0;
    raw(&n, sizeof n);
    if (n > bytes_ / item_bytes) throw SceneError("checkpoint: damaged (a count larger than the file)");
    return static_cast<std::size_t>(n);
  }
  void raw(void* to, std::size_t size) {
    in_.read(static_cast<char*>(to), static_cast<std::streamsize>(size));
    if (!in_) throw SceneError("checkpoint: damaged (it ends early)");
  }

  std::istream& in_;
  std::uint64_t bytes_;
};

}  // namespace ballast::engine
