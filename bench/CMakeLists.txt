# Commands that print performance figures (never timed unit tests).
add_executable(ballast_bench_settle settle.cpp)
target_link_libraries(ballast_bench_settle PRIVATE ballast_engine)
add_executable(ballast_bench_settle_clumps settle_clumps.cpp)
target_link_libraries(ballast_bench_settle_clumps PRIVATE ballast_engine)
add_executable(ballast_bench_repose repose.cpp)
target_link_libraries(ballast_bench_repose PRIVATE ballast_scene)
