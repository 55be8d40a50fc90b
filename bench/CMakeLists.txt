# Commands that print performance figures (never timed unit tests).
add_executable(ballast_bench_settle settle.cpp)
target_link_libraries(ballast_bench_settle PRIVATE ballast_engine)
add_executable(ballast_bench_settle_clumps settle_clumps.cpp)
target_link_libraries(ballast_bench_settle_clumps PRIVATE ballast_engine)
add_executable(ballast_bench_repose repose.cpp)
target_link_libraries(ballast_bench_repose PRIVATE ballast_scene)
add_executable(ballast_bench_stiffness stiffness.cpp)
target_link_libraries(ballast_bench_stiffness PRIVATE ballast_scene)
add_executable(ballast_bench_lift lift.cpp)
target_link_libraries(ballast_bench_lift PRIVATE ballast_scene)
# The same repose case in ballast and in LIGGGHTS (docs/peer.md); needs `liggghts` (scripts/setup --peer).
add_executable(ballast_bench_peer peer.cpp liggghts_deck.cpp peer_summary.cpp)
target_link_libraries(ballast_bench_peer PRIVATE ballast_scene ballast_stats)
# Request latency of `ballast serve` idle and with its workers on DEM (issue 20's load figures).
add_executable(ballast_bench_load load.cpp)
target_link_libraries(ballast_bench_load PRIVATE nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(ballast_bench_load PRIVATE BALLAST_EXE="$<TARGET_FILE:ballast>"
                                                      BALLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ballast_bench_load ballast)
# The lateral resistance test at several bed sizes (issue 19's performance figures).
add_executable(ballast_bench_lateral lateral.cpp)
target_link_libraries(ballast_bench_lateral PRIVATE ballast_scene)
target_compile_definitions(ballast_bench_lateral PRIVATE BALLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
