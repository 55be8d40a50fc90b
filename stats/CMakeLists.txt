# Response-surface statistics: designs, regression, term selection, ANOVA, optimisation, hypothesis tests and
# the laboratory repose statistics. Depends on Eigen only: no JSON, no engine (see shared STYLE.md).
add_library(ballast_stats
  anova.cpp
  box_search.cpp
  csv_table.cpp
  design.cpp
  desirability.cpp
  diagnostics.cpp
  distributions.cpp
  estimability.cpp
  factor.cpp
  fitted_model.cpp
  hypothesis_tests.cpp
  lab_repose.cpp
  optimize_target.cpp
  polynomial_coding.cpp
  random.cpp
  regression.cpp
  report_text.cpp
  response_surface.cpp
  selection.cpp
  surface_grid.cpp
  term.cpp
)
target_include_directories(ballast_stats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_stats PUBLIC Eigen3::Eigen)
