// libFuzzer target: an STL file (binary or ASCII) read as a mesh wall or a stone is, through a file in
// memory-backed /dev/shm (the reader takes a path).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "engine/errors.hpp"
#include "engine/triangle_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/ballast-fuzz-" + std::to_string(::getpid()) + ".stl";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    ballast::engine::read_stl(path);
  } catch (const ballast::engine::SceneError&) {
  }
  return 0;
}
