cmake_minimum_required(VERSION 3.25)
project(ballast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off keeps results bit-identical between builds that differ only in where FMA is used.
# -fno-math-errno lets std::sqrt be the bare instruction, without a test and a libm call to set errno for a
# negative argument that the contact code never passes; results are unchanged (same bits, measured).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno)
# A separate build of what the fuzz targets need (tests/fuzz, scripts/fuzz): clang, every library
# instrumented for libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer.
option(BALLAST_FUZZ "build only the libFuzzer targets and the libraries they read with" OFF)
if(BALLAST_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(valijson REQUIRED)
find_package(Threads REQUIRED)
if(BALLAST_FUZZ)
  add_subdirectory(engine)
  add_subdirectory(scene)
  add_subdirectory(stats)
  add_subdirectory(loop)
  add_subdirectory(tests/fuzz)
  return()
endif()
# The job service: SQLite for its store, Debian's compiled cpp-httplib (through pkg-config, so that the
# header's feature macros match the library) for its HTTP.
find_package(SQLite3 REQUIRED)
# zlib: a job moved between machines carries its runs' checkpoints gzipped (jobs/job_restore.cpp).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The renderer: OSMesa (Mesa's offscreen OpenGL on the CPU) and libpng.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)

add_subdirectory(engine)
add_subdirectory(scene)
add_subdirectory(stats)
add_subdirectory(render)
add_subdirectory(loop)
add_subdirectory(jobs)
add_subdirectory(server)
add_subdirectory(cli)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
