# The `ballast` command: git-style subcommands over the engine and the scene-file edge.
add_executable(ballast
  main.cpp
  help_texts.cpp
  lateral_command.cpp
  local_runs.cpp
  loop_command.cpp
  measure_heap_command.cpp
  render_command.cpp
  repose_command.cpp
  restore_command.cpp
  run_command.cpp
  serve_command.cpp
  shapes_command.cpp
  stats_commands.cpp
  submit_command.cpp
  synth_command.cpp
  task_command.cpp
  test_run_options.cpp
)
target_link_libraries(ballast PRIVATE ballast_scene ballast_stats ballast_loop ballast_server ballast_render)
# `ballast serve` serves the source tree's web page unless --web names another folder.
target_compile_definitions(ballast PRIVATE BALLAST_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
