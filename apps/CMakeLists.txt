configure_file(navigator/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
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
