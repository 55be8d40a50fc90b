# The DEM engine: contact laws, walls, neighbour search, integration. Knows no JSON, HTTP or SQLite.
add_library(ballast_engine
  ballast_shapes.cpp
  clump_template.cpp
  contact_law.cpp
  grading.cpp
  heap_measurement.cpp
  material.cpp
  neighbor_list.cpp
  rain_fill.cpp
  repose_test.cpp
  run_scene.cpp
  simulation.cpp
  stl.cpp
  thread_pool.cpp
  time_step.cpp
  triangle_mesh.cpp
)
target_include_directories(ballast_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_engine PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_definitions(ballast_engine PRIVATE BALLAST_ENGINE_VERSION="${PROJECT_VERSION}")
