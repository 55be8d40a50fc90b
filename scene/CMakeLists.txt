# The JSON file edge: scene files, repose and lateral test configs and measured data sets in (validated against schemas/), result folders out.
set(BALLAST_SCENE_SCHEMA ${PROJECT_SOURCE_DIR}/schemas/scene.schema.json)
set(BALLAST_REPOSE_SCHEMA ${PROJECT_SOURCE_DIR}/schemas/repose.schema.json)
set(BALLAST_MEASURED_SCHEMA ${PROJECT_SOURCE_DIR}/schemas/measured_data.schema.json)
set(BALLAST_LATERAL_SCHEMA ${PROJECT_SOURCE_DIR}/schemas/lateral.schema.json)
# The schemas are compiled into the library so that `ballast` needs no file beside its input. Re-run the
# configure step when a schema changes, since configure_file only tracks its template.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BALLAST_SCENE_SCHEMA} ${BALLAST_REPOSE_SCHEMA}
             ${BALLAST_MEASURED_SCHEMA} ${BALLAST_LATERAL_SCHEMA})
file(READ ${BALLAST_SCENE_SCHEMA} BALLAST_SCENE_SCHEMA_TEXT)
file(READ ${BALLAST_REPOSE_SCHEMA} BALLAST_REPOSE_SCHEMA_TEXT)
file(READ ${BALLAST_MEASURED_SCHEMA} BALLAST_MEASURED_SCHEMA_TEXT)
file(READ ${BALLAST_LATERAL_SCHEMA} BALLAST_LATERAL_SCHEMA_TEXT)
configure_file(schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp @ONLY)

add_library(ballast_scene
  json_fields.cpp
  lateral_config.cpp
  lateral_result_writer.cpp
  measured_data.cpp
  particle_dump.cpp
  particle_shape.cpp
  repose_config.cpp
  repose_result_writer.cpp
  result_writer.cpp
  scene_loader.cpp
  sha256.cpp
  state_reader.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp
)
target_include_directories(ballast_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_scene PUBLIC ballast_engine nlohmann_json::nlohmann_json PRIVATE ballast_stats valijson)
# GCC 12 reports a false -Wrestrict inside valijson's inlined std::string::replace (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(json_fields.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
