# The scene-file edge: JSON scene files in (validated against schemas/scene.schema.json), result folders out.
set(BALLAST_SCENE_SCHEMA ${PROJECT_SOURCE_DIR}/schemas/scene.schema.json)
# The schema is compiled into the library so that `ballast` needs no file beside the scene. Re-run the
# configure step when the schema changes, since configure_file only tracks its template.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BALLAST_SCENE_SCHEMA})
file(READ ${BALLAST_SCENE_SCHEMA} BALLAST_SCENE_SCHEMA_TEXT)
configure_file(scene_schema.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/scene_schema.cpp @ONLY)

add_library(ballast_scene
  result_writer.cpp
  scene_loader.cpp
  sha256.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/scene_schema.cpp
)
target_include_directories(ballast_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_scene PUBLIC ballast_engine nlohmann_json::nlohmann_json PRIVATE valijson)
# GCC 12 reports a false -Wrestrict inside valijson's inlined std::string::replace (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(scene_loader.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
