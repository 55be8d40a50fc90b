# Catch2 (v2) tests, one executable per library; each test case is registered with CTest.
include(Catch)

add_library(ballast_test_main OBJECT test_main.cpp)
target_link_libraries(ballast_test_main PUBLIC Catch2::Catch2)

file(GLOB ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_executable(ballast_engine_tests ${ENGINE_TESTS})
target_link_libraries(ballast_engine_tests PRIVATE ballast_test_main ballast_engine)
catch_discover_tests(ballast_engine_tests TEST_PREFIX "engine: ")

file(GLOB LOOP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/loop/*.cpp)
add_executable(ballast_loop_tests ${LOOP_TESTS})
target_link_libraries(ballast_loop_tests PRIVATE ballast_test_main ballast_loop)
target_compile_definitions(ballast_loop_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(ballast_loop_tests TEST_PREFIX "loop: ")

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
# measure_heap_test.cpp sets the command's output beside engine::measure_heap's for the same spheres.
target_link_libraries(ballast_cli_tests PRIVATE ballast_test_main ballast_engine nlohmann_json::nlohmann_json)
target_compile_definitions(ballast_cli_tests PRIVATE BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                     BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(ballast_cli_tests ballast)
catch_discover_tests(ballast_cli_tests TEST_PREFIX "cli: ")

# The job service without HTTP: store, queue, workers, pipeline (tiny repose runs).
file(GLOB JOBS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/jobs/*.cpp)
add_executable(ballast_jobs_tests ${JOBS_TESTS})
target_link_libraries(ballast_jobs_tests PRIVATE ballast_test_main ballast_jobs)
target_compile_definitions(ballast_jobs_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                      BALLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                      BALLAST_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(ballast_jobs_tests ballast)
# The loop job through the queue ([loop-fixture]) is registered once below as the set-up of the "loop_job"
# fixture: it leaves its finished database for the web test's loop card.
catch_discover_tests(ballast_jobs_tests TEST_PREFIX "jobs: " TEST_SPEC "~[loop-fixture]")
add_test(NAME "jobs:a loop job through the queue gives the report of ballast loop, bit for bit (web fixture)"
         COMMAND ballast_jobs_tests "[loop-fixture]")
set_tests_properties("jobs:a loop job through the queue gives the report of ballast loop, bit for bit (web fixture)"
                     PROPERTIES FIXTURES_SETUP loop_job TIMEOUT 1200)

# The HTTP edge in process: request validation, problem mapping, and agreement with schemas/openapi.json.
file(GLOB SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp)
add_executable(ballast_server_tests ${SERVER_TESTS})
target_link_libraries(ballast_server_tests PRIVATE ballast_test_main ballast_server)
target_include_directories(ballast_server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# End-to-end cases start the real `ballast serve`; the finished tiny calibration's database and data folder
# are left in BALLAST_FIXTURE_DIR for the web-page test.
target_compile_definitions(ballast_server_tests PRIVATE BALLAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                        BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                        BALLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        BALLAST_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(ballast_server_tests ballast)
# Every case but the tiny calibration ([fixture]), which is registered once below as the set-up of the
# "tiny_calibration" fixture, so that one ctest run makes one calibration and the web test runs after it.
catch_discover_tests(ballast_server_tests TEST_PREFIX "server: " TEST_SPEC "~[fixture]" PROPERTIES TIMEOUT 1200)
add_test(NAME "server:tiny calibration end to end (web fixture)" COMMAND ballast_server_tests "[fixture]")
set_tests_properties("server:tiny calibration end to end (web fixture)" PROPERTIES
                     FIXTURES_SETUP tiny_calibration TIMEOUT 1200)

# The web page (web/) in Debian's headless Chromium, driven by playwright-core (web/node_modules, installed by
# scripts/setup), against the real `ballast serve` on copies of the tiny calibration's database and data
# folder. Without node, CTest reports the test as failed ("could not find executable"), not skipped.
find_program(NODE_EXECUTABLE node)
if(NOT NODE_EXECUTABLE)
  set(NODE_EXECUTABLE node)
endif()
add_test(NAME "web:job page, surface, heap pictures and form errors in headless Chromium"
         COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/job_page_test.mjs
                 --ballast $<TARGET_FILE:ballast>
                 --web ${PROJECT_SOURCE_DIR}/web
                 --fixture ${CMAKE_CURRENT_BINARY_DIR}/fixtures
                 --artifacts ${CMAKE_CURRENT_BINARY_DIR}/web-artifacts)
set_tests_properties("web:job page, surface, heap pictures and form errors in headless Chromium" PROPERTIES
                     FIXTURES_REQUIRED "tiny_calibration;loop_job" TIMEOUT 300)

# The fuzz targets' corpora, replayed (tests/fuzz; the fuzzing itself is scripts/fuzz).
add_subdirectory(fuzz)
