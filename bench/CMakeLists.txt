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
