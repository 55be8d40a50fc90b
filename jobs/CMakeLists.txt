# The job service without HTTP: job kinds, the SQLite store, the queue, worker threads and the calibration
# pipeline (design -> DEM repose runs -> fit with term selection -> optimum -> verification -> t test/TOST),
# and pictures of the runs' stored snapshots (render/).
add_library(ballast_jobs
  fault_points.cpp
  data_folder.cpp
  job_request.cpp
  job_restore.cpp
  job_types.cpp
  loop_stages.cpp
  pipeline_plan.cpp
  lateral_runner.cpp
  repose_runner.cpp
  run_files.cpp
  run_table.cpp
  run_task.cpp
  service.cpp
  slurm.cpp
  slurm_executor.cpp
  snapshot_pictures.cpp
  sqlite.cpp
  store.cpp
  surface_analysis.cpp
  verification_report.cpp
)
target_include_directories(ballast_jobs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ballast_jobs PUBLIC ballast_engine ballast_stats ballast_scene ballast_loop ballast_render nlohmann_json::nlohmann_json
                      SQLite::SQLite3 ZLIB::ZLIB Threads::Threads)
