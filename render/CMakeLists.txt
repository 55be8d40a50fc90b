# The renderer: a read-only particle state to pixels through OSMesa (offscreen, CPU), PNG through libpng, and
# the same spheres as ParaView's .vtu. Knows the engine's state types only: no JSON, HTTP or SQLite.
add_library(ballast_render
  camera.cpp
  color_map.cpp
  cut.cpp
  gl_context.cpp
  picture.cpp
  png_io.cpp
  renderer.cpp
  scale_bar.cpp
  shaders.cpp
  sphere_set.cpp
  vtu_writer.cpp
  wall_mesh.cpp
)
target_link_libraries(ballast_render PUBLIC ballast_engine PRIVATE PkgConfig::OSMESA PNG::PNG)

# Prints render times of large generated heaps: ballast_bench_render [--clumps 20000] [--size 1024x768].
add_executable(ballast_bench_render bench_render.cpp)
target_link_libraries(ballast_bench_render PRIVATE ballast_render)
