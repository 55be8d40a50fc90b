# Closing the loop with measured data: measured conditions and the model's predictions with their seed
# noise, residual tests, the catalogue of candidate effects and model comparison. Decides which runs it needs
# and reads their results; it does not run the engine itself.
add_library(ballast_loop
  candidates.cpp
  comparison.cpp
  lateral_rounds.cpp
  observables.cpp
  predictions.cpp
  report_json.cpp
  stages.cpp
  residuals.cpp
  seed_pairing.cpp
)
target_include_directories(ballast_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_loop PUBLIC ballast_engine ballast_stats ballast_scene)
