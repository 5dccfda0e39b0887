configure_file(navigator/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
# What a command does once its flags are read: run, match and a batch's drive with their
# outputs and summaries. The program and libnavigator.so (nav_batch_drive) share it.
add_library(nav_jobs STATIC
  navigator/args.cpp
  navigator/interrupt.cpp
  navigator/run_options.cpp
  navigator/run_setup.cpp
  navigator/run_replay.cpp
  navigator/run_summary.cpp
  navigator/run_job.cpp
  navigator/match_job.cpp
  navigator/match_config.cpp
  navigator/batch_drives.cpp
  navigator/batch_job.cpp
  navigator/map_area.cpp
  navigator/score_print.cpp
  navigator/track_export.cpp
  navigator/trace_observations.cpp
  navigator/report_model.cpp
  navigator/report_svg.cpp
  navigator/report_page.cpp)
target_include_directories(nav_jobs PUBLIC navigator PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(nav_jobs PUBLIC nav::core nav::gps nav::maps nav::mapmatch nav::fusion
  nlohmann_json::nlohmann_json)
nav_set_warnings(nav_jobs)

add_executable(navigator
  navigator/main.cpp
  navigator/cmd_inspect.cpp
  navigator/cmd_run.cpp
  navigator/cmd_import.cpp
  navigator/cmd_match.cpp
  navigator/cmd_eval.cpp
  navigator/cmd_simulate.cpp
  navigator/cmd_live.cpp
  navigator/live_sources.cpp
  navigator/live_session.cpp
  navigator/inspect_report.cpp
  navigator/cmd_report.cpp
  navigator/cmd_batch.cpp
  navigator/cmd_perturb.cpp
  navigator/eval_every.cpp)
target_include_directories(navigator PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated navigator)
target_link_libraries(navigator PRIVATE nav_jobs nav::core nav::gps nav::maps nav::mapmatch
  nav::fusion nav::sim nlohmann_json::nlohmann_json Threads::Threads)
nav_set_warnings(navigator)

# The push API in a dozen lines, built so that it stays right (docs/ENGINE.md).
add_executable(embed_example embed_example/main.cpp)
target_link_libraries(embed_example PRIVATE nav::maps nav::fusion)
nav_set_warnings(embed_example)
