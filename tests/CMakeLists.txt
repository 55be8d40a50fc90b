# Catch2 (v2) tests, one executable per library; each test case is registered with CTest.
include(Catch)

add_library(ballast_test_main OBJECT test_main.cpp)
target_link_libraries(ballast_test_main PUBLIC Catch2::Catch2)

file(GLOB ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_executable(ballast_engine_tests ${ENGINE_TESTS})
target_link_libraries(ballast_engine_tests PRIVATE ballast_test_main ballast_engine)
catch_discover_tests(ballast_engine_tests TEST_PREFIX "engine: ")

file(GLOB SCENE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
add_executable(ballast_scene_tests ${SCENE_TESTS})
target_link_libraries(ballast_scene_tests PRIVATE ballast_test_main ballast_scene)
target_compile_definitions(ballast_scene_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(ballast_scene_tests TEST_PREFIX "scene: ")

file(GLOB STATS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stats/*.cpp)
add_executable(ballast_stats_tests ${STATS_TESTS})
target_link_libraries(ballast_stats_tests PRIVATE ballast_test_main ballast_stats)
target_compile_definitions(ballast_stats_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(ballast_stats_tests TEST_PREFIX "stats: ")

# The renderer through OSMesa (no display needed); the .vtu test parses with expat.
find_package(EXPAT REQUIRED)
file(GLOB RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
add_executable(ballast_render_tests ${RENDER_TESTS})
target_link_libraries(ballast_render_tests PRIVATE ballast_test_main ballast_render EXPAT::EXPAT
                                                   nlohmann_json::nlohmann_json)
# render_command_test.cpp runs the real `ballast render`.
target_compile_definitions(ballast_render_tests PRIVATE BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                        BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(ballast_render_tests ballast)
catch_discover_tests(ballast_render_tests TEST_PREFIX "render: ")

# End-to-end: the real `ballast` executable on a tiny scene.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(ballast_cli_tests ${CLI_TESTS})
target_link_libraries(ballast_cli_tests PRIVATE ballast_test_main nlohmann_json::nlohmann_json)
target_compile_definitions(ballast_cli_tests PRIVATE BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                     BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(ballast_cli_tests ballast)
catch_discover_tests(ballast_cli_tests TEST_PREFIX "cli: ")

# The job service without HTTP: store, queue, workers, pipeline (tiny repose runs).
file(GLOB JOBS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/jobs/*.cpp)
add_executable(ballast_jobs_tests ${JOBS_TESTS})
target_link_libraries(ballast_jobs_tests PRIVATE ballast_test_main ballast_jobs)
target_compile_definitions(ballast_jobs_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(ballast_jobs_tests TEST_PREFIX "jobs: ")

# The HTTP edge in process: request validation, problem mapping, and agreement with schemas/openapi.json.
file(GLOB SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp)
add_executable(ballast_server_tests ${SERVER_TESTS})
target_link_libraries(ballast_server_tests PRIVATE ballast_test_main ballast_server)
target_include_directories(ballast_server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# End-to-end cases start the real `ballast serve`; the finished tiny calibration's database is left in
# BALLAST_FIXTURE_DIR for the web-page tests.
target_compile_definitions(ballast_server_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                        BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                        BALLAST_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(ballast_server_tests ballast)
catch_discover_tests(ballast_server_tests TEST_PREFIX "server: " PROPERTIES TIMEOUT 1200)
