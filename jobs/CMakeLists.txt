# What a command does once its flags are read: run, match and a batch's drive with their
# outputs, summaries and reports. The program (apps/) and libnavigator.so (nav_batch_drive,
# capi/) share it; it includes nothing of theirs.
add_library(nav_jobs STATIC
  args.cpp
  interrupt.cpp
  run_options.cpp
  run_setup.cpp
  run_replay.cpp
  run_summary.cpp
  run_job.cpp
  match_job.cpp
  match_config.cpp
  batch_drives.cpp
  batch_job.cpp
  map_area.cpp
  score_print.cpp
  track_export.cpp
  trace_observations.cpp
  report_model.cpp
  report_svg.cpp
  report_page.cpp
  report_parts.cpp
  match_report_page.cpp)
target_include_directories(nav_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nav_jobs PUBLIC nav::core nav::gps nav::maps nav::mapmatch nav::fusion
  nlohmann_json::nlohmann_json)
nav_set_warnings(nav_jobs)
