# The HTTP edge of the job service: routes under /api/v1 (cpp-httplib), requests validated against
# schemas/ (valijson through scene::SchemaValidator), errors as RFC 9457 problem+json, mapped in one place.
set(SERVER_SCHEMAS job_request repose_job verification_job calibration_job loop_job lateral_job)
foreach(name ${SERVER_SCHEMAS})
  string(TOUPPER ${name} upper)
  set(file ${PROJECT_SOURCE_DIR}/schemas/${name}.schema.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} ${upper}_SCHEMA)
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/lab_repose.schema.json
                                                             ${PROJECT_SOURCE_DIR}/schemas/openapi.json)
file(READ ${PROJECT_SOURCE_DIR}/schemas/lab_repose.schema.json LAB_REPOSE_SCHEMA)
file(READ ${PROJECT_SOURCE_DIR}/schemas/openapi.json OPENAPI_DOCUMENT)
configure_file(schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp @ONLY)

add_library(ballast_server
  api_server.cpp
  json_views.cpp
  problem.cpp
  request_validation.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp
)
target_include_directories(ballast_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_server PUBLIC ballast_jobs PkgConfig::HTTPLIB)
