# The DEM engine: contact laws, walls, neighbour search, integration. Knows no JSON, HTTP or SQLite.
add_library(ballast_engine
  ballast_shapes.cpp
  body_order.cpp
  clump_template.cpp
  contact_law.cpp
  grading.cpp
  heap_measurement.cpp
  lateral_bed.cpp
  lateral_run.cpp
  material.cpp
  neighbor_list.cpp
  pair_batch.cpp
  checkpoint_file.cpp
  rain_fill.cpp
  repose_test.cpp
  run_scene.cpp
  sharing_policy.cpp
  simulation.cpp
  periodic_box.cpp
  simulation_state.cpp
  stl.cpp
  thread_pool.cpp
  time_step.cpp
  triangle_mesh.cpp
)
target_include_directories(ballast_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_engine PUBLIC Eigen3::Eigen Threads::Threads)

# engine_version(): the project version and the commit of the source tree, rewritten at every build when it
# changes (cmake/engine_version.cmake), so a result never names a stale commit.
set(BALLAST_VERSION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/engine_version.cpp)
add_custom_target(ballast_engine_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${BALLAST_VERSION_SOURCE}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/engine_version.cmake
  BYPRODUCTS ${BALLAST_VERSION_SOURCE}
  COMMENT "engine version from git")
target_sources(ballast_engine PRIVATE ${BALLAST_VERSION_SOURCE})
add_dependencies(ballast_engine ballast_engine_version)

# The batched pair law (pair_law.cpp), compiled once per instruction set; pair_batch.cpp picks the widest
# the processor runs. Each build defines one function only (see the top of pair_law.cpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(BALLAST_PAIR_LAWS "avx512:-mavx512f" "avx2:-mavx2" "sse2:")
else()
  set(BALLAST_PAIR_LAWS "generic:")
endif()
foreach(law ${BALLAST_PAIR_LAWS})
  string(REPLACE ":" ";" parts "${law}")
  list(GET parts 0 isa)
  add_library(ballast_pair_law_${isa} OBJECT pair_law.cpp)
  target_include_directories(ballast_pair_law_${isa} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(ballast_pair_law_${isa} PRIVATE Eigen3::Eigen)
  target_compile_definitions(ballast_pair_law_${isa} PRIVATE BALLAST_PAIR_LAW_NAME=contact_law_${isa})
  list(LENGTH parts part_count)
  if(part_count GREATER 1)
    list(GET parts 1 flag)
    if(flag)
      target_compile_options(ballast_pair_law_${isa} PRIVATE ${flag})
    endif()
  endif()
  target_sources(ballast_engine PRIVATE $<TARGET_OBJECTS:ballast_pair_law_${isa}>)
endforeach()
