#pragma once
/// SHA-256 (FIPS 180-4), used to name the exact scene file a result came from.
#include <string>

namespace ballast::scene {

/// The SHA-256 digest of `bytes` as 64 lower-case hexadecimal digits.
std::string sha256_hex(const std::string& bytes);

}  // namespace ballast::scene
